"""What :func:`dlfkit.simulate` prepares before a run: the vehicles (compiled once, remembered by
value), the road profiles as the loop reads them, the time-step limits and the initial
equilibrium (see :mod:`dlfkit.simulation`)."""

from __future__ import annotations

from collections.abc import Sequence
from typing import NamedTuple

import dataclasses
import threading

import numpy as np

from ..bridges.base import BeamBridge
from ..road import MAX_PROFILE_SAMPLES, RoadProfile
from ..vehicles.system import VehicleSystem

__all__ = ["MAX_BRIDGE_OMEGA_DT", "MAX_VEHICLE_OMEGA_DT", "required_profile_range",
           "largest_time_step"]
#: Largest ``w_max dt`` allowed for the highest bridge mode kept: at least four steps per
#: period. The modes are propagated exactly, but their forcing is sampled at the RK stages.
MAX_BRIDGE_OMEGA_DT = np.pi / 2.0
#: Largest ``|lambda| dt`` allowed for the vehicle's eigenvalues (leaf springs locked up, all
#: dampers in): explicit RK4 is stable to about 2.8 on both axes and accurate to 1e-4 per cycle
#: below 0.5. ``|lambda|`` is the natural frequency of an underdamped mode and about
#: ``2 zeta w`` for a heavily damped one, so the check covers stiff dampers as well as springs.
MAX_VEHICLE_OMEGA_DT = 0.5


def required_profile_range(vehicle_length, bridge_span, speed, approach_length,
                           free_vibration=0.0) -> tuple[float, float]:
    """Stretch of road [m] every axle drives over in :func:`simulate`.

    Parameters
    ----------
    vehicle_length : float
        Front to last axle group [m].
    bridge_span : float
        Deck length [m] (the span of a simple span).
    speed : float
        Speed [m/s].
    approach_length : float
        Front axle start before the left support [m].
    free_vibration : float
        Extra time after the last axle leaves [s].
    """
    lo = -approach_length - vehicle_length
    hi = bridge_span + vehicle_length + speed * free_vibration
    return lo, hi


def _as_systems(vehicle):
    """The distinct vehicle objects prepared (:class:`_Prepared`), each vehicle's index among
    them, and where each first appears.

    A Monte Carlo batch repeats one truck over many profiles; compiling it once keeps the
    set-up and the static reference curves proportional to the distinct vehicles only.
    """
    vehicles = list(vehicle) if isinstance(vehicle, Sequence) else [vehicle]
    if not vehicles:
        raise ValueError("vehicle must be a vehicle or a non-empty sequence of vehicles")
    first_seen, inverse, prepared, where = {}, [], [], []
    for i, v in enumerate(vehicles):
        if not hasattr(v, "system"):
            raise TypeError(f"vehicle must be a dlfkit vehicle model, got {type(v).__name__}")
        if id(v) not in first_seen:
            first_seen[id(v)] = len(prepared)
            prepared.append(_prepared(v))
            where.append(i)
        inverse.append(first_seen[id(v)])
    systems = [p.system for p in prepared]
    first = systems[0].layout()
    for i, s in zip(where[1:], systems[1:]):
        if s.layout() != first:
            raise ValueError(f"vehicle[{i}] is a {s.kind} with another layout than vehicle[0] "
                             f"({systems[0].kind}); a batch holds vehicles of one kind")
    return prepared, np.asarray(inverse, dtype=np.int64), where


class _Prepared(NamedTuple):
    """What :func:`simulate` needs of one vehicle: its system, time-step limit and arrays."""

    system: VehicleSystem
    dt_limit: float          # largest dt [s] (_vehicle_dt_limit)
    worst: complex           # the eigenvalue that sets it [1/s]
    arrays: dict             # _stack of this one system (a batch axis of 1), read-only


def _prepare(vehicle) -> _Prepared:
    """Compile ``vehicle`` and work out what depends on it alone."""
    s = vehicle.system()
    limit, worst = _vehicle_dt_limit(s)
    return _Prepared(s, limit, worst, _stack_one(s))


#: Prepared vehicles by value (see _prepared), oldest first, at most _PREPARED_MAX.
_PREPARED: dict = {}
_PREPARED_BY_ID: dict = {}
_PREPARED_MAX = 64
_PREPARED_LOCK = threading.Lock()


