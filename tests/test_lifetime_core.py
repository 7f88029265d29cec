"""Lifetime load effects: events, static effects, governing events, dynamics, blocks, resumes."""

import multiprocessing
from concurrent.futures import ProcessPoolExecutor

import numpy as np
import pandas as pd
import pytest

import dlfkit
from dlfkit.bridges import Grillage
from dlfkit.lifetime.dynamic import RowForces, RowVehicles
from dlfkit.lifetime.events import find_events, static_effects
from dlfkit.lifetime.influence import LaneInfluence
from dlfkit.lifetime.roads import LaneRoads
from dlfkit.lifetime.run import lifetime_load_effects
from dlfkit.lifetime.schema import DAY
from dlfkit.responses import Deflection, Moment
from dlfkit.vehicles.paper_trucks import TruckAssumptions, paper_truck, truck_layout

KIP = 4448.2216152605
WB = TruckAssumptions(tandems="walking_beam")


def paper_row(name, gross, time, lane=0, speed=24.6):
    """A traffic row of a paper truck with its tandems as real axles (walking beams)."""
    lay = truck_layout(name, WB)
    centres = np.concatenate([[0.0], np.cumsum(lay["distances"])])
    offs, ws = [], []
    for c, n, f in zip(centres, lay["axles"], lay["fractions"]):
        e = [0.0] if n == 1 else [-WB.tandem_spread / 2, WB.tandem_spread / 2]
        offs += [c + x for x in e]
        ws += [f * gross / n] * n
    offs = np.array(offs) - offs[0]
    row = {"time": time, "lane": lane, "direction": 1, "speed": speed, "vehicle_class": name,
           "n_axles": len(ws), "gross_weight": float(np.sum(ws))}
    row.update({f"spacing_{i + 1}": s for i, s in enumerate(np.diff(offs))})
    row.update({f"weight_{i + 1}": w for i, w in enumerate(ws)})
    return row


def table(rows, days):
    df = pd.DataFrame(rows).sort_values("time", kind="stable").reset_index(drop=True)
    df.attrs["days"] = days
    return df


def random_traffic(days, per_day, lanes=1, seed=0, speed=(22.0, 27.0)):
    rng = np.random.default_rng(seed)
    rows = []
    for lane in range(lanes):
        t = np.sort(rng.uniform(0, days * DAY, days * per_day))
        t = t + 3.0 * np.arange(t.size)                  # at least 3 s apart in a lane
        t = t[t < days * DAY]
        for ti in t:
            name = rng.choice(["S2", "S3", "T4", "T5"], p=[0.09, 0.05, 0.19, 0.67])
            rows.append(paper_row(name, rng.uniform(20, 80) * KIP, ti, lane,
                                  rng.uniform(*speed)))
    return table(rows, days)


@pytest.fixture(scope="module")
def beam():
    return dlfkit.Bridge.paper_example()


@pytest.fixture(scope="module")
def grillage():
    return Grillage.paper_example()


def test_paper_row_matches_the_dynamic_truck():
    """The rows' axles are the walking-beam paper truck's contacts, loads and offsets."""
    for name in ("S2", "S3", "T4", "T5"):
        row = pd.Series(paper_row(name, 50 * KIP, 0.0))
        s = RowVehicles()(row).system()
        n = int(row["n_axles"])
        w = row[[f"weight_{i + 1}" for i in range(n)]].to_numpy(float)
        offs = np.concatenate([[0], np.cumsum(row[[f"spacing_{i + 1}" for i in range(n - 1)]]
                                              .to_numpy(float))])
        np.testing.assert_allclose(s.static_loads, w, rtol=1e-12)
        np.testing.assert_allclose(s.axle_offsets, offs, atol=1e-12)


def test_events_group_vehicles_while_the_bridge_is_occupied(beam):
    rows = [paper_row("T5", 60 * KIP, 10.0), paper_row("S2", 20 * KIP, 11.0, lane=1),
            paper_row("T4", 40 * KIP, 100.0)]
    ev = find_events(table(rows, 1), beam.length)
    assert ev.n_vehicles.tolist() == [2, 1]
    np.testing.assert_allclose(ev.t_begin, [10.0, 100.0])
    # the T4 leaves when its last axle passes the exit
    t4 = paper_row("T4", 40 * KIP, 100.0)
    length = sum(t4[f"spacing_{i}"] for i in range(1, t4["n_axles"]))
    assert ev.t_end[1] == pytest.approx(100.0 + (beam.length + length) / 24.6, rel=1e-12)


