"""``lifetime_load_effects``: a bridge's traffic, block by block, static and with dynamics.

The run is cut into blocks of whole days (``block_days``). Each block is one task, on this
process or on an executor (a process pool, Dask): its traffic (a slice of the table, or the
stream's own days generated where the task runs), its events and their static effects, the
dynamics of its governing events and of a random sample of typical events (fatigue, the mean
DLF of single trucks). A block's result is small and depends only on the run's inputs and the
block's days, so the run is the same bit for bit whatever the executor, the number of workers
and the block size, and memory is bounded by one block whatever the number of years. With
``out`` every finished block is kept on disk and a run can be resumed (:mod:`.store`).
"""

from __future__ import annotations

import contextlib
import zlib
from concurrent.futures import Executor

import numpy as np
import pandas as pd

from .. import _validate as V
from ..bridges.base import BeamBridge
from ..simulation import DEFAULT_APPROACH_LENGTH
from .dynamic import event_convoy, simulate_event
from .fatigue import turning_points
from .events import DEFAULT_POSITION_STEP, FINE_POSITION_STEP, find_events, static_effects
from .governing import candidates, top_per_block
from .influence import LaneInfluence, lane_count
from .roads import LaneRoads
from .schema import DAY, check_traffic, traffic_days

__all__ = ["lifetime_load_effects", "DEFAULT_TOP", "DEFAULT_SAMPLE", "DEFAULT_BLOCK_DAYS",
           "LifetimeOptions", "process_pool", "wander_offsets"]

#: Events simulated dynamically per day and response: the largest static effects [A]
#: (docs/scripts/lifetime_study.py: every girder's 75-year total within 1 % of 8 from 4 on).
DEFAULT_TOP = 4
#: Typical events simulated per day for fatigue and the mean single-truck DLF [A].
DEFAULT_SAMPLE = 4
#: Sampled events whose histories are kept for fatigue [-] [A] (a uniform random subset of the
#: sample: the fatigue ratio's sampling error at 5,000 events is well under 1 %).
MAX_FATIGUE_EVENTS = 5000
#: Free vibration simulated after a sampled event's last axle leaves [s] [A]: the bridge's
#: ringing down adds fatigue cycles (docs/scripts/fatigue_free_vibration.py: the ratio is
#: within 0.2 % of 5 s at 2 s, 2.8 % low at 0 s).
DEFAULT_FREE_VIBRATION = 2.0
#: Distance the vehicles move in one time step of the dynamic simulations [m] [A]: 1 ms at
#: 25 m/s (the paper's step at 55 mph). A constant position step makes the bridge's tables of
#: a truck the same at every speed (they are remembered), and a slower truck's excitation is
#: slower too. docs/model.md §13.3 gives its convergence.
DEFAULT_DYNAMIC_STEP = 0.025
#: The largest time step of the dynamic simulations [s] [A].
MAX_DT = 0.002
#: Days per block (task) [-].
DEFAULT_BLOCK_DAYS = 25
#: Traffic kept before and after a block's days to close the events that straddle midnight [s].
_MARGIN = 3600.0
_KEY_SAMPLE = 0x5A3B
_KEY_WANDER = 0x3A9D
#: Spacing of the lateral offsets at which a wandering run tabulates its lines [m] [A].
WANDER_STEP = 0.05


