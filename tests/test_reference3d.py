"""The engine's three-dimensional truck against the independent reference (tests/reference3d.py).

The reference builds a 3-D RigidTruck (bounce, pitch, roll of the body; hop and roll of each
lumped axle; left and right springs and tires, each with half the group's values) from the
truck's public parameters and integrates it with the bridge by DOP853 (rtol 1e-9, atol 1e-11 m),
restarting at every profile knot. The engine (``dlfkit.simulate``) runs its own assembly and its
fixed-step integrating-factor RK4 at dt = 1 ms.

The engine is run twice: with ``modal_method="displacement"`` against the reference's plain
modal superposition, and with its default mode-acceleration method against the reference's
mode-acceleration deflection (exact static part under the wheel loads plus the modes' dynamic
parts). The contact forces do not depend on that choice.

Tolerances: 0.5 % of the peak for everything held against the engine (the DLF relative to the
reference's; histories relative to the reference's peak), the criterion asked of the engine;
each test states what it measured (1e-6 .. 8e-4), the differences being the engine's fixed
1 ms step. Checks of the reference against itself or against tests/reference.py are tighter.

Profiles: sums of 50 cosines (``reference.cosine_profile``), S = a g^-1.92 on [0.05, 1.5] c/m,
sampled every 0.1 m from 10.0301 m before the truck's start: at 24.6 m/s and 1 ms the
wheels are never within 0.1 mm of a knot at an output time (at a knot the slope, hence a tire
damper's force, jumps and either side is right). A different seed on each track; the truck's
wheelbase (5 m) is a whole number of samples, so front and rear wheels cross knots together
(fewer restarts).
"""

from __future__ import annotations

import functools
import sys
import warnings
from pathlib import Path

import numpy as np
import pytest

sys.path.insert(0, str(Path(__file__).parent))

import dlfkit  # noqa: E402
from dlfkit.bridges import Grillage  # noqa: E402
from dlfkit.responses import Deflection  # noqa: E402
from dlfkit.vehicles import LinearSuspension, RigidTruck  # noqa: E402
from reference import cosine_profile, reference_crossing  # noqa: E402
from reference3d import reference_crossing_3d, truck3d  # noqa: E402

TOL = 5e-3            # the brief's criterion: 0.5 % of the peak
A_MEAN = 0.0098e-4    # Table 4's mean roughness coefficient [m^3]
SPEED = 24.6          # m/s (55 mph)
APPROACH = 12.0       # m, short: keeps the reference cheap
REF_KW = dict(rtol=1e-9, atol=1e-11, max_step=4e-3)
BEAM = dlfkit.Bridge.paper_example()


def make_truck(tire_damping=(0.0, 0.0), model="3d", **kw):
    """A two-axle truck with linear suspensions, wheelbase 5 m (50 profile samples)."""
    return RigidTruck(body_mass=9000.0, pitch_inertia=4e4, axle_spacing=5.0, cg_fraction=0.6,
                      axle_masses=(700.0, 1100.0),
                      suspensions=(LinearSuspension(6e5, 1.5e4), LinearSuspension(1.2e6, 2.5e4)),
                      tire_stiffness=(3.5e6, 7e6), tire_damping=tire_damping, model=model, **kw)


def tracks(a, seeds, length):
    if a is None:
        return [None, None]
    return [cosine_profile(-APPROACH - 10.0301, length + 10.0, dx=0.1, a=a, gamma=(0.05, 1.5),
                           seed=s) for s in seeds]


