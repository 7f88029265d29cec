"""Three-dimensional trucks (model="3d"): roll, left and right wheels, two tracks, side by side.

Held to the planar trucks (a 3-D truck on identical tracks, centred on a symmetric bridge, is
the planar truck to round-off: its roll is never excited), to closed-form roll frequencies,
to mirror symmetry (a rough left track is a rough right track mirrored), and to linear
superposition (trucks side by side).
"""

import numpy as np
import pytest

import dlfkit
from dlfkit.bridges import Grillage
from dlfkit.responses import Deflection, Moment
from dlfkit.vehicles import Convoy, LinearSuspension, MovingForce, RigidTruck, paper_truck


@pytest.fixture(scope="module")
def deck():
    return Grillage.paper_example()


@pytest.fixture(scope="module")
def rough():
    return dlfkit.RoadProfile.from_psd(0.5e-5, 1.92, start=-80, end=60, seed=3).faded_in(10.0)


@pytest.mark.parametrize("name, kw", [("S2", {}), ("T4", {}), ("T5", {}),
                                      ("T5", {"tandems": "walking_beam"}),
                                      ("T5", {"tandems": "independent",
                                              "tandem_load_sharing": 0.3}),
                                      ("S3", {"suspension": "linear"})])
def test_3d_on_identical_tracks_is_the_planar_truck(deck, rough, name, kw):
    """Identical tracks, centred on a symmetric grillage (and on the beam): every girder's
    DLF and the contact forces of the planar truck to 1e-9."""
    p = paper_truck(name, 200e3, **kw)
    q = paper_truck(name, 200e3, model="3d", **kw)
    resp = deck.girder_responses(Moment(15.24)) + (Deflection(15.24),)
    a = dlfkit.simulate(p, deck, 24.6, rough, responses=resp)
    b = dlfkit.simulate(q, deck, 24.6, rough, responses=resp)
    for x, y in zip(a.responses, b.responses):
        assert y.dlf == pytest.approx(x.dlf, abs=1e-9)
    # each planar contact is the sum of its left and right wheels
    pairs = b.contact_force.reshape(b.contact_force.shape[0], -1, 2).sum(axis=2)
    assert np.max(np.abs(pairs - a.contact_force)) < 1e-9 * np.max(a.contact_force)
    beam = dlfkit.Bridge.paper_example()
    assert dlfkit.simulate(q, beam, 24.6, rough).dlf == pytest.approx(
        dlfkit.simulate(p, beam, 24.6, rough).dlf, abs=1e-9)
    # the planar truck's frequencies are among the 3-D truck's; roll adds its own
    fp, fq = p.natural_frequencies(), q.natural_frequencies()
    assert all(np.min(np.abs(fq - f)) < 1e-9 * f for f in fp)
    assert fq.size > fp.size


def test_roll_frequency_closed_form():
    """A rigid truck on very stiff tires: the body's roll frequency is
    sqrt(sum_g K_g (s/2)^2 / I_x) / 2 pi (springs s apart, each side half the rate)."""
    K, s, I = 5e5, 1.1, 9000.0
    t = RigidTruck(body_mass=8000.0, pitch_inertia=2e4, axle_spacing=5.0, cg_fraction=0.4,
                   axle_masses=(600.0, 900.0), tire_stiffness=(1e12, 1e12),
                   suspensions=(LinearSuspension(K, 0.0), LinearSuspension(2 * K, 0.0)),
                   model="3d", roll_inertia=I, suspension_spread=s)
    f_roll = np.sqrt((K + 2 * K) * (s / 2) ** 2 / I) / (2 * np.pi)
    f = t.natural_frequencies()
    assert np.min(np.abs(f - f_roll)) < 1e-5 * f_roll


def test_one_rough_track_rolls_the_truck_and_mirrors(deck, rough):
    """A rough left track and a smooth right one roll the truck; the mirror image (rough right)
    rolls it the other way and loads the girders in mirror (girder i <-> 4 - i) to 1e-9."""
    q = paper_truck("T5", 250e3, model="3d")
    flat = dlfkit.RoadProfile(rough.x, np.zeros_like(rough.x))
    resp = deck.girder_responses(Moment(15.24))
    left = dlfkit.simulate(q, deck, 24.6, [rough, flat], responses=resp)
    right = dlfkit.simulate(q, deck, 24.6, [flat, rough], responses=resp)
    roll = [i for i, n in enumerate(left.dof_names) if n.startswith("roll_")]
    assert np.max(np.abs(left.vehicle_displacement[:, roll])) > 1e-4          # it rolls [rad]
    assert np.allclose(left.vehicle_displacement[:, roll],
                       -right.vehicle_displacement[:, roll], rtol=0, atol=1e-12)
    for i in range(5):
        a, b = left.responses[i], right.responses[4 - i]
        assert np.max(np.abs(a.dynamic - b.dynamic)) < 1e-9 * np.max(np.abs(a.dynamic))
    # on identical tracks it does not roll at all
    same = dlfkit.simulate(q, deck, 24.6, rough, responses=resp)
    assert np.max(np.abs(same.vehicle_displacement[:, roll])) < 1e-12


