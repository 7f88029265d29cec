"""Markdown table of docs/scripts/out/readings.csv (written by readings.py) -> out/readings.md.

Run (repository root):  python docs/scripts/readings_table.py
"""
import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))
from _common import Output, read_csv, usage  # noqa: E402

usage(__doc__)
T = ("S2", "S3", "T4", "T5")
df = read_csv("readings.csv")
lines = ["| reading (amplitude, γ unit) | suspension | deck IRI median (p10–p90) m/km | "
         + " | ".join(f"{t} mean ± SE / SD / lift" for t in T) + " |",
         "|---|---|---|" + "---|" * 4]
for (c, f, s), g in df.groupby(["convention", "psd_frequency", "suspension"], sort=False):
    g = g.set_index("truck"); r = g.iloc[0]
    amp = "√(4SΔγ)" if c == "paper" else "√(2SΔγ)"
    lines.append(f"| {amp}, {f}/m | {s} | {r.iri_median:.2f} ({r.iri_p10:.2f}–{r.iri_p90:.2f}) | "
                 + " | ".join(f"{g.loc[t,'mean']:.3f} ± {g.loc[t,'se_mean']:.3f} / "
                              f"{g.loc[t,'sd']:.3f} / {100*g.loc[t,'lift']:.0f} %" for t in T)
                 + " |")
with Output("readings.md", note="table of out/readings.csv (see its header)") as out:
    for ln in lines:
        out.print(ln)