@pytest.mark.parametrize("which", ["beam", "grillage"])
def test_static_effect_of_a_truck_is_its_influence_sum(which, beam, grillage):
    """The compiled event sum equals the exact influence (not the tables) at the sampled
    positions to 1e-6 of the peak, and the sampled peak is within the screening bound."""
    bridge = beam if which == "beam" else grillage
    resp = (Moment(12.0), Deflection(15.24)) if which == "beam" else \
        (Moment(15.24, girder=0), Moment(15.24, girder=2), Deflection(10.0, girder=1))
    row = paper_row("T5", 70 * KIP, 5.0, lane=0)
    tr = table([row], 1)
    infl = LaneInfluence(bridge, resp, 1)
    ev = find_events(tr, bridge.length)
    step = 0.05
    got, when = static_effects(ev, infl, step=step)
    offs = np.concatenate([[0], np.cumsum([row[f"spacing_{i}"] for i in range(1, 5)])])
    w = np.array([row[f"weight_{i}"] for i in range(1, 6)])
    front = np.arange(0, bridge.length + offs[-1] + step, step)
    x = front[:, None] - offs[None, :]
    on = (x >= 0) & (x <= bridge.length)
    for r, response in enumerate(resp):
        if which == "beam":
            line = bridge.influence(response, np.clip(x, 0, bridge.length))
        else:
            y = bridge.lane_centre(0)
            h = 0.9144
            xc = np.clip(x, 0, bridge.length)
            line = 0.5 * (bridge.influence(response, xc, y - h) +
                          bridge.influence(response, xc, y + h))
        exact = np.sum(np.where(on, line, 0.0) * w, axis=1)
        peak = exact.max()
        assert got[0, r] == pytest.approx(peak, rel=1e-6)
        fine, _ = static_effects(ev, infl, step=0.002)
        _, _, miss = static_effects(ev, infl, step=0.5, bound=True)
        coarse, _ = static_effects(ev, infl, step=0.5)
        assert coarse[0, r] <= fine[0, r] + 1e-9 * abs(fine[0, r])
        assert coarse[0, r] + miss[0, r] >= fine[0, r]


def test_screening_keeps_every_daily_maximum(grillage):
    """Daily static maxima of the two-pass rule equal the fine step on every event, bit for bit."""
    tr = random_traffic(4, 300, lanes=2, seed=3)
    resp = grillage.girder_responses(Moment(15.24))
    res = lifetime_load_effects(tr, grillage, resp, dynamic=None, progress=False, top=1)
    infl = LaneInfluence(grillage, resp, 2)
    ev = find_events(tr, grillage.length)
    fine, _ = static_effects(ev, infl, step=0.01)
    for r, name in enumerate(res.names):
        want = pd.Series(fine[:, r]).groupby(ev.day).max()
        np.testing.assert_array_equal(res.daily[f"static_{name}"].to_numpy(), want.to_numpy())


def test_a_one_truck_event_is_simulate_bit_for_bit(grillage):
    row = paper_row("T5", 72 * KIP, 3600.0, lane=1, speed=23.1)
    tr = table([row], 1)
    resp = grillage.girder_responses(Moment(15.24))
    res = lifetime_load_effects(tr, grillage, resp, seed=5, progress=False, sample=1)
    roads = LaneRoads("paper", 2, grillage.length, seed=5)
    truck = paper_truck("T5", row["gross_weight"], WB)
    sim = dlfkit.simulate(truck, grillage, 23.1, roads.lanes[1], responses=resp,
                          history=False, lateral_position=grillage.lane_centre(1),
                          dt=0.025 / 23.1)
    g = res.governing
    assert len(g) == 1 and g["n_vehicles"].iloc[0] == 1
    for r in range(len(resp)):
        assert g[f"total_{r}"].iloc[0] == sim.response_max[0, r]
        assert res.daily[f"total_{res.names[r]}"].iloc[0] == sim.response_max[0, r]
    # the sampled event is the same crossing with histories: the same extremes
    s = res.sample
    for r in range(len(resp)):
        assert s[f"total_{r}"].iloc[0] == pytest.approx(sim.response_max[0, r], rel=1e-12)


