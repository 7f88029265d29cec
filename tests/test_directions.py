"""Vehicles crossing from the right end (``simulate(direction=-1)``), alone and meeting.

Held to the mirror image (a vehicle from the right on a symmetric deck is one from the left
on the mirrored road, at the mirrored section) and to superposition (moving forces meeting
are the sum of each alone, the bridge being linear).
"""

from __future__ import annotations

import numpy as np
import pytest

import dlfkit
from dlfkit.bridges import ContinuousBeam, Grillage
from dlfkit.bridges.directions import DirectedPath
from dlfkit.responses import Deflection, Moment, Reaction, Shear
from dlfkit.road import RoadProfile
from dlfkit.simulation.preparation import _mirrored_profile
from dlfkit.vehicles import Convoy, MovingForce, SprungMass


@pytest.fixture(scope="module")
def road():
    return RoadProfile.from_psd(4e-6, 2.0, start=-150.0, end=200.0, seed=11)


def _mirror(resp, L):
    if isinstance(resp, Shear):
        return None
    return type(resp)(L - resp.x) if isinstance(resp, (Moment, Deflection)) else None


@pytest.mark.parametrize("vehicle", [MovingForce((90e3, 60e3), (4.3,)),
                                     SprungMass(mass=20e3, stiffness=2e6, damping=3e4)])
def test_from_the_right_is_the_mirror_image_on_a_beam(vehicle, road):
    """A linear vehicle (no leaf springs): the mirror image to 1e-12."""
    b = dlfkit.Bridge.paper_example()
    L = b.length
    resp = (Moment(0.3 * L), Deflection(0.55 * L))
    back = dlfkit.simulate(vehicle, b, 22.0, road, responses=resp, direction=-1)
    fwd = dlfkit.simulate(vehicle, b, 22.0, _mirrored_profile(road, L),
                          responses=tuple(_mirror(r, L) for r in resp))
    np.testing.assert_allclose(back.response_dynamic_all, fwd.response_dynamic_all,
                               rtol=0, atol=1e-12 * np.abs(fwd.response_dynamic_all).max())
    np.testing.assert_allclose(back.dlf, fwd.dlf, rtol=1e-12)


def test_a_shear_from_the_right_changes_sign_in_the_mirror(road):
    b = dlfkit.Bridge.paper_example()
    L = b.length
    f = MovingForce((100e3,), ())
    back = dlfkit.simulate(f, b, 20.0, None, responses=(Shear(0.26 * L),), direction=-1)
    fwd = dlfkit.simulate(f, b, 20.0, None, responses=(Shear(0.74 * L, side="left"),))
    np.testing.assert_allclose(back.response_static_all[0, :, 0],
                               -fwd.response_static_all[0, :, 0], atol=1e-9)


def test_an_unsymmetric_deck_is_not_its_mirror_but_its_reactions_swap():
    """A two-span beam with unequal spans: a force from the right loads the far support
    first; its reactions are those of a force from the left on the mirrored beam."""
    kw = dict(flexural_rigidity=2.8e10, mass_per_length=9000.0, n_modes=8)
    c = ContinuousBeam(spans=(12.0, 20.0), **kw)
    m = ContinuousBeam(spans=(20.0, 12.0), **kw)
    f = MovingForce((100e3,), ())
    back = dlfkit.simulate(f, c, 20.0, None, responses=(Reaction(0), Reaction(2)),
                           direction=-1)
    fwd = dlfkit.simulate(f, m, 20.0, None, responses=(Reaction(2), Reaction(0)))
    np.testing.assert_allclose(back.response_dynamic_all, fwd.response_dynamic_all,
                               atol=1e-9 * np.abs(fwd.response_dynamic_all).max())


def test_trucks_meeting_on_a_grillage_superpose():
    g = Grillage.paper_example()
    resp = g.girder_responses(Moment(0.45 * g.length))
    a, b = MovingForce((60e3, 150e3), (4.0,)), MovingForce((50e3, 120e3, 120e3), (4.5, 1.3))
    lead = 9.0
    both = dlfkit.simulate(Convoy((a, b), (lead,), lanes=(0, 2)), g, 25.0, responses=resp,
                           direction=(1, -1), lateral_position=(g.lane_centre(0),
                                                                g.lane_centre(2)))
    alone_a = dlfkit.simulate(a, g, 25.0, responses=resp, lateral_position=g.lane_centre(0))
    alone_b = dlfkit.simulate(b, g, 25.0, responses=resp, lateral_position=g.lane_centre(2),
                              direction=-1, approach_length=50.0 + lead)
    n = alone_a.t.size
    summed = alone_a.response_dynamic_all[0] + alone_b.response_dynamic_all[0, :n]
    np.testing.assert_allclose(both.response_dynamic_all[0, :n], summed,
                               atol=1e-12 * np.abs(summed).max())
    assert both.t.size == alone_b.t.size


def test_the_directed_deck_refuses_bad_directions():
    with pytest.raises(ValueError, match="directions must be"):
        DirectedPath(dlfkit.Bridge.paper_example(), (1, 0))
    with pytest.raises(TypeError, match="deck must be"):
        DirectedPath("bridge", (1,))
    d = DirectedPath(dlfkit.Bridge.paper_example(), (1, -1))
    with pytest.raises(ValueError, match="contacts \\(2\\)"):
        d.mode_shapes(np.zeros((3, 3)))


