"""Exploration: does plausible axle-hop damping remove lift-off, and what DLF remains?

Vehicle variants (tire damping added by building the trucks directly, c = 2 zeta_t sqrt(k_t m_axle)
per axle group; not a TruckAssumptions field) x three readings of Table 4, 4 trucks, CRN.

Run:  cd /work/main && PYTHONPATH=. /tmp/venv/bin/python docs/scripts/explore_damping.py [NW NP SEED]
Writes docs/scripts/out/explore_damping.csv.
"""
import sys
import pandas as pd
sys.path.insert(0, "docs/scripts")
from _common import TRUCKS, options, run, stats, tire_damping_ratio

NW, NP, SEED = (int(x) for x in (sys.argv[1:4] if len(sys.argv) > 3 else (20, 10, 11)))
VARIANTS = {
    "leaf": ({}, 0.0),
    "leaf + tire z0.05": ({}, 0.05),
    "leaf + tire z0.10": ({}, 0.10),
    "leaf, 2 tires/other axle, tire z0.05": ({"tires_other_axle": 2}, 0.05),
    "linear z0.2 + tire z0.05": ({"suspension": "linear", "damping_ratio": 0.2}, 0.05),
    "linear z0.3": ({"suspension": "linear", "damping_ratio": 0.3}, 0.0),
}
READINGS = [("paper", "cycles"), ("one-sided", "cycles"), ("paper", "radians")]
rows = []
for conv, freq in READINGS:
    for name, (akw, zt) in VARIANTS.items():
        opt = options(convention=conv, psd_frequency=freq, **akw)
        for t in TRUCKS:
            fr = run(t, opt, NW, NP, SEED, modify=tire_damping_ratio(zt) if zt else None)
            s = stats(fr, n_boot=100)
            rows.append({"reading": f"{conv},{freq}", "variant": name, "truck": t, **s})
        g = pd.DataFrame(rows[-4:])
        print(f"{conv:9s} {freq:7s} {name:38s} " + "  ".join(
            f"{r.truck} {r['mean']:.3f}/{r.sd:.3f}/{r.lift:.0%}" for _, r in g.iterrows()), flush=True)
pd.DataFrame(rows).to_csv("docs/scripts/out/explore_damping.csv", index=False)
