"""What the grillage's assumptions [A] do to each girder's DLF (issue #17).

Run (repository root, after `pip install -e .`):  python docs/scripts/grillage_assumptions.py
Writes docs/scripts/out/grillage_assumptions.txt. The T5 Monte Carlo (Table 2 weights, Table 4
roughness, 10 weights x 4 profiles, seed 1, 55 mph) on ``Grillage.paper_example()``, the
truck centred in lane 0 (the lane over girders 0-1), the mid-span moment of every girder; each
line changes one assumption and gives every girder's mean DLF and the section's (the paper's
beam) and the exterior girder's mean static share.
"""
import dataclasses
import sys
import time
from pathlib import Path

import numpy as np

import dlfkit
from dlfkit.bridges import Diaphragm, Grillage
from dlfkit.montecarlo import LateralPosition
from dlfkit.responses import Moment
from dlfkit.traffic import VehicleFamily, paper_family

if any(a in ("-h", "--help") for a in sys.argv[1:]):
    print(__doc__.strip())
    raise SystemExit(0)

base = Grillage.paper_example()
lane0 = LateralPosition.in_lane(0)
variants = {
    "baseline (paper_example, lane 0)": (base, lane0, {}),
    "one wheel line (track 0)": (base, lane0, {"track_width": 0.0}),
    "deck D x 0.5": (dataclasses.replace(base, deck_flexural_rigidity=0.5 * base.deck_flexural_rigidity), lane0, {}),
    "deck D x 2": (dataclasses.replace(base, deck_flexural_rigidity=2 * base.deck_flexural_rigidity), lane0, {}),
    "deck twisting x 0": (dataclasses.replace(base, deck_torsional_rigidity=0.0), lane0, {}),
    "girder GJ x 10": (dataclasses.replace(base, girder_torsional_rigidity=10 * base.girder_torsional_rigidity), lane0, {}),
    "3 diaphragms (L/4, L/2, 3L/4), EI 50 MN m^2": (dataclasses.replace(base, diaphragms=tuple(
        Diaphragm(f * base.length, 5e7) for f in (0.25, 0.5, 0.75))), lane0, {}),
    "polar inertia 2000 kg m^2/m": (dataclasses.replace(base, girder_polar_inertia=2000.0), lane0, {}),
    "10 modes": (dataclasses.replace(base, n_modes=10), lane0, {}),
    "30 modes": (dataclasses.replace(base, n_modes=30), lane0, {"dt": 5e-4}),
    "wander sd 0.25 m in lane 0": (base, LateralPosition.wander(0, 0.25), {}),
    "wander sd 0.5 m in lane 0": (base, LateralPosition.wander(0, 0.5), {}),
    "centred (y = 0)": (base, LateralPosition.fixed(0.0), {}),
}


def t5(gross_weight):
    """The paper's T5 (its track 6 ft)."""
    return dlfkit.paper_truck("T5", gross_weight)


def t5_one_wheel_line(gross_weight):
    """The T5 on one wheel line (track 0)."""
    return dlfkit.paper_truck("T5", gross_weight, track_width=0.0)


def family(factory):
    # one name for every variant: the same weight stream, the same roads (common numbers)
    p = paper_family("T5")
    return VehicleFamily("T5 (study)", factory, p.weight_mean, p.weight_sd, p.weight_min,
                         p.weight_max)


lines = [f"{'variant':<46}" + "".join(f"{'G' + str(g):>7}" for g in range(5))
         + f"{'section':>9}{'share G0':>9}{'time':>7}"]
for name, (bridge, lat, extra) in variants.items():
    t0 = time.perf_counter()
    mid = Moment(0.5 * bridge.length)
    resp = bridge.girder_responses(mid) + (mid,)
    fam = family(t5_one_wheel_line if extra.get("track_width") == 0.0 else t5)
    spec = dlfkit.dlf_spectrum(fam, 10, 4, bridge=bridge, responses=resp, seed=1, lateral=lat,
                               progress=False, **{k: v for k, v in extra.items() if k == "dt"})
    s = spec.girder_summary()
    sec = spec.to_frame()[f"dlf_{mid.name}"].mean()
    lines.append(f"{name:<46}" + "".join(f"{m:>7.3f}" for m in s["mean"])
                 + f"{sec:>9.3f}{s['static_share'].iloc[0]:>9.3f}{time.perf_counter() - t0:>6.1f}s")
    print(lines[-1], flush=True)
text = "\n".join(lines)
out = Path(__file__).parent / "out" / "grillage_assumptions.txt"
out.write_text(text + "\n")