class LifetimeOptions:
    """The numerical choices of a lifetime run (each an [A] with its default documented)."""

    def __init__(self, top=DEFAULT_TOP, sample=DEFAULT_SAMPLE, block_days=DEFAULT_BLOCK_DAYS,
                 position_step=DEFAULT_POSITION_STEP, fine_step=FINE_POSITION_STEP,
                 approach_length=DEFAULT_APPROACH_LENGTH, dt=None,
                 free_vibration=DEFAULT_FREE_VIBRATION, dynamic_step=DEFAULT_DYNAMIC_STEP):
        self.top = V.integer("top", top, 1, 1000)
        self.sample = V.integer("sample", sample, 0, 10_000)
        self.block_days = V.integer("block_days", block_days, 1, 100_000)
        self.position_step = V.positive("position_step", position_step, "m")
        self.fine_step = V.positive("fine_step", fine_step, "m")
        if self.fine_step > self.position_step:
            raise ValueError(f"fine_step ({self.fine_step:g} m) must not exceed position_step "
                             f"({self.position_step:g} m)")
        self.approach_length = V.nonnegative("approach_length", approach_length, "m")
        self.dt = None if dt is None else V.positive("dt", dt, "s")
        self.free_vibration = V.nonnegative("free_vibration", free_vibration, "s")
        self.dynamic_step = V.in_range("dynamic_step", dynamic_step, 0.0, 0.1, lo_open=True,
                                       unit="m")

    def time_step(self, speed: float) -> float:
        """The dynamic simulations' time step at ``speed`` [s]: ``dt`` if given, else
        ``dynamic_step / speed`` (at most 2 ms) [A].

        Parameters
        ----------
        speed : float
            The convoy's speed [m/s].
        """
        return self.crossing(speed)[1]

    def crossing(self, speed: float) -> tuple:
        """The speed and time step a dynamic simulation runs at ``speed`` [m/s, s].

        With the default position step, the front axle's half-step ``speed * dt / 2`` is made
        the same bits at every speed, so that a truck's bridge tables are remembered across
        speeds (``simulation._step_tables``): ``dt`` within a few ulp of
        ``dynamic_step / speed`` and, when no such ``dt`` gives it, the speed moved by an ulp
        or two (a few 1e-16 relative: nothing physical). A function of the speed alone, so a
        run gives the same bits whatever the blocks and executor.

        Parameters
        ----------
        speed : float
            The convoy's speed [m/s].
        """
        speed = V.positive("speed", speed, "m/s")
        if self.dt is not None:
            return float(speed), self.dt
        dt = self.dynamic_step / speed
        if dt >= MAX_DT:
            return float(speed), MAX_DT
        half = 0.5 * self.dynamic_step
        for v in _ulps_near(float(speed), 8):
            for cand in _ulps_near(self.dynamic_step / v):
                if v * (0.5 * cand) == half:
                    return v, cand
        return float(speed), dt

    def to_dict(self) -> dict:
        """The options as a dict (for a run's fingerprint and its summary)."""
        return dict(self.__dict__)


def _ulps_near(x: float, n: int = 3):
    """``x`` and its floating-point neighbours up to ``n`` ulp either side, nearest first."""
    out, up, down = [x], x, x
    for _ in range(n):
        up, down = float(np.nextafter(up, np.inf)), float(np.nextafter(down, -np.inf))
        out += [down, up]
    return out


def _lateral_of(bridge):
    """``(lane, offset) -> y`` on a bridge with girders, None on a beam."""
    if lane_count(bridge) is None:
        return None
    centres = tuple(float(bridge.lane_centre(i)) for i in range(lane_count(bridge)))
    return _LaneCentre(centres)


class _LaneCentre:
    def __init__(self, centres):
        self.centres = centres

    def __call__(self, lane, offset):
        return self.centres[lane] + offset


def _block_traffic(task):
    """The traffic of a block's days with a margin on each side (module docstring), the time
    the slice stops at [s] and whether any traffic follows it."""
    d0, d1 = task["days"]
    source = task["source"]
    if isinstance(source, pd.DataFrame):
        t = source["time"].to_numpy()
        stop = d1 * DAY + _MARGIN
        a, b = np.searchsorted(t, [d0 * DAY - _MARGIN, stop])
        return source.iloc[a:b], stop, b < len(source)
    lo, hi = max(0, d0 - 1), d1 + 1
    return source.block(lo, hi - lo), hi * DAY, True


