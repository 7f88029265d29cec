"""Coupled truck-road-bridge crossing: :func:`simulate` (Hwang & Nowak 1989, Figs 6-7).

The vehicle starts with its front axle ``approach_length`` before the left end of the deck, in
static equilibrium on the local road profile (velocities zero), and the bridge at rest. It moves
at constant ``speed`` over the same profile; the run ends when the last axle group leaves the
deck, plus ``free_vibration`` seconds if asked.

Responses (:mod:`dlfkit.responses`): any deflection, bending moment, shear or reaction of the
bridge, by the mode-acceleration method - the exact static response under the instantaneous
axle forces plus each mode's dynamic part (docs/model.md §8). The default is the
paper's: the deflection at the middle of the first span. The dynamic load factor of a response
is the extreme of its dynamic history with the sign of the static extreme, over the static
extreme [P for the midspan deflection], the static history being the exact influence-line
value under the static axle loads at the same positions.

Integration (see :mod:`dlfkit._kernel`): fixed step ``dt`` (0.001 s by default, the paper's),
Lawson integrating-factor RK4 with the bridge modes propagated exactly and all vehicle-bridge
coupling evaluated at every stage from the current state, so the tire force-deflection
compatibility the paper iterates to a relative tolerance of 0.001 holds here to the step's
O(dt^4) truncation error, without iteration. A tire whose force would pull on the deck lifts
off: its contact force is held at zero until it lands again. The time step is checked against
the vehicle's fastest linearised eigenvalue (stiffness *and* damping, leaf springs locked up)
and the bridge's highest mode before the run; the results are checked finite and bounded after.

Batches: give a sequence of vehicles of one kind and/or a multi-profile :class:`RoadProfile`;
the batch runs as compiled, thread-parallel calls (numba) over chunks of time steps, so the
fixed costs are paid once and Ctrl-C stops a long run between chunks.

The package: :mod:`.preparation` (vehicles, profiles, time steps, initial state),
:mod:`.wheel_paths` (the bridge tables under the wheels), :mod:`.results` (static extremes
and checks); the engine call itself is here. Every name stays importable from here.
"""

from __future__ import annotations

import sys
import threading
import time
import types
import warnings

import numpy as np

from .. import _validate as V
from .._blas import one_blas_thread
from .._kernel import LANES
from .._kernel_lanes import run_groups
from .._kernel_single import run_single
from .._kernel_support import engine_is_compiled, flops_per_step, nonzeros, prepare
from ..bridges.base import BeamBridge
from ..results import SimulationResult
from ..road import RoadProfile
from .preparation import (  # noqa: F401 - moved there
                          MAX_BRIDGE_OMEGA_DT, MAX_VEHICLE_OMEGA_DT, _PREPARED,
                          _PREPARED_BY_ID, _PREPARED_LOCK, _PREPARED_MAX, _Prepared,
                          _as_systems, _bridge_dt_limit, _check_time_step, _initial_state,
                          _is_value, _lane_profiles, _prepare, _prepared, _set_by_dampers,
                          _stack, _stack_one, _uniform_profile, _vehicle_dt_limit,
                          _vehicle_eigenvalues, largest_time_step, required_profile_range)
from .wheel_paths import (  # noqa: F401 - moved there
                          _BASIS_TABLES_MAX_BYTES, _TABLES, _TABLES_LOCK, _TABLES_MAX,
                          _TABLES_MAX_BYTES, _bridge_tables, _compute_bridge_tables,
                          _check_clearance, _geometries, _lane_weights, _line_basis,
                          _on_deck, _vehicle_positions, _wheel_path, _wheels_at)
from .results import (  # noqa: F401 - moved there
                      _REFINE, _check_finite, _check_static, _static_basis, _static_extremes,
                      _static_extremes_basis)
from . import preparation, results, wheel_paths  # the parts, for _Package

__all__ = ["simulate", "DEFAULT_DT", "DEFAULT_APPROACH_LENGTH", "MAX_BRIDGE_OMEGA_DT",
           "MAX_VEHICLE_OMEGA_DT", "MAX_STEPS", "MAX_HISTORY_BYTES", "ROAD_SPEED_RANGE",
           "MODAL_METHODS", "SpeedWarning", "required_profile_range", "largest_time_step",
           "engine_is_compiled", "warm_up", "MAX_TABLE_BYTES"]

