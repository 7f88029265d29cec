"""One-at-a-time sensitivity of mean DLF, SD and lift-off to each open assumption (CRN).

Run:  cd /work/main && PYTHONPATH=. /tmp/venv/bin/python docs/scripts/oat.py BASELINE [NW NP SEED]
BASELINE is a key of _common.CONFIGS (default "radians-leaf"). Every row changes ONE thing from
the baseline; all rows share the seed (same weights, roughness draws and profile phases).
Writes docs/scripts/out/oat_<BASELINE>.csv and prints a markdown table of changes vs baseline.
"""
import dataclasses
import sys
import pandas as pd
sys.path.insert(0, "docs/scripts")
from _common import TRUCKS, config, run, stats, tire_damping_ratio, INCH, LB_PER_IN, MPH

BASE = sys.argv[1] if len(sys.argv) > 1 else "radians-leaf"
NW, NP, SEED = (int(x) for x in (sys.argv[2:5] if len(sys.argv) > 4 else (30, 10, 7)))
opt0, zt0 = config(BASE)
A0 = opt0.assumptions
lb = LB_PER_IN
# (label, kind, field, value, trucks)   kind: "opt" | "A" | "zt" (tire damping ratio)
CASES = [
    ("speed 40 mph", "opt", "speed", 40 * MPH, TRUCKS),
    ("speed 70 mph", "opt", "speed", 70 * MPH, TRUCKS),
    ("gamma 0.01-10 c/m", "opt", "gamma_range", (0.01, 10.0), TRUCKS),
    ("gamma 0.05-1.5 c/m", "opt", "gamma_range", (0.05, 1.5), TRUCKS),
    ("a, n per profile", "opt", "roughness_per", "profile", TRUCKS),
    ("approach 20 m", "opt", "approach_length", 20.0, TRUCKS),
    ("approach 100 m", "opt", "approach_length", 100.0, TRUCKS),
    ("no lift-off (tensile contact)", "opt", "lift_off", False, TRUCKS),
    ("dt 0.0005 s", "opt", "dt", 0.0005, TRUCKS),
    ("friction_ratio 0.05", "A", "friction_ratio", 0.05, TRUCKS),
    ("friction_ratio 0.15", "A", "friction_ratio", 0.15, TRUCKS),
    ("decay_length 0.05 in", "A", "decay_length", 0.05 * INCH, TRUCKS),
    ("decay_length 0.25 in", "A", "decay_length", 0.25 * INCH, TRUCKS),
    ("decay_length 0.5 in", "A", "decay_length", 0.5 * INCH, TRUCKS),
    ("initial_friction +1", "A", "initial_friction", 1.0, TRUCKS),
    ("initial_friction -1", "A", "initial_friction", -1.0, TRUCKS),
    ("spring_rate_front 3000 lb/in", "A", "spring_rate_front", 3000 * lb, TRUCKS),
    ("spring_rate_front 6000 lb/in", "A", "spring_rate_front", 6000 * lb, TRUCKS),
    ("spring_rate_drive 4000 lb/in", "A", "spring_rate_drive", 4000 * lb, TRUCKS),
    ("spring_rate_drive 10000 lb/in", "A", "spring_rate_drive", 10000 * lb, TRUCKS),
    ("spring_rate_trailer 4000 lb/in", "A", "spring_rate_trailer", 4000 * lb, ("T4", "T5")),
    ("spring_rate_trailer 10000 lb/in", "A", "spring_rate_trailer", 10000 * lb, ("T4", "T5")),
    ("linear susp. zeta 0.1", "A2", {"suspension": "linear", "damping_ratio": 0.1}, None, TRUCKS),
    ("linear susp. zeta 0.3", "A2", {"suspension": "linear", "damping_ratio": 0.3}, None, TRUCKS),
    ("tire_rate 5000 lb/in", "A", "tire_rate", 5000 * lb, TRUCKS),
    ("tire_rate 7500 lb/in", "A", "tire_rate", 7500 * lb, TRUCKS),
    ("tires_other_axle 2", "A", "tires_other_axle", 2, TRUCKS),
    ("tire damping zeta_t 0.03", "zt", None, 0.03, TRUCKS),
    ("tire damping zeta_t 0.06", "zt", None, 0.06, TRUCKS),
    ("single_unit_rear 'rear' (1500 lb)", "A", "single_unit_rear", "rear", ("S2", "S3")),
    ("t4_axles (1,2,1)", "A", "t4_axles", (1, 2, 1), ("T4",)),
    ("overhang_ratio 0", "A", "overhang_ratio", 0.0, TRUCKS),
    ("overhang_ratio 0.5", "A", "overhang_ratio", 0.5, TRUCKS),
    ("tractor_cg_fraction 0.3", "A", "tractor_cg_fraction", 0.3, ("T4", "T5")),
    ("tractor_cg_fraction 0.5", "A", "tractor_cg_fraction", 0.5, ("T4", "T5")),
    ("fifth_wheel_fraction 0.9", "A", "fifth_wheel_fraction", 0.9, ("T4", "T5")),
]


