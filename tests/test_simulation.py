"""simulate(): Frýba's moving force, physics sanity, convergence in dt and modes, batches, errors."""

import numpy as np
import pytest

import dlfkit
from dlfkit import Bridge, RoadProfile, simulate
from dlfkit.bridges.simple import fryba_midspan_deflection
from dlfkit.units import INCH
from dlfkit.vehicles import MovingForce, SprungMass
from dlfkit.vehicles import paper_truck as calibrated_truck

# The lift-off and convergence cases below were designed on the paper's literal trucks (four
# 10,000 lb/in tires per dual axle, undamped tires, beta = 0.1 in); the defaults are also run.
LITERAL = dict(tires_other_axle=4, tire_damping_ratio=0.0, decay_length=0.1 * INCH)


def paper_truck(name, weight, **kw):
    return calibrated_truck(name, weight, **{**LITERAL, **kw})


# --------------------------------------------------------------------------- Frýba (docs/model.md §11.1)
def test_fryba_closed_form_matches_the_reference_table():
    # The closed form itself against docs/model.md §11.1's [C] table (50 modes, 2 % damping) and its
    # undamped limit: the classical Frýba v0 / (1 - alpha^2) ... maximum 1.757 v0 at alpha 0.615.
    b = Bridge.paper_example(n_modes=50)
    for alpha, daf in [(0.1, 1.068), (0.5, 1.659), (1.0, 1.501)]:
        v = alpha * 2 * b.natural_frequencies[0] * b.span
        t = np.linspace(0, b.span / v + 2 / b.natural_frequencies[0], 20001)
        y = fryba_midspan_deflection(t, 1e5, v, b)
        assert y.max() / (1e5 * b.span**3 / (48 * b.flexural_rigidity)) == pytest.approx(
            daf, abs=1.5e-3)


@pytest.mark.parametrize("alpha, daf_50_modes", [(0.1, 1.068), (0.5, 1.659), (1.0, 1.501)])
def test_moving_force_matches_fryba(alpha, daf_50_modes, paper_bridge):
    b, P = paper_bridge, 100e3
    v = alpha * 2 * b.natural_frequencies[0] * b.span
    res = simulate(MovingForce([P]), b, speed=v, approach_length=0.0,
                   free_vibration=2.0 / b.natural_frequencies[0])
    y_ref = fryba_midspan_deflection(res.t, P, v, b)
    # Issue tolerance: max midspan deflection within 0.5 % (measured ~1e-5).
    assert res.max_dynamic[0] == pytest.approx(y_ref.max(), rel=5e-3)
    assert np.max(np.abs(res.midspan_deflection - y_ref)) < 5e-3 * y_ref.max()
    # DAF against docs/model.md §11.1's 50-mode table: 5 modes within 0.2 %.
    assert res.dlf == pytest.approx(daf_50_modes, rel=2e-3)
    assert res.max_static[0] == pytest.approx(P * b.span**3 / (48 * b.flexural_rigidity),
                                              rel=1e-6)


# --------------------------------------------------------------------------- physics sanity
def test_creeping_speed_on_smooth_road_gives_dlf_one(paper_bridge):
    res = simulate(paper_truck("T5", 200e3), paper_bridge, speed=0.5, approach_length=1.0,
                   history=False)
    # Quasi-static: only the 5-mode truncation (< 0.07 %) and alpha ~ 0.002 remain.
    assert res.dlf == pytest.approx(1.0, abs=1.5e-3)
    assert not res.lifted_off


@pytest.mark.parametrize("name", ["S2", "T5"])
@pytest.mark.parametrize("suspension", ["leaf", "linear"])
def test_vehicle_on_rigid_smooth_road_stays_in_equilibrium(name, suspension, paper_bridge):
    # On the smooth rigid approach (before the front axle reaches the bridge) nothing excites
    # the vehicle: it must stay exactly in static equilibrium, leaf friction state included.
    res = simulate(paper_truck(name, 150e3, suspension=suspension), paper_bridge, speed=20.0,
                   approach_length=40.0)
    before = res.front_axle_position < 0.0
    assert before.sum() > 1000
    assert np.max(np.abs(res.vehicle_displacement[before])) < 1e-15
    np.testing.assert_allclose(res.contact_force[before],
                               np.broadcast_to(res.static_loads_of(0), (before.sum(), 2 if
                                               name == "S2" else 3)), rtol=1e-14)
    if suspension == "leaf":
        assert np.max(np.abs(res.leaf_friction_force[before])) < 1e-9


