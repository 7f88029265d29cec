"""The bridge as the loop sees it under the wheels: a grillage's wheel paths (one lateral
position, or each crossing its own on the girder-line basis), the axle geometries and the mode
and influence tables at every position the time grid visits (see :mod:`dlfkit.simulation`)."""

from __future__ import annotations

import threading

import numpy as np

from .. import _validate as V
from .preparation import _is_value

__all__ = []


def _geometries(offs):
    """Distinct axle-offset rows (geometry) and each vehicle's index among them."""
    keys, gidx, rows = {}, [], []
    for row in offs:
        key = tuple(row.tolist())
        if key not in keys:
            keys[key] = len(rows)
            rows.append(row)
        gidx.append(keys[key])
    return np.array(rows), np.asarray(gidx, np.int64)


#: Bridge tables of the last few crossings (see _bridge_tables), oldest first.
_TABLES: dict = {}
_TABLES_MAX = 4
#: Largest tables remembered [bytes] (a large batch of geometries is not).
_TABLES_MAX_BYTES = 16 * 1024**2
_TABLES_LOCK = threading.Lock()
#: Largest girder-line basis tables remembered [bytes] (they serve every lateral position: the
#: wander of a Monte Carlo run, the events of a lifetime simulation), one set at a time.
_BASIS_TABLES_MAX_BYTES = 320 * 1024**2


#: Tables of wheel paths keyed by the step the front axle moves, not by speed and time step
#: (:func:`_step_tables`): the lifetime runs' trucks of one layout at many speeds share them.
_STEP_TABLES: dict = {}
_STEP_TABLES_MAX = 12
#: Largest step-table set remembered, and all of them together [bytes]: a 3-D T5's six
#: contacts' tables (~20 MiB) must fit, or every 3-D crossing rebuilds them (issue 27:
#: 2.8x the planar crossing instead of 1.4x, docs/speed.md).
_STEP_TABLES_MAX_BYTES = 64 * 1024**2
_STEP_TABLES_TOTAL_BYTES = 256 * 1024**2


def _step_tables(bridge, responses, geoms, x_front0, speed, dt, n_steps, method):
    """The tables of a deck whose slopes scale by the speed last (``WheelPath``, ``LineBasis``),
    remembered by the positions they visit: ``x_front0 + k speed dt / 2``. Only the slopes'
    table depends on the speed, as ``speed * slope``: it is that product of the remembered
    unscaled slopes, the same bits as the deck's own ``dphi *= speed``."""
    step = speed * (0.5 * dt)
    # past the step where every axle has left the deck the tables are zero (a deck field is
    # zero off the deck): they are computed and remembered up to there, so crossings that
    # ring down for times of their own share them, and padded with zeros after
    n_on = _steps_on_deck(bridge.length, geoms, x_front0, step)
    if n_on > n_steps + 2:              # a crossing cut short: its own tables
        n_on = int(n_steps)
    key = (bridge, tuple(responses), geoms.shape, geoms.tobytes(), float(x_front0),
           float(step), n_on, method)
    try:
        with _TABLES_LOCK:
            hit = _STEP_TABLES.pop(key, None)
            if hit is not None:                 # the most recently used last
                _STEP_TABLES[key] = hit
    except TypeError:
        hit, key = None, None
    if hit is None:
        # speed 1 and time step 2 step: the same positions (exact), slopes unscaled
        hit = _compute_bridge_tables(bridge, responses, geoms, x_front0, 1.0, 2.0 * step,
                                     n_on, method)
        hit = hit + (_live_rows(hit[1]),)
        size = sum(a.nbytes for a in hit)
        if key is not None and size <= _STEP_TABLES_MAX_BYTES:
            for a in hit:
                a.flags.writeable = False
            with _TABLES_LOCK:
                held = sum(sum(a.nbytes for a in v) for v in _STEP_TABLES.values())
                while _STEP_TABLES and (len(_STEP_TABLES) >= _STEP_TABLES_MAX
                                        or held + size > _STEP_TABLES_TOTAL_BYTES):
                    old = _STEP_TABLES.pop(next(iter(_STEP_TABLES)))
                    held -= sum(a.nbytes for a in old)
                _STEP_TABLES[key] = hit
    if n_on != n_steps:
        hit = _padded(hit, n_steps) if n_on < n_steps else _cut(hit, n_steps)
    phi, dphi, live = hit[0], hit[1], hit[-1]
    if speed == 1.0:
        vphi = dphi
    else:
        # only the rows with a nonzero slope are scaled (the others stay zero): the same bits
        # as dphi * speed, a fraction of the work when most half-steps are on the approach
        vphi = np.zeros(dphi.shape)          # calloc: the rows left zero cost no writes
        flat, rows = vphi.reshape(-1, *dphi.shape[2:]), dphi.reshape(-1, *dphi.shape[2:])
        flat[live] = rows[live] * speed
    vphi.flags.writeable = False
    return (phi, vphi) + tuple(hit[2:-1])


