"""Responses (deflection, moment, shear, reaction) by the mode-acceleration method.

Closed forms: Frýba's moving force with the static correction (fryba_response) for the midspan
moment and the support shear; creeping-speed limits; mode-count and time-step convergence of
moment and shear; result API; the stability check against damping; chunked runs bit for bit.
"""

import numpy as np
import pytest

import dlfkit
from dlfkit import simulation
from dlfkit.bridges import Bridge, fryba_response, rayleigh_damping
from dlfkit.responses import Deflection, Moment, Reaction, Shear
from dlfkit.vehicles import MovingForce, SprungMass, paper_truck


@pytest.fixture(scope="module")
def bridge():
    return Bridge.paper_example()


@pytest.fixture(scope="module")
def rough(bridge):
    return dlfkit.RoadProfile.from_psd(0.3e-6, 1.92, start=-80, end=60, seed=3).faded_in(10.0)


@pytest.mark.parametrize("alpha", [0.1, 0.5, 1.0])
@pytest.mark.parametrize("which", ["moment", "shear"])
def test_moving_force_moment_and_shear_match_closed_form(alpha, which, bridge):
    """Engine (mode acceleration, 5 modes) against Frýba + static correction: 0.5 % of the peak."""
    L = bridge.span
    resp = Moment(L / 2) if which == "moment" else Shear(L / 4)
    v = alpha * 2 * bridge.natural_frequencies[0] * L
    P = 1e5
    res = simulate_force(bridge, P, v, resp)
    ref = fryba_response(res.t, P, v, bridge, resp)
    rr = res.responses[0]
    peak = np.abs(ref).max()
    # away from the jump of the shear under the force (the grid straddles it differently)
    keep = np.abs(v * res.t - resp.x) > 2 * v * res.dt
    assert np.abs(rr.dynamic - ref)[keep].max() < 5e-3 * peak
    ext_ref = ref[np.argmax(np.abs(ref))]
    assert rr.dynamic_extreme[0] == pytest.approx(ext_ref, rel=5e-3)


def simulate_force(bridge, P, v, resp, **kw):
    return dlfkit.simulate(MovingForce([P]), bridge, v, approach_length=0.0, responses=resp,
                           dt=min(1e-3, bridge.span / v / 2000), **kw)


def test_static_correction_beats_plain_modes_for_moment(bridge):
    """Plain modal moment converges slowly; with the static correction 3 modes already do."""
    L, P, v = bridge.span, 1e5, 10.0
    t = np.linspace(0, L / v, 2001)
    many = Bridge.paper_example(n_modes=60)
    exact = fryba_response(t, P, v, many, Moment(L / 3))
    err = {}
    for n in (3, 5, 9):
        b = Bridge.paper_example(n_modes=n)
        for corr in (True, False):
            y = fryba_response(t, P, v, b, Moment(L / 3), static_correction=corr)
            err[n, corr] = np.abs(y - exact).max() / np.abs(exact).max()
    assert err[3, True] < 1e-3 and err[5, True] < 2e-4
    for n in (3, 5, 9):
        assert err[n, True] < 0.2 * err[n, False]
    assert err[9, False] < err[3, False]          # the plain series does converge, slowly


@pytest.mark.parametrize("resp", [Moment(15.24), Shear(0.0), Shear(10.0, side="left"),
                                  Reaction(1), Deflection(7.0)])
def test_truck_response_converges_in_modes_and_time_step(resp, rough):
    truck = paper_truck("T5", 200e3)
    dl = {}
    for n in (5, 9, 15):
        b = Bridge.paper_example(n_modes=n)
        dt = min(1e-3, 0.9 * simulation.largest_time_step(b, truck))
        dl[n] = dlfkit.simulate(truck, b, 24.6, rough, responses=resp, dt=dt).dlf
    assert abs(dl[5] - dl[15]) < 5e-3 * dl[15], dl
    assert abs(dl[9] - dl[15]) < 2e-3 * dl[15], dl
    b = Bridge.paper_example()
    half = dlfkit.simulate(truck, b, 24.6, rough, responses=resp, dt=5e-4).dlf
    assert half == pytest.approx(dl[5], rel=1e-3)


def test_acceleration_converges_faster_than_displacement_for_shear(rough):
    truck = paper_truck("S2", 120e3)
    ref = dlfkit.simulate(truck, Bridge.paper_example(n_modes=15), 24.6, rough,
                          responses=Shear(0.0), dt=2e-4).dlf
    b = Bridge.paper_example(n_modes=5)
    acc = dlfkit.simulate(truck, b, 24.6, rough, responses=Shear(0.0)).dlf
    dis = dlfkit.simulate(truck, b, 24.6, rough, responses=Shear(0.0),
                          modal_method="displacement").dlf
    assert abs(acc - ref) < 0.25 * abs(dis - ref)


