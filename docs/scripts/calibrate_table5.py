"""Calibrate Table 5 over TABLE5_PARAMETERS (docs/calibration.md §9, issue #13).

Usage: python docs/scripts/calibrate_table5.py [BUDGET [SEED [--resume] [--tag NAME]]]
(default 360 runs, seed 13; ``--tag NAME`` writes the outputs as ``..._NAME`` so that a second
search does not replace the first). The same search as

    dlfkit calibrate --target data/table5_dlf.csv --parameters table5 --budget 360 --seed 13 \\
        --tolerance 0.03 --out docs/scripts/out/calibrate_table5

(30 weights x 5 profiles per truck per search run; the best 3 re-run at 150 x 20 per truck on
the final seed, seed + 1,000,003, not used in the search). Also runs the current dlfkit defaults
(the nominal values) at the final size and seed for comparison. Writes into docs/scripts/out/:
calibrate_table5/ (the resumable run: run.json, evaluations.jsonl, result.json),
calibration_table5.json (the result, with the provenance header in its ``meta``),
calibration_table5.txt and calibration_table5_{residuals,front,sensitivity}.csv (every
evaluation is in the .json and in calibrate_table5/evaluations.jsonl).
"""

import sys
import time

import numpy as np


import _common as C
from dlfkit import dlf_spectrum
from dlfkit.calibration import TABLE5_PARAMETERS, spectrum_statistics, calibrate
from dlfkit.data import load_table
from dlfkit.units import INCH, LB_PER_IN, MPH

C.usage(__doc__, n_max=5)
argv = sys.argv[1:]
TAG = ""
if "--tag" in argv:
    k = argv.index("--tag")
    TAG = "_" + argv[k + 1]
    del argv[k:k + 2]
args = [a for a in argv if a != "--resume"]
BUDGET = int(args[0]) if args else 360
SEED = int(args[1]) if len(args) > 1 else 13
RESUME = "--resume" in sys.argv
RUN = C.OUT / f"calibrate_table5{TAG}"
SHOW = {"speed": (MPH, "mph"), "decay_length": (INCH, "in"),
        "spring_rate_front": (LB_PER_IN, "lb/in"), "spring_rate_drive": (LB_PER_IN, "lb/in"),
        "spring_rate_trailer": (LB_PER_IN, "lb/in")}


def shown(name, v):
    if name in SHOW and isinstance(v, float):
        return f"{v / SHOW[name][0]:.4g} {SHOW[name][1]}"
    return f"{v:.4g}" if isinstance(v, float) else repr(v)


target = load_table("dlf")
t0 = time.perf_counter()
res = calibrate(target, TABLE5_PARAMETERS, budget=BUDGET, seed=SEED, n_weights=30,
                n_profiles=5, final_weights=150, final_profiles=20, final_top=3,
                tolerance=0.03, out=RUN, resume=RUN.exists() and RESUME)
wall = time.perf_counter() - t0
# The nominal set (the dlfkit defaults) at the final size and seed, for comparison.
t1 = time.perf_counter()
fs = res.settings["final_seed"]
nominal = {}
for tr in target.index:
    st = spectrum_statistics(dlf_spectrum(tr, 150, 20, seed=fs, progress=False).frame,
                     ["mean", "sd", "lift_off_fraction"])
    nominal[tr] = st
wall_nominal = time.perf_counter() - t1
nom_row = res.evaluations[res.evaluations["stage"] == "nominal"].iloc[0]
nominal_objective = sum(
    ((nominal[tr][s][0] - target.loc[tr, s]) / max(nom_row[f"{tr}_{s}_se"], 1e-3)) ** 2
    for tr in target.index for s in ("mean", "sd"))

ev = res.evaluations
t_search = float(ev.loc[ev["stage"] != "final", "seconds"].sum())
t_final = float(ev.loc[ev["stage"] == "final", "seconds"].sum())
note = (f"search {BUDGET} runs at 30x5 per truck, seed {SEED}; final best 3 at 150x20 per truck, "
        f"seed {fs}; tolerance 0.03; run times summed over the evaluations (nice -n 10, 2 shared "
        f"cores): search {t_search:.0f} s, final {t_final:.0f} s; this invocation "
        f"{wall:.0f} s{' (resumed: evaluated candidates read back)' if RESUME else ''}; "
        f"nominal comparison {wall_nominal:.0f} s")
