"""The engine (dlfkit.simulate) against the independent reference solver (tests/reference.py).

The reference integrates the coupled vehicle-bridge equations with scipy's DOP853 at rtol 1e-10
(atol 1e-13 m on displacements), restarting at every profile knot so that each piece is smooth.
It is itself checked first: mass matrices against the rigid-body kinetic energy, its compiled
right-hand side against the plain numpy one, its bridge against Frýba's closed form, its start
state on a ramp, and its insensitivity to its own tolerances.

Tolerances (each test states its own):

* DLF within 0.5 % of the reference (the issue's criterion; measured 1e-8 .. 3e-4).
* Midspan history on the common grid within 0.2 % of the peak deflection (measured <= 6e-4).
* Contact-force history within 1 % of the largest static axle load (measured <= 4e-3), away
  from profile knots under damped tires (there the slope, hence the damper force, jumps and
  either side is right).

Profiles: sums of 50 cosines, amplitudes sqrt(4 S dg), S = a g^-1.92 on [0.05, 3] c/m, sampled
every 0.02 m (``reference.cosine_profile``). With the paper's mean a = 0.0098 cm^2/(c/m) every
paper truck lifts off (docs/model.md §12.2), so the "rough" cases without lift-off use a / 16
(amplitudes / 4, rms 1.4 mm); the lift-off cases use a / 4 and a itself.
"""

from __future__ import annotations

import functools
import sys
from pathlib import Path

import numpy as np
import pytest

sys.path.insert(0, str(Path(__file__).parent))

import dlfkit  # noqa: E402
from dlfkit.units import INCH  # noqa: E402
from dlfkit.vehicles import MovingForce, SprungMass  # noqa: E402
from dlfkit.vehicles import paper_truck as calibrated_truck  # noqa: E402
from reference import (  # noqa: E402
    G, _System, cosine_profile, reference_crossing, reference_vehicle,
    rigid_truck_mass_matrix, static_midspan, tractor_trailer_mass_matrix,
    _kinetic_energy_mass_matrix,
)

DLF_TOL = 5e-3        # engine DLF vs reference, relative (issue criterion)
HIST_TOL = 2e-3       # midspan history, fraction of the peak deflection
FORCE_TOL = 1e-2      # contact-force history, fraction of the largest static axle load
APPROACH = 25.0       # m, keeps the reference cheap
A_MEAN = 0.0098e-4    # Table 4's mean roughness coefficient [m^3]
TRUCK_SPEED = 24.6    # m/s (55 mph)

# Yang & Yau-like sprung-mass case (docs/model.md §11.2 with E = 2.87e9)
YY_BRIDGE = dlfkit.Bridge(25.0, 2.87e9 * 2.9, 2303.0, 0.02, 5)
YY_SPEED = 100.0 / 3.6
PAPER_BRIDGE = dlfkit.Bridge.paper_example()


def _profile(bridge, a, seed):
    return cosine_profile(-APPROACH - 20.0, bridge.span + 20.0, dx=0.02, a=a, seed=seed)


# Most cases were designed on the paper's literal trucks (four 10,000 lb/in tires on a dual
# axle, undamped tires, beta = 0.1 in), whose lift-off behaviour they rely on; the *_calibrated
# cases check the defaults (damped tires) too.
LITERAL = dict(tires_other_axle=4, tire_damping_ratio=0.0, decay_length=0.1 * INCH)


def paper_truck(name, weight, **kw):
    return calibrated_truck(name, weight, **{**LITERAL, **kw})