def _assert_superposed(both, alone_a, alone_b, governing):
    """The convoy's history is the sum of its two trucks' alone (to 1e-9 of its peak), and
    the run's governing total is the convoy's extreme."""
    n = min(alone_a.t.size, alone_b.t.size, both.t.size)
    for r in range(both.response_max.shape[1]):
        summed = alone_a.response_dynamic_all[0, :n, r] + alone_b.response_dynamic_all[0, :n, r]
        peak = np.abs(both.response_dynamic_all[0, :, r]).max()
        np.testing.assert_allclose(both.response_dynamic_all[0, :n, r], summed,
                                   atol=1e-9 * peak)
        assert governing[f"total_{r}"].iloc[0] == pytest.approx(both.response_max[0, r],
                                                               rel=1e-12)


def test_moving_forces_superpose(grillage):
    """Two trucks side by side as moving forces: the event's history is the sum of the two
    trucks' histories alone (the bridge is linear), so its extreme is the sum's extreme."""
    a = paper_row("T5", 70 * KIP, 50.0, lane=0, speed=25.0)
    b = paper_row("T4", 50 * KIP, 50.4, lane=1, speed=25.0)
    tr = table([a, b], 1)
    resp = (Moment(15.24, girder=1), Moment(15.24, girder=3))
    res = lifetime_load_effects(tr, grillage, resp, seed=1, progress=False, vehicles=RowForces(),
                                road=None, sample=0)
    g = res.governing
    assert g["n_vehicles"].iloc[0] == 2 and g["simulated"].iloc[0] == 2
    forces = RowForces()
    f_a, f_b = forces(pd.Series(a)), forces(pd.Series(b))
    lead = 0.4 * 25.0                       # a is 10 m ahead of b, both in the convoy
    both = dlfkit.simulate(dlfkit.vehicles.Convoy((f_a, f_b), (lead,), lanes=(0, 1)), grillage,
                           25.0, responses=resp, dt=0.001,
                           lateral_position=(grillage.lane_centre(0), grillage.lane_centre(1)))
    alone_a = dlfkit.simulate(f_a, grillage, 25.0, responses=resp, dt=0.001,
                              lateral_position=grillage.lane_centre(0))
    alone_b = dlfkit.simulate(f_b, grillage, 25.0, responses=resp, dt=0.001,
                              lateral_position=grillage.lane_centre(1),
                              approach_length=50.0 + lead,
                              free_vibration=0.0)
    _assert_superposed(both, alone_a, alone_b, g)


def test_a_lone_truck_crossing_from_the_right_is_simulate_from_the_right(grillage):
    """Direction -1: a lone truck's event is simulate(direction=-1) on its lane's road, bit
    for bit, and that is the mirror image of a run from the left on the mirrored road at the
    mirrored section (a symmetric deck). The deck is symmetric to 1e-13 (its FE modes), and
    the leaf springs' stick-slip switches carry that to ~3e-9 in the truck's response: 1e-7."""
    from dlfkit.simulation.preparation import _mirrored_profile
    row = paper_row("T5", 72 * KIP, 3600.0, lane=1, speed=23.1) | {"direction": -1}
    tr = table([row], 1)
    resp = grillage.girder_responses(Moment(0.3 * grillage.length))
    res = lifetime_load_effects(tr, grillage, resp, seed=5, progress=False, sample=0)
    roads = LaneRoads("paper", 2, grillage.length, seed=5)
    truck = paper_truck("T5", row["gross_weight"], WB)
    kw = dict(responses=resp, history=False, lateral_position=grillage.lane_centre(1),
              dt=0.025 / 23.1)
    back = dlfkit.simulate(truck, grillage, 23.1, roads.lanes[1], direction=-1, **kw)
    for r in range(len(resp)):
        assert res.governing[f"total_{r}"].iloc[0] == back.response_max[0, r]
    kw["responses"] = grillage.girder_responses(Moment(0.7 * grillage.length))
    mirror = dlfkit.simulate(truck, grillage, 23.1, _mirrored_profile(roads.lanes[1],
                                                                      grillage.length), **kw)
    np.testing.assert_allclose(back.response_max, mirror.response_max, rtol=1e-7)
    np.testing.assert_allclose(back.response_static_extreme, mirror.response_static_extreme,
                               rtol=1e-12)
    # the simulation's static extreme is the event's static effect (its 1 cm grid and lines
    # interpolated between 1 cm stations: 1.3e-4 here; the truck the other way round, 14 %)
    np.testing.assert_allclose(res.governing[[f"sim_static_{r}" for r in range(len(resp))]]
                               .to_numpy()[0], res.governing[[f"static_{r}" for r in
                                                              range(len(resp))]].to_numpy()[0],
                               rtol=5e-4)


