"""Print the markdown table of docs/scripts/out/readings.csv (written by readings.py)."""
import pandas as pd
T = ("S2", "S3", "T4", "T5")
df = pd.read_csv("docs/scripts/out/readings.csv")
print("| reading (amplitude, γ unit) | suspension | deck IRI median (p10–p90) m/km | "
      + " | ".join(f"{t} mean ± SE / SD / lift" for t in T) + " |")
print("|---|---|---|" + "---|" * 4)
for (c, f, s), g in df.groupby(["convention", "psd_frequency", "suspension"], sort=False):
    g = g.set_index("truck"); r = g.iloc[0]
    amp = "√(4SΔγ)" if c == "paper" else "√(2SΔγ)"
    print(f"| {amp}, {f}/m | {s} | {r.iri_median:.2f} ({r.iri_p10:.2f}–{r.iri_p90:.2f}) | " + " | ".join(
        f"{g.loc[t,'mean']:.3f} ± {g.loc[t,'se_mean']:.3f} / {g.loc[t,'sd']:.3f} / {100*g.loc[t,'lift']:.0f} %"
        for t in T) + " |")
