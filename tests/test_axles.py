"""Axle groups (walking beams, independent axles) and convoys of several vehicles.

The 5-axle tractor-semitrailer with walking-beam tandems against the independent solve_ivp
reference; limits (spread -> 0 is the lumped group, a full load-sharing link is the walking
beam); static axle loads; a convoy of moving forces is the superposition of its vehicles; a
second truck not yet on the bridge changes nothing; bad input names the parameter.
"""

import sys
from pathlib import Path

import numpy as np
import pytest

sys.path.insert(0, str(Path(__file__).resolve().parent))

import dlfkit  # noqa: E402
from dlfkit.responses import Deflection, Moment  # noqa: E402
from dlfkit.vehicles import (AxleGroup, Convoy, LeafSpring, LinearSuspension,  # noqa: E402
                             MovingForce, RigidTruck, paper_truck)
from reference import cosine_profile, reference_crossing  # noqa: E402

BRIDGE = dlfkit.Bridge.paper_example()


@pytest.fixture(scope="module")
def rough():
    return dlfkit.RoadProfile.from_psd(0.3e-6, 1.92, start=-300, end=260, seed=7).faded_in(10.0)


@pytest.mark.parametrize("name", ["S2", "S3", "T4", "T5"])
@pytest.mark.parametrize("tandems", ["lumped", "walking_beam", "independent"])
def test_static_axle_loads_sum_to_the_gross_weight(name, tandems):
    v = paper_truck(name, 180e3, tandems=tandems)
    assert v.axle_loads().sum() == pytest.approx(180e3, rel=1e-12)
    assert np.all(v.axle_loads() > 0)
    pos = v.axle_positions()
    assert pos[0] == 0.0 and np.all(np.diff(pos) > 0)
    n_axles = {"S2": 2, "S3": 3, "T4": 4, "T5": 5}[name]
    assert pos.size == (n_axles if tandems != "lumped" else {"S2": 2, "S3": 2}.get(name, 3))


def test_walking_beam_five_axle_matches_reference():
    """T5 with walking-beam drive and trailer tandems on a rough deck: engine vs solve_ivp
    (own matrices, own beam statics), DLF and histories within 0.5 %."""
    truck = paper_truck("T5", 200e3, tandems="walking_beam")
    assert len(truck.axle_positions()) == 5
    px, pz = cosine_profile(-50.0, BRIDGE.span + 25.0, dx=0.02, a=0.3e-6, seed=3)
    prof = dlfkit.RoadProfile(px, pz)
    eng = dlfkit.simulate(truck, BRIDGE, 24.6, prof, approach_length=25.0,
                          modal_method="displacement")
    ref = reference_crossing(truck, BRIDGE, 24.6, px, pz, approach_length=25.0, rtol=1e-9,
                             atol=1e-12)
    assert eng.dlf == pytest.approx(ref.dlf, rel=5e-3)
    peak = ref.midspan.max()
    assert np.abs(eng.midspan_deflection - ref.midspan).max() < 5e-3 * peak
    np.testing.assert_allclose(eng.contact_force, ref.contact_force, rtol=0,
                               atol=1e-2 * truck.axle_loads().max())
    np.testing.assert_allclose(eng.static_loads[0], ref.static_loads, rtol=1e-12)


def test_walking_beam_with_no_spread_is_the_lumped_group(rough):
    lumped = paper_truck("T5", 200e3)
    beam = paper_truck("T5", 200e3, tandems="walking_beam", tandem_spread=1e-4)
    a = dlfkit.simulate(lumped, BRIDGE, 24.6, rough)
    b = dlfkit.simulate(beam, BRIDGE, 24.6, rough)
    assert b.dlf == pytest.approx(a.dlf, rel=1e-5)
    np.testing.assert_allclose(b.midspan_deflection, a.midspan_deflection, rtol=0,
                               atol=3e-5 * a.midspan_deflection.max())   # O(spread) at the span ends


def test_full_load_sharing_is_the_walking_beam_and_the_link_approaches_it(rough):
    beam = dlfkit.simulate(paper_truck("S3", 200e3, tandems="walking_beam"), BRIDGE, 24.6, rough)
    gap = {}
    for lam in (0.0, 0.9, 0.99, 1.0):
        v = paper_truck("S3", 200e3, tandems="independent", tandem_load_sharing=lam)
        gap[lam] = abs(dlfkit.simulate(v, BRIDGE, 24.6, rough).dlf - beam.dlf)
    assert gap[1.0] < 1e-9
    assert gap[0.99] < gap[0.9] < gap[0.0] or gap[0.0] < 1e-4


def test_tandem_axles_load_the_deck_at_their_own_places():
    v = paper_truck("S3", 200e3, tandems="walking_beam")
    res = dlfkit.simulate(v, BRIDGE, 1.0, approach_length=0.5, history=True)
    # with the truck creeping, each axle's force is its static load
    np.testing.assert_allclose(res.contact_force[-1] if False else res.contact_force[10],
                               v.axle_loads(), rtol=1e-3)
    # the static curve is the sum over the individual axles at their own positions
    x = res.axle_positions
    expect = BRIDGE.static_response(Deflection(BRIDGE.span / 2), x, v.axle_loads())
    np.testing.assert_allclose(res.midspan_static, expect, rtol=1e-12, atol=1e-15)