@pytest.mark.parametrize("bridge_kind", ["beam", "grillage"])
def test_trucks_meeting_superpose_as_moving_forces(bridge_kind, beam, grillage):
    """Two trucks meeting (lane 0 one way, lane 1 the other) as moving forces: one convoy
    whose history is the sum of each truck's alone, each in its own direction (the bridge is
    linear), and whose static extreme is the event's static effect."""
    bridge = beam if bridge_kind == "beam" else grillage
    a = paper_row("T5", 70 * KIP, 50.0, lane=0, speed=25.0)
    b = paper_row("T4", 50 * KIP, 50.2, lane=1, speed=25.0) | {"direction": -1}
    tr = table([a, b], 1)
    resp = (Moment(15.24),) if bridge_kind == "beam" else \
        (Moment(15.24, girder=1), Moment(12.0, girder=3))
    res = lifetime_load_effects(tr, bridge, resp, seed=1, progress=False, vehicles=RowForces(),
                                road=None, sample=0)
    g = res.governing
    assert g["n_vehicles"].iloc[0] == 2 and g["simulated"].iloc[0] == 2
    forces = RowForces()
    f_a, f_b = forces(pd.Series(a)), forces(pd.Series(b))
    lead = 0.2 * 25.0                       # a entered 5 m of travel before b
    lat = {} if bridge_kind == "beam" else \
        {"lateral_position": (grillage.lane_centre(0), grillage.lane_centre(1))}
    both = dlfkit.simulate(dlfkit.vehicles.Convoy((f_a, f_b), (lead,), lanes=(0, 1)), bridge,
                           25.0, responses=resp, dt=0.001, direction=(1, -1), **lat)
    one = (lambda i: {}) if bridge_kind == "beam" else \
        (lambda i: {"lateral_position": grillage.lane_centre(i)})
    alone_a = dlfkit.simulate(f_a, bridge, 25.0, responses=resp, dt=0.001, **one(0))
    alone_b = dlfkit.simulate(f_b, bridge, 25.0, responses=resp, dt=0.001, direction=-1,
                              approach_length=50.0 + lead, **one(1))
    _assert_superposed(both, alone_a, alone_b, g)
    for r in range(len(resp)):
        assert g[f"sim_static_{r}"].iloc[0] == pytest.approx(g[f"static_{r}"].iloc[0],
                                                             rel=2e-4)


def test_simulate_refuses_a_bad_direction(beam, grillage):
    truck = dlfkit.paper_truck("S2", 100e3)
    for bad in (0, 2, (1, -1), "left"):
        with pytest.raises(ValueError, match="direction must be"):
            dlfkit.simulate(truck, beam, 24.0, direction=bad)
    c = dlfkit.vehicles.Convoy((truck, truck), (20.0,), lanes=(0, 0))
    with pytest.raises(ValueError, match="lane 0 holds vehicles of both directions"):
        dlfkit.simulate(c, beam, 24.0, direction=(1, -1))
    with pytest.raises(ValueError, match="not one per crossing"):
        dlfkit.simulate([truck, truck], grillage, 24.0, direction=-1,
                        lateral_position=np.array([[0.0], [1.0]]))


def test_blocks_and_executors_give_the_same_run_bit_for_bit(beam, tmp_path):
    tr = random_traffic(4, 60, lanes=2, seed=11)
    resp = (Moment(15.24), Deflection(15.24))
    kw = dict(seed=2, progress=False, sample=2, top=2)
    one = lifetime_load_effects(tr, beam, resp, block_days=1, **kw)
    big = lifetime_load_effects(tr, beam, resp, block_days=3, **kw)
    pd.testing.assert_frame_equal(one.daily, big.daily, check_exact=True)
    pd.testing.assert_frame_equal(one.governing, big.governing, check_exact=True)
    pd.testing.assert_frame_equal(one.sample, big.sample, check_exact=True)
    ctx = multiprocessing.get_context("spawn")
    with ProcessPoolExecutor(2, mp_context=ctx) as pool:
        pooled = lifetime_load_effects(tr, beam, resp, block_days=2, executor=pool, **kw)
    pd.testing.assert_frame_equal(one.daily, pooled.daily, check_exact=True)
    pd.testing.assert_frame_equal(one.governing, pooled.governing, check_exact=True)