# name: (truck factory, roughness a or None, seeds (left, right), lift_off)
CASES = {
    "smooth": (make_truck, None, (1, 2), True),
    "rough": (make_truck, A_MEAN / 4, (1, 2), True),
    # damped tires (the damper sees each track's slope), own roll inertias and spread
    "rough_tire_damping": (lambda: make_truck(tire_damping=(3e3, 6e3), roll_inertia=9000.0,
                                              suspension_spread=1.2, axle_roll_gyration=0.5),
                           A_MEAN / 4, (3, 4), True),
    # the paper's S2 in 3-D with linear suspensions (calibrated: damped tires)
    "paper_S2": (lambda: dlfkit.paper_truck("S2", 70e3, model="3d", suspension="linear"),
                 A_MEAN / 4, (7, 8), True),
    # Table 4's mean roughness: every wheel of this truck lifts off
    "liftoff": (make_truck, A_MEAN, (5, 6), True),
    # the same without lift-off (tension allowed)
    "tension": (make_truck, A_MEAN, (5, 6), False),
}


@functools.lru_cache(maxsize=None)
def run(name, bridge_kind="beam", lateral=0.0):
    make, a, seeds, lift_off = CASES[name]
    truck = make()
    bridge = BEAM if bridge_kind == "beam" else DECK()
    prof = tracks(a, seeds, bridge.length)
    ref = reference_crossing_3d(truck, bridge, SPEED, prof, approach_length=APPROACH,
                                lift_off=lift_off, lateral_position=lateral, **REF_KW)
    rp = None if a is None else [dlfkit.RoadProfile(*p) for p in prof]
    extra = {}
    if bridge_kind != "beam":
        extra = dict(lateral_position=lateral,
                     responses=bridge.girder_responses(Deflection(0.5 * bridge.length)))
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")          # lift-off warnings
        eng = dlfkit.simulate(truck, bridge, SPEED, rp, approach_length=APPROACH,
                              lift_off=lift_off, modal_method="displacement", **extra)
        eng_ma = dlfkit.simulate(truck, bridge, SPEED, rp, approach_length=APPROACH,
                                 lift_off=lift_off, **extra)
    return truck, ref, eng, eng_ma


@functools.lru_cache(maxsize=None)
def DECK():
    return Grillage.paper_example(n_modes=12)


def _rel(a, b):
    return float(np.max(np.abs(a - b)) / np.max(np.abs(b)))


# ============================================================================ the reference itself
def test_reference_truck_statics_and_symmetry():
    """The reference's own model: static wheel loads sum to the weight (1e-12), the stiffness
    and damping matrices are symmetric, and the body roll frequency on rigid tires is the closed
    form sqrt(sum_g K_g (spread/2)^2 / I_x) / 2 pi (1e-6: the tire rate is 1e6 times larger)."""
    t = make_truck()
    tr = truck3d(t)
    weight = (t.body_mass + sum(t.axle_masses)) * 9.80665
    assert tr.W.sum() == pytest.approx(weight, rel=1e-12)
    assert np.array_equal(tr.stiffness, tr.stiffness.T)
    assert np.array_equal(tr.damping, tr.damping.T)
    stiff = make_truck(roll_inertia=9000.0)
    stiff = RigidTruck(**{**{f: getattr(stiff, f) for f in (
        "body_mass", "pitch_inertia", "axle_spacing", "cg_fraction", "axle_masses",
        "suspensions", "model", "roll_inertia", "suspension_spread")},
        "tire_stiffness": (1e12, 1e12)})
    r = truck3d(stiff)
    K = r.stiffness + r.rows.T @ (r.kt[:, None] * r.rows)
    w2 = np.linalg.eigvals(np.linalg.solve(r.mass, K)).real
    K_sum = sum(s.stiffness for s in stiff.suspensions)
    f_roll = np.sqrt(K_sum * (stiff.suspension_spread / 2) ** 2 / 9000.0) / (2 * np.pi)
    f = np.sqrt(np.abs(w2)) / (2 * np.pi)
    assert np.min(np.abs(f - f_roll)) < 1e-6 * f_roll


