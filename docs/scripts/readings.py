"""Table 4's four readings (Eq 15 sqrt(4 S dg) vs one-sided sqrt(2 S dg)) x (gamma in cycles/m vs
rad/m) x (leaf vs linear suspension), all four trucks, common random numbers.

Run:  cd /work/main && PYTHONPATH=. /tmp/venv/bin/python docs/scripts/readings.py [NW NP SEED]
Writes docs/scripts/out/readings.csv and prints a markdown table.
Everything else at the dlfkit defaults (55 mph, gamma 0.05-3 c/m, approach 50 m, fade-in 10 m,
leaf: 4000/6000/6000 lb/in, friction 0.10, beta 0.1 in; linear: same rates, damping_ratio 0.10).
"""
import sys
import pandas as pd
sys.path.insert(0, "docs/scripts")
from _common import TRUCKS, PAPER, options, run, stats, deck_iri, Timer

NW, NP, SEED = (int(x) for x in (sys.argv[1:4] if len(sys.argv) > 3 else (40, 10, 11)))
READINGS = [("paper", "cycles"), ("one-sided", "cycles"), ("paper", "radians"),
            ("one-sided", "radians")]
rows = []
with Timer() as T:
    for conv, freq in READINGS:
        iri = None
        for susp in ("leaf", "linear"):
            opt = options(convention=conv, psd_frequency=freq, suspension=susp)
            for t in TRUCKS:
                fr = run(t, opt, NW, NP, SEED)
                if iri is None:
                    iri = deck_iri(fr, opt)   # roughness draws are the same for every truck
                rows.append({"convention": conv, "psd_frequency": freq, "suspension": susp,
                             "truck": t, **stats(fr), **iri})
                print(rows[-1], flush=True)
df = pd.DataFrame(rows)
df.to_csv("docs/scripts/out/readings.csv", index=False)
print(f"\n{NW} weights x {NP} profiles, seed {SEED}, {T.dt:.0f} s\n")
print("| reading | susp | IRI median (p10-p90) m/km | " + " | ".join(
    f"{t} mean±SE / SD / lift" for t in TRUCKS) + " |")
print("|---|---|---|" + "---|" * 4)
for (c, f, s), g in df.groupby(["convention", "psd_frequency", "suspension"], sort=False):
    g = g.set_index("truck")
    cells = [f"{g.loc[t,'mean']:.3f}±{g.loc[t,'se_mean']:.3f} / {g.loc[t,'sd']:.3f} / "
             f"{100*g.loc[t,'lift']:.0f}%" for t in TRUCKS]
    r = g.iloc[0]
    print(f"| {c}, {f} | {s} | {r.iri_median:.2f} ({r.iri_p10:.2f}-{r.iri_p90:.2f}) | "
          + " | ".join(cells) + " |")
print("| paper Table 5 | | | " + " | ".join(f"{PAPER[t][0]} / {PAPER[t][1]}" for t in TRUCKS) + " |")