def wander_offsets(traffic: pd.DataFrame, sd: float, room: float, seed: int) -> np.ndarray:
    """Each vehicle's lateral offset from its lane centre: a normal of ``sd`` truncated to
    ``+-room`` (both wheels in the lane), drawn by inverse CDF [A].

    The uniform of each vehicle is a hash (splitmix64) of the run's seed, its lane and its
    arrival time's bits, so a vehicle gets the same offset in any block and on any executor,
    and a traffic table gets the same offsets whatever its slicing.

    Parameters
    ----------
    traffic : pandas.DataFrame
        Traffic rows.
    sd : float
        Standard deviation [m], > 0.
    room : float
        Half the lane width less half the track width [m].
    seed : int
        The run's seed.
    """
    from scipy.special import ndtr, ndtri
    t = np.ascontiguousarray(traffic["time"].to_numpy(np.float64)).view(np.uint64)
    lane = traffic["lane"].to_numpy(np.int64).astype(np.uint64)
    with np.errstate(over="ignore"):
        x = t ^ (lane * np.uint64(0x9E3779B97F4A7C15)) ^ np.uint64(
            (int(seed) * 0xD1B54A32D192ED03 + _KEY_WANDER) % 2**64)
        x = x + np.uint64(0x9E3779B97F4A7C15)
        x = (x ^ (x >> np.uint64(30))) * np.uint64(0xBF58476D1CE4E5B9)
        x = (x ^ (x >> np.uint64(27))) * np.uint64(0x94D049BB133111EB)
        x = x ^ (x >> np.uint64(31))
    u = ((x >> np.uint64(11)).astype(np.float64) + 0.5) * 2.0**-53
    lo, hi = ndtr(-room / sd), ndtr(room / sd)
    return sd * np.clip(ndtri(lo + u * (hi - lo)), -room / sd, room / sd)


def _sample_events(day, n_events_day_first, sample, seed, d0, d1):
    """A seeded random sample of ``sample`` events of each day (all of a day with fewer), and
    each pick's priority in [0, 1) for the bounded fatigue reservoir (:class:`_Reservoir`)."""
    picks, prio = [], []
    for d in range(d0, d1):
        a, b = n_events_day_first[d - d0], n_events_day_first[d - d0 + 1]
        n = b - a
        if n == 0 or sample == 0:
            continue
        rng = np.random.default_rng(np.random.SeedSequence(seed, spawn_key=(_KEY_SAMPLE, d)))
        k = min(sample, n)
        picks.append(a + np.sort(rng.choice(n, size=k, replace=False)))
        prio.append(rng.random(k))
    if not picks:
        return np.zeros(0, np.int64), np.zeros(0)
    return np.concatenate(picks), np.concatenate(prio)


class _Reservoir:
    """The sampled events' turning points kept for fatigue, at most ``size`` of them: those of
    smallest priority over the whole run (a uniform random subset, the same whatever the order
    the blocks finish in), so memory stays bounded however many years run [A]."""

    def __init__(self, size: int):
        self.size = size
        self.items = []                   # (priority, day, index, turning points)

    def add(self, block: dict) -> None:
        prio = block.pop("priority", None)
        rev = block.pop("reversals", None) or []
        if not rev:
            return
        days = block["sample"]["day"].to_numpy()
        self.items += [(float(p), int(d), i, r) for i, (p, d, r) in enumerate(zip(prio, days, rev))]
        if len(self.items) > 2 * self.size:
            self._trim()

    def _trim(self):
        self.items.sort(key=lambda t: t[0])
        del self.items[self.size:]

    def kept(self) -> list:
        """The kept events' turning points, in day order."""
        self._trim()
        return [t[3] for t in sorted(self.items, key=lambda t: (t[1], t[2]))]


def _run_block(task) -> dict:
    """One block's results (module docstring); a module-level function for process pools.
    Its large temporary arrays are kept off fresh page mappings in Dask's workers
    (:func:`dlfkit._malloc.large_arrays`: twice as fast there)."""
    from .._malloc import large_arrays
    with large_arrays():
        return _block(task)