def test_dask_local_cluster_gives_the_same_run(beam):
    distributed = pytest.importorskip("distributed")
    tr = random_traffic(2, 40, lanes=1, seed=4)
    resp = (Moment(15.24),)
    here = lifetime_load_effects(tr, beam, resp, seed=3, progress=False, block_days=1, sample=1)
    with distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=True,
                                  dashboard_address=None) as cluster, \
            distributed.Client(cluster) as client:
        there = lifetime_load_effects(tr, beam, resp, seed=3, progress=False, block_days=1,
                                      sample=1, executor=client.get_executor())
    pd.testing.assert_frame_equal(here.daily, there.daily, check_exact=True)
    pd.testing.assert_frame_equal(here.governing, there.governing, check_exact=True)


def test_resume_finishes_a_kept_run_and_refuses_another(beam, tmp_path):
    from dlfkit.runstore import RunMismatchError
    tr = random_traffic(3, 40, lanes=1, seed=8)
    resp = (Moment(15.24),)
    out = tmp_path / "run"
    kw = dict(seed=1, progress=False, block_days=1, sample=1)
    full = lifetime_load_effects(tr, beam, resp, out=out, **kw)
    blocks = sorted(out.glob("block-*.pkl"))
    assert len(blocks) == 3
    blocks[1].unlink()                                 # as if interrupted in that block
    again = lifetime_load_effects(tr, beam, resp, out=out, resume=True, **kw)
    pd.testing.assert_frame_equal(full.daily, again.daily, check_exact=True)
    with pytest.raises(ValueError, match="already holds a run"):
        lifetime_load_effects(tr, beam, resp, out=out, **kw)
    with pytest.raises(RunMismatchError, match="another run"):
        lifetime_load_effects(tr, beam, resp, out=out, resume=True, **{**kw, "seed": 2})
    heavier = tr.copy()
    heavier.loc[0, "weight_1"] *= 1.001
    heavier.loc[0, "gross_weight"] = heavier.loc[0, [c for c in heavier.columns
                                                     if c.startswith("weight_")]].sum()
    with pytest.raises(RunMismatchError):
        lifetime_load_effects(heavier, beam, resp, out=out, resume=True, **kw)


def test_bad_input_is_refused_by_name(beam):
    tr = random_traffic(1, 10, seed=1)
    resp = (Moment(15.24),)
    with pytest.raises(TypeError, match="traffic"):
        lifetime_load_effects([1, 2], beam, resp)
    with pytest.raises(ValueError, match="dynamic"):
        lifetime_load_effects(tr, beam, resp, dynamic="all")
    both = tr.copy()
    both.loc[both.index[::2], "direction"] = -1
    with pytest.raises(ValueError, match="lane 0 holds vehicles of both directions"):
        lifetime_load_effects(both, beam, resp)
    lifetime_load_effects(both, beam, resp, dynamic=None, progress=False)   # static is fine
    back = tr.copy()
    back["direction"] = -1
    with pytest.raises(ValueError, match="3-D trucks"):
        lifetime_load_effects(back, Grillage.paper_example(), resp,
                              vehicles=RowVehicles(model="3d"))
    with pytest.raises(ValueError, match="top"):
        lifetime_load_effects(tr, beam, resp, top=0)
    with pytest.raises(ValueError, match="fine_step"):
        lifetime_load_effects(tr, beam, resp, fine_step=1.0, position_step=0.5)
    bad = tr.copy()
    bad.loc[3, "speed"] = np.nan
    with pytest.raises(ValueError, match="row 3 .*speed"):
        lifetime_load_effects(bad, beam, resp)
    g = Grillage.paper_example()
    four = tr.copy()
    four["lane"] = 3
    with pytest.raises(ValueError, match="lanes"):
        lifetime_load_effects(four, g, g.girder_responses(Moment(15.24)), dynamic=None)