@pytest.mark.parametrize("alpha", [0.1, 0.5])
def test_a_force_from_the_right_matches_frybas_closed_form(alpha):
    """Frýba's modal forcing of a force entering at the right end is
    ``sin(j pi (L - v t) / L) = (-1)^(j+1) sin(j pi v t / L)``: each modal coordinate is the
    one of a force from the left times ``(-1)^(j+1)``, and the deflection at ``x`` is
    ``sum_j sin(j pi x / L) (-1)^(j+1) z_j(t)``: a closed form independent of the engine."""
    from dlfkit.bridges.simple import fryba_modal_coordinates
    b, P = dlfkit.Bridge.paper_example(), 100e3
    L = b.span
    v = alpha * 2 * b.natural_frequencies[0] * L
    x = 0.3 * L
    res = dlfkit.simulate(MovingForce((P,)), b, v, responses=(Deflection(x),), approach_length=0.0,
                          free_vibration=2.0 / b.natural_frequencies[0], direction=-1,
                          modal_method="displacement")
    z = fryba_modal_coordinates(res.t, P, v, b)
    j = b.modes
    ref = np.tensordot(np.sin(j * np.pi * x / L) * (-1.0) ** (j + 1), z, axes=(0, 0))
    got = res.response_dynamic_all[0, :, 0]
    # the engine's integration against the closed form: as for a force from the left (5e-3)
    assert np.max(np.abs(got - ref)) < 5e-3 * ref.max()
    assert got.max() == pytest.approx(ref.max(), rel=5e-3)
    # and not the force from the left's history at that section (the test can tell them apart)
    fwd = np.tensordot(np.sin(j * np.pi * x / L), z, axes=(0, 0))
    assert np.max(np.abs(got - fwd)) > 0.05 * ref.max()


def test_three_d_trucks_cross_from_the_left_only():
    from dlfkit.vehicles.paper_trucks import TruckAssumptions, paper_truck
    g = Grillage.paper_example()
    truck = paper_truck("T5", 300e3, TruckAssumptions(model="3d"))
    with pytest.raises(ValueError, match="3-D trucks on wheel tracks cross from the left"):
        dlfkit.simulate(truck, g, 24.0, None, direction=-1, lateral_position=0.0)


def test_each_lanes_road_is_read_from_its_own_end():
    """Trucks meeting on a very stiff deck barely couple: each truck's motion in the convoy
    is its motion alone, in its own direction on its own lane's road (the roads are not
    swapped between lanes, and lane 1's is read from the right end)."""
    p = dlfkit.Bridge.paper_example()
    b = dlfkit.Bridge(p.span, 1e4 * p.flexural_rigidity, p.mass_per_length, n_modes=1)
    L = b.length
    roads = [RoadProfile.from_psd(8e-6, 2.0, start=-150.0, end=L + 150.0, seed=s)
             for s in (21, 22)]
    a = SprungMass(mass=15e3, stiffness=1.5e6, damping=2e4)
    c = Convoy((a, a), (6.0,), lanes=(0, 1))
    both = dlfkit.simulate(c, b, 20.0, roads, direction=(1, -1), dt=0.0005)
    alone_a = dlfkit.simulate(a, b, 20.0, roads[0], dt=0.0005)
    alone_b = dlfkit.simulate(a, b, 20.0, roads[1], dt=0.0005, direction=-1,
                              approach_length=56.0)
    n = alone_a.t.size
    qa, qb = both.vehicle_displacement_all[0, :n, 0], both.vehicle_displacement_all[0, :, 1]
    scale = np.abs(alone_b.vehicle_displacement_all).max()
    np.testing.assert_allclose(qa, alone_a.vehicle_displacement_all[0, :, 0], atol=1e-4 * scale)
    np.testing.assert_allclose(qb, alone_b.vehicle_displacement_all[0, :, 0], atol=1e-4 * scale)
    # and lane 1 read from the left would be another motion altogether
    wrong = dlfkit.simulate(a, b, 20.0, roads[1], dt=0.0005, approach_length=56.0)
    assert np.abs(qb - wrong.vehicle_displacement_all[0, :, 0]).max() > 0.1 * scale


def test_a_users_own_modes_from_the_right_are_the_mirror_image():
    """ModalBridge (tabulated modes of the paper's beam): a force from the right at 0.3 L is
    one from the left at 0.7 L, to 1e-12."""
    from dlfkit.bridges import ModalBridge
    b = dlfkit.Bridge.paper_example()
    L = b.length
    m = ModalBridge.from_bridge(b, np.linspace(0, L, 401),
                                responses=(Deflection(0.3 * L), Deflection(0.7 * L)))
    f = MovingForce((100e3, 50e3), (4.0,))
    back = dlfkit.simulate(f, m, 20.0, None, responses=(Deflection(0.3 * L),), direction=-1)
    fwd = dlfkit.simulate(f, m, 20.0, None, responses=(Deflection(0.7 * L),))
    np.testing.assert_allclose(back.response_dynamic_all, fwd.response_dynamic_all,
                               atol=1e-12 * np.abs(fwd.response_dynamic_all).max())