@pytest.mark.parametrize("name", ["rough", "rough_tire_damping", "paper_S2"])
def test_natural_frequencies_match_the_engine(name):
    """The reference's undamped frequencies (its mass matrix against its suspension plus tire
    stiffness) equal the engine truck's ``natural_frequencies()`` (1e-10 relative; measured
    5e-15): the same seven modes (bounce, pitch, body roll, two axle hops, two axle rolls)."""
    t = CASES[name][0]()
    r = truck3d(t)
    K = r.stiffness + r.rows.T @ (r.kt[:, None] * r.rows)
    f = np.sort(np.sqrt(np.linalg.eigvals(np.linalg.solve(r.mass, K)).real)) / (2 * np.pi)
    fe = np.sort(np.asarray(t.natural_frequencies()))
    assert f.size == fe.size == 7
    np.testing.assert_allclose(f, fe, rtol=1e-10)


# ============================================================================ beam: DLF and forces
@pytest.mark.parametrize("name", list(CASES))
def test_beam_dlf_and_wheel_forces(name):
    """Simple span, two different tracks (or a smooth road): the midspan DLF within 0.5 % of
    the reference, the midspan history within 0.5 % of its peak and each wheel's load history
    (FL, FR, RL, RR) within 0.5 % of its peak, the engine's body roll history within 0.5 % of
    the reference's peak. Measured: DLF <= 6.1e-5, midspan history <= 1.2e-4, wheel loads
    <= 1.3e-4 with undamped tires and <= 8.4e-4 with damped ones (an RK4 step across a profile
    knot integrates the jump of the damper force at first order), roll <= 4.9e-4. The lift-off
    case must lift the same wheels in both, the tension case must pull on the deck. The
    engine's default (mode-acceleration) deflection against the reference's: the same
    tolerances, measured the same (DLF <= 6.1e-5, history <= 1.2e-4)."""
    truck, ref, eng, eng_ma = run(name)
    assert eng.dlf == pytest.approx(ref.dlf[0], rel=TOL)
    assert _rel(eng.midspan_deflection, ref.deflection[:, 0]) < TOL
    assert eng_ma.dlf == pytest.approx(ref.dlf_ma[0], rel=TOL)
    assert _rel(eng_ma.midspan_deflection, ref.deflection_ma[:, 0]) < TOL
    P = eng.contact_force
    for w in range(4):
        peak = ref.contact_force[:, w].max()
        assert np.max(np.abs(P[:, w] - ref.contact_force[:, w])) < TOL * peak, w
    if name == "liftoff":
        assert ref.lifted.any()
        assert np.any(P.min(axis=0) <= 0.0)
        assert np.array_equal(ref.lifted, P.min(axis=0) <= 0.0)
    if name == "tension":
        assert ref.contact_force.min() < 0.0
    if CASES[name][1] is not None:
        roll = eng.vehicle_displacement[:, list(eng.dof_names).index("roll_body")]
        assert np.max(np.abs(ref.q[:, 2])) > 1e-4             # two tracks roll it [rad]
        assert _rel(roll, ref.q[:, 2]) < TOL


def test_identical_tracks_do_not_roll():
    """Both wheels on one profile (damped tires): the body and axle roll stay zero in the
    reference (1e-12 rad; the rolls decouple exactly) and in the engine, the left and right
    wheel loads are equal (1e-9 of the static wheel load), and the 3-D reference is the planar
    reference of tests/reference.py (an independent code with Eq 4's DOFs): DLF within 1e-6 and
    each axle's load (left + right) within 1e-6 of the peak (both at tight tolerances; measured
    5e-9 and 1.4e-8). The engine's DLF within 0.5 % (measured 4e-5)."""
    truck = make_truck(tire_damping=(3e3, 6e3))
    p = tracks(A_MEAN / 4, (1, 1), BEAM.length)
    ref = reference_crossing_3d(truck, BEAM, SPEED, p, approach_length=APPROACH, **REF_KW)
    assert np.max(np.abs(ref.q[:, [2, 4, 6]])) < 1e-12
    W = ref.truck.W.max()
    assert np.max(np.abs(ref.contact_force[:, 0::2] - ref.contact_force[:, 1::2])) < 1e-9 * W
    planar = reference_crossing(make_truck(tire_damping=(3e3, 6e3), model="planar"), BEAM,
                                SPEED, *p[0], approach_length=APPROACH)
    assert ref.dlf[0] == pytest.approx(planar.dlf, rel=1e-6)
    pairs = ref.contact_force[:, 0::2] + ref.contact_force[:, 1::2]
    assert np.max(np.abs(pairs - planar.contact_force)) < 1e-6 * planar.contact_force.max()
    rp = dlfkit.RoadProfile(*p[0])
    eng = dlfkit.simulate(truck, BEAM, SPEED, [rp, rp], approach_length=APPROACH)
    rolls = [i for i, n in enumerate(eng.dof_names) if "roll" in n]
    assert np.max(np.abs(eng.vehicle_displacement[:, rolls])) < 1e-12
    assert np.max(np.abs(eng.contact_force[:, 0::2] - eng.contact_force[:, 1::2])) < 1e-9 * W
    assert eng.dlf == pytest.approx(ref.dlf[0], rel=TOL)


