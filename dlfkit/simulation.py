"""Coupled truck-road-bridge crossing: :func:`simulate` (Hwang & Nowak 1989, Figs 6-7).

The vehicle starts with its front axle ``approach_length`` before the left support, in static
equilibrium on the local road profile (velocities zero), and the bridge at rest. It moves at
constant ``speed`` over the same profile; the run ends when the last axle group leaves the span,
plus ``free_vibration`` seconds if asked. The dynamic load factor is
``max_t y_dyn(L/2, t) / max_t y_stat(L/2, t)`` [P], the static deflection being the exact
influence-line value under the static axle-group loads at the same positions.

Integration (see :mod:`dlfkit._kernel`): fixed step ``dt`` (0.001 s by default, the paper's),
Lawson integrating-factor RK4 with the bridge modes propagated exactly and all vehicle-bridge
coupling evaluated at every stage from the current state. The coupled system is advanced as one,
so the tire force-deflection compatibility the paper iterates to a relative tolerance of 0.001
holds here to the step's O(dt^4) truncation error, without iteration. A tire whose force would
pull on the deck lifts off: its contact force is held at zero until it lands again.

Batches: give a sequence of vehicles of one kind and/or a multi-profile :class:`RoadProfile`; the
batch runs as one compiled, thread-parallel call (numba), so the fixed costs are paid once.
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np

from . import _validate as V
from ._kernel import run_batch
from .bridges import Bridge
from .results import SimulationResult
from .road import RoadProfile
from .vehicles.system import VehicleSystem

__all__ = ["simulate", "DEFAULT_DT", "DEFAULT_APPROACH_LENGTH", "MAX_BRIDGE_OMEGA_DT",
           "MAX_VEHICLE_OMEGA_DT", "required_profile_range", "largest_time_step"]

#: Default time step [s] [P: "the time step used is 0.001 sec"].
DEFAULT_DT = 0.001
#: Default approach length before the left support [m] [A]: 50 m (164 ft) lets the start
#: transient of the paper's trucks decay over about 2 s at highway speed (model.md §4).
DEFAULT_APPROACH_LENGTH = 50.0
#: Largest ``w_max dt`` allowed for the highest bridge mode kept: at least four steps per
#: period. The modes are propagated exactly, but their forcing is sampled at the RK stages.
MAX_BRIDGE_OMEGA_DT = np.pi / 2.0
#: Largest ``w_max dt`` allowed for the vehicle (leaf springs locked up): explicit RK4 is stable
#: to 2.8 and accurate to 1e-4 per cycle below 0.5.
MAX_VEHICLE_OMEGA_DT = 0.5


def required_profile_range(vehicle_length, bridge_span, speed, approach_length,
                           free_vibration=0.0) -> tuple[float, float]:
    """Stretch of road [m] every axle drives over in :func:`simulate`.

    Parameters
    ----------
    vehicle_length : float
        Front to last axle group [m].
    bridge_span : float
        Span [m].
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
    """Compiled systems of the distinct vehicle objects, and each vehicle's index among them.

    A Monte Carlo batch repeats one truck over many profiles; compiling it once keeps the
    set-up and the static reference curves proportional to the distinct vehicles only.
    """
    vehicles = list(vehicle) if isinstance(vehicle, Sequence) else [vehicle]
    if not vehicles:
        raise ValueError("vehicle must be a vehicle or a non-empty sequence of vehicles")
    first_seen, inverse, systems, where = {}, [], [], []
    for i, v in enumerate(vehicles):
        if not hasattr(v, "system"):
            raise TypeError(f"vehicle must be a dlfkit vehicle model, got {type(v).__name__}")
        if id(v) not in first_seen:
            first_seen[id(v)] = len(systems)
            systems.append(v.system())
            where.append(i)
        inverse.append(first_seen[id(v)])
    first = systems[0].layout()
    for i, s in zip(where[1:], systems[1:]):
        if s.layout() != first:
            raise ValueError(f"vehicle[{i}] is a {s.kind} with another layout than vehicle[0] "
                             f"({systems[0].kind}); a batch holds vehicles of one kind")
    return systems, np.asarray(inverse, dtype=np.int64), where