def _prepared(vehicle) -> _Prepared:
    """``_prepare(vehicle)``, remembered for vehicles that are values.

    The workbench and parameter studies run one truck many times, and compiling it, its
    eigenvalues (the time-step limit) and its kernel arrays cost more than the rest of a
    crossing's set-up. Only vehicles that compare by value and cannot change (:func:`_is_value`)
    are remembered, keyed by that value; their arrays are made read-only, so nothing that
    reads them can change a later run.
    """
    same = _PREPARED_BY_ID.get(id(vehicle))     # this very object again: no walk, no hash
    if same is not None and same[0] is vehicle:
        return same[1]
    if not _is_value(vehicle):
        return _prepare(vehicle)
    try:
        hit = _PREPARED.get(vehicle)
    except TypeError:                       # unhashable after all: nothing to key on
        return _prepare(vehicle)
    if hit is None:
        hit = _prepare(vehicle)
        for a in list(vars(hit.system).values()) + list(hit.arrays.values()):
            if isinstance(a, np.ndarray):
                a.flags.writeable = False
    with _PREPARED_LOCK:
        for table in (_PREPARED, _PREPARED_BY_ID):
            while len(table) >= _PREPARED_MAX:
                table.pop(next(iter(table)))
        _PREPARED[vehicle] = hit
        # holding the object keeps its id from being reused while it is a key
        _PREPARED_BY_ID[id(vehicle)] = (vehicle, hit)
    return hit


def _is_value(obj) -> bool:
    """Whether ``obj`` is immutable and compares by value all the way down: numbers, strings,
    None, tuples of values, and frozen dlfkit dataclasses of values (the vehicle models).

    A user's class may be mutable or compare by identity while its ``system()`` changes, so
    only dlfkit's own frozen models qualify. Fields left out of the comparison must be derived
    ones (``init=False``, set from the others in ``__post_init__``, e.g. a bridge's ``_xi``).
    """
    if obj is None or isinstance(obj, (bool, int, float, complex, str, np.number)):
        return True
    if isinstance(obj, tuple):
        return all(_is_value(x) for x in obj)
    cls = type(obj)
    params = getattr(cls, "__dataclass_params__", None)
    if params is None or not (params.frozen and params.eq) \
            or not cls.__module__.startswith("dlfkit."):
        return False
    for f in dataclasses.fields(obj):
        if not f.compare:
            if f.init:
                return False
        elif not _is_value(getattr(obj, f.name)):
            return False
    return True


def _stack_one(s: VehicleSystem) -> dict:
    """One system's arrays with a leading batch axis of 1, in the form the kernel uses."""
    n, nc, nl = s.n_dof, s.n_contacts, s.n_leaf
    AK = np.zeros((1, n, n)); AC = np.zeros((1, n, n))
    Gc = np.zeros((1, n, nc)); Gl = np.zeros((1, n, nl))
    if n:
        Minv = np.linalg.inv(s.mass)
        AK[0], AC[0] = Minv @ s.stiffness, Minv @ s.damping
        Gc[0] = Minv @ s.contact_matrix.T          # a tire force on its row's DOFs
        Gl[0] = -Minv @ s.leaf_matrix.T            # +h on the body, -h on the axle
    get = lambda name: np.array(getattr(s, name), dtype=float).reshape(1, -1)
    return dict(AK=AK, AC=AC, Gc=Gc, Gl=Gl,
                Cc=np.array(s.contact_matrix, dtype=float).reshape(1, nc, n),
                Lm=np.array(s.leaf_matrix, dtype=float).reshape(1, nl, n),
                kt=get("tire_stiffness"), ct=get("tire_damping"), W=get("static_loads"),
                offs=get("axle_offsets"), fc=get("leaf_friction").reshape(1, nl),
                beta=get("leaf_decay_length").reshape(1, nl),
                h0=get("leaf_initial").reshape(1, nl),
                lane=np.array(s.contact_lane, dtype=np.int64).reshape(1, nc))


def _stack(prepared: list[_Prepared]) -> dict:
    """Per-vehicle arrays with a leading batch axis, in the form the kernel uses (read only)."""
    if len(prepared) == 1:
        return prepared[0].arrays
    return {name: np.concatenate([p.arrays[name] for p in prepared])
            for name in prepared[0].arrays}


