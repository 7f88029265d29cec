"""Vehicle models: mass matrices against the paper's Eqs 3, 4 and 7, statics, paper trucks."""

import numpy as np
import pytest

from dlfkit.units import FT, G, KIP, LB, LB_PER_IN
from dlfkit.vehicles import (LeafSpring, LinearSuspension, MovingForce, RigidTruck, SprungMass,
                             TractorTrailer, TruckAssumptions, body_pitch_inertia, paper_truck,
                             trapezoid_inertia)

MEAN_KIPS = {"S2": 15.26, "S3": 26.35, "T4": 27.99, "T5": 44.41}  # Table 2


def _tt(**kw):
    args = dict(tractor_mass=5000.0, trailer_mass=11000.0, tractor_inertia=2.0e4,
                trailer_inertia=9.0e4, tractor_wheelbase=4.3, trailer_wheelbase=10.1,
                tractor_cg_fraction=0.4, fifth_wheel_fraction=0.9, trailer_cg_fraction=0.55,
                axle_masses=(545.0, 2270.0, 1360.0),
                suspensions=(LinearSuspension(7e5, 5e3), LinearSuspension(2e6, 1e4),
                             LeafSpring(2e6, 8e3, 2.5e-3)),
                tire_stiffness=(3.5e6, 1.4e7, 1.4e7))
    args.update(kw)
    return TractorTrailer(**args)


def test_tractor_trailer_mass_matrix_is_eq7():
    v = _tt()
    m1, m2, I1, I2 = v.tractor_mass, v.trailer_mass, v.tractor_inertia, v.trailer_inertia
    s1, s2 = v.tractor_wheelbase, v.trailer_wheelbase
    a1, a3, a5 = v.tractor_cg_fraction, v.fifth_wheel_fraction, v.trailer_cg_fraction
    a2, a4, a6 = 1 - a1, 1 - a3, 1 - a5
    # The paper's c1..c6 (Eq 7, as reconstructed and checked in docs/model.md §2.3).
    c1 = I2 * a4**2 / s2**2 + I1 / s1**2 + a2**2 * m1 + a4**2 * a6**2 * m2
    c2 = I2 * a3 * a4 / s2**2 - I1 / s1**2 + a1 * a2 * m1 + a3 * a4 * a6**2 * m2
    c3 = a4 * a5 * a6 * m2 - I2 * a4 / s2**2
    c4 = I2 * a3**2 / s2**2 + I1 / s1**2 + a1**2 * m1 + a3**2 * a6**2 * m2
    c5 = a3 * a5 * a6 * m2 - I2 * a3 / s2**2
    c6 = a5**2 * m2 + I2 / s2**2
    expected = np.array([[c1, c2, c3], [c2, c4, c5], [c3, c5, c6]])
    np.testing.assert_allclose(v.body_mass_matrix(), expected, rtol=1e-12)


def test_rigid_truck_mass_matrix_is_eq4():
    v = paper_truck("S2", 70e3)
    m, I, s, a1 = v.body_mass, v.pitch_inertia, v.axle_spacing, v.cg_fraction
    a2 = 1 - a1
    expected = np.array([[m * a2**2 + I / s**2, m * a1 * a2 - I / s**2],
                         [m * a1 * a2 - I / s**2, m * a1**2 + I / s**2]])
    np.testing.assert_allclose(v.body_mass_matrix(), expected, rtol=1e-12)


def test_eq3_equals_trapezoid_eq2_and_limits():
    # Eq 3 for ends A = a + c, B = b + c equals Eq 2's trapezoid with the same mass and length.
    W, a, b, c = 8000.0, 3.0, 2.2, 1.1
    A, B = a + c, b + c
    h = A + B
    # Trapezoid with centroid at A from the p-end: A = h (p + 2q) / (3 (p + q)) -> q/p.
    k = (3 * A / h - 1) / (2 - 3 * A / h)      # q/p
    p = 1.0
    q = k * p
    rho = W / (h * (p + q) / 2)
    assert body_pitch_inertia(W, a, b, c) == pytest.approx(trapezoid_inertia(rho, p, q, h),
                                                            rel=1e-12)
    # Rectangle limit W (A+B)^2/12; triangle limit W (A+B)^2/18 (docs/model.md §2.1).
    assert body_pitch_inertia(W, 2.0, 2.0, 0.5) == pytest.approx(W * 5.0**2 / 12, rel=1e-12)
    assert body_pitch_inertia(W, 1.0, 2.0, 0.0) == pytest.approx(W * 3.0**2 / 18, rel=1e-12)
    with pytest.raises(ValueError, match="trapezoid"):
        body_pitch_inertia(W, 1.0, 5.0, 0.0)
    assert body_pitch_inertia(W, 1.0, 5.0, 0.0, clip=True) == pytest.approx(W * 36 / 18)


