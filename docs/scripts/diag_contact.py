"""Diagnostic: where do wheels lift off, and how large is the tire-force scatter (CoV)?

For each truck at its mean weight, crossings on decks of the mean spectrum (a = 0.0098 cm^2/(c/m),
n = 1.92) and n = 1.5 / 2.3 under a chosen reading; reports the dynamic contact-force CoV of each
axle group (std/static over the run, on the approach + bridge), the lift-off fraction and the
front-axle position of the first lift-off (x < 0: still on the approach).

Trucks from the study's base set "literal" (docs/calibration.md §8) with the suspension changes
named per case; tire damping through TruckAssumptions.tire_damping_ratio.

Run (repository root, after `pip install -e .`):  python docs/scripts/diag_contact.py
(several minutes: 108 batches of 40 crossings). Writes docs/scripts/out/diag_contact.txt.
"""
import sys
import warnings
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent))
from _common import TRUCKS, MEAN_WEIGHT_KIPS, Output, absolute, truck_assumptions, usage  # noqa: E402

from dlfkit import Bridge, RoadProfile, paper_truck, simulate  # noqa: E402
from dlfkit.simulation import required_profile_range  # noqa: E402
from dlfkit.units import KIP, MPH  # noqa: E402

usage(__doc__)
warnings.filterwarnings("ignore", "All-NaN slice", RuntimeWarning)


def assumptions(**over):
    """TruckAssumptions of the base set \"literal\" with ``over`` (study units)."""
    return truck_assumptions(absolute(over)[0])


br = Bridge.paper_example()
v = 55 * MPH
NPROF = 40


def case(truck, conv, freq, n, A, a_cm=0.0098):
    veh = paper_truck(truck, MEAN_WEIGHT_KIPS[truck] * KIP, A)
    a = a_cm * 1e-4 * ((2 * np.pi) ** (1 - n) if freq == "radians" else 1.0)
    lo, hi = required_profile_range(veh.length, br.span, v, 50.0)
    prof = RoadProfile.from_psd(a, n, start=lo - 1, end=hi + 1, dx=0.02, convention=conv,
                                       method="fft", n_profiles=NPROF, seed=3).faded_in(10.0)
    res = simulate([veh] * NPROF, br, v, prof, approach_length=50.0)
    F = res.contact_force_all                 # (B, nt, nax)
    W = res.static_loads[:, None, :]
    x = res.front_axle_position
    sel = x > -40.0                           # after the fade-in transient
    cov = (F[:, sel, :].std(axis=1) / W[:, 0, :]).mean(axis=0)
    t_lift = np.nanmin(np.where(np.isfinite(res.lift_off_time), res.lift_off_time, np.nan), axis=1) \
        if np.isfinite(res.lift_off_time).any() else np.full(NPROF, np.nan)
    x_lift = -50.0 + v * t_lift
    lifted = np.isfinite(x_lift)
    return cov, lifted.mean(), (np.nanmedian(x_lift) if lifted.any() else np.nan), res.dlf.mean()


if __name__ == "__main__":
    CASES = {"leaf": {}, "linear z=0.1": {"suspension": "linear", "damping_ratio": 0.1},
             "linear z=0.3 + tire z=0.05": {"suspension": "linear", "damping_ratio": 0.3,
                                            "tire_damping_ratio": 0.05}}
    out = Output("diag_contact.txt", options={k: absolute(v)[0] for k, v in CASES.items()},
                 note=f"trucks at their mean weight, {NPROF} profiles per case, 55 mph, seed 3")
    for conv, freq in [("paper", "cycles"), ("one-sided", "radians")]:
        for label, over in CASES.items():
            A = assumptions(**over)
            for n in (1.5, 1.92, 2.3):
                for t in TRUCKS:
                    cov, lf, xl, dlf = case(t, conv, freq, n, A)
                    out.print(f"{conv:9s} {freq:7s} {label:26s} n={n:4.2f} {t}: tire-force CoV "
                          f"{np.round(cov, 2)}  lift {lf:4.0%}  median x_first_lift {xl:6.1f} m"
                          f"  mean DLF {dlf:.3f}")
    out.close()