# name: (vehicle factory, bridge, speed, profile (a, seed) or None, expect lift-off[, lift_off])
CASES = {
    "sprung_smooth": (lambda: SprungMass(5750.0, 1.595e6), YY_BRIDGE, YY_SPEED, None, False),
    "sprung_damped_rough": (lambda: SprungMass(5750.0, 1.595e6, 2e4), YY_BRIDGE, YY_SPEED,
                            (A_MEAN / 16, 1), False),
    "S2_linear_smooth": (lambda: paper_truck("S2", 70e3, suspension="linear"), PAPER_BRIDGE,
                         TRUCK_SPEED, None, False),
    "S2_linear_rough": (lambda: paper_truck("S2", 70e3, suspension="linear"), PAPER_BRIDGE,
                        TRUCK_SPEED, (A_MEAN / 16, 1), False),
    "S2_leaf_smooth": (lambda: paper_truck("S2", 70e3), PAPER_BRIDGE, TRUCK_SPEED, None, False),
    "S2_leaf_rough": (lambda: paper_truck("S2", 70e3), PAPER_BRIDGE, TRUCK_SPEED,
                      (A_MEAN / 16, 1), False),
    # leaf springs started on the unloading envelope (h0 = -F_c) instead of the mid-line
    "S2_leaf_h0_rough": (lambda: paper_truck("S2", 70e3, initial_friction=-1.0), PAPER_BRIDGE,
                         TRUCK_SPEED, (A_MEAN / 16, 1), False),
    "T5_linear_smooth": (lambda: paper_truck("T5", 200e3, suspension="linear"), PAPER_BRIDGE,
                         TRUCK_SPEED, None, False),
    "T5_linear_rough": (lambda: paper_truck("T5", 200e3, suspension="linear"), PAPER_BRIDGE,
                        TRUCK_SPEED, (A_MEAN / 16, 1), False),
    "T5_leaf_smooth": (lambda: paper_truck("T5", 200e3), PAPER_BRIDGE, TRUCK_SPEED, None, False),
    "T5_leaf_rough": (lambda: paper_truck("T5", 200e3), PAPER_BRIDGE, TRUCK_SPEED,
                      (A_MEAN / 16, 1), False),
    # lift-off: a light S2 (50 kN) on rougher decks
    "S2light_linear_liftoff": (lambda: paper_truck("S2", 50e3, suspension="linear"),
                               PAPER_BRIDGE, TRUCK_SPEED, (A_MEAN, 1), True),
    "S2light_leaf_liftoff": (lambda: paper_truck("S2", 50e3), PAPER_BRIDGE, TRUCK_SPEED,
                             (A_MEAN / 4, 1), True),
    # the calibrated defaults: damped tires (the contact damper sees the road slope)
    "S2_calibrated_rough": (lambda: calibrated_truck("S2", 70e3), PAPER_BRIDGE, TRUCK_SPEED,
                            (A_MEAN / 16, 1), False),
    "T5_calibrated_rough": (lambda: calibrated_truck("T5", 200e3), PAPER_BRIDGE, TRUCK_SPEED,
                            (A_MEAN / 16, 1), False),
    # the linear model (tension allowed) on the same deck as S2light_linear_liftoff
    "S2light_linear_tension": (lambda: paper_truck("S2", 50e3, suspension="linear"),
                               PAPER_BRIDGE, TRUCK_SPEED, (A_MEAN, 1), False, False),
}
SLOW_CASES = {"T5_linear_rough", "T5_leaf_rough", "S2light_linear_liftoff", "T5_calibrated_rough",
              "S2light_leaf_liftoff", "S2light_linear_tension"}


def _lift_off(name):
    return CASES[name][5] if len(CASES[name]) > 5 else True


@functools.lru_cache(maxsize=None)
def run_case(name):
    """(vehicle, reference result, engine result, profile (x, z) or None) of a case, cached."""
    make, bridge, speed, prof = CASES[name][:4]
    lift_off = _lift_off(name)
    vehicle = make()
    if prof is None:
        px = pz = None
        profile = None
    else:
        px, pz = _profile(bridge, *prof)
        profile = dlfkit.RoadProfile(px, pz)
    ref = reference_crossing(vehicle, bridge, speed, px, pz, approach_length=APPROACH,
                             lift_off=lift_off)
    eng = dlfkit.simulate(vehicle, bridge, speed, profile, approach_length=APPROACH,
                          lift_off=lift_off)
    return vehicle, ref, eng, (px, pz)


def _params():
    return [pytest.param(n, marks=pytest.mark.slow) if n in SLOW_CASES else n for n in CASES]


# ============================================================================ the reference itself
def test_rigid_truck_mass_matrix_is_the_kinetic_energy_form():
    """Eq 4's symmetric form = J^T diag(m1, Iy) J for CG = a2 y1 + a1 y2, theta = (y1 - y2)/s."""
    m1, iy, s, a1 = 5460.0, 23600.0, 4.88, 0.577
    a2 = 1 - a1
    body = _kinetic_energy_mass_matrix([[a2, a1], [1 / s, -1 / s]], [m1, iy])
    M = rigid_truck_mass_matrix(m1, iy, s, a1, 544.0, 1134.0)
    np.testing.assert_allclose(M[:2, :2], body, rtol=1e-14)     # pure algebra
    np.testing.assert_allclose(np.diag(M)[2:], [544.0, 1134.0], rtol=0)