def test_start_state_is_static_equilibrium_on_the_profile(paper_bridge, rough_profile):
    # On a rigid deck over the rough profile a vehicle started in static equilibrium has,
    # at t = 0, contact forces equal to its static loads.
    res = simulate(paper_truck("T5", 200e3), paper_bridge, speed=20.0, profile=rough_profile)
    np.testing.assert_allclose(res.contact_force[0], res.static_loads_of(0), rtol=1e-10)


# --------------------------------------------------------------------------- convergence
@pytest.mark.parametrize("name, weight, suspension, defaults", [
    ("S2", 70e3, "leaf", False), ("S2", 70e3, "linear", False), ("T5", 200e3, "linear", False),
    ("S2", 70e3, "leaf", True), ("T5", 200e3, "leaf", True),
])
def test_time_step_convergence(paper_bridge, rough_profile, name, weight, suspension, defaults):
    make = calibrated_truck if defaults else paper_truck
    truck = make(name, weight, suspension=suspension)
    dlf = [simulate(truck, paper_bridge, 24.6, rough_profile, dt=dt, history=False)
           for dt in (1e-3, 5e-4, 2.5e-4)]
    assert not any(r.lifted_off for r in dlf)      # smooth dynamics: the 0.1 % criterion
    d1, d2, d4 = (r.dlf for r in dlf)
    # Issue tolerance: halving dt changes the DLF by less than 0.1 % (measured <= 6e-5).
    assert abs(d1 / d2 - 1) < 1e-3
    assert abs(d2 / d4 - 1) < 1e-3


def test_time_step_convergence_with_lift_off(paper_bridge, severe_profile):
    # With wheels leaving the deck the dynamics are non-smooth and near-chaotic with leaf
    # springs (docs/model.md §12.2); halving dt still moves the DLF by less than 0.5 % here
    # (measured 1.3e-4 for the S2, 2.5e-3 for the T5 on this profile).
    for name, weight in (("S2", 70e3), ("T5", 200e3)):
        truck = paper_truck(name, weight)
        r1 = simulate(truck, paper_bridge, 24.6, severe_profile, history=False)
        r2 = simulate(truck, paper_bridge, 24.6, severe_profile, dt=5e-4, history=False)
        assert r1.lifted_off and r2.lifted_off
        assert abs(r1.dlf / r2.dlf - 1) < 5e-3


def test_mode_count_convergence(rough_profile):
    truck = paper_truck("S2", 70e3)
    dlf = {n: simulate(truck, Bridge.paper_example(n_modes=n), 24.6, rough_profile, dt=2.5e-4,
                       history=False).dlf for n in (1, 3, 5, 9)}
    # The default 5 modes are within 0.1 % of 9; one mode is not enough.
    assert abs(dlf[5] / dlf[9] - 1) < 1e-3
    assert abs(dlf[3] / dlf[9] - 1) < 5e-3


# --------------------------------------------------------------------------- batches
def test_batch_equals_single_runs(paper_bridge):
    trucks = [paper_truck("T5", w) for w in (120e3, 200e3, 300e3)]
    prof = RoadProfile.from_psd(0.0098e-4, 1.92, start=-80, end=60, n_profiles=3, seed=3)
    batch = simulate(trucks, paper_bridge, 24.6, prof)
    for i in range(3):
        one = simulate(trucks[i], paper_bridge, 24.6, prof[i])
        assert batch.dlf[i] == one.dlf
        np.testing.assert_array_equal(batch.midspan_deflection[i], one.midspan_deflection)
    df = batch.to_frame()
    assert len(df) == 3 and np.allclose(df["dlf"], batch.dlf)
    # One vehicle against several profiles, history off.
    lean = simulate(trucks[1], paper_bridge, 24.6, prof, history=False)
    assert lean.dlf[1] == batch.dlf[1]
    with pytest.raises(AttributeError, match="history"):
        lean.midspan_deflection