@pytest.mark.parametrize("name", ["S2", "S3", "T4", "T5"])
def test_paper_truck_statics_follow_table3(name):
    W = MEAN_KIPS[name] * KIP
    v = paper_truck(name, W)
    loads = v.static_axle_loads
    assert loads.sum() == pytest.approx(W, rel=1e-12)
    frac = {"S2": [0.40, 0.60], "S3": [0.31, 0.69], "T4": [0.24, 0.39, 0.37],
            "T5": [0.18, 0.47, 0.35]}[name]
    np.testing.assert_allclose(loads / W, frac, rtol=1e-12)
    spacing = {"S2": [16.0], "S3": [18.2], "T4": [12.0, 29.7], "T5": [14.0, 33.1]}[name]
    np.testing.assert_allclose(np.diff(v.axle_offsets), np.array(spacing) * FT, rtol=1e-12)
    # Static equilibrium of the compiled system: K q = 0 at rest, and the tires carry W_k.
    sysm = v.system()
    assert np.all(np.linalg.eigvalsh(sysm.mass) > 0)
    assert np.all(np.linalg.eigvalsh(sysm.stiffness) > 0)
    f = v.natural_frequencies()
    assert 1.0 < f[0] < 5.0 and f[-1] < 25.0     # body modes ~2-3 Hz, axle hop ~13-18 Hz
    assert np.all(v.natural_frequencies("lockup") >= f - 1e-9)


def test_paper_truck_unsprung_and_tires():
    v = paper_truck("T5", 200e3)
    np.testing.assert_allclose(np.array(v.axle_masses) * G, np.array([1200, 5000, 3000]) * LB,
                               rtol=1e-12)
    # Default: a dual assembly counts as one 10,000 lb/in "tire" (docs/calibration.md).
    np.testing.assert_allclose(v.tire_stiffness, np.array([2, 4, 4]) * 10_000 * LB_PER_IN,
                               rtol=1e-12)
    every_tire = paper_truck("T5", 200e3, tires_other_axle=4)
    np.testing.assert_allclose(every_tire.tire_stiffness,
                               np.array([2, 8, 8]) * 10_000 * LB_PER_IN, rtol=1e-12)
    # Tire damping: zeta_t of critical for the axle mass on its tires.
    zeta = np.array(v.tire_damping) / (2 * np.sqrt(np.array(v.tire_stiffness)
                                                   * np.array(v.axle_masses)))
    np.testing.assert_allclose(zeta, 0.03, rtol=1e-12)
    assert paper_truck("T5", 200e3, tire_damping_ratio=0.0).tire_damping == (0.0, 0.0, 0.0)
    # Kingpin equilibrium: trailer moments about the kingpin.
    assert v.kingpin_load == pytest.approx(v.trailer_mass * G * (1 - v.trailer_cg_fraction))
    s2 = paper_truck("S2", 70e3, single_unit_rear="rear")
    assert s2.axle_masses[1] * G == pytest.approx(1500 * LB)


def test_assumptions_override_and_linear_suspension():
    v = paper_truck("S3", 120e3, suspension="linear", damping_ratio=0.2)
    assert all(isinstance(s, LinearSuspension) for s in v.suspensions)
    assert all(s.damping > 0 for s in v.suspensions)
    leaf = paper_truck("S3", 120e3, friction_ratio=0.05)
    sprung_rear = leaf.body_mass * G * leaf.cg_fraction
    assert leaf.suspensions[1].friction == pytest.approx(0.05 * sprung_rear, rel=1e-12)
    t = TruckAssumptions().table()
    assert {"name", "value", "default"} <= set(t.columns) and len(t) >= 15


def test_sprung_mass_and_moving_force():
    sm = SprungMass(5750.0, 1.595e6)
    assert sm.natural_frequencies()[0] == pytest.approx(np.sqrt(1.595e6 / 5750) / 2 / np.pi)
    assert sm.static_axle_loads[0] == pytest.approx(5750 * G)
    mf = MovingForce([50e3, 70e3, 70e3], axle_spacings=[4.3, 9.0])
    np.testing.assert_allclose(mf.axle_offsets, [0.0, 4.3, 13.3])
    assert mf.gross_weight == pytest.approx(190e3)
    assert mf.to_frame().shape == (3, 4)


@pytest.mark.parametrize("call, name", [
    (lambda: paper_truck("S7", 1e5), "truck name"),
    (lambda: paper_truck("S2", 10e3), "gross_weight"),
    (lambda: paper_truck("S2", -5.0), "gross_weight"),
    (lambda: paper_truck("T5", np.nan), "gross_weight"),
    (lambda: paper_truck("T5", 2e5, friction_ratio=-0.1), "friction_ratio"),
    (lambda: paper_truck("T4", 2e5, t4_axles=(1, 1, 1)), "t4_axles"),
    (lambda: paper_truck("T5", 2e5, suspension="air"), "suspension"),
    (lambda: SprungMass(0.0, 1e6), "mass"),
    (lambda: SprungMass(1e3, -1e6), "stiffness"),
    (lambda: MovingForce([1e5, 1e5]), "axle_spacings"),
    (lambda: MovingForce([-1e5]), "loads"),
    (lambda: LeafSpring(1e6, 1e3, 0.0), "decay_length"),
    (lambda: LeafSpring(1e6, 1e3, 1e-3, initial_friction=2.0), "initial_friction"),
    (lambda: _tt(tractor_mass=0.0), "tractor_mass"),
    (lambda: _tt(trailer_cg_fraction=1.0), "trailer_cg_fraction"),
    (lambda: _tt(tire_stiffness=(1e6, 1e6)), "tire_stiffness"),
    (lambda: _tt(suspensions=(1, 2, 3)), "suspensions"),
])
def test_bad_input_names_parameter(call, name):
    with pytest.raises((ValueError, TypeError), match=name):
        call()
