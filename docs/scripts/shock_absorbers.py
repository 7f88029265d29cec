"""Table 5 with leaf springs plus parallel shock absorbers (docs/calibration.md §7).

Usage: python docs/scripts/shock_absorbers.py ZETA [ZETA ...]   e.g. 0.2 0.3
Set C9 (docs/calibration.md §8) with TruckAssumptions.shock_damping_ratio = ZETA; 150 weights x
10 profiles x 4 trucks, seed 2024 (about a minute per ZETA on 2 cores). Prints, per truck,
mean ± SE clustered by weight / SD / lift-off fraction, and writes
docs/scripts/out/shock_absorbers_<ZETA-ZETA...>.txt with a provenance header.
"""
import sys
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent))
from _common import TRUCKS, Output, options, usage  # noqa: E402

from dlfkit import dlf_spectrum  # noqa: E402
from dlfkit.montecarlo import table5  # noqa: E402

usage(__doc__)
zetas = [float(a) for a in sys.argv[1:]] or [0.3]
NW, NP, SEED = 150, 10, 2024
opts = {z: options("C9", shock_damping_ratio=z) for z in zetas}
with Output(f"shock_absorbers_{'-'.join(f'{z:g}' for z in zetas)}.txt",
            options={f"zeta={z:g}": o for z, o in opts.items()},
            note=f"set C9 + shock_damping_ratio = zeta; {NW} weights x {NP} profiles, seed {SEED}; "
                 "columns: truck:mean±SE(clustered by weight)/SD/lift-off fraction") as out:
    for z, opt in opts.items():
        sp = {t: dlf_spectrum(t, NW, NP, seed=SEED, options=opt, progress=False) for t in TRUCKS}
        tb = table5(sp)
        se = {t: s.frame.groupby("weight_index")["dlf"].mean().std(ddof=1) / np.sqrt(NW)
              for t, s in sp.items()}
        out.print(f"{z:g} " + " ".join(
            f"{r.truck}:{r['mean']:.3f}±{se[r.truck]:.3f}/{r.sd:.3f}/{r.lift_off_fraction:.2f}"
            for _, r in tb.iterrows()))
