"""Table 4's four readings (Eq 15 sqrt(4 S dg) vs one-sided sqrt(2 S dg)) x (gamma in cycles/m vs
rad/m) x (leaf vs linear suspension), all four trucks, common random numbers.

Run (repository root, after `pip install -e .`):  python docs/scripts/readings.py [NW NP SEED]
(the calibration ran 40 10 11, about 70 s). Writes docs/scripts/out/readings.csv and
readings.txt (with headers); docs/scripts/readings_table.py turns the csv into readings.md.
Everything else is the study's base set "literal" (docs/calibration.md §8): 55 mph, gamma
0.05-3 c/m, approach 50 m, fade-in 10 m, leaf 4000/6000/6000 lb/in, friction 0.10, beta 0.1 in,
4 tires per other axle, no tire damping, no shocks; linear: same rates, damping_ratio 0.10.
"""
import sys
from pathlib import Path

import pandas as pd

sys.path.insert(0, str(Path(__file__).resolve().parent))
from _common import (TRUCKS, PAPER, Output, options, run, save_csv, stats, deck_iri,  # noqa: E402
                     usage, Timer)

usage(__doc__)
NW, NP, SEED = (int(x) for x in (sys.argv[1:4] if len(sys.argv) > 3 else (40, 10, 11)))
READINGS = [("paper", "cycles"), ("one-sided", "cycles"), ("paper", "radians"),
            ("one-sided", "radians")]
opts = {f"{c},{f},{s}": options("literal", convention=c, psd_frequency=f, suspension=s)
        for c, f in READINGS for s in ("leaf", "linear")}
out = Output("readings.txt", options=opts, note=f"{NW} weights x {NP} profiles, seed {SEED}")
rows = []
with Timer() as T:
    for conv, freq in READINGS:
        iri = None
        for susp in ("leaf", "linear"):
            opt = opts[f"{conv},{freq},{susp}"]
            for t in TRUCKS:
                fr = run(t, opt, NW, NP, SEED)
                if iri is None:
                    iri = deck_iri(fr, opt)   # roughness draws are the same for every truck
                rows.append({"convention": conv, "psd_frequency": freq, "suspension": susp,
                             "truck": t, **stats(fr), **iri})
                out.print(rows[-1])
df = pd.DataFrame(rows)
save_csv(df, "readings.csv", options=opts, note=f"{NW} weights x {NP} profiles, seed {SEED}")
out.print(f"\n{NW} weights x {NP} profiles, seed {SEED}, {T.dt:.0f} s\n")
out.print("| reading | susp | IRI median (p10-p90) m/km | " + " | ".join(
    f"{t} mean±SE / SD / lift" for t in TRUCKS) + " |")
out.print("|---|---|---|" + "---|" * 4)
for (c, f, s), g in df.groupby(["convention", "psd_frequency", "suspension"], sort=False):
    g = g.set_index("truck")
    cells = [f"{g.loc[t,'mean']:.3f}±{g.loc[t,'se_mean']:.3f} / {g.loc[t,'sd']:.3f} / "
             f"{100*g.loc[t,'lift']:.0f}%" for t in TRUCKS]
    r = g.iloc[0]
    out.print(f"| {c}, {f} | {s} | {r.iri_median:.2f} ({r.iri_p10:.2f}-{r.iri_p90:.2f}) | "
              + " | ".join(cells) + " |")
out.print("| paper Table 5 | | | " + " | ".join(f"{PAPER[t][0]} / {PAPER[t][1]}" for t in TRUCKS)
          + " |")
out.close()