def _uniform_profile(profile, lo, hi, name="profile"):
    """One RoadProfile as a uniform-grid array (n_profiles, n) with start and spacing."""
    if profile is None:
        return np.zeros((1, 2)), np.array([lo - 1.0]), np.array([hi - lo + 2.0])
    if not isinstance(profile, RoadProfile):
        raise TypeError(f"{name} must be a RoadProfile or None, got {type(profile).__name__}")
    if not profile.covers(lo, hi):
        raise ValueError(f"{name} covers x in [{profile.start:.2f}, {profile.end:.2f}] m but the "
                         f"axles drive over [{lo:.2f}, {hi:.2f}] m; extend it or shorten "
                         "approach_length / free_vibration")
    x = profile.x
    elev = profile.as_batch()
    if not profile.is_uniform:
        # The kernel indexes a uniform grid; resample at the finest spacing the user gave.
        dx = float(np.min(np.diff(x)))
        if ((x[-1] - x[0]) / dx + 1) * elev.shape[0] > MAX_PROFILE_SAMPLES:   # issue #19
            raise ValueError(f"{name} is not uniform and its finest spacing is {dx:g} m: "
                             f"resampling onto it needs {(x[-1] - x[0]) / dx + 1:,.0f} points "
                             f"a profile; resample it onto a uniform grid first")
        xu = np.arange(x[0], x[-1] + 0.5 * dx, dx)
        xu = xu[xu <= x[-1]]
        elev = np.stack([np.interp(xu, x, e) for e in elev])
        x = xu
    n = elev.shape[0]
    return elev, np.full(n, float(x[0])), np.full(n, float(x[1] - x[0]))


def _mirrored_profile(profile, length):
    """``profile`` (in the deck's ``x``) as a vehicle crossing from the right end meets it: in
    its travelled coordinate ``s = length - x``, ascending."""
    if profile is None:
        return None
    if not isinstance(profile, RoadProfile):
        raise TypeError(f"profile must be a RoadProfile, got {type(profile).__name__}")
    return RoadProfile(float(length) - profile.x[::-1], profile.elevation[..., ::-1])


def _lane_profiles(profile, n_lanes, lo, hi):
    """Every lane's profiles stacked in one array, and where each lane's rows start.

    ``profile`` is one RoadProfile (every lane drives it) or a sequence of one per lane.
    Returns ``(elev, px0, pdx, first_row, rows_per_lane)``.
    """
    if not isinstance(profile, (list, tuple)):
        # every lane drives the one profile (or batch): its rows as they are
        elev, px0, pdx = _uniform_profile(profile, lo, hi)
        return (elev, px0, pdx, np.zeros(n_lanes, np.int64),
                np.full(n_lanes, elev.shape[0], np.int64))
    if len(profile) != n_lanes:
        raise ValueError(f"profile must be one RoadProfile or one per lane: the vehicles use "
                         f"{n_lanes} lane(s), got {len(profile)} profiles")
    parts = [_uniform_profile(p, lo, hi, f"profile[{i}]") for i, p in enumerate(profile)]
    rows = [p[0].shape[0] for p in parts]
    counts = {r for r in rows if r > 1}
    if len(counts) > 1:
        raise ValueError(f"the lanes' profiles must hold 1 or the same number of profiles, got "
                         f"{rows}")
    width = max(p[0].shape[1] for p in parts)
    # pad the shorter grids with their last sample (never read: each covers the path)
    elev = np.concatenate([np.pad(p[0], ((0, 0), (0, width - p[0].shape[1])), mode="edge")
                           for p in parts])
    first = np.cumsum([0] + rows[:-1])
    return (np.ascontiguousarray(elev), np.concatenate([p[1] for p in parts]),
            np.concatenate([p[2] for p in parts]), np.asarray(first, np.int64),
            np.asarray(rows, np.int64))


def _bridge_dt_limit(bridge: BeamBridge) -> float:
    return MAX_BRIDGE_OMEGA_DT / bridge.angular_frequencies[-1]


def _vehicle_eigenvalues(system: VehicleSystem) -> np.ndarray:
    """Eigenvalues of the linearised vehicle on a rigid road, leaf springs locked up [1/s]."""
    n = system.n_dof
    if n == 0:
        return np.zeros(0, complex)
    Minv = np.linalg.inv(system.mass)
    A = np.zeros((2 * n, 2 * n))
    A[:n, n:] = np.eye(n)
    A[n:, :n] = -Minv @ system.small_amplitude_stiffness()
    A[n:, n:] = -Minv @ system.damping
    return np.linalg.eigvals(A)