@pytest.mark.parametrize("resp", [Moment(10.0), Shear(5.0), Reaction(0), Reaction(1),
                                  Deflection(15.24)])
def test_creeping_truck_dlf_is_one(resp, bridge):
    res = dlfkit.simulate(paper_truck("S3", 200e3), bridge, 0.5, approach_length=1.0,
                          responses=resp)
    assert res.dlf == pytest.approx(1.0, abs=3e-3)


def test_static_history_is_the_influence_line(bridge):
    truck = paper_truck("T5", 200e3)
    res = dlfkit.simulate(truck, bridge, 20.0, responses=[Moment(12.0), Reaction(0)])
    W = truck.static_axle_loads
    x = res.axle_positions
    for rr in res.responses:
        expect = bridge.static_response(rr.response, x, W)
        np.testing.assert_allclose(rr.static, expect, rtol=1e-12, atol=1e-9 * np.abs(expect).max())


def test_result_api_and_legacy_attributes(bridge, rough):
    truck = paper_truck("T5", 200e3)
    res = dlfkit.simulate(truck, bridge, 24.6, rough,
                          responses=[Deflection(bridge.span / 2), Moment(bridge.span / 2)])
    default = dlfkit.simulate(truck, bridge, 24.6, rough)
    assert res.dlf == default.dlf
    np.testing.assert_array_equal(res.midspan_deflection, default.midspan_deflection)
    assert [r.name for r in res.responses] == ["deflection@15.24m", "moment@15.24m"]
    assert res.response("moment@15.24m").dlf == res.responses[1].dlf
    frame = res.to_frame()
    assert {"dlf", "dlf_deflection@15.24m", "dlf_moment@15.24m"} <= set(frame.columns)
    assert res.responses[1].x == pytest.approx(bridge.span / 2)
    only_moment = dlfkit.simulate(truck, bridge, 24.6, rough, responses=Moment(5.0))
    with pytest.raises(AttributeError, match="no deflection response"):
        only_moment.midspan_deflection
    with pytest.raises(KeyError, match="no response"):
        res.response("shear@0m+")


def test_batch_responses_have_one_dlf_per_crossing(bridge):
    trucks = [paper_truck("T5", w) for w in (150e3, 250e3)]
    prof = dlfkit.RoadProfile.from_psd(0.3e-6, 1.92, start=-80, end=60, n_profiles=2, seed=5)
    res = dlfkit.simulate(trucks, bridge, 24.6, prof, responses=[Moment(15.0), Shear(0.0)],
                          history=False)
    for rr in res.responses:
        assert rr.dlf.shape == (2,) and np.all(rr.dlf > 0.9)


@pytest.mark.parametrize("resp, match", [
    (Deflection(31.0), "off the deck"), (Moment(-1.0), "off the deck"),
    (Shear(0.0, side="left"), "off the deck"), (Reaction(2), "supports"),
    ("moment", "Response"), ([], "at least one"),
    ([Moment(3.0), Moment(3.0)], "repeated"),
])
def test_bad_responses_are_named(resp, match, bridge):
    with pytest.raises((ValueError, TypeError), match=match):
        dlfkit.simulate(MovingForce([1e5]), bridge, 20.0, responses=resp)


def test_bad_response_arguments():
    with pytest.raises(TypeError, match="x must be a number"):
        Moment("mid")
    with pytest.raises(ValueError, match="side"):
        Shear(1.0, side="middle")
    with pytest.raises(TypeError, match="support"):
        Reaction(1.5)


def test_flags_must_be_booleans(bridge):
    for name, bad in (("lift_off", "no"), ("lift_off", None), ("history", 1)):
        with pytest.raises(TypeError, match=name):
            dlfkit.simulate(MovingForce([1e5]), bridge, 20.0, **{name: bad})
    with pytest.raises(ValueError, match="modal_method"):
        dlfkit.simulate(MovingForce([1e5]), bridge, 20.0, modal_method="exact")


def test_stiff_damping_is_refused_with_its_name(bridge):
    with pytest.raises(ValueError, match="damp"):
        dlfkit.simulate(paper_truck("T5", 200e3, shock_damping_ratio=50.0), bridge, 24.6)
    with pytest.raises(ValueError, match="damp"):
        dlfkit.simulate(SprungMass(5750.0, 1.6e6, damping=1e9), bridge, 24.6)
    truck = SprungMass(5750.0, 1.6e6, damping=1e6)
    dt = simulation.largest_time_step(bridge, truck)
    res = dlfkit.simulate(truck, bridge, 24.6, dt=dt)      # at the limit: runs, finite
    assert np.isfinite(res.dlf)