def test_swapped_tracks_mirror_the_reference():
    """The reference alone: swapping the left and right tracks negates every roll and swaps
    the left and right wheel loads (1e-9 relative; the model is mirror-symmetric), and leaves
    the midspan deflection of the beam unchanged (1e-9 of its peak)."""
    truck, ref, _, _ = run("rough")
    p = tracks(A_MEAN / 4, (1, 2), BEAM.length)[::-1]
    mir = reference_crossing_3d(truck, BEAM, SPEED, p, approach_length=APPROACH, **REF_KW)
    roll = [2, 4, 6]
    assert np.max(np.abs(mir.q[:, roll] + ref.q[:, roll])) < 1e-9 * np.abs(ref.q[:, roll]).max()
    same = [0, 1, 3, 5]
    assert np.max(np.abs(mir.q[:, same] - ref.q[:, same])) < 1e-9 * np.abs(ref.q[:, same]).max()
    swapped = ref.contact_force[:, [1, 0, 3, 2]]
    assert np.max(np.abs(mir.contact_force - swapped)) < 1e-9 * ref.contact_force.max()
    assert _rel(mir.deflection, ref.deflection) < 1e-9


# ============================================================================ grillage
@pytest.mark.parametrize("name, lateral", [("rough", 1.5), ("liftoff", -2.0)])
def test_grillage_girder_dlfs_off_centre(name, lateral):
    """The paper's bridge as five girders (12 modes), the truck off-centre on two different
    tracks: every girder's midspan DLF within 0.5 % of the reference, its deflection history
    within 0.5 % of its peak, the wheel loads within 0.5 % of their peaks; the static girder
    deflections (both from the bridge's influence surface) to 1e-12. Measured: DLFs <= 1.3e-5,
    histories <= 1.6e-4, wheel loads <= 2.9e-4 (three wheels lift off in the second case);
    the engine's default mode-acceleration deflections against the reference's likewise
    (DLFs <= 1.3e-5, histories <= 1.6e-4), where plain superposition with these 12 modes is
    1-2 % off the mode-acceleration DLFs of the far girders."""
    truck, ref, eng, eng_ma = run(name, "deck", lateral)
    for i, (r, m) in enumerate(zip(eng.responses, eng_ma.responses)):
        assert r.dlf == pytest.approx(ref.dlf[i], rel=TOL), i
        assert _rel(r.dynamic, ref.deflection[:, i]) < TOL, i
        assert _rel(r.static, ref.static[:, i]) < 1e-12, i
        assert m.dlf == pytest.approx(ref.dlf_ma[i], rel=TOL), i
        assert _rel(m.dynamic, ref.deflection_ma[:, i]) < TOL, i
    P = eng.contact_force
    for w in range(4):
        peak = ref.contact_force[:, w].max()
        assert np.max(np.abs(P[:, w] - ref.contact_force[:, w])) < TOL * peak, w
