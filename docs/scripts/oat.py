"""One-at-a-time sensitivity of mean DLF, SD and lift-off to each open assumption (CRN).

Run (repository root, after `pip install -e .`):  python docs/scripts/oat.py BASELINE [NW NP SEED]
(the calibration ran `python docs/scripts/oat.py radians-leaf 30 10 7`, about 4 minutes)
BASELINE is a key of _common.CONFIGS (default "radians-leaf"). Every row changes ONE thing from
the baseline; all rows share the seed (same weights, roughness draws and profile phases).
Writes docs/scripts/out/oat_<BASELINE>.csv and .txt (with headers): a markdown table of changes
vs the baseline.
"""
import dataclasses
import sys
from pathlib import Path

import pandas as pd

sys.path.insert(0, str(Path(__file__).resolve().parent))
from _common import TRUCKS, Output, config, options, run, save_csv, stats, usage  # noqa: E402

usage(__doc__)

BASE = sys.argv[1] if len(sys.argv) > 1 else "radians-leaf"
NW, NP, SEED = (int(x) for x in (sys.argv[2:5] if len(sys.argv) > 4 else (30, 10, 7)))
opt0 = config(BASE)
# (label, overrides in _common's study units: mph, lb/in, in, c/m, m, s; trucks)
CASES = [
    ("speed 40 mph", {"speed": 40}, TRUCKS),
    ("speed 70 mph", {"speed": 70}, TRUCKS),
    ("gamma 0.01-10 c/m", {"gamma_range": (0.01, 10.0)}, TRUCKS),
    ("gamma 0.05-1.5 c/m", {"gamma_range": (0.05, 1.5)}, TRUCKS),
    ("a, n per profile", {"roughness_per": "profile"}, TRUCKS),
    ("approach 20 m", {"approach_length": 20.0}, TRUCKS),
    ("approach 100 m", {"approach_length": 100.0}, TRUCKS),
    ("no lift-off (tensile contact)", {"lift_off": False}, TRUCKS),
    ("dt 0.0005 s", {"dt": 0.0005}, TRUCKS),
    ("friction_ratio 0.05", {"friction_ratio": 0.05}, TRUCKS),
    ("friction_ratio 0.15", {"friction_ratio": 0.15}, TRUCKS),
    ("decay_length 0.05 in", {"decay_length": 0.05}, TRUCKS),
    ("decay_length 0.25 in", {"decay_length": 0.25}, TRUCKS),
    ("decay_length 0.5 in", {"decay_length": 0.5}, TRUCKS),
    ("initial_friction +1", {"initial_friction": 1.0}, TRUCKS),
    ("initial_friction -1", {"initial_friction": -1.0}, TRUCKS),
    ("spring_rate_front 3000 lb/in", {"spring_rate_front": 3000}, TRUCKS),
    ("spring_rate_front 6000 lb/in", {"spring_rate_front": 6000}, TRUCKS),
    ("spring_rate_drive 4000 lb/in", {"spring_rate_drive": 4000}, TRUCKS),
    ("spring_rate_drive 10000 lb/in", {"spring_rate_drive": 10000}, TRUCKS),
    ("spring_rate_trailer 4000 lb/in", {"spring_rate_trailer": 4000}, ("T4", "T5")),
    ("spring_rate_trailer 10000 lb/in", {"spring_rate_trailer": 10000}, ("T4", "T5")),
    ("linear susp. zeta 0.1", {"suspension": "linear", "damping_ratio": 0.1}, TRUCKS),
    ("linear susp. zeta 0.3", {"suspension": "linear", "damping_ratio": 0.3}, TRUCKS),
    ("tire_rate 5000 lb/in", {"tire_rate": 5000}, TRUCKS),
    ("tire_rate 7500 lb/in", {"tire_rate": 7500}, TRUCKS),
    ("tires_other_axle 2", {"tires_other_axle": 2}, TRUCKS),
    ("tire damping zeta_t 0.03", {"tire_damping_ratio": 0.03}, TRUCKS),
    ("tire damping zeta_t 0.06", {"tire_damping_ratio": 0.06}, TRUCKS),
    ("single_unit_rear 'rear' (1500 lb)", {"single_unit_rear": "rear"}, ("S2", "S3")),
    ("t4_axles (1,2,1)", {"t4_axles": (1, 2, 1)}, ("T4",)),
    ("overhang_ratio 0", {"overhang_ratio": 0.0}, TRUCKS),
    ("overhang_ratio 0.5", {"overhang_ratio": 0.5}, TRUCKS),
    ("tractor_cg_fraction 0.3", {"tractor_cg_fraction": 0.3}, ("T4", "T5")),
    ("tractor_cg_fraction 0.5", {"tractor_cg_fraction": 0.5}, ("T4", "T5")),
    ("fifth_wheel_fraction 0.9", {"fifth_wheel_fraction": 0.9}, ("T4", "T5")),
]


def one(t, opt):
    return stats(run(t, opt, NW, NP, SEED), n_boot=50)


out = Output(f"oat_{BASE}.txt", options={"baseline": opt0, "cases": [[c[0], c[1]] for c in CASES]},
             note=f"{NW} weights x {NP} profiles, seed {SEED}; every case = baseline + its overrides")
rows = []
base = {t: one(t, opt0) for t in TRUCKS}
for t in TRUCKS:
    rows.append({"case": "baseline", "truck": t, **base[t]})
out.print("baseline", {t: (round(float(b["mean"]), 3), round(float(b["sd"]), 3), b["lift"])
                       for t, b in base.items()})
for label, over, trucks in CASES:
    n0 = len(rows)
    opt = options(BASE, **over)
    for t in trucks:
        try:
            s = one(t, opt)
        except ValueError as e:          # e.g. a weight split impossible for some draws
            out.print(label, t, "ERROR", e); continue
        rows.append({"case": label, "truck": t, **s})
    out.print(label, [(r["truck"], round(float(r["mean"] - base[r["truck"]]["mean"]), 3),
                       round(float(r["sd"] - base[r["truck"]]["sd"]), 3), r["lift"])
                      for r in rows[n0:]])
df = pd.DataFrame(rows)
save_csv(df, f"oat_{BASE}.csv", options={"baseline": opt0})

out.print(f"\nBaseline {BASE}: {NW} weights x {NP} profiles, seed {SEED}")
out.print("| case | " + " | ".join(f"{t} dmean / dSD / lift" for t in TRUCKS) + " |")
out.print("|---|" + "---|" * 4)
b = df[df.case == "baseline"].set_index("truck")
out.print("| **baseline** (mean / SD / lift) | " + " | ".join(
    f"{b.loc[t,'mean']:.3f}±{b.loc[t,'se_mean']:.3f} / {b.loc[t,'sd']:.3f} / {100*b.loc[t,'lift']:.0f}%"
    for t in TRUCKS) + " |")
for label, g in df[df.case != "baseline"].groupby("case", sort=False):
    g = g.set_index("truck")
    cells = [(f"{g.loc[t,'mean']-b.loc[t,'mean']:+.3f} / {g.loc[t,'sd']-b.loc[t,'sd']:+.3f} / "
              f"{100*g.loc[t,'lift']:.0f}%") if t in g.index else "-" for t in TRUCKS]
    out.print(f"| {label} | " + " | ".join(cells) + " |")
out.close()