def test_unbounded_runs_are_refused_before_they_start(bridge):
    with pytest.raises(ValueError, match="time steps"):
        dlfkit.simulate(MovingForce([1e5]), bridge, 1e-6, history=False)
    with pytest.raises(ValueError, match="approach_length"):
        dlfkit.simulate(MovingForce([1e5]), bridge, 20.0, approach_length=1e7, history=False)
    with pytest.warns(simulation.SpeedWarning, match="road traffic"):
        dlfkit.simulate(paper_truck("S2", 100e3), bridge, 60.0, approach_length=5.0,
                        history=False)


def test_overdamped_rayleigh_modes_run(bridge):
    xi = rayleigh_damping(Bridge.paper_example(n_modes=9).natural_frequencies, 0, 1, 0.02, 0.15)
    assert xi[0] == pytest.approx(0.02) and xi[1] == pytest.approx(0.15)
    assert xi[-1] > 1.0                            # the top mode is overdamped
    b = Bridge.paper_example(n_modes=9, damping_ratio=xi)
    res = dlfkit.simulate(paper_truck("T5", 200e3), b, 24.6, responses=[Moment(15.24)],
                          free_vibration=1.0, dt=4e-4)
    assert np.isfinite(res.dlf) and 0.9 < res.dlf < 1.5


def test_propagators_match_the_underdamped_closed_form(bridge):
    w, xi, dt = bridge.angular_frequencies, bridge.damping_ratios, 1e-3
    wd = w * np.sqrt(1 - xi**2)
    e, c, s = np.exp(-xi * w * dt), np.cos(wd * dt), np.sin(wd * dt)
    E = bridge.modal_propagators(dt)
    np.testing.assert_allclose(E[:, 0, 0], e * (c + xi * w / wd * s), rtol=1e-12)
    np.testing.assert_allclose(E[:, 0, 1], e * s / wd, rtol=1e-12)
    np.testing.assert_allclose(E[:, 1, 0], -e * w**2 * s / wd, rtol=1e-12)


def test_chunked_runs_are_bit_identical(bridge, rough, monkeypatch):
    truck = paper_truck("T4", 180e3)
    full = dlfkit.simulate(truck, bridge, 24.6, rough, responses=[Moment(10.0), Shear(0.0)])
    monkeypatch.setattr(simulation, "_CHUNK_WORK", 37)
    parts = dlfkit.simulate(truck, bridge, 24.6, rough, responses=[Moment(10.0), Shear(0.0)])
    np.testing.assert_array_equal(full.response_dynamic_all, parts.response_dynamic_all)
    np.testing.assert_array_equal(full.contact_force_all, parts.contact_force_all)


def test_modal_bridge_of_the_simple_span_reproduces_it(bridge, rough):
    """The paper's bridge given as a table of its own modes runs the same crossing (1e-6)."""
    from dlfkit.bridges import ModalBridge
    x = np.linspace(0.0, bridge.span, 4001)
    table = ModalBridge.from_bridge(bridge, x, responses=[Deflection(15.24), Moment(10.0)])
    truck = paper_truck("T5", 200e3)
    for modal_method in ("acceleration", "displacement"):
        a = dlfkit.simulate(truck, bridge, 24.6, rough, responses=[Deflection(15.24), Moment(10.0)],
                            modal_method=modal_method)
        b = dlfkit.simulate(truck, table, 24.6, rough, responses=[Deflection(15.24), Moment(10.0)],
                            modal_method=modal_method)
        for ra, rb in zip(a.responses, b.responses):
            assert rb.dlf == pytest.approx(ra.dlf, rel=1e-6 if ra.name.startswith("d") else 1e-4)


def test_continuous_two_span_truck_hogging_and_sagging():
    """Two equal spans: the sagging DLF and the hogging pier moment's DLF, both sensible, and
    the static pier moment under one axle at mid span 1 equals -3PL/32."""
    from dlfkit.bridges import ContinuousBeam
    b = ContinuousBeam(spans=(25.0, 25.0), flexural_rigidity=1.4e10, mass_per_length=2579.0,
                       n_modes=6)
    assert b.static_response(Moment(25.0), [12.5], [1e5])[()] == pytest.approx(-3 * 1e5 * 25 / 32)
    prof = dlfkit.RoadProfile.from_psd(0.3e-6, 1.92, start=-80, end=90, seed=4).faded_in(10.0)
    res = dlfkit.simulate(paper_truck("T5", 200e3), b, 24.6, prof,
                          responses=[Moment(12.5), Moment(25.0), Reaction(1)])
    sag, hog, pier = res.responses
    assert sag.static_extreme[0] > 0 and hog.static_extreme[0] < 0 < pier.static_extreme[0]
    for r in res.responses:       # the pier moment is the most sensitive (1.67 on this deck)
        assert 0.95 < r.dlf < 2.0
    smooth = dlfkit.simulate(paper_truck("T5", 200e3), b, 24.6,
                             responses=[Moment(12.5), Moment(25.0), Reaction(1)])
    for r in smooth.responses:
        assert r.dlf == pytest.approx(1.0, abs=0.03)