def _block(task) -> dict:
    import time
    clock = time.perf_counter()
    d0, d1 = task["days"]
    infl: LaneInfluence = task["influence"]
    opt: LifetimeOptions = task["options"]
    n_days, n_resp = d1 - d0, infl.table.shape[2]
    tr, stop, more = _block_traffic(task)
    tr = check_traffic(tr)
    if task.get("wander") is not None:
        sd, room = task["wander"]
        tr = tr.assign(lateral=wander_offsets(tr, sd, room, task["seed"]))
    ev = find_events(tr, infl.length)
    keep = (ev.t_begin >= d0 * DAY) & (ev.t_begin < d1 * DAY)
    # an event of the block's days still on the bridge where the slice stops could be joined
    # by the traffic after it: cut, it would be wrong without a word
    cut = keep & (ev.t_end >= stop)
    if more and cut.any():
        day = int(ev.day[np.flatnonzero(cut)[0]])
        raise ValueError(f"traffic: the bridge is never empty from day {day} until "
                         f"{stop / DAY:.3g} days (congested traffic): an event longer than the "
                         f"{_MARGIN:g} s a block looks ahead cannot be told apart; lifetime runs "
                         "need gaps between events (free-flow traffic), or give block_days "
                         "covering the whole run")
    idx = np.flatnonzero(keep)
    day = ev.day[idx]
    screened, _, miss = static_effects(ev, infl, step=opt.position_step, which=idx, bound=True)
    cand = np.unique(np.concatenate([candidates(day, screened[:, r], miss[:, r], opt.top)
                                     for r in range(n_resp)])) if idx.size else idx
    fine, t_fine = static_effects(ev, infl, step=opt.fine_step, which=idx[cand])
    best = screened.copy()
    best[cand] = fine
    sign = infl.sign
    daily_static = np.zeros((n_days, n_resp))
    daily_events = np.bincount(day - d0, minlength=n_days) if idx.size else np.zeros(n_days, int)
    vehicles = ev.n_vehicles[idx]
    daily_vehicles = np.bincount(day - d0, weights=vehicles, minlength=n_days).astype(np.int64) \
        if idx.size else np.zeros(n_days, np.int64)
    for r in range(n_resp):
        s = sign[r] * best[:, r]
        m = np.full(n_days, 0.0)
        np.maximum.at(m, day - d0, s) if idx.size else None
        daily_static[:, r] = sign[r] * m
    out = {"days": (d0, d1), "daily_static": daily_static, "daily_events": daily_events,
           "daily_vehicles": daily_vehicles,
           "events_by_size": np.bincount(vehicles, minlength=9)[:9] if idx.size
           else np.zeros(9, np.int64)}
    dynamic = task["dynamic"]
    if dynamic is None:
        out["daily_total"] = np.full((n_days, n_resp), np.nan)
        out["governing"] = None
        out["sample"] = None
        out["seconds"] = time.perf_counter() - clock
        return out
    # the governing events: the top per day and response at the fine step
    sel = {}
    for r in range(n_resp):
        for c in cand[top_per_block(day[cand], sign[r] * fine[:, r], opt.top)]:
            sel.setdefault(int(c), r)
    order = np.array(sorted(sel), np.int64)
    rows = []
    vehicle_of = task["vehicle_of"]
    lat = _lateral_of(task["bridge"])
    for c in order:
        e = idx[c]
        g = int(np.searchsorted(cand, c))
        t_peak = t_fine[g, sel[int(c)]]
        rows.append(_dynamic_row(ev, e, t_peak, task, vehicle_of, lat, False)
                    | {"day": int(ev.day[e]), "static": fine[g]})
    out["governing"] = _rows_frame(rows, n_resp)
    daily_total = np.zeros((n_days, n_resp))
    if rows:
        g_day = out["governing"]["day"].to_numpy() - d0
        tot = np.stack([r["total"] for r in rows])
        for r in range(n_resp):
            m = np.zeros(n_days)
            np.maximum.at(m, g_day, sign[r] * tot[:, r])
            daily_total[:, r] = sign[r] * m
    out["daily_total"] = daily_total
    # a random sample of typical events (fatigue, the mean DLF of single trucks)
    firsts = np.searchsorted(day, np.arange(d0, d1 + 1)) if idx.size else np.zeros(n_days + 1, int)
    pick, priority = _sample_events(day, firsts, opt.sample, task["seed"], d0, d1)
    srows = []
    if pick.size:
        s_fine, s_t = static_effects(ev, infl, step=opt.fine_step, which=idx[pick])
        for q, c in enumerate(pick):
            e = idx[c]
            r0 = int(np.argmax(np.abs(s_fine[q])))
            srows.append(_dynamic_row(ev, e, s_t[q, r0], task, vehicle_of, lat, True)
                         | {"day": int(ev.day[e]), "static": s_fine[q]})
    out["sample"] = _rows_frame(srows, n_resp)
    out["reversals"] = [r["reversals"] for r in srows]
    out["priority"] = priority
    out["seconds"] = time.perf_counter() - clock
    return out