def _stack(systems: list[VehicleSystem]) -> dict:
    """Per-vehicle arrays with a leading batch axis, in the form the kernel uses."""
    s0 = systems[0]
    n, nc, nl = s0.n_dof, s0.n_contacts, s0.n_leaf
    B = len(systems)
    AK = np.zeros((B, n, n)); AC = np.zeros((B, n, n))
    Gc = np.zeros((B, n, nc)); Gl = np.zeros((B, n, nl))
    for i, s in enumerate(systems):
        if n == 0:
            continue
        Minv = np.linalg.inv(s.mass)
        AK[i], AC[i] = Minv @ s.stiffness, Minv @ s.damping
        for k, d in enumerate(s.contact_dof):
            if d >= 0:
                Gc[i, :, k] = Minv[:, d]
        for l, (b, a) in enumerate(zip(s.leaf_body_dof, s.leaf_axle_dof)):
            Gl[i, :, l] = Minv[:, b] - Minv[:, a]   # +h on the body, -h on the axle
    get = lambda name: np.array([getattr(s, name) for s in systems], dtype=float).reshape(B, -1)
    return dict(AK=AK, AC=AC, Gc=Gc, Gl=Gl, cdof=s0.contact_dof.astype(np.int64),
                kt=get("tire_stiffness"), ct=get("tire_damping"), W=get("static_loads"),
                offs=get("axle_offsets"), lb=s0.leaf_body_dof.astype(np.int64),
                la=s0.leaf_axle_dof.astype(np.int64), fc=get("leaf_friction").reshape(B, nl),
                beta=get("leaf_decay_length").reshape(B, nl),
                h0=get("leaf_initial").reshape(B, nl))


def _uniform_profiles(profile, lo, hi):
    """Profiles as a uniform-grid array (n_profiles, n) with start and spacing."""
    if profile is None:
        return np.zeros((1, 2)), np.array([lo - 1.0]), np.array([hi - lo + 2.0])
    if not isinstance(profile, RoadProfile):
        raise TypeError(f"profile must be a RoadProfile or None, got {type(profile).__name__}")
    if not profile.covers(lo, hi):
        raise ValueError(f"profile covers x in [{profile.start:.2f}, {profile.end:.2f}] m but the "
                         f"axles drive over [{lo:.2f}, {hi:.2f}] m; extend it or shorten "
                         "approach_length / free_vibration")
    x = profile.x
    elev = profile.as_batch()
    if not profile.is_uniform:
        # The kernel indexes a uniform grid; resample at the finest spacing the user gave.
        dx = float(np.min(np.diff(x)))
        xu = np.arange(x[0], x[-1] + 0.5 * dx, dx)
        xu = xu[xu <= x[-1]]
        elev = np.stack([np.interp(xu, x, e) for e in elev])
        x = xu
    n = elev.shape[0]
    return (np.ascontiguousarray(elev), np.full(n, float(x[0])),
            np.full(n, float(x[1] - x[0])))


def _bridge_dt_limit(bridge: Bridge) -> float:
    return MAX_BRIDGE_OMEGA_DT / bridge.angular_frequencies[-1]


def _vehicle_dt_limit(system: VehicleSystem) -> float:
    if system.n_dof == 0:
        return np.inf
    return MAX_VEHICLE_OMEGA_DT / (2 * np.pi * system.natural_frequencies("lockup")[-1])


def largest_time_step(bridge: Bridge, vehicle=None) -> float:
    """The largest ``dt`` :func:`simulate` accepts for this bridge and vehicle [s].

    Parameters
    ----------
    bridge : Bridge
        Its highest mode kept sets one limit (``MAX_BRIDGE_OMEGA_DT``).
    vehicle : vehicle model, optional
        Its highest frequency with leaf springs locked up sets the other
        (``MAX_VEHICLE_OMEGA_DT``).
    """
    limit = _bridge_dt_limit(bridge)
    if vehicle is not None:
        limit = min(limit, _vehicle_dt_limit(vehicle.system()))
    return float(limit)