def test_lift_off_is_reported():
    # A light single unit on a rough deck at speed lifts a wheel; contact never tensile.
    b = Bridge.paper_example()
    rough = RoadProfile.from_psd(0.06e-4, 1.92, start=-80, end=60, seed=11)  # Table 4's max a
    res = simulate(paper_truck("S2", 50e3), b, 30.0, rough)
    assert res.lifted_off
    assert np.min(res.contact_force) == 0.0
    assert np.isfinite(res.lift_off_time).any()
    lin = simulate(paper_truck("S2", 50e3), b, 30.0, rough, lift_off=False)
    assert np.min(lin.contact_force) < 0.0 and not lin.lifted_off


def test_sprung_mass_biggs_case_and_history_frame():
    # Biggs / Yang & Yau case on an undamped 25 m beam (docs/model.md §11.2 [C]): max midspan
    # 2.407 mm, static 2.206 mm, DAF 1.091; the moving-force equivalent 2.397 mm.
    b = Bridge(span=25.0, flexural_rigidity=2.87e9 * 2.9, mass_per_length=2303.0, n_modes=5,
               damping_ratio=0.0)
    res = simulate(SprungMass(5750.0, 1.595e6, 0.0), b, speed=100 / 3.6, approach_length=0.0)
    assert res.max_dynamic[0] == pytest.approx(2.407e-3, rel=2e-3)
    assert res.max_static[0] == pytest.approx(2.206e-3, rel=1e-3)
    assert res.dlf == pytest.approx(1.091, rel=2e-3)
    mf = simulate(MovingForce([5750 * 9.80665]), b, speed=100 / 3.6, approach_length=0.0)
    assert mf.max_dynamic[0] == pytest.approx(2.397e-3, rel=2e-3)
    h = res.history_frame()
    assert {"t_s", "midspan_deflection_m", "contact_force_0_n"} <= set(h.columns)
    assert len(h) == res.t.size


# --------------------------------------------------------------------------- bad input
@pytest.mark.parametrize("kwargs, name", [
    (dict(speed=0.0), "speed"), (dict(speed=-3.0), "speed"), (dict(speed=np.nan), "speed"),
    (dict(dt=0.0), "dt"), (dict(dt=0.05), "dt"), (dict(approach_length=-1.0), "approach_length"),
    (dict(free_vibration=-1.0), "free_vibration"),
])
def test_bad_arguments_name_parameter(kwargs, name, paper_bridge):
    args = dict(speed=20.0)
    args.update(kwargs)
    with pytest.raises((ValueError, TypeError), match=name):
        simulate(paper_truck("S2", 70e3), paper_bridge, **args)


def test_time_step_too_coarse_for_modes():
    with pytest.raises(ValueError, match=r"dt=0.001 s is too coarse for n_modes=10"):
        simulate(MovingForce([1e5]), Bridge.paper_example(n_modes=10), speed=20.0)
    # ... and the remedy the message names works.
    simulate(MovingForce([1e5]), Bridge.paper_example(n_modes=10), speed=20.0, dt=5e-4)


def test_profile_must_cover_path(paper_bridge):
    short = RoadProfile.flat(-10.0, 40.0)
    with pytest.raises(ValueError, match="profile covers"):
        simulate(paper_truck("T5", 2e5), paper_bridge, 20.0, short)
    with pytest.raises(TypeError, match="profile"):
        simulate(paper_truck("T5", 2e5), paper_bridge, 20.0, profile=np.zeros(10))


def test_batch_of_mixed_kinds_or_counts_rejected(paper_bridge):
    with pytest.raises(ValueError, match="one kind"):
        simulate([paper_truck("S2", 7e4), paper_truck("T5", 2e5)], paper_bridge, 20.0)
    prof = RoadProfile.flat(-80, 60).as_batch()
    two = RoadProfile(np.arange(-80, 60.01, 0.05), np.zeros((2, 2801)))
    with pytest.raises(ValueError, match="pairs vehicles with profiles"):
        simulate([paper_truck("S2", w) for w in (7e4, 8e4, 9e4)], paper_bridge, 20.0, two)
    with pytest.raises(TypeError, match="bridge"):
        simulate(paper_truck("S2", 7e4), "bridge", 20.0)
    with pytest.raises(TypeError, match="vehicle"):
        simulate(object(), paper_bridge, 20.0)
    assert prof.shape[0] == 1