def test_wander_moves_each_truck_the_same_in_static_and_dynamic_runs(grillage):
    """With wander each truck has one offset (the same in every block), the static effect of a
    lone truck is the influence at its wheels, and its event is simulate at that position."""
    from dlfkit.lifetime.run import wander_offsets
    tr = random_traffic(2, 30, lanes=2, seed=5)
    room = 0.5 * (grillage.lane_width - 1.8288 - 1.2192)
    a = wander_offsets(tr, 0.25, room, seed=3)
    b = wander_offsets(tr.iloc[10:], 0.25, room, seed=3)
    assert np.array_equal(a[10:], b) and np.all(np.abs(a) <= room) and a.std() > 0.1 and np.abs(a).max() > 0.25
    assert not np.array_equal(a, wander_offsets(tr, 0.25, room, seed=4))
    resp = grillage.girder_responses(Moment(15.24))[:2]
    res = lifetime_load_effects(tr, grillage, resp, seed=3, wander=0.25, progress=False,
                                sample=0, top=1)
    # the static of a lone truck at its offset against the exact influence (not the tables)
    one = table([paper_row("T5", 70 * KIP, 100.0, lane=0)], 1).assign(lateral=0.2)
    infl = LaneInfluence(grillage, resp, 1, offsets=tuple(np.linspace(-room, room, 37)))
    ev = find_events(one, grillage.length)
    got, _ = static_effects(ev, infl, step=0.05)
    row = one.iloc[0]
    offs = np.concatenate([[0], np.cumsum([row[f"spacing_{i}"] for i in range(1, 5)])])
    w = np.array([row[f"weight_{i}"] for i in range(1, 6)])
    x = np.arange(0, grillage.length + offs[-1] + 0.05, 0.05)[:, None] - offs[None, :]
    on = (x >= 0) & (x <= grillage.length)
    y = grillage.lane_centre(0) + 0.2
    xc = np.clip(x, 0, grillage.length)
    for r, response in enumerate(resp):
        line = 0.5 * (grillage.influence(response, xc, y - 0.9144) +
                      grillage.influence(response, xc, y + 0.9144))
        assert got[0, r] == pytest.approx(np.sum(np.where(on, line, 0) * w, axis=1).max(),
                                          rel=2e-4)
    # a lone truck's total is simulate at its own offset
    lone = table([paper_row("T5", 72 * KIP, 3600.0, lane=1, speed=23.1)], 1)
    res1 = lifetime_load_effects(lone, grillage, resp, seed=5, wander=0.25, progress=False,
                                 sample=0)
    y1 = grillage.lane_centre(1) + wander_offsets(lone, 0.25, room, seed=5)[0]
    roads = LaneRoads("paper", 2, grillage.length, seed=5)
    sim = dlfkit.simulate(paper_truck("T5", lone["gross_weight"].iloc[0], WB), grillage, 23.1,
                          roads.lanes[1], responses=resp, history=False, lateral_position=y1,
                          dt=0.025 / 23.1)
    for r in range(len(resp)):
        assert res1.governing[f"total_{r}"].iloc[0] == sim.response_max[0, r]
    assert res.daily["events"].sum() == find_events(tr, grillage.length).n_events
    with pytest.raises(ValueError, match="beam has no width"):
        lifetime_load_effects(tr, dlfkit.Bridge.paper_example(), (Moment(15.24),), wander=0.25)
    with pytest.raises(ValueError, match="wander"):
        lifetime_load_effects(tr, grillage, resp, wander=-1.0)


def test_the_fatigue_reservoir_is_bounded_and_order_free(beam, monkeypatch):
    """At most MAX_FATIGUE_EVENTS sampled events keep their histories, the same subset
    whatever the block size (the smallest priorities)."""
    from dlfkit.lifetime import run
    monkeypatch.setattr(run, "MAX_FATIGUE_EVENTS", 5)
    tr = random_traffic(4, 40, lanes=1, seed=2)
    kw = dict(seed=1, progress=False, sample=3, top=1)
    a = lifetime_load_effects(tr, beam, (Moment(15.24),), block_days=1, **kw)
    b = lifetime_load_effects(tr, beam, (Moment(15.24),), block_days=4, **kw)
    assert len(a.sample) == 12 and len(a.reversals) == 5
    for x, y in zip(a.reversals, b.reversals):
        assert np.array_equal(x[0][0], y[0][0]) and np.array_equal(x[0][1], y[0][1])
    assert a.fatigue(section_modulus=0.03).to_frame()["events_static"].iloc[0] == 5