def _check_time_step(dt, bridge: Bridge, systems, where):
    limit = _bridge_dt_limit(bridge)
    if dt > limit:
        raise ValueError(
            f"dt={dt:g} s is too coarse for n_modes={bridge.n_modes} (highest mode "
            f"{bridge.natural_frequencies[-1]:.1f} Hz): need dt <= {limit:.3g} s, or fewer "
            "modes")
    for i, s in zip(where, systems):
        limit = _vehicle_dt_limit(s)
        if dt > limit:
            raise ValueError(
                f"dt={dt:g} s is too coarse for vehicle[{i}] (highest mode "
                f"{s.natural_frequencies('lockup')[-1]:.1f} Hz with leaf springs locked): need "
                f"dt <= {limit:.3g} s")


def _initial_state(st, elev, px0, pdx, vidx, pidx, x_front0):
    """Static equilibrium on the profile under each axle at t = 0 (velocities zero)."""
    B = vidx.size
    n = st["AK"].shape[1]
    q0 = np.zeros((B, n))
    if n == 0:
        return q0
    for b in range(B):
        iv, ip = vidx[b], pidx[b]
        xk = x_front0 - st["offs"][iv]
        r = np.interp(xk, px0[ip] + pdx[ip] * np.arange(elev.shape[1]), elev[ip])
        # M^-1 K q0 = M^-1 (sum_k e_k k_t r_k) - M^-1 D h0, i.e. A_K q0 = G_c (k_t r) + G_l h0
        rhs = st["Gc"][iv] @ (st["kt"][iv] * r) + st["Gl"][iv] @ st["h0"][iv]
        q0[b] = np.linalg.solve(st["AK"][iv], rhs)
    return q0


def _max_static(bridge, offs, W, front, static):
    """Maximum static midspan deflection over front-axle positions, refined off the time grid.

    The static curve is smooth in the position, so refining the grid maximum over its two
    neighbouring intervals (201 points) gives the true maximum to ~1e-9 relative even when the
    time grid is coarse in space (fast vehicles).
    """
    i = np.clip(np.argmax(static, axis=1), 1, front.size - 2)
    fine = front[i - 1][:, None] + (front[i + 1] - front[i - 1])[:, None] * np.linspace(0, 1, 201)
    pos = fine[:, :, None] - offs[:, None, :]
    refined = np.sum(bridge.midspan_influence(pos) * W[:, None, :], axis=-1).max(axis=1)
    return np.maximum(refined, static.max(axis=1))


