"""Verification numbers of the bridges, responses, axle groups and convoys (issues #8, #9).

Run (repository root, after `pip install -e .`):  python docs/scripts/verification_beyond.py
Prints each check's measured error; the tests (tests/test_responses.py, test_bridges_*.py,
test_axles.py) hold them to their tolerances.
"""
import sys

import numpy as np

import dlfkit
from dlfkit import Bridge, simulate
from dlfkit.bridges import ContinuousBeam, ModalBridge, fryba_response
from dlfkit.responses import Deflection, Moment, Reaction, Shear
from dlfkit.vehicles import Convoy, MovingForce, paper_truck

if any(a in ("-h", "--help") for a in sys.argv[1:]):
    print(__doc__.strip())
    raise SystemExit(0)
b = Bridge.paper_example()
L = b.span
rough = dlfkit.RoadProfile.from_psd(0.3e-6, 1.92, start=-300, end=260, seed=7).faded_in(10.0)

# moving force: moment and shear against Frýba with the static correction
for alpha in (0.1, 0.5, 1.0):
    v = alpha * 2 * b.natural_frequencies[0] * L
    errs = []
    for resp in (Moment(L / 2), Shear(L / 4)):
        r = simulate(MovingForce([1e5]), b, v, approach_length=0.0, responses=resp,
                     dt=min(1e-3, L / v / 2000))
        ref = fryba_response(r.t, 1e5, v, b, resp)
        keep = np.abs(v * r.t - resp.x) > 2 * v * r.dt
        errs.append(np.abs(r.responses[0].dynamic - ref)[keep].max() / np.abs(ref).max())
    print(f"Frýba alpha={alpha}: midspan moment history err/peak {errs[0]:.2e}, "
          f"shear at L/4 {errs[1]:.2e}")

# static correction: moment at L/3 under a moving force, 3/5/9 modes vs 60
t = np.linspace(0, L / 10.0, 2001)
exact = fryba_response(t, 1e5, 10.0, Bridge.paper_example(n_modes=60), Moment(L / 3))
for n in (3, 5, 9):
    bn = Bridge.paper_example(n_modes=n)
    e = [np.abs(fryba_response(t, 1e5, 10.0, bn, Moment(L / 3), static_correction=c) - exact).max()
         / np.abs(exact).max() for c in (True, False)]
    print(f"moment, {n} modes: mode acceleration err {e[0]:.1e}, plain modes err {e[1]:.1e}")

# truck responses: mode-count convergence (5 / 9 against 15 modes)
truck = paper_truck("T5", 200e3)
for resp in (Moment(15.24), Shear(0.0), Reaction(1)):
    d = {}
    for n in (5, 9, 15):
        bn = Bridge.paper_example(n_modes=n)
        dt = min(1e-3, 0.9 * dlfkit.simulation.largest_time_step(bn, truck))
        d[n] = simulate(truck, bn, 24.6, rough, responses=resp, dt=dt).dlf
    print(f"T5 {resp.name}: DLF {d[15]:.4f}; 5 modes {abs(d[5] / d[15] - 1):.1e}, "
          f"9 modes {abs(d[9] / d[15] - 1):.1e}")

# continuous spans: closed forms
two = ContinuousBeam(spans=(25.0, 25.0), flexural_rigidity=1.4e10, mass_per_length=2579.0)
f = two.natural_frequencies
print(f"two equal spans: f1 / single-span f1 - 1 = "
      f"{f[0] / Bridge(25.0, 1.4e10, 2579.0).natural_frequencies[0] - 1:.1e}, "
      f"f2/f1 / (3.92660231/pi)^2 - 1 = {f[1] / f[0] / (3.92660231204792 / np.pi) ** 2 - 1:.1e}")
P = 1e5
print(f"two spans, P mid span 1: deflection / (23PL^3/1536EI) - 1 = "
      f"{two.static_response(Deflection(12.5), [12.5], [P])[()] / (23 * P * 25**3 / (1536 * 1.4e10)) - 1:.1e}, "
      f"pier moment / (-3PL/32) - 1 = "
      f"{two.static_response(Moment(25.0), [12.5], [P])[()] / (-3 * P * 25 / 32) - 1:.1e}")

# tabulated modes of the simple span in a crossing
table = ModalBridge.from_bridge(b, np.linspace(0, L, 4001), responses=[Deflection(15.24), Moment(10.0)])
for resp in (Deflection(15.24), Moment(10.0)):
    a_, t_ = (simulate(truck, br, 24.6, rough, responses=resp).dlf for br in (b, table))
    print(f"ModalBridge of the simple span, {resp.name}: DLF difference {abs(t_ / a_ - 1):.1e}")

# tandems: limits
lumped = simulate(paper_truck("T5", 200e3), b, 24.6, rough).dlf
beam0 = simulate(paper_truck("T5", 200e3, tandems="walking_beam", tandem_spread=1e-4), b, 24.6,
                 rough).dlf
print(f"walking beam, spread 0.1 mm vs lumped: DLF difference {abs(beam0 / lumped - 1):.1e}")
beam = simulate(paper_truck("S3", 200e3, tandems="walking_beam"), b, 24.6, rough).dlf
for lam in (0.0, 0.9, 0.99, 1.0):
    ind = simulate(paper_truck("S3", 200e3, tandems="independent", tandem_load_sharing=lam), b,
                   24.6, rough).dlf
    print(f"independent S3, load sharing {lam}: |DLF - walking beam| {abs(ind - beam):.1e}")

# convoy of moving forces = superposition
fa, fb = MovingForce([80e3, 120e3], [4.0]), MovingForce([150e3], [])
conv = simulate(Convoy((fa, fb), (30.0,)), b, 20.0, approach_length=10.0)
ra = simulate(fa, b, 20.0, approach_length=10.0, free_vibration=(30.0 - 4.0) / 20.0 + 0.01)
rb = simulate(fb, b, 20.0, approach_length=40.0)
n = conv.t.size
tot = ra.midspan_deflection[:n] + rb.midspan_deflection
print(f"convoy of moving forces vs superposition: max err/peak "
      f"{np.abs(conv.midspan_deflection - tot).max() / np.abs(tot).max():.1e}")
