"""The grillage's engine tables computed where the wheels are, and BLAS held to one thread.

Speed work on the tables of a crossing (issue 24's lifetime events): the tables are evaluated
only at the half-steps where some wheel is on the deck, a section's shared work is done once
for all its girders, and crossings that ring down for times of their own share remembered
tables. Each is held here to the full evaluation, bit for bit.
"""

from __future__ import annotations

import threading

import numpy as np
import pytest

import dlfkit
from dlfkit._blas import _STATE, one_blas_thread, single_blas_thread
from dlfkit.bridges import Grillage
from dlfkit.bridges.grillage import wheel_path as W
from dlfkit.bridges.grillage.wheel_path import LineBasis
from dlfkit.responses import Deflection, Moment, Reaction, Shear
from dlfkit.simulation import wheel_paths as T


@pytest.fixture(scope="module")
def grillage():
    return Grillage.paper_example()


def _responses(g):
    return g.check_responses(g.girder_responses(Moment(15.24)) + (
        Moment(12.0, girder=1), Deflection(10.0, girder=1), Deflection(12.0),
        Shear(3.0, side="left", girder=2), Shear(30.48, side="left", girder=1),
        Shear(15.24, girder=3), Reaction(0)))


def _everywhere(monkeypatch):
    """The tables evaluated at every point (the old way)."""
    monkeypatch.setattr(W, "_on_deck_rows", lambda f, x, length: f(np.asarray(x, float)))


@pytest.mark.parametrize("kind", ["wheel_path", "line_basis"])
def test_tables_where_the_wheels_are_equal_the_full_evaluation(grillage, kind, monkeypatch):
    deck = (grillage.wheel_path(((-1.0, 0.83), (-1.0, 0.83), (-0.5, 1.33)))
            if kind == "wheel_path" else LineBasis(grillage, tuple(range(10))))
    resp = _responses(grillage)
    offs = np.array([[0.0, 4.0, 9.5], [0.0, 3.0, 11.0]])
    pos = (-50.0 + 0.025 * np.arange(4500))[None, :, None] - offs[:, None, :]

    def tables():
        phi, dphi = deck._modes_on_grid(-50.0, 0.0125, 9000, offs)
        return phi, dphi, deck.influence_many(resp, pos), deck.influence_many(resp, pos[0, 2000])
    windowed = tables()
    _everywhere(monkeypatch)
    full = tables()
    for a, b in zip(windowed, full):
        assert a.shape == b.shape
        assert np.array_equal(a, b) and np.array_equal(np.signbit(a), np.signbit(b))
    # the approach is most of the points: no wheel on the deck there, all zero
    assert not np.any(windowed[0][:, :4000])


def test_tables_of_no_wheel_on_the_deck_are_zero(grillage):
    wp = grillage.wheel_path(((0.0,),))
    x = np.full((7, 1), -3.0)
    assert np.array_equal(wp.influence_many(_responses(grillage)[:2], x), np.zeros((7, 1, 2)))


def test_a_sections_shared_work_gives_each_girders_own_numbers(grillage):
    resp = _responses(grillage)
    p = grillage._points(np.linspace(-1.0, 31.0, 901), np.linspace(-4.0, 4.0, 901))
    shared = grillage._local_many(resp, p)
    for r, got in zip(resp, shared):
        assert np.array_equal(got, grillage._local_at(r, p))


def test_crossings_ringing_down_for_other_times_share_the_tables(grillage):
    """The tables past the last axle's exit are zero: a crossing with 2 s of free vibration
    reuses the tables of one with 1 s (padded), with the bits of a fresh run."""
    truck = dlfkit.paper_truck("T5", 250e3)
    resp = grillage.girder_responses(Moment(15.24))[:2]
    y, v = grillage.lane_centre(0), 24.0
    dt = 0.025 / v

    def run(fv):
        return dlfkit.simulate(truck, grillage, v, dt=dt, responses=resp, lateral_position=y,
                               free_vibration=fv)
    T._STEP_TABLES.clear()
    fresh = run(2.0)
    T._STEP_TABLES.clear()
    run(1.0)
    reused = run(2.0)
    assert len(T._STEP_TABLES) == 1
    for name in ("response_max", "response_min", "response_static_extreme"):
        assert np.array_equal(getattr(reused, name), getattr(fresh, name))
    assert np.array_equal(reused.response_dynamic_all[0], fresh.response_dynamic_all[0])


@pytest.mark.parametrize("extra", [2500, 0, -1, -2])
def test_padded_or_cut_tables_equal_the_tables_computed_in_full(grillage, extra):
    """Tables remembered up to the last axle's exit serve crossings that end later (padded)
    or a step or two sooner (cut), with the bits of tables computed for them."""
    wp = grillage.wheel_path(((-1.0, 0.83), (-1.0, 0.83)))
    resp = tuple(_responses(grillage)[:3])
    geoms = np.array([[0.0, 4.2], [0.0, 7.9]])
    speed, dt = 22.0, 0.025 / 22.0
    past = T._steps_on_deck(wp.length, geoms, -50.0, 0.5 * speed * dt)
    n = past + extra
    T._STEP_TABLES.clear()
    T._step_tables(wp, resp, geoms, -50.0, speed, dt, past + 7, "acceleration")
    got = T._step_tables(wp, resp, geoms, -50.0, speed, dt, n, "acceleration")
    assert len(T._STEP_TABLES) == 1                       # one set served both
    want = T._compute_bridge_tables(wp, resp, geoms, -50.0, speed, dt, n, "acceleration")
    for a, b in zip(got, want):
        assert a.shape == b.shape and np.array_equal(a, b)