def _dynamic_row(ev, e, t_peak, task, vehicle_of, lat, history):
    rows = ev.rows(e)
    conv = event_convoy(rows, t_peak, task["influence"].length,
                        lambda i: vehicle_of(rows.iloc[i]), lat)
    conv["speed"], dt = task["options"].crossing(conv["speed"])
    res = simulate_event(conv, task["bridge"], task["influence"].responses, task["roads"],
                         history=history, approach_length=task["options"].approach_length,
                         dt=dt,
                         free_vibration=task["options"].free_vibration if history else 0.0)
    sign = task["influence"].sign
    total = np.where(sign > 0, res.response_max[0], res.response_min[0])
    row = {"n_vehicles": len(rows), "simulated": _n_simulated(conv), "subset": conv["subset"],
           "speed": conv["speed"], "total": np.asarray(total, float),
           "sim_static": np.asarray(res.response_static_extreme[0], float),
           "lift_off": bool(np.any(~np.isnan(res.lift_off_time)))}
    if history:
        # the histories' turning points: all rainflow counting needs, a few per cent of them
        row["reversals"] = [(turning_points(res.response_static_all[0][:, r]),
                             turning_points(res.response_dynamic_all[0][:, r]))
                            for r in range(len(sign))]
    return row


def _n_simulated(conv) -> int:
    return len(getattr(conv["vehicle"], "vehicles", (None,)))


def _rows_frame(rows, n_resp):
    cols = {k: [r[k] for r in rows] for k in ("day", "n_vehicles", "simulated", "subset",
                                              "speed", "lift_off")}
    f = pd.DataFrame(cols)
    for key in ("static", "total", "sim_static"):
        arr = np.stack([r[key] for r in rows]) if rows else np.zeros((0, n_resp))
        for r in range(n_resp):
            f[f"{key}_{r}"] = arr[:, r]
    return f


def _default_vehicle_of(assumptions=None):
    """Traffic row -> dynamic dlfkit vehicle (:func:`dlfkit.lifetime.fleet.to_vehicle`)."""
    from .dynamic import RowVehicles
    return RowVehicles(assumptions)


def _describe_source(source) -> object:
    from ..runstore import checksum, describe
    if isinstance(source, pd.DataFrame):
        cols = {c: source[c].to_numpy() for c in source.columns if c != "vehicle_class"}
        cols["vehicle_class"] = np.array([zlib.crc32(str(x).encode()) for x in
                                          source["vehicle_class"]], np.int64)
        return {"traffic_table": checksum(cols), "days": traffic_days(source)}
    return describe(source, "traffic")