def test_tractor_trailer_mass_matrix_is_the_kinetic_energy_form():
    """Eq 7's c1..c6 = J^T diag(m1, I1, m2, I2) J with Eq 6's geometry (docs/model.md §2.3)."""
    m1, m2, i1, i2 = 5200.0, 11000.0, 16800.0, 209000.0
    s1, s2, a1, a3, a5 = 4.27, 10.09, 0.4, 0.9, 0.52
    a2, a4, a6 = 1 - a1, 1 - a3, 1 - a5
    J = [[a2, a1, 0.0],                          # tractor CG
         [1 / s1, -1 / s1, 0.0],                 # tractor pitch
         [a6 * a4, a6 * a3, a5],                 # trailer CG = a5 y3 + a6 (a4 y1 + a3 y2)
         [a4 / s2, a3 / s2, -1 / s2]]            # trailer pitch = (yk - y3) / s2
    body = _kinetic_energy_mass_matrix(J, [m1, i1, m2, i2])
    M = tractor_trailer_mass_matrix(m1, m2, i1, i2, s1, s2, a1, a3, a5, 544.0, 2268.0, 1361.0)
    np.testing.assert_allclose(M[:3, :3], body, rtol=1e-13)
    np.testing.assert_allclose(M, M.T, rtol=0, atol=0)


@pytest.mark.parametrize("make", [
    lambda: SprungMass(5750.0, 1.595e6, 2e4),
    lambda: paper_truck("S2", 50e3),
    lambda: paper_truck("T5", 200e3, suspension="linear"),
    lambda: paper_truck("T5", 200e3, tire_rate=1.75e6),
    lambda: paper_truck("T5", 200e3, tandems="walking_beam"),
], ids=["sprung", "S2_leaf", "T5_linear", "T5_leaf", "T5_walking_beam"])
def test_compiled_rhs_equals_plain_rhs(make):
    """The numba transcription agrees with the numpy right-hand side on random states, with some
    tires lifted off and leaf springs moving both ways (1e-9 of the largest derivative)."""
    vehicle = make()
    px, pz = _profile(PAPER_BRIDGE, A_MEAN, 3)
    rv = reference_vehicle(vehicle)
    sy = _System(rv, PAPER_BRIDGE, TRUCK_SPEED, px, pz, APPROACH, True)
    rng = np.random.default_rng(0)
    lifted_seen = False
    for t in np.linspace(0.0, 3.0, 25):
        s = sy.initial_state()
        s = s + rng.normal(0, 1, s.size) * sy.atol(1e-3) * 10.0    # ~1 cm, 1 m/s, 10 F_c ...
        n, nl = sy.n, sy.nl
        s[2 * n:2 * n + nl] = rng.uniform(-1, 1, nl) * sy.sFc[sy.leaf_idx]
        a, b = sy.rhs_plain(t, s), sy.rhs_fast(t, s)
        np.testing.assert_allclose(b, a, rtol=0, atol=1e-9 * np.abs(a).max())
        lifted_seen |= bool(np.any(sy.contact(t, s)[3] == 0.0))
        # with the profile piece and on-span flag frozen as inside a chunk (all axles)
        sy.freeze_seg[:] = sy.freeze_on[:] = True
        sy.set_piece(*(p[0] for p in sy.pieces(t + 1e-4)))
        a, b = sy.rhs_plain(t, s), sy.rhs_fast(t, s)
        np.testing.assert_allclose(b, a, rtol=0, atol=1e-9 * np.abs(a).max())
        sy.freeze_seg[:] = sy.freeze_on[:] = False
        sy.set_piece()
    assert lifted_seen