def test_every_speed_gets_the_same_half_step():
    """The lifetime runs' crossings move the front axle the same bits each half-step at any
    speed (the time step, or else the speed, nudged by ulps), so their tables are shared."""
    from dlfkit.lifetime.run import LifetimeOptions
    opt = LifetimeOptions()
    speeds = np.random.default_rng(3).uniform(14.0, 33.0, 4000)
    exact = 0
    for v in speeds:
        u, dt = opt.crossing(v)
        exact += u * (0.5 * dt) == 0.5 * opt.dynamic_step
        assert abs(u - v) <= 8 * np.spacing(v) and abs(dt * u - opt.dynamic_step) < 1e-15
    assert exact >= 0.995 * speeds.size                   # the rest: tables of their own
    assert opt.time_step(23.1) == opt.crossing(23.1)[1] == 0.025 / 23.1
    assert LifetimeOptions(dt=0.001).crossing(20.0) == (20.0, 0.001)
    for bad in (0.0, -3.0, float("nan"), "fast"):
        with pytest.raises((ValueError, TypeError), match="speed"):
            opt.crossing(bad)


def _blas_threads():
    from threadpoolctl import threadpool_info
    return sorted({i["num_threads"] for i in threadpool_info() if i["user_api"] == "blas"})


def test_the_engine_holds_blas_to_one_thread_and_gives_it_back():
    import scipy.linalg  # noqa: F401 - scipy's OpenBLAS loaded, as in a run
    from threadpoolctl import threadpool_limits
    with threadpool_limits(2, user_api="blas"):
        before = _blas_threads()
        assert before == [2]
        assert one_blas_thread(_blas_threads)() == [1]
        with single_blas_thread():                        # nested: still one, then back
            assert one_blas_thread(_blas_threads)() == [1]
            assert _blas_threads() == [1]
        assert _blas_threads() == before
        # overlapping calls from threads: the last to leave restores
        inside, go = threading.Event(), threading.Event()

        def hold():
            with single_blas_thread():
                inside.set()
                go.wait(10)
        t = threading.Thread(target=hold)
        t.start()
        inside.wait(10)
        with single_blas_thread():
            pass
        assert _STATE["depth"] == 1 and _STATE["limit"] is not None   # the thread holds it
        go.set()
        t.join(10)
        assert _STATE["depth"] == 0 and _blas_threads() == before


def test_simulate_runs_on_one_blas_thread(grillage, monkeypatch):
    seen = []
    from dlfkit.bridges.base import BeamBridge
    real = BeamBridge.modal_propagators

    def spy(self, dt):
        seen.append(_blas_threads())
        return real(self, dt)
    monkeypatch.setattr(BeamBridge, "modal_propagators", spy)
    dlfkit.simulation._PROPAGATORS.clear()
    dlfkit.simulate(dlfkit.paper_truck("S2", 100e3), grillage, 23.1, dt=0.0011,
                    lateral_position=0.0)
    assert seen and all(s == [1] for s in seen)


def test_a_3d_trucks_tables_are_remembered_within_the_budget(grillage):
    """A 3-D T5's six contacts' tables (over the 16 MiB of other tables) are remembered, so a
    second crossing reuses them; the remembered sets stay within their total budget."""
    from dlfkit.vehicles.paper_trucks import TruckAssumptions, paper_truck
    truck = paper_truck("T5", 300e3, TruckAssumptions(model="3d"))
    resp = grillage.girder_responses(Moment(15.24))
    T._STEP_TABLES.clear()
    v = 24.0
    dlfkit.simulate(truck, grillage, v, dt=0.025 / v, responses=resp, lateral_position=0.0)
    (entry,) = T._STEP_TABLES.values()
    assert sum(a.nbytes for a in entry) > T._TABLES_MAX_BYTES
    calls = []
    real = T._compute_bridge_tables
    T._compute_bridge_tables = lambda *a, **k: calls.append(1) or real(*a, **k)
    try:
        dlfkit.simulate(truck, grillage, v, dt=0.025 / v, responses=resp, lateral_position=0.0)
    finally:
        T._compute_bridge_tables = real
    assert calls == []
    for y in np.linspace(-2.0, 2.0, 12):              # many sets: the total stays bounded
        dlfkit.simulate(truck, grillage, v, dt=0.025 / v, responses=resp, lateral_position=y)
    held = sum(sum(a.nbytes for a in e) for e in T._STEP_TABLES.values())
    assert held <= T._STEP_TABLES_TOTAL_BYTES and len(T._STEP_TABLES) < 13