def lifetime_load_effects(traffic, bridge, responses, dynamic="governing", seed=0,
                          executor: Executor | None = None, out=None, resume: bool = False,
                          progress=None, *, days=None, road="paper", options=None,
                          vehicles=None, wander=None, **option_kw):
    """Static and total load effects of a bridge's traffic, block maxima, ADR and fatigue.

    Parameters
    ----------
    traffic : pandas.DataFrame or TrafficStream
        A traffic table (:mod:`dlfkit.lifetime.schema`: from ``TrafficStream.generate``,
        :func:`read_traffic`, or a user's), or a :class:`TrafficStream` whose days are then
        generated block by block where each block runs (memory bounded by one block).
    bridge : BeamBridge
        Any dlfkit bridge. On a :class:`~dlfkit.bridges.Grillage` each lane is its own lane of
        the deck (lane ``l`` at ``bridge.lane_centre(l)``); on a beam every lane acts on the one
        line (superposed) [A].
    responses : Response or sequence of Response
        What to compute: ``Deflection/Moment/Shear/Reaction(..., girder=i)``.
    dynamic : {"governing", None}
        ``"governing"`` (default): simulate the dynamics of the ``top`` events with the largest
        static effect per day and response, and of ``sample`` random events per day (fatigue,
        mean DLF); None: the static run only.
    seed : int
        Root seed [-], >= 0 (the roads, the random sample of events). Same seed, same result on
        any executor.
    executor : concurrent.futures.Executor, optional
        Where the blocks run (a ``spawn`` process pool, a Dask ``client.get_executor()``); None:
        this process.
    out : str or pathlib.Path, optional
        A folder that keeps every finished block, so that an interrupted run loses nothing.
    resume : bool
        Finish the run kept in ``out`` (the same configuration, checked by its fingerprint).
    progress : bool, optional
        A progress bar over days; None: one outside pytest.
    days : int, optional
        With a TrafficStream: how many days [-], > 0 (required).
    road : str, RoadProfile, sequence or None
        The bridge's road, one surface per lane for the whole life (:mod:`.roads`). Default
        Table 4's mean spectrum.
    options : LifetimeOptions, optional
        Numerical options; or give them as keywords: ``top`` (default 4), ``sample`` (4),
        ``block_days`` (25), ``position_step`` (0.5 m), ``fine_step`` (0.01 m),
        ``approach_length`` (50 m), ``dynamic_step`` (2.5 cm: ``dt = dynamic_step / speed``),
        ``dt`` (a fixed time step instead), ``free_vibration`` (2 s, sampled events).
    **option_kw
        The options as keywords (instead of ``options``).
    wander : float, optional
        On a grillage: each truck's centre line wanders about its lane centre, a normal of this
        standard deviation [m] (e.g. 0.25 m, ``LateralPosition``'s [A]) truncated so that its
        wheels stay 2 ft from the lane's edges (two trucks abreast keep LRFD's 4 ft) [A], the
        same truck the same offset in the static and the dynamic runs. Default None: every
        truck on its lane centre (or the table's ``lateral`` column).
    vehicles : callable, optional
        ``traffic row -> dlfkit vehicle`` for the dynamics; default
        :class:`dlfkit.lifetime.fleet.RowVehicles` (the paper's trucks for the paper's
        classes, axle groups from the spacings otherwise).

    Returns
    -------
    LifetimeResult
    """
    from .result import LifetimeResult
    from .store import RunFolder
    if not isinstance(bridge, BeamBridge):
        raise TypeError(f"bridge must be a dlfkit bridge, got {type(bridge).__name__}")
    if dynamic not in ("governing", None):
        raise ValueError(f"dynamic must be 'governing' or None, got {dynamic!r}")
    seed = V.integer("seed", seed, 0, None)
    resume = V.flag("resume", resume)
    if options is None:
        options = LifetimeOptions(**option_kw)
    elif option_kw:
        raise TypeError("give options= or option keywords, not both")
    if isinstance(traffic, pd.DataFrame):
        traffic = check_traffic(traffic)
        n_days = traffic_days(traffic)
        if days is not None:
            raise ValueError("days: a traffic table covers its own days (attrs['days'])")
        n_lanes = int(traffic["lane"].max()) + 1 if len(traffic) else 1
        backwards = bool((traffic["direction"] < 0).any())
        if dynamic is not None and backwards:
            both = traffic.groupby("lane")["direction"].nunique()
            if (both > 1).any():
                raise ValueError(f"traffic: lane {int(both.index[both > 1][0])} holds vehicles "
                                 "of both directions; the dynamics run each lane one way "
                                 "(give each direction its own lane), or dynamic=None")
    else:
        if not hasattr(traffic, "block") or not hasattr(traffic, "lane_settings"):
            raise TypeError("traffic must be a traffic table (pandas.DataFrame) or a "
                            f"TrafficStream, got {type(traffic).__name__}")
        if days is None:
            raise ValueError("days: give the number of days to generate from the TrafficStream")
        n_days = V.integer("days", days, 1, None)
        n_lanes = traffic.n_lanes
        backwards = any(ln.direction < 0 for ln in traffic.lane_settings)
    resp = bridge.check_responses(responses)
    vehicle_of = vehicles if vehicles is not None else _default_vehicle_of()
    if dynamic is not None and backwards and getattr(vehicle_of, "model", "planar") == "3d":
        raise ValueError("traffic: lanes in direction -1 with 3-D trucks (vehicles=RowVehicles("
                         "model='3d')): 3-D trucks on wheel tracks cross from the left end "
                         "only; give planar trucks, every lane direction +1, or dynamic=None")
    offsets, wander_spec = _wander(bridge, wander, traffic)
    influence = LaneInfluence(bridge, resp, n_lanes, offsets=offsets)
    three_d = getattr(vehicle_of, "model", "planar") == "3d"
    roads = LaneRoads(road, n_lanes, bridge.length, seed, tracks=three_d) \
        if dynamic is not None else None
    params = {"source": _describe_source(traffic), "bridge": bridge, "responses": list(resp),
              "dynamic": dynamic, "seed": seed, "days": n_days,
              "road": None if roads is None else roads.describe(), "options": options.to_dict(),
              "vehicles": vehicle_of, "wander": wander_spec}
    folder = RunFolder(out, params, resume) if out is not None else None
    base = {"source": traffic, "influence": influence, "bridge": bridge, "roads": roads,
            "options": options, "dynamic": dynamic, "seed": seed, "vehicle_of": vehicle_of,
            "wander": wander_spec}
    blocks = [(d, min(d + options.block_days, n_days)) for d in range(0, n_days,
                                                                      options.block_days)]
    done = folder.kept() if folder is not None else {}
    reservoir = _Reservoir(MAX_FATIGUE_EVENTS)
    results = {}
    for b, res in done.items():
        reservoir.add(res)
        results[b] = res
    todo = [b for b in blocks if b not in results]
    from ..montecarlo.spectrum import _progress
    bar = _progress(n_days, progress, unit="day", desc="lifetime")
    if bar is not None and results:
        bar.update(sum(b - a for a, b in results))

    def finished(task, res):
        if folder is not None:
            folder.add(res)
        reservoir.add(res)                 # the turning points leave the block here
        results[task["days"]] = res
        if bar is not None:
            bar.update(task["days"][1] - task["days"][0])

    try:
        _execute(({**base, "days": b} for b in todo), executor, finished)
    except KeyboardInterrupt:
        kept = sum(b - a for a, b in results)
        where = (f"; the finished blocks are kept in {folder.path}: rerun with resume=True"
                 if folder is not None else "; give out=FOLDER to keep finished blocks")
        raise KeyboardInterrupt(f"interrupted after {kept:,} of {n_days:,} days{where}") from None
    finally:
        if bar is not None:
            bar.close()
    result = LifetimeResult.from_blocks([results[b] for b in blocks], resp, influence.sign,
                                        bridge, params, reservoir.kept())
    if folder is not None:
        folder.finish()
    return result