def one(t, opt, zt):
    zt_mod = tire_damping_ratio(zt) if zt else None
    return stats(run(t, opt, NW, NP, SEED, modify=zt_mod), n_boot=50)


rows = []
base = {t: one(t, opt0, zt0) for t in TRUCKS}
for t in TRUCKS:
    rows.append({"case": "baseline", "truck": t, **base[t]})
print("baseline", {t: (round(b["mean"], 3), round(b["sd"], 3), b["lift"]) for t, b in base.items()},
      flush=True)
for label, kind, fld, val, trucks in CASES:
    n0 = len(rows)
    for t in trucks:
        opt, zt = opt0, zt0
        if kind == "opt":
            opt = dataclasses.replace(opt0, **{fld: val})
        elif kind == "A":
            opt = dataclasses.replace(opt0, assumptions=dataclasses.replace(A0, **{fld: val}))
        elif kind == "A2":
            opt = dataclasses.replace(opt0, assumptions=dataclasses.replace(A0, **fld))
        else:
            zt = val
        try:
            s = one(t, opt, zt)
        except ValueError as e:          # e.g. a weight split impossible for some draws
            print(label, t, "ERROR", e); continue
        rows.append({"case": label, "truck": t, **s})
    print(label, [(r["truck"], round(r["mean"] - base[r["truck"]]["mean"], 3),
                   round(r["sd"] - base[r["truck"]]["sd"], 3), r["lift"])
                  for r in rows[n0:]], flush=True)
df = pd.DataFrame(rows)
df.to_csv(f"docs/scripts/out/oat_{BASE}.csv", index=False)

print(f"\nBaseline {BASE}: {NW} weights x {NP} profiles, seed {SEED}")
print("| case | " + " | ".join(f"{t} dmean / dSD / lift" for t in TRUCKS) + " |")
print("|---|" + "---|" * 4)
b = df[df.case == "baseline"].set_index("truck")
print("| **baseline** (mean / SD / lift) | " + " | ".join(
    f"{b.loc[t,'mean']:.3f}±{b.loc[t,'se_mean']:.3f} / {b.loc[t,'sd']:.3f} / {100*b.loc[t,'lift']:.0f}%"
    for t in TRUCKS) + " |")
for label, g in df[df.case != "baseline"].groupby("case", sort=False):
    g = g.set_index("truck")
    cells = [(f"{g.loc[t,'mean']-b.loc[t,'mean']:+.3f} / {g.loc[t,'sd']-b.loc[t,'sd']:+.3f} / "
              f"{100*g.loc[t,'lift']:.0f}%") if t in g.index else "-" for t in TRUCKS]
    print(f"| {label} | " + " | ".join(cells) + " |")