def test_time_step_too_coarse_for_vehicle(paper_bridge):
    stiff = SprungMass(100.0, 1e9)          # 503 Hz: RK4 needs dt <= 0.16 ms
    with pytest.raises(ValueError, match=r"too coarse for vehicle\[1\]"):
        simulate([SprungMass(5750.0, 1.6e6), stiff], paper_bridge, speed=20.0)
    with pytest.raises(ValueError, match=r"vehicle\[0\], set by its highest mode \(503\.3 Hz"):
        simulate(stiff, paper_bridge, speed=20.0)
    # a damper of c/m = 17,000 1/s: a real eigenvalue far beyond the undamped 2.7 Hz
    damped = SprungMass(5750.0, 1.6e6, 1e8)
    with pytest.raises(ValueError, match=r"set by its dampers \(a heavily damped mode"):
        simulate(damped, paper_bridge, speed=20.0)


def test_prepared_vehicles_are_remembered_by_value_only(paper_bridge):
    # simulate() remembers a frozen dlfkit vehicle's system, time-step limit and arrays by its
    # value (read-only), and never a user's mutable vehicle: changing it changes the next run.
    from dlfkit import simulation as S
    a, b = SprungMass(5750.0, 1.6e6), SprungMass(5750.0, 1.6e6)
    assert S._is_value(a) and S._is_value(paper_truck("T5", 300e3))
    assert S._prepared(a) is S._prepared(b)
    assert not S._prepared(a).arrays["AK"].flags.writeable
    # the time-step check still runs on a remembered vehicle
    stiff = SprungMass(100.0, 1e9)
    for _ in range(2):
        with pytest.raises(ValueError, match="too coarse for vehicle"):
            simulate(stiff, paper_bridge, speed=20.0)

    class Mutable:
        def __init__(self, load):
            self.load = load

        def system(self):
            return MovingForce([self.load]).system()

    v = Mutable(1e5)
    assert not S._is_value(v)
    first = simulate(v, paper_bridge, speed=20.0, history=False).response_max[0, 0]
    v.load = 2e5
    second = simulate(v, paper_bridge, speed=20.0, history=False).response_max[0, 0]
    assert second == pytest.approx(2 * first, rel=1e-12)
    res = simulate(a, paper_bridge, speed=20.0, history=False)
    res.contact_vehicle[:] = 7                  # the result's arrays are the caller's own
    assert simulate(a, paper_bridge, speed=20.0, history=False).contact_vehicle[0] == 0


def test_bridge_tables_are_remembered_read_only(paper_bridge):
    # A repeated crossing reuses its bridge tables: the same bits, the tables read-only; a
    # bridge of another value gets its own.
    from dlfkit import simulation as S
    truck = paper_truck("T5", 300e3)
    S._TABLES.clear()
    first = simulate(truck, paper_bridge, speed=24.6)
    (tables,) = S._TABLES.values()
    assert not any(a.flags.writeable for a in tables)
    again = simulate(truck, Bridge.paper_example(), speed=24.6)
    assert len(S._TABLES) == 1
    np.testing.assert_array_equal(again.response_dynamic_all, first.response_dynamic_all)
    np.testing.assert_array_equal(again.contact_force_all, first.contact_force_all)
    other = simulate(truck, Bridge.paper_example(damping_ratio=0.03), speed=24.6)
    assert len(S._TABLES) == 2 and other.dlf != first.dlf


def test_largest_time_step_is_the_checks_boundary():
    from dlfkit.simulation import largest_time_step
    b = Bridge.paper_example(n_modes=10)
    dt = largest_time_step(b, MovingForce([1e5]))
    assert dt == pytest.approx(np.pi / 2 / b.angular_frequencies[-1], rel=1e-12)
    simulate(MovingForce([1e5]), b, speed=20.0, dt=dt)
    with pytest.raises(ValueError, match="too coarse"):
        simulate(MovingForce([1e5]), b, speed=20.0, dt=dt * 1.001)
    stiff = SprungMass(100.0, 1e9)
    assert largest_time_step(Bridge.paper_example(), stiff) == pytest.approx(
        0.5 / np.sqrt(1e9 / 100.0), rel=1e-9)