def test_compiled_rhs_equals_plain_rhs_on_a_continuous_bridge():
    """Tabulated modes (a three-span beam): the compiled right-hand side interpolates them as
    the plain one does (np.interp), on and off the deck, with tires lifted."""
    from dlfkit.bridges import ContinuousBeam
    bridge = ContinuousBeam(spans=(20.0, 30.0, 25.0),
                            flexural_rigidity=(1.2e10, 1.6e10, 1.4e10),
                            mass_per_length=(2400.0, 2700.0, 2500.0), n_modes=6)
    px, pz = _continuous_profile(bridge)
    rv = reference_vehicle(paper_truck("T5", 200e3, tandems="walking_beam"))
    sy = _System(rv, bridge, TRUCK_SPEED, px, pz, APPROACH, True)
    assert sy.tab is not None
    rng = np.random.default_rng(1)
    lifted_seen = False
    for t in np.linspace(0.0, 4.5, 31):
        s = sy.initial_state()
        s = s + rng.normal(0, 1, s.size) * sy.atol(1e-3) * 10.0
        a, b = sy.rhs_plain(t, s), sy.rhs_fast(t, s)
        np.testing.assert_allclose(b, a, rtol=0, atol=1e-9 * np.abs(a).max())
        lifted_seen |= bool(np.any(sy.contact(t, s)[3] == 0.0))
    assert lifted_seen


def test_static_loads_follow_the_paper_formulas():
    """W_k from the paper's statics equal the engine's (shared inputs must agree to 1e-12)."""
    for v in (paper_truck("S2", 70e3), paper_truck("S3", 120e3), paper_truck("T4", 130e3),
              paper_truck("T5", 200e3), SprungMass(5750.0, 1.6e6)):
        rv = reference_vehicle(v)
        np.testing.assert_allclose(rv.W, v.static_axle_loads, rtol=1e-12)
        np.testing.assert_allclose(rv.offsets, v.axle_offsets, rtol=1e-12, atol=1e-12)
    assert reference_vehicle(paper_truck("T5", 200e3)).W.sum() == pytest.approx(200e3, rel=1e-12)


def test_start_state_on_a_ramp_is_a_rigid_lift():
    """On a linear ramp r = 0.01 x the static equilibrium is the rigid-body lift that puts every
    axle on the road with unchanged spring forces: axles at r(x_k), bodies above them (1e-12 m)."""
    x = np.linspace(-100.0, 100.0, 11)
    for v in (paper_truck("S2", 70e3), paper_truck("T5", 200e3)):
        rv = reference_vehicle(v)
        sy = _System(rv, PAPER_BRIDGE, TRUCK_SPEED, x, 0.01 * x, APPROACH, True)
        q0 = sy.initial_state()[:sy.n]
        r = 0.01 * (-APPROACH - rv.offsets)
        na = rv.W.size
        np.testing.assert_allclose(q0[na:], r, atol=1e-12)
        np.testing.assert_allclose(q0[:na], r, atol=1e-12)


def test_reference_bridge_matches_fryba_closed_form():
    """Constant force on the paper's bridge, 5 modes, 2 % damping: the reference's forced-phase
    midspan history equals docs/model.md §11.1's damped closed form to 1e-8 of its peak."""
    b, P = PAPER_BRIDGE, 100e3
    v = 0.5 * 2 * b.natural_frequencies[0] * b.span                 # alpha = 0.5
    ref = reference_crossing(MovingForce([P]), b, v, approach_length=0.0)
    t = ref.t[ref.t <= b.span / v]
    L, m = b.span, b.mass_per_length
    F0 = 2 * P / (m * L)
    exact = np.zeros_like(t)
    for j in range(1, b.n_modes + 1):
        w = j**2 * np.pi**2 * np.sqrt(b.flexural_rigidity / (m * L**4))
        xi, W = 0.02, j * np.pi * v / L
        D = (w**2 - W**2) ** 2 + (2 * xi * w * W) ** 2
        wd = w * np.sqrt(1 - xi**2)
        A = 2 * xi * w * W * F0 / D
        B = F0 * W / (D * wd) * (2 * xi**2 * w**2 - (w**2 - W**2))
        z = (F0 / D * ((w**2 - W**2) * np.sin(W * t) - 2 * xi * w * W * np.cos(W * t))
             + np.exp(-xi * w * t) * (A * np.cos(wd * t) + B * np.sin(wd * t)))
        exact += z * np.sin(j * np.pi / 2)
    np.testing.assert_allclose(ref.midspan[:t.size], exact, rtol=0, atol=1e-8 * exact.max())
    assert ref.max_static == pytest.approx(P * L**3 / (48 * b.flexural_rigidity), rel=1e-6)