def _wander(bridge, wander, traffic):
    """The lateral offsets to tabulate and the (sd, room) of the draws (module docstring)."""
    from ..vehicles.models import DEFAULT_TRACK_WIDTH
    has_lateral = isinstance(traffic, pd.DataFrame) and "lateral" in traffic.columns \
        and bool(np.any(traffic["lateral"].to_numpy() != 0))
    if wander is None and not has_lateral:
        return (0.0,), None
    if lane_count(bridge) is None:
        raise ValueError("wander / a 'lateral' column: a beam has no width (lanes act on the one "
                         "line); use a dlfkit.bridges.Grillage")
    from ..bridges.grillage import TRUCK_GAP
    # [A] each truck's wheels stay TRUCK_GAP / 2 from its lane's edges, so two trucks abreast
    # in adjacent lanes always keep LRFD's 4 ft between their wheels
    room = 0.5 * (bridge.lane_width - DEFAULT_TRACK_WIDTH - TRUCK_GAP)
    if room <= 0:
        raise ValueError(f"wander: a {DEFAULT_TRACK_WIDTH:g} m track with {TRUCK_GAP:g} m to "
                         f"the next lane's trucks leaves no room in {bridge.lane_width:g} m lanes")
    n = int(np.ceil(room / WANDER_STEP))
    offsets = tuple(np.linspace(-room, room, 2 * n + 1).tolist())
    if wander is None:
        return offsets, None
    if has_lateral:
        raise ValueError("wander: the traffic table has its own 'lateral' column; give "
                         "wander=None to use it, or drop the column")
    sd = V.positive("wander", wander, "m")
    if sd > 2.0:
        raise ValueError(f"wander must be a standard deviation in (0, 2] m, got {sd:g}")
    return offsets, (sd, room)


@contextlib.contextmanager
def process_pool(workers: int):
    """A ``spawn`` process pool of ``workers`` for ``executor=`` (None for 1: this process).

    Parameters
    ----------
    workers : int
        Processes, >= 1.
    """
    workers = V.integer("workers", workers, 1, 1024)
    if workers == 1:
        yield None
        return
    import multiprocessing
    from concurrent.futures import ProcessPoolExecutor
    with ProcessPoolExecutor(workers, mp_context=multiprocessing.get_context("spawn")) as pool:
        yield pool


def _execute(tasks, executor, finished):
    """Run block tasks here or on an executor (the spectrum's runner, at most two tasks per
    worker in flight)."""
    from ..montecarlo.spectrum import _check_executor
    from ..montecarlo.spectrum import _execute as run_tasks
    _check_executor(executor)
    run_tasks(tasks, executor, finished, fn=_run_block)