def test_three_dimensional_trucks_run_on_their_lanes_two_tracks(grillage):
    """RowVehicles(model="3d"): each lane's road is two coherent tracks, and a lone 3-D truck's
    event is simulate of that truck on its lane's tracks, bit for bit."""
    row = paper_row("T5", 65 * KIP, 1000.0, lane=0, speed=24.0)
    tr = table([row], 1)
    resp = grillage.girder_responses(Moment(15.24))[:3]
    res = lifetime_load_effects(tr, grillage, resp, seed=4, progress=False, sample=0,
                                vehicles=RowVehicles(model="3d"))
    roads = LaneRoads("paper", 1, grillage.length, seed=4, tracks=True)
    truck = paper_truck("T5", row["gross_weight"], TruckAssumptions(tandems="walking_beam",
                                                                   model="3d"))
    sim = dlfkit.simulate(truck, grillage, 24.0, roads.for_lanes([0]), responses=resp,
                          history=False, lateral_position=grillage.lane_centre(0),
                          dt=0.025 / 24.0)
    for r in range(len(resp)):
        assert res.governing[f"total_{r}"].iloc[0] == sim.response_max[0, r]


def test_summary_gives_the_runs_own_ratio_and_the_codes(beam):
    import warnings
    tr = random_traffic(12, 40, lanes=1, seed=6)
    res = lifetime_load_effects(tr, beam, (Moment(15.24),), seed=2, progress=False, top=1,
                                sample=2)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", UserWarning)
        s = res.summary(75)
    name = res.names[0]
    want = res.daily[f"total_{name}"].max() / res.daily[f"static_{name}"].max()
    assert s.loc[name, "adr_run"] == pytest.approx(want, rel=1e-15)
    assert s.loc[name, "adr"] == pytest.approx(s.loc[name, "total"] / s.loc[name, "static"])
    assert s.loc[name, "lrfd_im"] == 1.33
    assert s.loc[name, "aashto_eq1"] == pytest.approx(1 + 50 / (100 + 125))
    assert s.loc[name, "shape_static"] == 0.0           # 12 days: a Gumbel
    assert (res.to_frame()["events"] > 0).all()


def test_remembered_tables_across_speeds_give_the_same_bits(grillage):
    """A truck's wheel-path tables are remembered by the positions they visit: a crossing at a
    second speed with the same position step reuses them and gives the bits of a fresh run."""
    from dlfkit.lifetime.run import LifetimeOptions
    from dlfkit.simulation import wheel_paths as W
    truck = paper_truck("T5", 250e3, WB)
    resp = grillage.girder_responses(Moment(15.24))[:2]
    y = grillage.lane_centre(0)
    opt = LifetimeOptions()
    speeds = [v for v in (23.0, 24.1, 26.5, 27.3) if v * (0.5 * opt.time_step(v)) == 0.0125][:2]
    assert len(speeds) == 2

    def run(v):
        return dlfkit.simulate(truck, grillage, v, dt=opt.time_step(v), responses=resp,
                               lateral_position=y, history=False)
    W._STEP_TABLES.clear()
    fresh = run(speeds[1])
    W._STEP_TABLES.clear()
    run(speeds[0])
    reused = run(speeds[1])
    assert len(W._STEP_TABLES) == 1                    # one set of tables served both speeds
    assert np.array_equal(reused.response_max, fresh.response_max)
    assert np.array_equal(reused.response_static_extreme, fresh.response_static_extreme)


def test_an_event_longer_than_a_block_looks_ahead_is_refused(beam):
    """Congested traffic that keeps the bridge occupied across a block's end is refused (it
    would be cut into wrong events); with one block over the whole run it runs."""
    rows = [paper_row("T5", 60 * KIP, DAY - 5000.0 + 1.5 * i, speed=20.0) for i in range(6000)]
    tr = table(rows, 2)
    with pytest.raises(ValueError, match="never empty from day 0"):
        lifetime_load_effects(tr, beam, (Moment(15.24),), dynamic=None, block_days=1,
                              progress=False)
    res = lifetime_load_effects(tr, beam, (Moment(15.24),), dynamic=None, block_days=2,
                                progress=False)
    assert res.daily["events"].tolist() == [1, 0]