def test_convoy_of_moving_forces_is_the_superposition():
    a, b = MovingForce([80e3, 120e3], [4.0]), MovingForce([150e3], [])
    d, v, appr = 30.0, 20.0, 10.0
    conv = dlfkit.simulate(Convoy((a, b), (d,)), BRIDGE, v, approach_length=appr,
                           responses=[Deflection(15.24), Moment(10.0)])
    nt = conv.t.size
    fv = (d - a.length) / v + 0.01
    ra = dlfkit.simulate(a, BRIDGE, v, approach_length=appr, free_vibration=fv,
                         responses=[Deflection(15.24), Moment(10.0)])
    rb = dlfkit.simulate(b, BRIDGE, v, approach_length=appr + d,
                         responses=[Deflection(15.24), Moment(10.0)])
    assert rb.t.size == nt and ra.t.size >= nt
    for r in range(2):
        total = ra.responses[r].dynamic[:nt] + rb.responses[r].dynamic
        peak = np.abs(total).max()
        np.testing.assert_allclose(conv.responses[r].dynamic, total, rtol=0, atol=1e-9 * peak)
    np.testing.assert_allclose(conv.vehicle_contact_force(1)[:, 0], 150e3, rtol=1e-12)
    assert conv.vehicle_contact_force(0).shape == (nt, 2)


def test_second_truck_beyond_the_span_changes_nothing(rough):
    """While the second truck is still on the approach, the first one's crossing is the same as
    alone - also on its own lane's profile."""
    first, second = paper_truck("T5", 200e3), paper_truck("S2", 100e3)
    alone = dlfkit.simulate(first, BRIDGE, 24.6, rough)
    d = 200.0
    lane2 = dlfkit.RoadProfile.from_psd(0.3e-6, 1.92, start=-300, end=260, seed=8).faded_in(10.0)
    for lanes, prof in (((0, 0), rough), ((0, 1), [rough, lane2])):
        pair = dlfkit.simulate(Convoy((first, second), (d,), lanes=lanes), BRIDGE, 24.6, prof)
        n = alone.t.size
        # until the second truck's front axle reaches the bridge
        enter = int(np.floor((d - alone.approach_length - first.length) / 24.6 / alone.dt))
        k = min(n, enter)
        np.testing.assert_allclose(pair.midspan_deflection[:k], alone.midspan_deflection[:k],
                                   rtol=0, atol=1e-12)
        np.testing.assert_allclose(pair.vehicle_contact_force(0)[:k], alone.contact_force[:k],
                                   rtol=1e-12)


def test_convoys_run_in_batches(rough):
    prof = dlfkit.RoadProfile.from_psd(0.3e-6, 1.92, start=-120, end=100, n_profiles=3, seed=2)
    pair = Convoy((paper_truck("T5", 200e3), paper_truck("T5", 150e3)), (40.0,))
    res = dlfkit.simulate([pair] * 3, BRIDGE, 24.6, prof.faded_in(10.0), history=False)
    assert res.dlf.shape == (3,) and np.all(res.dlf > 0.9)


@pytest.mark.parametrize("make, match", [
    (lambda: AxleGroup(500.0, 1e6, axle_offsets=(-0.6, 0.6), arrangement="walking_beam"),
     "pitch_inertia"),
    (lambda: AxleGroup(500.0, 1e6, axle_offsets=(0.0, 1.2)), "group centre"),
    (lambda: AxleGroup(500.0, 1e6, axle_offsets=(0.6, -0.6)), "increase"),
    (lambda: AxleGroup(500.0, 1e6, arrangement="tridem"), "arrangement"),
    (lambda: AxleGroup(500.0, 1e6, load_sharing=0.5), "load_sharing"),
    (lambda: AxleGroup(-1.0, 1e6), "mass"),
    (lambda: Convoy((MovingForce([1e5], []), MovingForce([1e5], [])), ()), "spacing"),
    (lambda: Convoy((paper_truck("T5", 2e5), paper_truck("S2", 1e5)), (10.0,)), "overlap"),
    (lambda: Convoy((MovingForce([1e5], []),), (), lanes=(-1,)), "lanes"),
    (lambda: RigidTruck(1e4, 5e4, 5.0, 0.5, suspensions=(LinearSuspension(1e6),) * 2,
                        axle_groups=(AxleGroup(500.0, 1e6),)), "axle_groups"),
    (lambda: RigidTruck(1e4, 5e4, 5.0, 0.5, axle_masses=(500.0, 800.0),
                        suspensions=(LinearSuspension(1e6),) * 2, tire_stiffness=(1e6, 2e6),
                        axle_groups=(AxleGroup(500.0, 1e6),) * 2), "not both"),
    (lambda: paper_truck("S3", 2e5, tandems="bogie"), "tandems"),
])
def test_bad_axle_and_convoy_input_is_named(make, match):
    with pytest.raises((ValueError, TypeError), match=match):
        make()


def test_lane_profiles_must_match_the_lanes(rough):
    pair = Convoy((paper_truck("S2", 1e5), paper_truck("S2", 1e5)), (20.0,), lanes=(0, 1))
    with pytest.raises(ValueError, match="one per lane"):
        dlfkit.simulate(pair, BRIDGE, 24.6, [rough])


def test_leaf_spring_groups_keep_their_friction():
    leaf = LeafSpring(1e6, 5e3, 0.005, shock_damping=1e4)
    v = RigidTruck(1.2e4, 6e4, 5.0, 0.6, suspensions=(leaf, leaf), axle_groups=(
        AxleGroup(600.0, 1.5e6), AxleGroup(1200.0, 1.5e6, 300.0, axle_offsets=(-0.65, 0.65),
                                           arrangement="independent")))
    s = v.system()
    assert s.n_leaf == 3 and s.leaf_friction.sum() == pytest.approx(1e4)
    assert np.isfinite(dlfkit.simulate(v, BRIDGE, 24.6).dlf)
