"""Exploration: does plausible axle-hop damping remove lift-off, and what DLF remains?

Vehicle variants of the study's base set "literal" (docs/calibration.md §8; tire damping
c = 2 zeta_t sqrt(k_t m_axle) per axle group, TruckAssumptions.tire_damping_ratio) x three readings
of Table 4, 4 trucks, CRN.

Run (repository root, after `pip install -e .`):  python docs/scripts/explore_damping.py [NW NP SEED]
(the calibration ran 20 10 11). Writes docs/scripts/out/explore_damping.csv and .txt (headers).
"""
import sys
from pathlib import Path

import pandas as pd

sys.path.insert(0, str(Path(__file__).resolve().parent))
from _common import TRUCKS, Output, options, run, save_csv, stats, usage  # noqa: E402

usage(__doc__)

NW, NP, SEED = (int(x) for x in (sys.argv[1:4] if len(sys.argv) > 3 else (20, 10, 11)))
VARIANTS = {
    "leaf": {},
    "leaf + tire z0.05": {"tire_damping_ratio": 0.05},
    "leaf + tire z0.10": {"tire_damping_ratio": 0.10},
    "leaf, 2 tires/other axle, tire z0.05": {"tires_other_axle": 2, "tire_damping_ratio": 0.05},
    "linear z0.2 + tire z0.05": {"suspension": "linear", "damping_ratio": 0.2,
                                 "tire_damping_ratio": 0.05},
    "linear z0.3": {"suspension": "linear", "damping_ratio": 0.3},
}
READINGS = [("paper", "cycles"), ("one-sided", "cycles"), ("paper", "radians")]
note = f"{NW} weights x {NP} profiles, seed {SEED}; variants are overrides of the set 'literal'"
out = Output("explore_damping.txt", options={"readings": READINGS, "variants": VARIANTS},
             note=note)
rows = []
for conv, freq in READINGS:
    for name, over in VARIANTS.items():
        opt = options("literal", convention=conv, psd_frequency=freq, **over)
        for t in TRUCKS:
            fr = run(t, opt, NW, NP, SEED)
            s = stats(fr, n_boot=100)
            rows.append({"reading": f"{conv},{freq}", "variant": name, "truck": t, **s})
        g = pd.DataFrame(rows[-4:])
        out.print(f"{conv:9s} {freq:7s} {name:38s} " + "  ".join(
            f"{r.truck} {r['mean']:.3f}/{r.sd:.3f}/{r.lift:.0%}" for _, r in g.iterrows()))
out.close()
save_csv(pd.DataFrame(rows), "explore_damping.csv",
         options={"readings": READINGS, "variants": VARIANTS}, note=note)