def simulate(vehicle, bridge: Bridge, speed, profile: RoadProfile | None = None, *,
             approach_length=DEFAULT_APPROACH_LENGTH, dt=DEFAULT_DT, free_vibration=0.0,
             lift_off: bool = True, history: bool = True) -> SimulationResult:
    """Simulate vehicles crossing a bridge over a road profile; return the DLF and histories.

    Parameters
    ----------
    vehicle : vehicle model or sequence of them
        A :mod:`dlfkit.vehicles` model (``MovingForce``, ``SprungMass``, ``RigidTruck``,
        ``TractorTrailer``, or a :func:`~dlfkit.vehicles.paper_truck`), or a sequence of models
        of one kind for a batch.
    bridge : Bridge
        The bridge.
    speed : float
        Vehicle speed [m/s], > 0 (55 mph = 24.6 m/s).
    profile : RoadProfile, optional
        Road elevation [m] against x [m] from the left support, one or several profiles; it must
        cover every axle's path (:func:`required_profile_range`). None means a smooth road.
    approach_length : float
        Distance of the front axle before the left support at the start [m], >= 0.
        Default 50 m [A].
    dt : float
        Time step [s], > 0. Default 0.001 s [P].
    free_vibration : float
        Time simulated after the last axle leaves the span [s], >= 0. Default 0.
    lift_off : bool
        If True (default) a contact force never becomes tensile; False gives the linear model
        (tension allowed), for benchmarks.
    history : bool
        Keep full time histories (default). False keeps only maxima and lift-off data, with
        memory independent of the run length - for large Monte Carlo batches.

    Returns
    -------
    SimulationResult
        With ``dlf``, ``t``, ``midspan_deflection``, ``midspan_static`` and more.

    Notes
    -----
    A batch is the broadcast of the vehicles (1 or B) against the profiles (1 or B); the speed,
    bridge and time grid are shared.
    """
    if not isinstance(bridge, Bridge):
        raise TypeError(f"bridge must be a dlfkit.Bridge, got {type(bridge).__name__}")
    speed = V.positive("speed", speed, "m/s")
    dt = V.positive("dt", dt, "s")
    approach_length = V.nonnegative("approach_length", approach_length, "m")
    free_vibration = V.nonnegative("free_vibration", free_vibration, "s")
    systems, vehicle_of, where = _as_systems(vehicle)
    _check_time_step(dt, bridge, systems, where)
    st = _stack(systems)

    length = float(st["offs"].max())
    lo, hi = required_profile_range(length, bridge.span, speed, approach_length, free_vibration)
    elev, px0, pdx = _uniform_profiles(profile, lo, hi)
    nv, npf = vehicle_of.size, elev.shape[0]
    if nv != 1 and npf != 1 and nv != npf:
        raise ValueError(f"a batch pairs vehicles with profiles: got {nv} vehicles and {npf} "
                         "profiles (give 1 of either, or as many of both)")
    B = max(nv, npf)
    vidx = vehicle_of[np.arange(B) % nv]                  # sample -> distinct vehicle
    pidx = np.arange(B) % npf if npf > 1 else np.zeros(B, np.int64)
    vidx, pidx = vidx.astype(np.int64), pidx.astype(np.int64)

    duration = (approach_length + bridge.span + length) / speed + free_vibration
    n_steps = int(np.ceil(duration / dt - 1e-9))
    x_front0 = -approach_length
    q0 = _initial_state(st, elev, px0, pdx, vidx, pidx, x_front0)

    n, nc, nl = q0.shape[1], st["W"].shape[1], st["fc"].shape[1]
    nt = n_steps + 1 if history else 1
    mid = np.zeros((B, nt)); pout = np.zeros((B, nt, nc))
    qout = np.zeros((B, nt, n)); hout = np.zeros((B, nt, nl))
    mx = np.zeros(B); lift = np.zeros((B, nc), np.int64); minp = np.zeros((B, nc))
    phi_mid = np.sin(bridge.modes * np.pi / 2.0)
    need_dphi = bool(np.any(st["ct"] > 0))
    run_batch(vidx, pidx, q0, st["h0"], st["AK"], st["AC"], st["Gc"], st["Gl"], st["cdof"],
              st["kt"], st["ct"], st["W"], st["offs"], st["lb"], st["la"], st["fc"], st["beta"],
              elev, px0, pdx, float(x_front0), speed, bridge.span, bridge.modal_mass, phi_mid,
              bridge.modal_propagators(dt), bridge.modal_propagators(dt / 2), dt, n_steps,
              lift_off, need_dphi, history, mid, pout, qout, hout, mx, lift, minp)

    t = np.arange(n_steps + 1) * dt
    front = x_front0 + speed * t
    # Static midspan deflection under the static loads at the same positions, exact.
    pos = front[None, :, None] - st["offs"][:, None, :]                 # (nv, nt, nc)
    static = np.sum(bridge.midspan_influence(pos) * st["W"][:, None, :], axis=-1)
    max_static = _max_static(bridge, st["offs"], st["W"], front, static)[vidx]
    static = static[vidx]
    return SimulationResult(
        t=t, front_axle_position=front, axle_offsets=st["offs"][vidx],
        midspan_deflection_all=mid if history else None,
        midspan_static_all=static if history else None,
        contact_force_all=pout if history else None,
        vehicle_displacement_all=qout if history else None,
        leaf_friction_force_all=hout if history else None,
        max_dynamic=mx, max_static=max_static,
        lift_off_time=np.where(lift >= 0, lift * dt, np.nan), min_contact_force=minp,
        static_loads=st["W"][vidx], dof_names=systems[0].dof_names, kind=systems[0].kind,
        speed=speed, dt=dt, approach_length=approach_length, free_vibration=free_vibration,
        n_modes=bridge.n_modes, span=bridge.span)