#: Default time step [s] [P: "the time step used is 0.001 sec"].
DEFAULT_DT = 0.001
#: Default approach length before the left support [m] [A]: 50 m (164 ft) lets the start
#: transient of the paper's trucks decay over about 2 s at highway speed (docs/model.md §6.3).
DEFAULT_APPROACH_LENGTH = 50.0
#: Most time steps one crossing may take [-] (2,000 s at the paper's dt): beyond it the run is
#: refused before anything is allocated (a creeping speed or a very long approach).
MAX_STEPS = 2_000_000
#: Most memory the time histories of one call may take [bytes]; ``history=False`` needs none.
MAX_HISTORY_BYTES = 2 * 1024**3
#: Most bytes the mode tables of one call may take [B], checked before they are built.
MAX_TABLE_BYTES = 2 * 1024**3
#: Speeds of road traffic [m/s]: a truck outside 0.1-45 m/s (0.2-100 mph) gets a SpeedWarning.
ROAD_SPEED_RANGE = (0.1, 45.0)
#: How the bridge responses are formed from the modes.
MODAL_METHODS = ("acceleration", "displacement")
#: Crossing-steps per compiled call: about 0.2 s of work, so Ctrl-C is seen promptly.
_CHUNK_WORK = 400_000
#: Batches of at most this many crossings run one crossing per group, in the kernel's scalar
#: loop (_kernel.run_single); larger ones in lock-step lanes (_kernel.run_groups, LANES).
_SCALAR_BATCH = 4


class SpeedWarning(UserWarning):
    """A truck speed outside the range of road traffic (:data:`ROAD_SPEED_RANGE`)."""