@pytest.mark.slow
def test_reference_is_insensitive_to_its_own_tolerances():
    """Light S2 with leaf springs and lift-off of both axles (a / 4 deck, 5 m approach to keep it
    cheap): rtol 1e-8 vs 1e-10, and restarting at the knots or not (a different step sequence),
    move the reference DLF by < 1e-6 (measured 2e-8 and 1e-8; rtol 1e-12 without restarts: 1e-9)
    and the midspan history by < 1e-6 of its peak."""
    bridge, speed = PAPER_BRIDGE, TRUCK_SPEED
    vehicle = paper_truck("S2", 50e3)
    px, pz = _profile(bridge, A_MEAN / 4, 1)
    kw = dict(approach_length=5.0)
    base = reference_crossing(vehicle, bridge, speed, px, pz, **kw)
    loose = reference_crossing(vehicle, bridge, speed, px, pz, rtol=1e-8, **kw)
    no_restart = reference_crossing(vehicle, bridge, speed, px, pz, breakpoints=None, **kw)
    assert base.lifted.all()
    for other in (loose, no_restart):
        assert other.dlf == pytest.approx(base.dlf, rel=1e-6)
        assert np.abs(other.midspan - base.midspan).max() < 1e-6 * base.max_dynamic


# ============================================================================ engine vs reference
@pytest.mark.parametrize("name", _params())
def test_engine_dlf_matches_reference(name):
    """DLF and peak deflection within 0.5 %; static history identical (same formula, 1e-9)."""
    _, ref, eng, _ = run_case(name)
    np.testing.assert_allclose(eng.t, ref.t, rtol=0, atol=1e-12)
    assert eng.dlf == pytest.approx(ref.dlf, rel=DLF_TOL)
    assert float(eng.max_dynamic[0]) == pytest.approx(ref.max_dynamic, rel=DLF_TOL)
    np.testing.assert_allclose(eng.midspan_static, ref.static, rtol=1e-9, atol=1e-15)


@pytest.mark.parametrize("name", _params())
def test_engine_histories_match_reference(name):
    """Midspan history within 0.2 % of its peak; contact forces within 1 % of the largest static
    load (skipping grid times within 1 um of a profile knot under a damped tire)."""
    vehicle, ref, eng, (px, _) = run_case(name)
    err = np.abs(eng.midspan_deflection - ref.midspan).max()
    assert err < HIST_TOL * ref.max_dynamic
    keep = np.ones(ref.t.size, bool)
    rv = reference_vehicle(vehicle)
    if px is not None:
        speed = CASES[name][2]
        for k in np.flatnonzero(rv.ct > 0):
            xk = -APPROACH + speed * ref.t - rv.offsets[k]
            j = np.clip(np.searchsorted(px, xk), 1, px.size - 1)
            keep &= np.minimum(np.abs(xk - px[j]), np.abs(xk - px[j - 1])) > 1e-6
    ferr = np.abs(eng.contact_force[keep] - ref.contact_force[keep]).max()
    assert ferr < FORCE_TOL * rv.W.max()


@pytest.mark.parametrize("name", _params())
def test_engine_lift_off_matches_reference(name):
    """Lift-off as expected for the case, and the same axle groups lift off in both solvers;
    without lift-off the smallest contact force agrees within 1 % of the largest static load."""
    _, ref, eng, _ = run_case(name)
    expect = CASES[name][4]
    assert eng.lifted_off is expect
    assert bool(ref.lifted.any()) is expect
    np.testing.assert_array_equal(np.isfinite(eng.lift_off_time[0]), ref.lifted)
    if not expect:
        np.testing.assert_allclose(eng.min_contact_force[0], ref.min_contact_force, rtol=0,
                                   atol=FORCE_TOL * ref.static_loads.max())
        if _lift_off(name):
            assert np.all(eng.contact_force > 0) and np.all(ref.min_contact_force > 0)
        else:   # the linear model goes into tension on this deck
            assert np.all(ref.min_contact_force < 0)