def _vehicle_dt_limit(system: VehicleSystem) -> tuple[float, complex]:
    """Largest dt for the vehicle [s], and the eigenvalue that sets it [1/s]."""
    lam = _vehicle_eigenvalues(system)
    if lam.size == 0:
        return np.inf, 0j
    worst = lam[np.argmax(np.abs(lam))]
    return MAX_VEHICLE_OMEGA_DT / float(np.abs(worst)), complex(worst)


def _set_by_dampers(system: VehicleSystem, worst: complex) -> bool:
    """Whether the limiting eigenvalue comes from the dampers: (nearly) real and far beyond
    the undamped frequencies. Only the error message needs it (another eigenproblem)."""
    w_undamped = 2 * np.pi * system.natural_frequencies("lockup")[-1]
    return bool(abs(worst.imag) < 0.5 * abs(worst) and abs(worst) > 1.05 * w_undamped)


def largest_time_step(bridge: BeamBridge, vehicle=None) -> float:
    """The largest ``dt`` :func:`simulate` accepts for this bridge and vehicle [s].

    Parameters
    ----------
    bridge : BeamBridge
        Its highest mode kept sets one limit (``MAX_BRIDGE_OMEGA_DT``).
    vehicle : vehicle model, optional
        Its fastest linearised eigenvalue, leaf springs locked up and dampers in, sets the other
        (``MAX_VEHICLE_OMEGA_DT``).
    """
    limit = _bridge_dt_limit(bridge)
    if vehicle is not None:
        limit = min(limit, _vehicle_dt_limit(vehicle.system())[0])
    return float(limit)


def _check_time_step(dt, bridge: BeamBridge, prepared, where):
    limit = _bridge_dt_limit(bridge)
    if dt > limit:
        raise ValueError(
            f"dt={dt:g} s is too coarse for n_modes={bridge.n_modes} (highest mode "
            f"{bridge.natural_frequencies[-1]:.1f} Hz): need dt <= {limit:.3g} s, or fewer "
            "modes")
    for i, p in zip(where, prepared):
        s, limit = p.system, p.dt_limit
        if dt > limit:
            why = ("its dampers (a heavily damped mode; lower the suspension, shock-absorber or "
                   "tire damping, or the time step)" if _set_by_dampers(s, p.worst) else
                   f"its highest mode ({s.natural_frequencies('lockup')[-1]:.1f} Hz with leaf "
                   "springs locked)")
            raise ValueError(f"dt={dt:g} s is too coarse for vehicle[{i}], set by {why}: need "
                             f"dt <= {limit:.3g} s for the explicit integration to be stable "
                             "and accurate")


def _initial_state(st, elev, px0, pdx, vidx, pidx, x_front0):
    """Static equilibrium on the profile under each axle at t = 0 (velocities zero).

    Vectorised over the batch; every crossing's numbers come from elementwise operations and
    one LAPACK solve of its own, so they do not depend on the batch it sits in.
    """
    B = vidx.size
    n = st["AK"].shape[1]
    if n == 0:
        return np.zeros((B, n))
    xk = x_front0 - st["offs"][vidx]                                  # (B, nc)
    x0, dx = px0[pidx], pdx[pidx]
    # np.interp on the uniform grid of each contact's profile: the interval holding x, then
    # the same formula (slope from the two samples)
    top = elev.shape[1] - 2                 # (np.clip is slower on these few values)
    j = np.minimum(np.maximum(np.floor((xk - x0) / dx).astype(np.int64), 0), top)
    j = np.minimum(np.maximum(j - (xk < x0 + dx * j) + (xk >= x0 + dx * (j + 1)), 0), top)
    xa, xb = x0 + dx * j, x0 + dx * (j + 1)
    ea, eb = elev[pidx, j], elev[pidx, j + 1]
    r = (eb - ea) / (xb - xa) * (xk - xa) + ea
    # M^-1 K q0 = M^-1 (sum_k C_k^T k_t r_k) - M^-1 L^T h0, i.e. A_K q0 = G_c (k_t r) + G_l h0
    Gc, Gl = st["Gc"][vidx], st["Gl"][vidx]
    force = st["kt"][vidx] * r
    rhs = np.zeros((B, n))
    for k in range(force.shape[1]):
        rhs += Gc[:, :, k] * force[:, k, None]
    hv = st["h0"][vidx]
    for l in range(hv.shape[1]):
        rhs += Gl[:, :, l] * hv[:, l, None]
    return np.linalg.solve(st["AK"][vidx], rhs[:, :, None])[:, :, 0]
