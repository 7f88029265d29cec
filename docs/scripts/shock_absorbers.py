"""Table 5 with leaf springs plus parallel shock absorbers (calibration.md §7).

Usage: PYTHONPATH=. python docs/scripts/shock_absorbers.py 0.0 0.2 0.3  (zeta values)
"""
import sys
import numpy as np, dlfkit
from dlfkit.montecarlo import table5, SpectrumOptions
from dlfkit.vehicles.paper_trucks import TruckAssumptions
for z in [float(a) for a in sys.argv[1:]]:
    opt = SpectrumOptions(assumptions=TruckAssumptions(shock_damping_ratio=z))
    sp = {t: dlfkit.dlf_spectrum(t, 150, 10, seed=2024, options=opt, progress=False) for t in ["S2","S3","T4","T5"]}
    tb = table5(sp)
    se = {t: s.frame.groupby("weight_index")["dlf"].mean().std(ddof=1)/np.sqrt(150) for t, s in sp.items()}
    print(z, " ".join(f"{r.truck}:{r['mean']:.3f}±{se[r.truck]:.3f}/{r.sd:.3f}/{r.lift_off_fraction:.2f}" for _, r in tb.iterrows()), flush=True)
