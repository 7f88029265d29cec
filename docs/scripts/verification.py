"""The engine verification numbers quoted in the issue note.

Run (repository root, after `pip install -e .`):  python docs/scripts/verification.py
"""
import sys
import numpy as np, dlfkit
from dlfkit import Bridge, simulate
from dlfkit.bridges import fryba_midspan_deflection
from dlfkit.vehicles import MovingForce, SprungMass, paper_truck

if any(a in ("-h", "--help") for a in sys.argv[1:]):
    print(__doc__.strip()); raise SystemExit(0)
b = Bridge.paper_example()
for alpha in (0.1, 0.5, 1.0):
    v = alpha*2*b.natural_frequencies[0]*b.span
    r = simulate(MovingForce([1e5]), b, v, approach_length=0.0, free_vibration=2/b.natural_frequencies[0])
    y = fryba_midspan_deflection(r.t, 1e5, v, b)
    print(f"Fryba alpha={alpha}: max rel err {abs(r.max_dynamic[0]/y.max()-1):.2e}, history err/peak {np.abs(r.midspan_deflection-y).max()/y.max():.2e}, DAF {r.dlf:.4f}")
yb = Bridge(25.0, 2.87e9*2.9, 2303.0, damping_ratio=0.0)
r = simulate(SprungMass(5750, 1.595e6), yb, 100/3.6, approach_length=0.0)
print(f"Biggs sprung mass: max {r.max_dynamic[0]*1e3:.4f} mm (2.407), DAF {r.dlf:.4f} (1.091)")
r = simulate(paper_truck("T5", 200e3), b, 0.5, approach_length=1.0, history=False)
print(f"creeping T5 DLF {r.dlf:.5f}")
prof = dlfkit.RoadProfile.from_psd(0.002e-4, 1.92, start=-80, end=80, dx=0.02, convention="one-sided", seed=7)
for name, w, kw in [("S2",70e3,{}),("T5",200e3,{}),("T5",200e3,dict(suspension="linear"))]:
    tr = paper_truck(name, w, **kw)
    d = [simulate(tr, b, 24.6, prof, dt=dt, history=False).dlf for dt in (1e-3, 5e-4)]
    dm = [simulate(tr, Bridge.paper_example(n_modes=n), 24.6, prof, dt=2.5e-4, history=False).dlf for n in (5, 9)]
    print(f"{name} {kw}: dt 1ms vs 0.5ms {abs(d[0]/d[1]-1):.1e}; modes 5 vs 9 {abs(dm[0]/dm[1]-1):.1e}")