res.meta = {"header": C.header(note=note)}
res.save(C.OUT / f"calibration_table5{TAG}.json")
opts = {"parameters": [p.to_dict() for p in TABLE5_PARAMETERS], "budget": BUDGET, "seed": SEED,
        "final_seed": fs}
C.save_csv(res.residuals, f"calibration_table5{TAG}_residuals.csv", options=opts, note=note)
C.save_csv(res.front, f"calibration_table5{TAG}_front.csv", options=opts, note=note)
C.save_csv(res.sensitivity.reset_index(), f"calibration_table5{TAG}_sensitivity.csv", options=opts,
           note=note)

with C.Output(f"calibration_table5{TAG}.txt", options=opts, note=note) as out:
    out.print(f"run time: search {t_search:.0f} s ({t_search / 60:.1f} min) for "
              f"{(ev['stage'] != 'final').sum()} distinct search runs, final {t_final:.0f} s for "
              f"{(ev['stage'] == 'final').sum()} runs; this invocation {wall:.0f} s; nominal at "
              f"the final size {wall_nominal:.0f} s")
    out.print(f"reached (all eight within 0.03): {res.reached}; S2 highest and T4 lowest: "
              f"{res.extremes_match('mean')}")
    out.print("\nbest set:")
    for k, v in res.best.items():
        p = next(q for q in TABLE5_PARAMETERS if q.name == k)
        out.print(f"  {k:22s} {shown(k, v):>14s}   (nominal {shown(k, p.nominal)}, range "
                  f"{shown(k, p.lo) if p.lo is not None else p.choices})")
    out.print("\nresiduals at 150 x 20 per truck, final seed (se: clustered by weight):")
    out.print(res.residuals.to_string(index=False, float_format=lambda x: f"{x:.4f}"))
    out.print("\nnominal set (dlfkit defaults) at the same final size and seed:")
    for tr, st in nominal.items():
        m, s, lf = st["mean"], st["sd"], st["lift_off_fraction"]
        out.print(f"  {tr}: mean {m[0]:.3f} +- {m[1]:.3f} (paper {target.loc[tr, 'mean']:.3f}) "
                  f"sd {s[0]:.3f} +- {s[1]:.3f} (paper {target.loc[tr, 'sd']:.3f}) "
                  f"lift {lf[0]:.0%}")
    out.print(f"  objective (the search's fixed SE scale) {nominal_objective:.1f}")
    fin = ev[ev["stage"] == "final"]
    cols = ["objective", "lift_off", "iri_median", "distance"]
    stats = [f"{tr}_{s}" for tr in target.index for s in ("mean", "sd")]
    out.print("\nfinal candidates (150 x 20):")
    out.print(fin[cols + stats + [c for c in fin.columns if c.startswith("param_")]]
              .to_string(index=False, float_format=lambda x: f"{x:.4g}"))
    out.print("\nPareto front of the search (objective vs lift-off, deck IRI, distance):")
    front = res.front[res.front["stage"] != "final"]
    out.print(front[["stage"] + cols + stats].to_string(index=False,
                                                        float_format=lambda x: f"{x:.3f}"))
    out.print("\nsensitivity (screen regression effects over the full range; local SE):")
    out.print(res.sensitivity.to_string(float_format=lambda x: f"{x:.3g}"))
    out.print(f"\nsingular values of the scaled Jacobian: "
              f"{np.array2string(res.singular_values, precision=3)}")
    best_search = ev[ev["stage"] != "final"].nsmallest(5, "objective")
    out.print("\nbest 5 of the search (30 x 5, search seed):")
    out.print(best_search[["stage"] + cols + stats].to_string(index=False,
                                                             float_format=lambda x: f"{x:.3f}"))
