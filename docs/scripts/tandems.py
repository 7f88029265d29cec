"""Table 5 with the tandems lumped (the paper's), as walking beams and as independent axles.

Usage: python docs/scripts/tandems.py [N_WEIGHTS N_PROFILES SEED]   default 150 10 2024
The dlfkit default set (S7, docs/calibration.md §7-§8) with TruckAssumptions.tandems set to each
arrangement, on common random numbers (same weights, roughness and phases), 4 trucks. Prints, per
arrangement and truck, mean ± SE clustered by weight / SD / lift-off fraction, and the wall time
of each arrangement's run; writes docs/scripts/out/tandems_<NW>x<NP>_s<SEED>.txt with a header.
"""
import sys
import time
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent))
from _common import TRUCKS, Output, options, usage  # noqa: E402

from dlfkit import dlf_spectrum  # noqa: E402
from dlfkit.montecarlo import table5  # noqa: E402

usage(__doc__)
args = sys.argv[1:]
NW, NP, SEED = (int(args[0]), int(args[1]), int(args[2])) if len(args) == 3 else (150, 10, 2024)
ARR = ("lumped", "walking_beam", "independent")
opts = {a: options("S7", tandems=a) for a in ARR}
dlf_spectrum("T5", 1, 2, seed=SEED, options=opts["walking_beam"], progress=False)   # compile
with Output(f"tandems_{NW}x{NP}_s{SEED}.txt", options=opts,
            note=f"set S7 + tandems; {NW} weights x {NP} profiles, seed {SEED}; columns: "
                 "truck:mean±SE(clustered by weight)/SD/lift-off fraction; wall time") as out:
    for a, opt in opts.items():
        t0 = time.perf_counter()
        sp = {t: dlf_spectrum(t, NW, NP, seed=SEED, options=opt, progress=False) for t in TRUCKS}
        wall = time.perf_counter() - t0
        tb = table5(sp)
        se = {t: s.frame.groupby("weight_index")["dlf"].mean().std(ddof=1) / np.sqrt(NW)
              for t, s in sp.items()}
        out.print(f"{a:>12} " + " ".join(
            f"{r.truck}:{r['mean']:.3f}±{se[r.truck]:.3f}/{r.sd:.3f}/{r.lift_off_fraction:.2f}"
            for _, r in tb.iterrows()) + f"  wall {wall:.1f} s")