def _lane_groups(gidx, lanes, key=None):
    """Crossings in lock-step groups of ``lanes`` sharing one geometry.

    Returns ``(src, dst, geo)``: the crossing each lane computes ``(G, lanes)`` (a short group
    is padded with copies of its last crossing), the row its outputs go to (``B``, a scratch
    row, for padding) and each group's geometry. ``key`` (one integer per crossing, the same
    for crossings of one geometry only) groups finer, e.g. by the lateral basis columns the
    crossings weigh, so that a group combines fewer of them; results do not depend on it.
    """
    B = gidx.size
    if lanes == 1:
        # a group per crossing, by geometry then crossing: what the loop below gives
        order = np.argsort(gidx, kind="stable").astype(np.int64)
        return order.reshape(B, 1), order.reshape(B, 1).copy(), gidx[order].astype(np.int64)
    src, dst, geo = [], [], []
    key = gidx if key is None else key
    for g in np.unique(key):
        members = np.flatnonzero(key == g)
        n_grp = -(-members.size // lanes)
        pad = n_grp * lanes - members.size
        src.append(np.concatenate([members, np.full(pad, members[-1])]).reshape(n_grp, lanes))
        dst.append(np.concatenate([members, np.full(pad, B)]).reshape(n_grp, lanes))
        geo.append(np.full(n_grp, gidx[members[0]]))
    return (np.concatenate(src).astype(np.int64), np.concatenate(dst).astype(np.int64),
            np.concatenate(geo).astype(np.int64))


def _lanes_last(a, src):
    """Rows ``src (G, L)`` of a per-crossing array ``(B, ...)`` as ``(G, ..., L)``, C-ordered."""
    return np.ascontiguousarray(np.moveaxis(a[src], 1, -1), dtype=a.dtype)


def _f64(a):
    """Float64, C-ordered and writeable: the one array type the compiled loop is built for."""
    return np.require(a, np.float64, ["C", "W"])


def _table_arg(a, dtype=np.float64):
    """A table as the loop takes it: ``dtype``, C-ordered and read-only - a view of ``a`` when it
    is that already (a remembered bridge table, a RoadProfile's elevations), so nothing is
    copied. The loop only reads its tables, and numba refuses to compile a write to a read-only
    array; taking every table read-only keeps one compiled signature."""
    v = np.require(a, dtype, ["C"]).view()
    v.flags.writeable = False
    return v


#: What the compiled loop did in this process, for ``dlfkit bench``: wall time in the loop
#: [s], crossing-steps of real crossings [-] and their estimated floating-point operations [-].
ENGINE_STATS = {"seconds": 0.0, "crossing_steps": 0, "flops": 0.0}

_PROPAGATORS: dict = {}


def _propagators(bridge, dt):
    """``bridge.modal_propagators(dt)``, remembered for the last few bridges (an expm per mode
    costs more than a whole crossing's set-up otherwise)."""
    key = (bridge.angular_frequencies.tobytes(), np.asarray(bridge.damping_ratios).tobytes(),
           float(dt))
    E = _PROPAGATORS.get(key)
    if E is None:
        if len(_PROPAGATORS) > 64:
            _PROPAGATORS.clear()
        E = _PROPAGATORS[key] = _f64(np.array(bridge.modal_propagators(dt), dtype=float))
    return E.copy()


_POOL = None


def _pool(threads):
    """The worker threads that run lane groups side by side (the loop releases the GIL)."""
    global _POOL
    if _POOL is None or _POOL._max_workers < threads:
        from concurrent.futures import ThreadPoolExecutor
        if _POOL is not None:
            _POOL.shutdown(wait=False)
        _POOL = ThreadPoolExecutor(max_workers=threads, thread_name_prefix="dlfkit-engine")
    return _POOL


def _threads() -> int:
    import numba
    return max(1, int(numba.get_num_threads()))


def _run_chunk(kernel, n_groups, threads, args, step0, step1):
    """One chunk of steps of every group, the groups cut in contiguous shares per thread."""
    if threads <= 1 or n_groups <= 1:
        kernel(0, n_groups, *args[0], step0, step1, *args[1])
        return
    cuts = np.linspace(0, n_groups, min(threads, n_groups) + 1).round().astype(int)
    futures = [_pool(threads).submit(kernel, int(a), int(b), *args[0], step0, step1, *args[1])
               for a, b in zip(cuts[:-1], cuts[1:])]
    try:
        for f in futures:
            f.result()
    except KeyboardInterrupt:
        for f in futures:          # let the running shares end before the state is dropped
            f.cancel()
        from concurrent.futures import wait
        wait(futures)
        raise


def warm_up(batch: bool = False, background: bool = False):
    """Compile (or load from numba's cache) the engine now, with a tiny crossing.

    Interfaces call it behind a "compiling the engine once..." message when
    :func:`engine_is_compiled` is False, so that the first real crossing starts at once.

    Parameters
    ----------
    batch : bool
        Prepare the lanes loop (batches of more than a few crossings, Monte Carlo)
        instead of the scalar one (single crossings).
    background : bool
        Do it on a daemon thread and return at once (e.g. the lanes loop while a
        student looks at the first single crossing); a crossing that needs it meanwhile waits
        for the compilation instead of starting another.

    Returns
    -------
    float or threading.Thread
        Wall time it took [s], or the thread doing it when ``background``.
    """
    if background:
        import threading
        th = threading.Thread(target=warm_up, args=(batch,), name="dlfkit-warm-up", daemon=True)
        th.start()
        return th
    from ..bridges import Bridge
    from ..vehicles import paper_truck
    t0 = time.perf_counter()
    n = _SCALAR_BATCH + 1 if batch else 1
    simulate([paper_truck("S2", 150e3)] * n, Bridge.paper_example(), 24.6, approach_length=0.0,
             history=False, dt=0.002)
    return time.perf_counter() - t0
_REFINE.flags.writeable = False


@one_blas_thread
def simulate(vehicle, bridge: BeamBridge, speed, profile: RoadProfile | None = None, *,
             responses=None, approach_length=DEFAULT_APPROACH_LENGTH, dt=DEFAULT_DT,
             free_vibration=0.0, lift_off: bool = True, history: bool = True,
             modal_method: str = "acceleration", lateral_position=None,
             direction=None) -> SimulationResult:
    """Simulate vehicles crossing a bridge over a road profile; return the DLFs and histories.

    Parameters
    ----------
    vehicle : vehicle model or sequence of them
        A :mod:`dlfkit.vehicles` model (``MovingForce``, ``SprungMass``, ``RigidTruck``,
        ``TractorTrailer``, or a :func:`~dlfkit.vehicles.paper_truck`), or a sequence of models
        of one kind for a batch.
    bridge : BeamBridge
        The bridge: :class:`dlfkit.Bridge` (simple span) or any :mod:`dlfkit.bridges` model.
    speed : float
        Vehicle speed [m/s], > 0 (55 mph = 24.6 m/s).
    profile : RoadProfile or sequence of RoadProfile, optional
        Road elevation [m] against x [m] from the left end of the deck, one or several
        profiles (a batch); it must cover every axle's path (:func:`required_profile_range`).
        None means a smooth road. For a :class:`~dlfkit.vehicles.Convoy` whose vehicles use
        several lanes, one RoadProfile per lane (each of 1 or B profiles).
    responses : Response or sequence of Response, optional
        What to compute (:mod:`dlfkit.responses`: ``Deflection(x)``, ``Moment(x)``,
        ``Shear(x, side)``, ``Reaction(i)``). Default the paper's: the deflection at the middle
        of the first span. ``result.dlf`` is the first one's.
    approach_length : float
        Distance of the front axle before the left end at the start [m], >= 0.
        Default 50 m [A].
    dt : float
        Time step [s], > 0. Default 0.001 s [P].
    free_vibration : float
        Time simulated after the last axle leaves the deck [s], >= 0. Default 0.
    lift_off : bool
        If True (default) a contact force never becomes tensile; False gives the linear model
        (tension allowed), for benchmarks.
    history : bool
        Keep full time histories (default). False keeps only extremes and lift-off data, with
        memory independent of the run length - for large Monte Carlo batches.
    modal_method : {"acceleration", "displacement"}
        Responses by the mode-acceleration method (default: exact static part plus the modal
        dynamic correction, converges fast for moments and shears) or by plain modal
        superposition ``sum_n r_n z_n`` (the textbook series, for comparisons).
    lateral_position : float, sequence of float or array, optional
        On a bridge with girders (:class:`~dlfkit.bridges.Grillage`): the vehicle's centre
        line across the deck [m from the bridge axis, girder 0 on the negative side]; for a
        :class:`~dlfkit.vehicles.Convoy`, one per vehicle. Each axle's load is shared equally
        by its two wheels ``track_width`` apart (one wheel line for a track width of 0; a 3-D
        truck's sides on their own lines), every wheel on the roadway. Default 0: centred (the
        paper's assumption); a convoy whose vehicles use several lanes, each centred in its
        lane. Vehicles in different lanes must keep their wheels at least 4 ft apart
        (:data:`~dlfkit.bridges.grillage.TRUCK_GAP`). A beam has no width: give None.
        **One position per crossing** of a batch: an array of shape
        ``(B, n_vehicles)`` (for single vehicles also ``(B,)`` with ``B > 1``); the batch then
        runs on the deck's girder-line tables, shared by every position (lateral wander at
        about the cost of a fixed position), each crossing within a few ulp of a run at its
        own position (and its wheels checked as that run's: on the roadway, 4 ft between
        vehicles abreast); ``result.lateral_position`` is then one tuple per crossing.
    direction : {1, -1} or sequence of them, optional
        The way each vehicle crosses: +1 (default) from the left end to the right, -1 from
        the right end to the left; for a :class:`~dlfkit.vehicles.Convoy`, one per vehicle
        (all at ``speed``, opposing traffic included). A vehicle going -1 runs the same motion
        in its own travelled coordinate ``s`` (its front axle ``approach_length`` before the
        right end at the start), at ``x = L - s`` on the deck, on its lane's profile read from
        the right end: give each lane's profile in the deck's ``x`` as always (one lane, one
        direction). ``result.front_axle_position`` is in the travelled coordinate. Not with
        lateral positions per crossing, nor with 3-D trucks on wheel tracks.

    Returns
    -------
    SimulationResult
        With ``dlf``, ``responses`` (one entry per response: ``name``, ``dynamic``, ``static``,
        ``dlf``), ``t``, ``midspan_deflection``, ``contact_force`` and more.

    Notes
    -----
    A batch is the broadcast of the vehicles (1 or B) against the profiles (1 or B); the speed,
    bridge and time grid are shared.
    """
    if not isinstance(bridge, BeamBridge):
        raise TypeError(f"bridge must be a dlfkit bridge (dlfkit.Bridge or a dlfkit.bridges "
                        f"model), got {type(bridge).__name__}")
    speed = V.positive("speed", speed, "m/s")
    dt = V.positive("dt", dt, "s")
    approach_length = V.nonnegative("approach_length", approach_length, "m")
    free_vibration = V.nonnegative("free_vibration", free_vibration, "s")
    lift_off = _flag("lift_off", lift_off)
    history = _flag("history", history)
    if modal_method not in MODAL_METHODS:
        raise ValueError(f"modal_method must be one of {MODAL_METHODS}, got {modal_method!r}")
    resp = bridge.check_responses(responses)
    n_asked = len(resp)
    # issue #25: the section of every response asked of all girders runs too (hidden), so
    # distribution() gives the section's own DLF, not a ratio of sums of girder extremes
    resp = resp + _hidden_sections(bridge, resp)
    prepared, vehicle_of, where = _as_systems(vehicle)
    systems = [p.system for p in prepared]
    if callable(getattr(profile, "check_vehicle", None)):     # tracks with their offsets
        profile.check_vehicle(systems[0])
    plan = bridge
    bridge, lateral, lat_w = _wheel_path(bridge, lateral_position, systems, where)
    directions = _directions(direction, systems[0])
    if directions is not None:
        bridge, profile = _directed(bridge, plan, profile, directions, systems[0], lat_w)
    _check_time_step(dt, bridge, prepared, where)
    st = _stack(prepared)
    if any(s.n_dof for s in systems) and not (ROAD_SPEED_RANGE[0] <= speed <= ROAD_SPEED_RANGE[1]):
        warnings.warn(f"speed={speed:g} m/s ({speed / 0.44704:.3g} mph) is outside the range of "
                      f"road traffic, {ROAD_SPEED_RANGE[0]:g}-{ROAD_SPEED_RANGE[1]:g} m/s",
                      SpeedWarning, stacklevel=2)

    length = float(st["offs"].max())
    L = bridge.length
    duration = (approach_length + L + length) / speed + free_vibration
    n_steps = int(np.ceil(duration / dt - 1e-9))
    if n_steps > MAX_STEPS:
        raise ValueError(f"this crossing needs {n_steps:,} time steps (speed={speed:g} m/s, "
                         f"approach_length={approach_length:g} m, free_vibration="
                         f"{free_vibration:g} s, dt={dt:g} s); at most {MAX_STEPS:,} are run: "
                         "raise the speed or dt, or shorten the approach / free vibration")
    lo, hi = required_profile_range(length, L, speed, approach_length, free_vibration)
    lanes = st["lane"][0]
    n_lanes = int(lanes.max()) + 1
    elev, px0, pdx, first_row, lane_rows = _lane_profiles(profile, n_lanes, lo, hi)
    nv, npf = vehicle_of.size, int(lane_rows.max())
    if nv != 1 and npf != 1 and nv != npf:
        raise ValueError(f"a batch pairs vehicles with profiles: got {nv} vehicles and {npf} "
                         "profiles (give 1 of either, or as many of both)")
    B = max(nv, npf)
    if lat_w is not None and lat_w.shape[0] != B:
        raise ValueError(f"lateral_position: one row per crossing needs {B} rows (the batch's "
                         f"crossings), got {lat_w.shape[0]}")
    n, nc, nl, nr = st["AK"].shape[1], st["W"].shape[1], st["fc"].shape[1], len(resp)
    nt = n_steps + 1
    if history and B * nt * (nr + nc + n + nl) * 8 > MAX_HISTORY_BYTES:
        raise ValueError(f"the time histories of {B} crossing(s) x {nt:,} steps would take "
                         f"{B * nt * (nr + nc + n + nl) * 8 / 1024**3:.1f} GiB (limit "
                         f"{MAX_HISTORY_BYTES / 1024**3:.0f} GiB); pass history=False to keep "
                         "only the extremes, or run fewer crossings per call")
    vidx = vehicle_of[np.arange(B) % nv].astype(np.int64)        # sample -> distinct vehicle
    # the profile under each contact of each crossing: its lane's row for this sample
    sample = np.arange(B)[:, None] % lane_rows[lanes][None, :]
    pidx = np.ascontiguousarray(first_row[lanes][None, :] + sample, dtype=np.int64)

    x_front0 = -approach_length
    geoms, g_of_vehicle = _geometries(st["offs"])
    own = None
    if lat_w is not None and B > 1 and np.unique(g_of_vehicle[vidx]).size == B:
        # every crossing its own axle geometry (events with gaps of their own): girder-line
        # tables would serve one crossing each, at several columns apiece. Each crossing gets
        # the tables of its own wheel paths instead, as a run at its position (the same
        # numbers), all in one call of the scalar loop
        own = [plan.wheel_path(systems[0].wheels_at(row)) for row in lateral]
        lat_w = None
        geoms, g_of_vehicle = np.ascontiguousarray(st["offs"][vidx]), None
    # issue #19: size the mode tables (shapes and slopes at every half-step and contact, each
    # briefly held twice) before building them: a 200-mode beam would ask for tens of GB
    n_basis = 1 if lat_w is None else lat_w.shape[-1]
    table_bytes = 32.0 * geoms.shape[0] * (2 * n_steps + 1) * geoms.shape[1] * bridge.n_modes \
        * n_basis
    if table_bytes > MAX_TABLE_BYTES:
        # crossings at positions of their own share the girder-line tables of their geometry
        # only: many geometries (events with gaps of their own) multiply them
        many = "" if lat_w is None or geoms.shape[0] == 1 else (
            f"; these {B} crossings have {geoms.shape[0]} axle geometries, each with "
            f"{n_basis} girder-line table columns: run fewer geometries per call (e.g. one "
            "call per geometry), or each crossing alone at its position")
        raise ValueError(f"the mode tables of this crossing ({bridge.n_modes} modes x "
                         f"{geoms.shape[1]} contacts x {2 * n_steps + 1:,} half-steps) would take "
                         f"{table_bytes / 1024**3:,.1f} GiB (limit MAX_TABLE_BYTES "
                         f"{MAX_TABLE_BYTES / 1024**3:g} GiB): keep fewer modes, raise dt or "
                         f"the speed, or shorten the approach" + many)
    t = np.arange(nt) * dt
    front = x_front0 + speed * t
    if own is not None:
        parts = [_bridge_tables(wp, resp, geoms[b:b + 1], x_front0, speed, dt, n_steps,
                                modal_method) for b, wp in enumerate(own)]
        phi, vphi, infl_k, infl = (np.concatenate([q[i] for q in parts]) for i in range(4))
        coef, corr = parts[0][4], parts[0][5]
        deck = np.concatenate([q[6] for q in parts])
        phi, vphi, infl_k = phi[:, :, :, None, :], vphi[:, :, :, None, :], infl_k[:, :, :, None, :]
        W_b = st["W"][vidx]
        static = np.einsum("vtkr,vk->vtr", infl, W_b)
        static_ext = np.concatenate([
            _static_extremes(wp, resp, geoms[b:b + 1], W_b[b:b + 1], front, static[b:b + 1])
            for b, wp in enumerate(own)])
        _check_static(static_ext, resp, speed, dt, L)
    else:
        phi, vphi, infl_k, infl, coef, corr, deck = _bridge_tables(
            bridge, resp, geoms, x_front0, speed, dt, n_steps, modal_method)
    if lat_w is None and own is None:
        # one wheel path for the whole batch: the tables as the loop takes them, with a lateral
        # basis of one column of weight 1 (the same numbers)
        phi, vphi, infl_k = phi[:, :, :, None, :], vphi[:, :, :, None, :], infl_k[:, :, :, None, :]
        # Static responses under the static loads at the same positions, exact; checked before
        # the run: a response that the loads never strain (a deflection at a support) has no DLF.
        static = np.einsum("gtkr,vk->vtr", infl, st["W"]) if geoms.shape[0] == 1 else \
            np.einsum("vtkr,vk->vtr", infl[g_of_vehicle], st["W"])
        static_ext = _static_extremes(bridge, resp, st["offs"], st["W"], front, static)
        _check_static(static_ext, resp, speed, dt, L)
    q0 = _initial_state(st, elev, px0, pdx, vidx, pidx, x_front0)
    nm = bridge.n_modes
    gidx = np.arange(B, dtype=np.int64) if own is not None else g_of_vehicle[vidx]
    threads = _threads()
    # lanes per group: 1 (the scalar loop) for a few crossings, else enough for every
    # thread to get a group, at most LANES. Results do not depend on it. Crossings at lateral
    # positions of their own always run the lanes loop (the scalar one has one wheel path).
    scalar = (B <= _SCALAR_BATCH and lat_w is None) or own is not None
    lanes = 1 if scalar else int(min(LANES, -(-B // threads)))
    key = None
    if lat_w is not None:
        # lanes of a group that weigh the same basis columns combine only those
        _, pattern = np.unique((lat_w != 0.0).reshape(B, -1), axis=0, return_inverse=True)
        key = gidx * (int(pattern.max()) + 1) + pattern.ravel()
    src, dst, ggeo = _lane_groups(gidx, lanes, key)
    G = src.shape[0]
    lw, jz = _lane_weights(lat_w, src, nc)
    vs = vidx[src]                                                   # (G, L) distinct vehicle
    if lanes == 1:
        # one lane: (G, ...) -> (G, ..., 1) is a new axis, no reordering (the same values)
        to_lanes = lambda a: _f64(a[vs[:, 0]][..., None])
    else:
        to_lanes = lambda a: _f64(np.moveaxis(a[vs], 1, -1))
    lanes_of = lambda name: to_lanes(st[name])
    state = (_f64(np.moveaxis(q0[src], 1, -1)), np.zeros((G, n, lanes)),
             np.zeros((G, nm, lanes)), np.zeros((G, nm, lanes)), lanes_of("h0"),
             np.full((G, nr, lanes), -np.inf), np.full((G, nr, lanes), np.inf),
             np.full((G, nc, lanes), -1, np.int64), np.full((G, nc, lanes), np.inf),
             np.full((G, nr, lanes), -1.0), np.zeros((G, nr, lanes)),
             np.zeros((G, nr, lanes), np.int64))
    rec = nt if history else 1
    # one scratch row (index B) takes the outputs of padding lanes
    hist = (np.zeros((B + 1, rec, nr)), np.zeros((B + 1, rec, nc)), np.zeros((B + 1, rec, n)),
            np.zeros((B + 1, rec, nl)))
    ibeta = 1.0 / np.where(st["beta"] > 0, st["beta"], np.inf)
    veh = (lanes_of("AK"), lanes_of("AC"), lanes_of("Gc"), lanes_of("Gl"), lanes_of("Cc"),
           lanes_of("kt"), lanes_of("ct"), lanes_of("W"), lanes_of("Lm"), lanes_of("fc"),
           to_lanes(ibeta),
           np.ascontiguousarray(np.moveaxis(pidx[src], 1, -1), dtype=np.int64))
    veh = veh + (nonzeros(veh[0], veh[1], veh[4], veh[2], veh[8], veh[3]),)
    road = (_table_arg(elev), _f64(px0), _f64(1.0 / pdx))
    brg = (_table_arg(phi), _table_arg(vphi), _table_arg(deck, np.int64), _table_arg(infl_k),
           _f64(lw[..., 0] if scalar else lw), np.ascontiguousarray(jz, dtype=np.int64),
           _f64(coef), _f64(corr),
           _f64(1.0 / bridge.modal_masses), _propagators(bridge, dt), _propagators(bridge, dt / 2))
    need_dphi = bool(np.any(st["ct"] > 0))
    # the scalar loop takes the per-lane arrays without their lane axis of 1 (views)
    lane = (lambda a: a[..., 0]) if scalar else (lambda a: a)
    args = ((lane(src), lane(dst), ggeo, _f64(geoms)) + tuple(lane(a) for a in veh[:-1])
            + veh[-1:] + road + brg + tuple(lane(a) for a in state) + hist,
            (float(x_front0), float(speed), float(dt)),
            (int(n_steps), lift_off, need_dphi, history))
    chunk = max(1, _CHUNK_WORK // B)
    tail = args[1]
    kernel = run_single if scalar else run_groups
    prepare(kernel, (0, G) + args[0] + tail + (0, 1) + args[2])
    t_loop = time.perf_counter()
    for step0 in range(0, nt, chunk):
        _run_chunk(kernel, G, threads, (args[0] + tail, args[2]), step0, min(step0 + chunk, nt))
    ENGINE_STATS["seconds"] += time.perf_counter() - t_loop
    ENGINE_STATS["crossing_steps"] += B * nt
    counts = veh[-1][:, :, 0].sum(axis=0).tolist()                  # terms per row, all groups
    rows = np.cumsum([0, n, nc, nc, nl, nl]).tolist()
    nnz = tuple(sum(counts[a:b]) / G for a, b in zip(rows[:-1], rows[1:]))
    # quiet steps (the approach, no axle on the deck yet) skip the modal sums
    first_on = np.where(deck.any(axis=1), deck.argmax(axis=1), deck.shape[1])[gidx]
    n_quiet = float(np.minimum(first_on // 2, nt).sum())
    n_active = float(jz[:, :, 0].mean())
    full = flops_per_step(n, nm, nc, nl, nr, need_dphi, nnz, n_basis=n_active)
    ENGINE_STATS["flops"] += (float(B * nt) - n_quiet) * full + n_quiet * flops_per_step(
        n, nm, nc, nl, nr, need_dphi, nnz, quiet=True, n_basis=n_active)

    real = dst.ravel() < B
    order = dst.ravel()[real]
    in_order = lanes == 1 and bool(np.all(order == np.arange(B)))

    def back(a):
        if in_order:                        # group g is crossing g: drop the lane axis
            return a[..., 0]
        flat = np.moveaxis(a, -1, 1).reshape((G * lanes,) + a.shape[1:-1])[real]
        res = np.empty_like(flat)
        res[order] = flat
        return res

    rmax, rmin, lift, minp, s_abs, s_val, s_idx = (back(a) for a in state[5:])
    r_hist, pout, qout, hout = (a[:B] for a in hist)
    if lat_w is not None:
        # every crossing its own wheel paths: its static curve's extreme came from the loop
        offs_b, W_b = st["offs"][vidx], st["W"][vidx]
        static_ext = _static_extremes_basis(bridge, resp, offs_b, W_b, lat_w, front, s_abs,
                                            s_val, s_idx)
        _check_static(static_ext, resp, speed, dt, L)
        static = _static_basis(infl, g_of_vehicle[vidx], W_b, lat_w) if history else None
        vrow = np.arange(B)
    else:
        vrow = vidx if own is None else np.arange(B)
    _check_finite(rmax, rmin, minp, static_ext, qout if history else None)
    k = n_asked                           # the responses asked; the hidden sections after them
    return SimulationResult(
        t=t, front_axle_position=front, axle_offsets=st["offs"][vidx],
        response_specs=resp[:k],
        response_dynamic_all=r_hist[..., :k] if history else None,
        response_static_all=static[vrow][..., :k] if history else None,
        response_max=rmax[:, :k], response_min=rmin[:, :k],
        response_static_extreme=static_ext[vrow][:, :k],
        section_specs=resp[k:], section_max=rmax[:, k:], section_min=rmin[:, k:],
        section_static_extreme=static_ext[vrow][:, k:],
        contact_force_all=pout if history else None,
        vehicle_displacement_all=qout if history else None,
        leaf_friction_force_all=hout if history else None,
        lift_off_time=np.where(lift >= 0, lift * dt, np.nan), min_contact_force=minp,
        static_loads=st["W"][vidx], dof_names=systems[0].dof_names, kind=systems[0].kind,
        speed=speed, dt=dt, approach_length=approach_length, free_vibration=free_vibration,
        n_modes=bridge.n_modes, span=L, modal_method=modal_method,
        contact_vehicle=np.array(systems[0].contact_vehicle), lateral_position=lateral,
        n_girders=getattr(plan, "n_girders", None))


def _directions(direction, system):
    """Each vehicle's direction (+1/-1) as an int array, or None when all go +1."""
    if direction is None:
        return None
    nv = system.n_vehicles
    try:
        d = np.asarray(direction, dtype=float).ravel()
    except (TypeError, ValueError):
        d = np.zeros(0)                     # named below
    if d.size == 1 and nv > 1:
        d = np.repeat(d, nv)
    if d.size != nv or not np.all(np.isin(d, (1.0, -1.0))):
        raise ValueError(f"direction must be +1 or -1, or one of them per vehicle of the convoy "
                         f"({nv}), got {direction!r}")
    d = d.astype(np.int64)
    return None if np.all(d == 1) else d


def _directed(bridge, plan, profile, directions, system, lat_w):
    """The deck under contacts of either direction (:class:`DirectedPath`) and each lane's
    profile as its vehicles meet it (read from the right end for direction -1)."""
    from ..bridges.directions import DirectedPath
    from .preparation import _mirrored_profile
    if lat_w is not None:
        raise ValueError("direction: vehicles crossing from the right end need one lateral "
                         "position for the batch, not one per crossing")
    contact = np.asarray(system.contact_vehicle, np.int64)
    back = directions[contact] < 0
    if callable(getattr(profile, "check_vehicle", None)) or \
            np.any(np.asarray(system.contact_lateral)[back] != 0.0):
        # a 3-D truck's sides would swap (its left is the deck's right going that way)
        raise ValueError("direction: 3-D trucks on wheel tracks cross from the left end only "
                         "(direction=1); give planar trucks for traffic in direction -1")
    by_lane = {}
    for v, lane in enumerate(np.asarray(system.vehicle_lane, np.int64).tolist()):
        if by_lane.setdefault(lane, directions[v]) != directions[v]:
            raise ValueError(f"direction: lane {lane} holds vehicles of both directions; a "
                             "lane's vehicles cross one way (give each direction its own lane)")
    if profile is not None:
        # the profiles are the contacts' lanes' (a planar truck's contacts: its lane's)
        lanes = np.asarray(system.contact_lane, np.int64)
        by_lane = {int(c): int(directions[v]) for c, v in zip(lanes, contact)}
        n_lanes = int(lanes.max()) + 1
        per = list(profile) if isinstance(profile, (list, tuple)) else [profile] * n_lanes
        if len(per) == n_lanes:             # else _lane_profiles names the mismatch
            profile = [_mirrored_profile(p, plan.length) if by_lane.get(i, 1) < 0 else p
                       for i, p in enumerate(per)]
    return DirectedPath(bridge, tuple(directions[contact].tolist())), profile


def _hidden_sections(bridge, resp) -> tuple:
    """The cross-sections (``girder=None``) of responses asked of every girder of a bridge with
    girders and not asked themselves, in order of first appearance."""
    import dataclasses
    ng = getattr(bridge, "n_girders", None)
    if ng is None:
        return ()
    groups = {}
    for spec in resp:
        if spec.girder is not None:
            groups.setdefault(dataclasses.replace(spec, girder=None), set()).add(spec.girder)
    return tuple(key for key, members in groups.items()
                 if members == set(range(ng)) and key not in resp)


def _flag(name, value) -> bool:
    """A real boolean (``lift_off='no'`` or ``None`` must not mean anything)."""
    if isinstance(value, (bool, np.bool_)):
        return bool(value)
    raise TypeError(f"{name} must be True or False, got {value!r}")


class _Package(types.ModuleType):
    """The package's module type: a name set here (a test's monkeypatch of ``_TABLES`` or
    ``_on_deck``) is set too in the part that uses it, as when this was one module."""

    def __setattr__(self, name, value):
        super().__setattr__(name, value)
        for part in (preparation, wheel_paths, results):
            if name in vars(part):
                setattr(part, name, value)


sys.modules[__name__].__class__ = _Package