@pytest.mark.slow
def test_chaotic_leaf_lift_off_converges_to_reference():
    """Leaf springs with heavy lift-off (light S2 on the paper's mean deck) are near-chaotic
    (docs/model.md §12.2): in the reference a speed change of 1e-7 moves the DLF by ~1e-4 (a perturbation
    grows ~3e4-fold in 2 s), and the engine at its default dt = 1 ms is 10 % off here (its O(dt)
    error amplified the same way). The engine converges to the reference as dt shrinks: at
    dt = 50 us the DLF is within 0.5 % (measured 3e-4). The reference moves 1.6e-4 between rtol
    1e-8 and 1e-10 (asserted < 1e-3); rtol 1e-10 vs 1e-12, with or without restarts at the knots,
    agree to ~5e-6, so 0.5 % leaves ample room."""
    bridge, speed = PAPER_BRIDGE, TRUCK_SPEED
    vehicle = paper_truck("S2", 50e3)
    px, pz = _profile(bridge, A_MEAN, 1)
    dt = 5e-5
    ref = reference_crossing(vehicle, bridge, speed, px, pz, approach_length=APPROACH, dt=dt)
    loose = reference_crossing(vehicle, bridge, speed, px, pz, approach_length=APPROACH, dt=dt,
                               rtol=1e-8)
    assert loose.dlf == pytest.approx(ref.dlf, rel=1e-3)
    eng = dlfkit.simulate(vehicle, bridge, speed, dlfkit.RoadProfile(px, pz),
                          approach_length=APPROACH, dt=dt)
    assert eng.lifted_off and ref.lifted.all()
    assert eng.dlf == pytest.approx(ref.dlf, rel=DLF_TOL)


# --------------------------------------------------------------------------- other bridges
@functools.lru_cache(maxsize=None)
def _continuous_case():
    from dlfkit.bridges import ContinuousBeam
    from dlfkit.responses import Deflection, Moment
    bridge = ContinuousBeam(spans=(20.0, 30.0, 25.0), flexural_rigidity=(1.2e10, 1.6e10, 1.4e10),
                            mass_per_length=(2400.0, 2700.0, 2500.0), n_modes=6)
    truck = calibrated_truck("T5", 220e3)
    px, pz = _continuous_profile(bridge)
    prof = dlfkit.RoadProfile(px, pz)
    x_mid = 10.0
    eng = dlfkit.simulate(truck, bridge, 24.0, prof, approach_length=25.0,
                          responses=[Deflection(x_mid), Moment(20.0)],
                          modal_method="displacement")
    ref = reference_crossing(truck, bridge, 24.0, px, pz, approach_length=25.0, rtol=1e-9,
                             atol=1e-12, x_out=x_mid)
    return bridge, truck, eng, ref, prof


def _continuous_profile(bridge):
    return cosine_profile(-60.0, bridge.length + 25.0, dx=0.05, a=0.3e-6, seed=11)


def test_truck_on_a_continuous_bridge_matches_reference():
    """T5 on three unequal spans (per-span EI and m), rough deck: the engine against solve_ivp
    with its own equations and the bridge's modes tabulated (0.5 % of the peak)."""
    bridge, truck, eng, ref, prof = _continuous_case()
    dyn = eng.responses[0]
    peak = np.abs(ref.midspan).max()
    assert np.abs(dyn.dynamic - ref.midspan).max() < 5e-3 * peak
    np.testing.assert_allclose(dyn.static, ref.static, rtol=1e-9, atol=1e-9 * peak)
    assert dyn.dlf == pytest.approx(ref.dlf, rel=5e-3)
    np.testing.assert_allclose(eng.contact_force, ref.contact_force, rtol=0,
                               atol=FORCE_TOL * truck.static_axle_loads.max())


def test_pier_moment_on_a_continuous_bridge_matches_reference():
    """The hogging moment over the first pier: the reference's modal coordinates and contact
    forces put through the mode-acceleration formula, against the engine (0.5 %)."""
    from dlfkit.responses import Moment
    bridge, truck, eng, ref, prof = _continuous_case()
    m = Moment(20.0)
    x = ref.t[:, None] * 24.0 - 25.0 - truck.axle_offsets[None, :]
    P = ref.contact_force
    c = bridge.modal_coefficients(m)
    F = np.einsum("tk,ntk->tn", P, bridge.mode_shapes(x))
    R = (np.sum(P * bridge.influence(m, x), axis=1)
         + ref.extra["z"] @ c - F @ (c / (bridge.modal_masses * bridge.angular_frequencies**2)))
    acc = dlfkit.simulate(truck, bridge, 24.0, prof, approach_length=25.0, responses=m)
    rr = acc.responses[0]
    assert rr.static_extreme[0] < 0                   # hogging: the DLF compares negatives
    assert np.abs(rr.dynamic - R).max() < 5e-3 * np.abs(R).max()
    assert rr.dynamic_extreme[0] == pytest.approx(R.min(), rel=5e-3)