def test_side_by_side_superposes(deck):
    """Two moving-force trucks abreast in two lanes (linear): the sum of each alone."""
    a = MovingForce([60e3, 140e3], (4.3,), track_width=1.8)
    b = MovingForce([50e3, 120e3, 120e3], (3.5, 1.3), track_width=1.8)
    resp = deck.girder_responses(Moment(15.24))
    ya, yb = deck.lane_centre(0), deck.lane_centre(1)
    pair = Convoy((a, b), spacing=(2.0,), lanes=(0, 1))
    both = dlfkit.simulate(pair, deck, 20.0, responses=resp, lateral_position=(ya, yb),
                           approach_length=0.0)
    alone_a = dlfkit.simulate(a, deck, 20.0, responses=resp, lateral_position=ya,
                              approach_length=0.0, free_vibration=1.0)
    t = both.t
    for i in range(5):
        s_b = dlfkit.simulate(Convoy((MovingForce([1e-9]), b), spacing=(2.0,), lanes=(0, 1)),
                              deck, 20.0, responses=resp[i], lateral_position=(ya, yb),
                              approach_length=0.0)
        want = np.interp(t, alone_a.t, alone_a.responses[i].dynamic) + s_b.responses[0].dynamic
        assert np.max(np.abs(both.responses[i].dynamic - want)) < 1e-9 * np.max(np.abs(want))


def test_bad_input_names_the_parameter():
    with pytest.raises(ValueError, match="roll_inertia"):
        paper_truck("S2", 150e3).__class__(**{**_fields(paper_truck("S2", 150e3)),
                                             "model": "3d", "roll_inertia": -1.0})
    with pytest.raises(ValueError, match="model must be one of"):
        paper_truck("S2", 150e3, model="4d")
    with pytest.raises(ValueError, match="track_width must be > 0 m for model='3d'"):
        paper_truck("T5", 200e3, model="3d", track_width=0.0)
    with pytest.raises(ValueError, match="suspension_spread"):
        paper_truck("T5", 200e3, model="3d", suspension_spread=4.0)
    with pytest.raises(ValueError, match="track_width"):
        paper_truck("T5", 200e3, track_width=3.5)
    a = MovingForce([1e5])
    with pytest.raises(ValueError, match="overlap in lane 0"):
        Convoy((a, a), spacing=(0.0,), lanes=(0, 0))
    with pytest.raises(ValueError, match="spacing must be >= 0"):
        Convoy((a, a), spacing=(-1.0,), lanes=(0, 1))


def _fields(truck):
    import dataclasses
    out = {f.name: getattr(truck, f.name) for f in dataclasses.fields(truck)}
    out.update(axle_masses=None, tire_stiffness=None)        # its groups hold them
    return out


def test_side_by_side_monte_carlo(deck):
    """Multiple presence: each crossing again with a second truck in the adjacent lane; the
    events are batch-invariant and each is the convoy simulated alone."""
    from dlfkit.montecarlo import LateralPosition
    from dlfkit.traffic import SideBySideTraffic
    resp = deck.girder_responses(Moment(15.24))
    tr = SideBySideTraffic()
    kw = dict(bridge=deck, responses=resp, seed=2, lateral=LateralPosition.wander(0, 0.2),
              traffic=tr, progress=False)
    a = dlfkit.dlf_spectrum("T5", 2, 2, **kw)
    b = dlfkit.dlf_spectrum("T5", 2, 2, batch_size=1, **kw)
    fa = a.to_frame()
    assert fa.equals(b.to_frame())
    lane1 = deck.lane_centre(1)
    room = 0.5 * (deck.lane_width - paper_truck("T5", 2e5).track_width)
    assert np.all(np.abs(fa["side_lateral_m"] - lane1) <= room)
    assert set(fa["side_truck"]) <= {"S2", "S3", "T4", "T5"}
    assert np.all(np.abs(fa["side_offset_m"]) <= 10.0)
    s = a.girder_summary(events="side_by_side")
    assert s["static_share"].sum() == pytest.approx(1.0, abs=1e-12)
    # the pair's static moment exceeds the single truck's on every girder near lane 1
    for g in (1, 2, 3):
        assert np.all(fa[f"static_pair_moment@15.24m:G{g}"] > fa[f"static_moment@15.24m:G{g}"])
    assert a.summary()["side_by_side_mean"] == pytest.approx(fa["dlf_side_by_side"].mean())
    with pytest.raises(ValueError, match="needs a bridge with girders"):
        dlfkit.dlf_spectrum("T5", 1, 1, traffic=tr, progress=False)
    narrow = Grillage.paper_example(n_girders=3)                # a 20 ft roadway: one lane
    with pytest.raises(ValueError, match="need two lanes"):
        dlfkit.dlf_spectrum("T5", 1, 1, bridge=narrow, traffic=tr, progress=False)


@pytest.mark.parametrize("kw", [dict(truck_model="3d", girder=1, lateral_position=-3.6),
                                dict(second_truck="S3", second_beside=True, gap=2.0, girder=2,
                                     lateral_position=-3.6576),
                                dict(truck_model="3d", second_truck="T4", second_beside=True,
                                     gap=3.0, roughness="iso", lateral_position=-3.6576)])
def test_workbench_3d_and_side_by_side_copy_as_code(kw):
    """The crossing settings with 3-D trucks and a second truck beside: copy-as-code gives
    the same DLF, bit for bit."""
    from dlfkit.scenario import CrossingSettings
    s = CrossingSettings(bridge_type="grillage", **kw)
    ns = {}
    exec(s.to_code(), ns)
    assert ns["result"].dlf == s.simulate().dlf
    with pytest.raises(ValueError, match="second_beside=True needs bridge_type='grillage'"):
        CrossingSettings(second_truck="S3", second_beside=True)


@pytest.mark.parametrize("lanes", ["ab", (0.5, 1), (None, 1), 3, (0, -1)])
def test_convoy_lanes_named(lanes):
    a = MovingForce([1e5])
    with pytest.raises(ValueError, match="lanes must be 2 whole numbers >= 0"):
        Convoy((a, a), (5.0,), lanes=lanes)