def _steps_on_deck(length, geoms, x_front0, step) -> int:
    """The whole steps of a crossing up to one past the last with an axle on the deck: the
    front axle at ``x_front0 + 2 k step``. The tables of every crossing of these axles,
    however long it runs, are these padded with zeros or cut."""
    reach = float(np.max(geoms)) if geoms.size else 0.0
    past = int(np.ceil((float(length) + reach - float(x_front0)) / (2.0 * step))) + 1
    return max(past, 1)


def _cut(tables, n_steps):
    """Tables of more steps cut to ``n_steps``: the rows the crossing's time grid visits."""
    phi, dphi, infl_k, infl, coef, corr, deck, live = tables
    half, full = 2 * n_steps + 1, n_steps + 1
    G, h0 = dphi.shape[:2]
    live = live[live % h0 < half]
    live = (live // h0) * half + live % h0
    cut = lambda a, n: np.ascontiguousarray(a[:, :n])       # noqa: E731 - one-liner
    return (cut(phi, half), cut(dphi, half), cut(infl_k, full), cut(infl, full), coef, corr,
            cut(deck, half), live)


def _padded(tables, n_steps):
    """Tables of fewer steps padded with zeros to ``n_steps`` (half-step tables ``2 n + 1``
    long, whole-step tables ``n + 1``); the modal coefficients and live rows as they are."""
    phi, dphi, infl_k, infl, coef, corr, deck, live = tables

    def pad(a, n):
        out = np.zeros((a.shape[0], n) + a.shape[2:], dtype=a.dtype)
        out[:, :a.shape[1]] = a
        out.flags.writeable = False
        return out
    half, full = 2 * n_steps + 1, n_steps + 1
    # live rows index (geometry, half-step) rows: re-index them for the longer half-step axis
    G, h0 = dphi.shape[:2]
    live = (live // h0) * half + live % h0
    return (pad(phi, half), pad(dphi, half), pad(infl_k, full), pad(infl, full), coef, corr,
            pad(deck, half), live)


def _live_rows(dphi):
    """Indices of the ``(geometry, half-step)`` rows of ``dphi`` that hold a nonzero value."""
    flat = dphi.reshape(dphi.shape[0] * dphi.shape[1], -1)
    return np.flatnonzero(np.any(flat != 0.0, axis=1))


def _bridge_tables(bridge, responses, geoms, x_front0, speed, dt, n_steps, method):
    """:func:`_compute_bridge_tables`, remembered for the last few crossings (read-only).

    The tables depend on the bridge, the responses, the axle geometry, the start, the speed
    and the time grid only: a weight slider or a Monte Carlo run over profiles repeats them,
    and they are the largest part of a crossing's set-up. Remembered when the bridge and the
    responses are values (:func:`_is_value`), keyed by them; the arrays are read-only (the
    loop takes read-only views of them, :func:`_table_arg`).
    """
    if getattr(bridge, "_slopes_scaled_last", False) and _is_value(bridge) \
            and _is_value(tuple(responses)):
        return _step_tables(bridge, responses, geoms, x_front0, speed, dt, n_steps, method)
    key = None
    if _is_value(bridge) and _is_value(tuple(responses)):
        key = (bridge, tuple(responses), geoms.shape, geoms.tobytes(), float(x_front0),
               float(speed), float(dt), int(n_steps), method)
        try:
            hit = _TABLES.get(key)
        except TypeError:                   # unhashable after all: nothing to key on
            key, hit = None, None
        if hit is not None:
            return hit
    out = _compute_bridge_tables(bridge, responses, geoms, x_front0, speed, dt, n_steps,
                                 method)
    size = sum(a.nbytes for a in out)
    big = size > _TABLES_MAX_BYTES
    if key is not None and size <= (_BASIS_TABLES_MAX_BYTES if hasattr(bridge, "columns")
                                    else _TABLES_MAX_BYTES):
        for a in out:
            a.flags.writeable = False
        with _TABLES_LOCK:
            if big:             # one large set (a girder-line basis) at a time
                for k in [k for k, v in _TABLES.items()
                          if sum(a.nbytes for a in v) > _TABLES_MAX_BYTES]:
                    _TABLES.pop(k)
            while len(_TABLES) >= _TABLES_MAX:
                _TABLES.pop(next(iter(_TABLES)))
            _TABLES[key] = out
    return out


def _compute_bridge_tables(bridge, responses, geoms, x_front0, speed, dt, n_steps, method):
    """Mode shapes, slopes and influence values at every axle position the grid visits, and
    where an axle is on the deck (:func:`_on_deck`)."""
    step = speed * (0.5 * dt)                                       # front axle per half-step
    phi, vphi = bridge._modes_on_grid(x_front0, step, 2 * n_steps + 1, geoms, speed)
    # the whole steps: the same positions as the even half-steps (the same bits)
    full = (x_front0 + step * np.arange(0, 2 * n_steps + 1, 2))[None, :, None] \
        - geoms[:, None, :]                                         # (G, n+1, nc)
    many = getattr(bridge, "influence_many", None)
    infl = many(responses, full) if many is not None else \
        np.stack([bridge.influence(r, full) for r in responses], axis=-1)
    coef = np.array([bridge.modal_coefficients(r) for r in responses], dtype=float)
    corr = coef / bridge.angular_frequencies ** 2
    if method == "displacement":
        infl_k, corr = np.zeros_like(infl), np.zeros_like(corr)
    else:
        infl_k = infl
    return phi, vphi, np.ascontiguousarray(infl_k), infl, coef, corr, _on_deck(phi)


def _on_deck(phi):
    """``(G, 2 n + 1)`` int64: 1 at the half-steps where some axle of the geometry is on the
    deck (some mode shape under it is nonzero), else 0. The loop skips the modal sums of steps
    with no axle on the deck while the bridge is at rest, which changes no number."""
    return np.ascontiguousarray(np.any(phi != 0.0, axis=tuple(range(2, phi.ndim))),
                                dtype=np.int64)


def _wheel_path(bridge, lateral_position, systems, where):
    """The bridge as the engine sees it: a Grillage along the vehicle's wheel paths
    (:class:`~dlfkit.bridges.grillage.WheelPath`), a beam as it is. Returns it, the
    vehicles' lateral positions (None on a beam) and, for lateral positions given per crossing,
    each crossing's weights of the deck's girder-line basis
    (:class:`~dlfkit.bridges.grillage.wheel_path.LineBasis`, which the bridge then is), else
    None."""
    if not hasattr(bridge, "wheel_path"):
        if lateral_position is not None:
            raise ValueError(f"lateral_position={lateral_position!r}: this "
                             f"{type(bridge).__name__} is one beam with no width; a lateral "
                             "position needs a bridge with girders (dlfkit.bridges.Grillage)")
        return bridge, None, None
    s0 = systems[0]
    for i, s in zip(where[1:], systems[1:]):
        if not (np.array_equal(s.contact_track, s0.contact_track)
                and np.array_equal(s.contact_lateral, s0.contact_lateral)):
            raise ValueError(f"vehicle[{i}] has other track widths than vehicle[0]; a batch on "
                             "a bridge with girders holds vehicles of one track")
    n_veh = s0.n_vehicles
    if lateral_position is not None:
        y = V.finite_array("lateral_position", lateral_position, ndim=(0, 1, 2))
        if y.ndim == 2 or (y.ndim == 1 and n_veh == 1 and y.size > 1):
            return _line_basis(bridge, y.reshape(y.shape[0], -1), s0, n_veh)
        lateral_position = y
    y = _vehicle_positions(bridge, s0, lateral_position)
    wheels = s0.wheels_at(y)
    bridge.check_wheels([w for pair in wheels for w in pair], "lateral_position")
    _check_clearance(s0, wheels, y)
    return bridge.wheel_path(wheels), tuple(float(v) for v in y), None


def _line_basis(bridge, y, s0, n_veh):
    """:func:`_wheel_path` for lateral positions per crossing, ``y (B, n_veh)``: the deck's
    girder-line basis (tables shared by every position) and each crossing's weights of it.
    Each crossing's wheels are placed and checked as a run at its own position (issue #25:
    :meth:`~dlfkit.vehicles.system.VehicleSystem.wheels_at`, the roadway, the clearance of
    vehicles abreast)."""
    from ..bridges.grillage.wheel_path import LineBasis
    if y.shape[1] != n_veh:
        raise ValueError(f"lateral_position per crossing must have one column per vehicle of "
                         f"the convoy ({n_veh}), got shape {y.shape}")
    two = s0.contact_track > 0
    # every contact as two wheels; one wheel line carries all on both (the second a copy)
    per = [s0.wheels_at(row) for row in y]
    wheels = np.array([[ws if len(ws) == 2 else (ws[0], ws[0]) for ws in row] for row in per],
                      dtype=float).reshape(y.shape[0], two.size, 2)
    bridge.check_wheels(wheels, "lateral_position")
    if n_veh > 1:
        for b, (row, ws) in enumerate(zip(y, per)):
            _check_clearance(s0, ws, row, f"lateral_position[{b}]")
    shares = np.where(two[:, None], 0.5, np.array([1.0, 0.0])[None, :])     # (nc, 2)
    w = LineBasis.weights(bridge, wheels, shares)                           # (B, nc, J)
    used = np.flatnonzero(np.any(w != 0.0, axis=(0, 1)))
    basis = LineBasis(bridge, tuple(used.tolist()))
    return basis, tuple(tuple(float(v) for v in row) for row in y), \
        np.ascontiguousarray(w[:, :, used])


def _vehicle_positions(bridge, system, lateral_position) -> np.ndarray:
    """Each vehicle's centre line across ``bridge`` [m] (issue #25): as given, or by default
    centred (y = 0) when all run in one lane and in their lanes' centres when they use several.

    Parameters
    ----------
    bridge : Grillage
        The bridge (its ``lane_centres``).
    system : VehicleSystem
        The vehicle (a convoy's lanes in ``vehicle_lane``).
    lateral_position : None, float or sequence of float
        As given to :func:`~dlfkit.simulation.simulate`, one position for the whole batch.
    """
    n_veh = system.n_vehicles
    lanes = system.vehicle_lane
    several = len(set(lanes.tolist())) > 1
    if lateral_position is None:
        if not several:
            return np.zeros(n_veh)
        for v, lane in enumerate(lanes):
            if lane >= len(bridge.lane_centres):
                raise ValueError(f"vehicles[{v}] is in lane {lane}, but this roadway has "
                                 f"{len(bridge.lane_centres)} lanes of {bridge.lane_width:g} m "
                                 "(bridge.lane_centres); give lateral_position=, one per vehicle")
        return np.array([bridge.lane_centres[lane] for lane in lanes], float)
    y = V.finite_array("lateral_position", lateral_position, ndim=(0, 1)).ravel()
    if y.size == 1 and n_veh > 1:
        if several:
            raise ValueError(f"lateral_position={float(y[0])!r}: one centre line for "
                             f"{n_veh} vehicles in lanes {tuple(lanes.tolist())} would put "
                             "vehicles abreast on one another; give one position per vehicle "
                             "[m], or none (each centred in its lane)")
        y = np.repeat(y, n_veh)
    if y.size != n_veh:
        raise ValueError(f"lateral_position must be one number or one per vehicle of the convoy "
                         f"({n_veh}) [m], got {y.size}; per crossing, give an array of shape "
                         f"(crossings, {n_veh})")
    return y


def _check_clearance(system, wheels, y, name="lateral_position") -> None:
    """Raise ValueError if the wheels of two vehicles in different lanes come closer than
    :data:`~dlfkit.bridges.grillage.TRUCK_GAP` (4 ft, AASHTO LRFD 3.6.1.3.1), naming both.

    Parameters
    ----------
    system : VehicleSystem
        The vehicle (a convoy).
    wheels : tuple of tuple of float
        Each contact's wheel positions [m across] (``system.wheels_at(y)``).
    y : array_like
        The vehicles' centre lines [m].
    name : str
        The parameter to name (``lateral_position[b]`` for crossing ``b`` of a batch with
        positions per crossing).
    """
    from ..bridges.grillage import TRUCK_GAP
    lanes = system.vehicle_lane
    per = {}
    for k, ws in enumerate(wheels):
        per.setdefault(int(system.contact_vehicle[k]), []).extend(ws)
    for i in range(system.n_vehicles):
        for j in range(i + 1, system.n_vehicles):
            if lanes[i] == lanes[j]:
                continue                    # one behind the other in one lane
            a, b = np.array(per[i]), np.array(per[j])
            gap = float(np.min(np.abs(a[:, None] - b[None, :])))
            overlap = a.min() < b.max() and b.min() < a.max()
            if overlap or gap < TRUCK_GAP - 1e-9:
                raise ValueError(
                    f"{name}: vehicles[{i}] (lane {lanes[i]}, centre line "
                    f"{float(y[i]):.3f} m) and vehicles[{j}] (lane {lanes[j]}, "
                    f"{float(y[j]):.3f} m) are abreast with their wheels "
                    f"{'overlapping' if overlap else f'{gap:.3f} m apart'}; wheels of vehicles "
                    f"in adjacent lanes must keep at least TRUCK_GAP = {TRUCK_GAP:.4f} m (4 ft, "
                    "AASHTO LRFD 3.6.1.3.1) apart")


def _lane_weights(lat_w, src, nc):
    """Each group's lateral weights ``(G, nc, J, L)`` and, per contact, the basis columns
    some lane weighs ``(G, nc, J + 1)`` (``[count, columns...]``). Without per-crossing
    positions: one column of weight 1."""
    G, L = src.shape
    if lat_w is None:
        jz = np.zeros((G, nc, 2), np.int64)
        jz[:, :, 0] = 1
        return np.ones((G, nc, 1, L)), jz
    lw = np.ascontiguousarray(np.moveaxis(lat_w[src], 1, -1))              # (G, nc, J, L)
    on = np.any(lw != 0.0, axis=-1)                                        # (G, nc, J)
    J = lw.shape[2]
    jz = np.zeros((G, nc, J + 1), np.int64)
    jz[:, :, 0] = on.sum(axis=-1)
    jz[:, :, 1:] = np.argsort(~on, axis=-1, kind="stable")
    return lw, jz


def _wheels_at(s0, y):
    """Each contact's wheel positions across [m] for the vehicles' centre lines ``y`` [m]:
    :meth:`~dlfkit.vehicles.system.VehicleSystem.wheels_at`, the one rule (kept under this
    name for old code)."""
    return s0.wheels_at(y)
