"""Independent reference for a three-dimensional two-axle truck on two wheel tracks.

A rigid truck with linear suspensions and one lumped axle per group (a dlfkit ``RigidTruck``
with ``model="3d"``, ``LinearSuspension`` springs and ``axle_masses``) crosses a bridge, its
left wheels on one road profile and its right wheels on another. The equations are written
here from the physics and integrated with :func:`scipy.integrate.solve_ivp` at tight
tolerances. Only the public parameters of the truck (``body_mass``, ``pitch_inertia``,
``axle_spacing``, ``cg_fraction``, ``axle_masses``, the suspensions' ``stiffness`` and
``damping``, ``tire_stiffness``, ``tire_damping``, ``track_width``, ``suspension_spread``,
``roll_inertia``, ``axle_roll_gyration``) and of the bridge are read: nothing of the engine's
vehicle assembly, time loop or kernel is used.

The truck (own DOF order, all upward / right-hand positive, deviations from the static
equilibrium on a flat rigid road, gravity balanced by the static loads):

* ``q = (z_c, theta, phi, z_f, phi_f, z_r, phi_r)``: body bounce at its mass centre, body
  pitch (nose up), body roll, front axle hop and roll, rear axle hop and roll. The front axle is
  at ``x = 0``, the rear at ``x = s`` behind it, the mass centre at ``a1 s``. A body point
  ``x`` behind the front axle and ``e`` to the right (``e < 0`` left) moves by
  ``z_c + (a1 s - x) theta + e phi``; an axle point ``e`` to the right by ``z_a + e phi_a``.
* Kinetic energy ``T = 1/2 (m z_c'^2 + I_y theta'^2 + I_x phi'^2 + sum_a (m_a z_a'^2 +
  I_a phi_a'^2))``: a diagonal mass matrix. ``I_x`` is ``roll_inertia`` (default
  ``m (0.8 m)^2``); ``I_a = m_a k_a^2`` with ``k_a`` the ``axle_roll_gyration``.
* Each group has a left and a right spring at ``e = -/+ suspension_spread / 2``, each with half
  the group's rate ``K`` and damping ``c``. Its compression (axle up relative to the body above
  it) is ``d = a . q`` with the row ``a`` = (axle point at e) - (body point at x_g, e); the
  potential ``1/2 (K/2) d^2`` and the Rayleigh dissipation ``1/2 (c/2) d'^2`` summed over the four
  springs give the stiffness and damping matrices ``sum (K/2) a a^T``, ``sum (c/2) a a^T``.
* Each axle has a left and a right wheel at ``e = -/+ track_width / 2`` with half the group's
  tire rate and damping and half its static load, ``W_f = m g (1 - a1) + m_f g`` (front),
  ``W_r = m g a1 + m_r g`` (rear). A wheel's tire deflection is ``y_w = r_w . q`` with
  ``r_w`` the axle point's row. The tire force increment is
  ``TF_w = k_w (y_w - u_w) + c_w (y_w' - u_w')``, ``u_w = r(x_w) - v(x_w, y_w, t)`` the road
  elevation of its own track minus the deck's downward deflection under the wheel; it acts on
  the truck as ``-TF_w r_w``. The wheel loads the deck with ``P_w = W_w - TF_w``, clamped at
  zero when the tire lifts off (then the truck feels ``TF_w = W_w``).
* Left wheels ride ``profiles[0]``, right wheels ``profiles[1]``; each profile is read by plain
  linear interpolation of its samples (flat beyond the ends), ``r'`` the current segment's
  slope.

The bridge, by modal superposition (``v`` downward, ``z_n'' + 2 xi_n w_n z_n' + w_n^2 z_n =
F_n / M_n``, ``F_n = sum_w P_w phi_n(x_w, y_w)`` over the wheels on the deck, and
``v' = sum_n phi_n z_n' + V dphi_n/dx z_n`` under a moving wheel):

* a simple span (``dlfkit.Bridge``): ``phi_n = sin(n pi x / L)``, ``M_n = mu L / 2``,
  ``w_n = (n pi / L)^2 sqrt(EI / mu)``, written here from ``span``, ``flexural_rigidity``,
  ``mass_per_length``, ``damping_ratio``, ``n_modes``; a beam has no width, so a wheel loads it
  at its ``x`` whatever its lateral position.
* a girder bridge (``dlfkit.bridges.Grillage``): its public mode shapes and slopes
  (``mode_shapes(x, y)``, ``mode_slopes(x, y)``) tabulated along each wheel line every 5 mm and
  interpolated linearly, with its ``angular_frequencies`` (``natural_frequencies`` times
  ``2 pi``), ``modal_masses`` and ``damping_ratios``: the modes are the shared input, as the
  beam's are. Each wheel runs at ``y = y_0 -/+ track_width / 2`` from the truck's centre line
  ``y_0``. A girder's deflection is ``sum_n phi_n(x, y_i) z_n``.

Start: the truck in static equilibrium on the two local profiles (so a truck whose tracks differ
starts rolled), velocities zero, the bridge at rest; the front axle ``approach_length`` before
the left support; the run ends when the rear axle leaves the deck. DLF = the largest dynamic
deflection over the output grid / the largest static deflection (static wheel loads at the same
positions) over it: on the beam from the closed-form static deflection, on the grillage from
the bridge's public influence surface ``influence(Deflection(x, girder=i), x_w, y_w)``.
The deflection is reported twice: by plain modal superposition ``sum_n phi_n(x) z_n``
(``deflection``, ``dlf``) and by the mode-acceleration method (``deflection_ma``,
``dlf_ma``): the exact static deflection under the wheel loads ``P_w(t)`` at their positions
plus ``sum_n phi_n(x) (z_n - F_n / (M_n w_n^2))``, which does not truncate the static part.

Integration: DOP853, rtol 1e-10, atol 1e-12 m (x100 on velocities), restarted at every time a
wheel crosses a profile knot or a span end (the right-hand side is smooth in between, each
wheel on one linear piece of its track); lift-off events are left to the step control.

Checks of the reference itself (tests/test_reference3d.py): static loads sum to the weight, the
body roll frequency on rigid tires is the closed form, swapping the tracks mirrors the run, and
on identical tracks the rolls stay zero and the run is tests/reference.py's planar truck (a
separate code in Eq 4's front/rear DOFs) to 1e-8.
"""

from __future__ import annotations

import math
import time
from dataclasses import dataclass, field

import numpy as np
from scipy.integrate import solve_ivp

G = 9.80665

__all__ = ["Truck3D", "truck3d", "Ref3DResult", "reference_crossing_3d", "DOF_NAMES"]

DOF_NAMES = ("body_bounce", "body_pitch", "body_roll", "front_hop", "front_roll", "rear_hop",
             "rear_roll")
BODY_ROLL_GYRATION = 0.8    # m: the default body roll gyration when roll_inertia is None


@dataclass
class Truck3D:
    """The truck in the reference's own terms (wheels: FL, FR, RL, RR)."""

    mass: np.ndarray          # (7, 7) diagonal
    stiffness: np.ndarray     # (7, 7) suspension stiffness matrix
    damping: np.ndarray       # (7, 7) suspension damping matrix
    rows: np.ndarray          # (4, 7) tire deflection rows
    kt: np.ndarray            # (4,) per wheel [N/m]
    ct: np.ndarray            # (4,) per wheel [N s/m]
    W: np.ndarray             # (4,) static wheel loads [N]
    offsets: np.ndarray       # (4,) behind the front axle [m]
    lateral: np.ndarray       # (4,) wheel offset from the centre line, right positive [m]
    track: np.ndarray         # (4,) which profile (0 left, 1 right)
    spring_rows: np.ndarray = field(default=None)   # (4, 7): FL, FR, RL, RR spring strokes


def truck3d(v) -> Truck3D:
    """Build :class:`Truck3D` from a dlfkit ``RigidTruck`` (``model="3d"``), public fields only."""
    if type(v).__name__ != "RigidTruck":
        raise TypeError("the 3-D reference knows RigidTruck only")
    if v.axle_masses is None:
        raise TypeError("the 3-D reference knows lumped axle groups (axle_masses) only")
    for s in v.suspensions:
        if type(s).__name__ != "LinearSuspension":
            raise TypeError("the 3-D reference knows LinearSuspension only")
    m, iy, s, a1 = float(v.body_mass), float(v.pitch_inertia), float(v.axle_spacing), \
        float(v.cg_fraction)
    ix = float(v.roll_inertia) if v.roll_inertia is not None else m * BODY_ROLL_GYRATION**2
    mf, mr = (float(x) for x in v.axle_masses)
    k_a = float(v.axle_roll_gyration)
    M = np.diag([m, iy, ix, mf, mf * k_a**2, mr, mr * k_a**2])
    es, et = 0.5 * float(v.suspension_spread), 0.5 * float(v.track_width)

    def body_point(x, e):
        r = np.zeros(7)
        r[0], r[1], r[2] = 1.0, a1 * s - x, e
        return r

    def axle_point(g, e):
        r = np.zeros(7)
        r[3 + 2 * g], r[4 + 2 * g] = 1.0, e
        return r

    K = np.zeros((7, 7))
    C = np.zeros((7, 7))
    srows = []
    for g, xg in enumerate((0.0, s)):
        sus = v.suspensions[g]
        for e in (-es, es):
            a = axle_point(g, e) - body_point(xg, e)
            srows.append(a)
            K += 0.5 * float(sus.stiffness) * np.outer(a, a)
            C += 0.5 * float(sus.damping) * np.outer(a, a)
    Wg = (m * G * (1.0 - a1) + mf * G, m * G * a1 + mr * G)
    rows, kt, ct, W, offs, lat, trk = [], [], [], [], [], [], []
    for g, xg in enumerate((0.0, s)):
        for side, e in enumerate((-et, et)):
            rows.append(axle_point(g, e))
            kt.append(0.5 * float(v.tire_stiffness[g]))
            ct.append(0.5 * float(v.tire_damping[g]))
            W.append(0.5 * Wg[g])
            offs.append(xg)
            lat.append(e)
            trk.append(side)
    return Truck3D(M, K, C, np.array(rows), np.array(kt), np.array(ct), np.array(W),
                   np.array(offs), np.array(lat), np.array(trk, int), np.array(srows))


# ---------------------------------------------------------------------------------------------
# Bridges: mode shapes (and slopes) under each wheel
# ---------------------------------------------------------------------------------------------
class _Beam:
    """Simple span from its own data: sine modes."""

    def __init__(self, bridge):
        self.L = float(bridge.span)
        mu, ei = float(bridge.mass_per_length), float(bridge.flexural_rigidity)
        self.N = int(bridge.n_modes)
        n = np.arange(1, self.N + 1, dtype=float)
        self.kn = n * np.pi / self.L
        self.w = self.kn**2 * math.sqrt(ei / mu)
        self.Mn = np.full(self.N, 0.5 * mu * self.L)
        self.xi = np.broadcast_to(np.asarray(bridge.damping_ratio, float), (self.N,)).copy()

    def shapes(self, x):
        """phi (nw, N), dphi/dx (nw, N) at wheel positions x (zero off the span)."""
        on = ((x >= 0.0) & (x <= self.L))[:, None]
        arg = x[:, None] * self.kn
        return np.sin(arg) * on, np.cos(arg) * self.kn * on

    def midspan_row(self):
        return np.sin(self.kn * self.L / 2.0)


class _Deck:
    """Grillage through its public modes, tabulated along each wheel line (5 mm, linear)."""

    H = 0.005

    def __init__(self, bridge, wheel_y):
        self.bridge = bridge
        self.L = float(bridge.length)
        self.N = int(bridge.n_modes)
        self.w = 2.0 * np.pi * np.asarray(bridge.natural_frequencies, float)
        self.Mn = np.asarray(bridge.modal_masses, float)
        self.xi = np.asarray(bridge.damping_ratios, float)
        self.nx = int(np.ceil(self.L / self.H))
        self.h = self.L / self.nx
        xg = np.arange(self.nx + 1) * self.h
        self.wheel_y = np.asarray(wheel_y, float)
        self.ys, self.line = np.unique(self.wheel_y, return_inverse=True)
        # (lines, nx + 1, N)
        self.phi = np.stack([np.asarray(bridge.mode_shapes(xg, np.full_like(xg, y))).T
                             for y in self.ys])
        self.dphi = np.stack([np.asarray(bridge.mode_slopes(xg, np.full_like(xg, y))).T
                              for y in self.ys])

    def shapes(self, x):
        on = (x >= 0.0) & (x <= self.L)
        u = np.clip(x, 0.0, self.L) / self.h
        i = np.minimum(np.floor(u).astype(int), self.nx - 1)
        f = (u - i)[:, None]
        ln = self.line
        p = self.phi[ln, i] * (1.0 - f) + self.phi[ln, i + 1] * f
        d = self.dphi[ln, i] * (1.0 - f) + self.dphi[ln, i + 1] * f
        return np.where(on[:, None], p, 0.0), np.where(on[:, None], d, 0.0)

    def girder_rows(self, x):
        """(n_girders, N): phi_n(x, y_i) on every girder line."""
        yg = np.asarray(self.bridge.girder_positions, float)
        return np.asarray(self.bridge.mode_shapes(np.full_like(yg, x), yg)).T


# ---------------------------------------------------------------------------------------------
# The coupled system
# ---------------------------------------------------------------------------------------------
@dataclass
class Ref3DResult:
    """Output of :func:`reference_crossing_3d` on the grid ``t``."""

    t: np.ndarray
    deflection: np.ndarray       # (n_t, n_out): midspan (beam) or each girder's (grillage) [m]
    static: np.ndarray           # (n_t, n_out) under the static wheel loads [m]
    dlf: np.ndarray              # (n_out,)
    contact_force: np.ndarray    # (n_t, 4) wheel loads P_w, wheels FL, FR, RL, RR [N]
    tire_force: np.ndarray       # (n_t, 4) tire force increments felt by the truck [N]
    q: np.ndarray                # (n_t, 7) truck DOFs (DOF_NAMES)
    qd: np.ndarray               # (n_t, 7)
    lifted: np.ndarray           # (4,) a wheel load reached zero at an output time
    truck: Truck3D
    n_rhs: int
    wall_time: float
    deflection_ma: np.ndarray = None   # (n_t, n_out) by the mode-acceleration method [m]
    dlf_ma: np.ndarray = None
    extra: dict = field(default_factory=dict)


class _System:
    def __init__(self, tr: Truck3D, bridge, speed, profiles, approach_length, lift_off,
                 lateral_position):
        self.tr = tr
        self.V = float(speed)
        self.x0 = -float(approach_length)
        self.lift_off = bool(lift_off)
        if type(bridge).__name__ == "SimplySupported":
            self.br = _Beam(bridge)
        elif type(bridge).__name__ == "Grillage":
            self.br = _Deck(bridge, float(lateral_position) + tr.lateral)
        else:
            raise TypeError("the 3-D reference knows a simple span and a Grillage")
        self.N = self.br.N
        self.two_xi_w = 2.0 * self.br.xi * self.br.w
        self.w2 = self.br.w**2
        self.Minv = np.diag(1.0 / np.diag(tr.mass))
        self.MinvK = self.Minv @ tr.stiffness
        self.MinvC = self.Minv @ tr.damping
        self.MinvR = self.Minv @ tr.rows.T          # (7, 4)
        px, pz = [], []
        for p in profiles:
            if p is None:
                px.append(np.array([-1e9, 1e9])); pz.append(np.zeros(2))
            else:
                px.append(np.asarray(p[0], float)); pz.append(np.asarray(p[1], float))
        self.px, self.pz = px, pz
        self.slope = [np.diff(z) / np.diff(x) for x, z in zip(px, pz)]
        self.piece = None                  # frozen (intercept, slope) per wheel, or None
        self.wheels_on = [np.flatnonzero(tr.track == k) for k in (0, 1)]
        self.n_rhs = 0

    def _line(self, x):
        """(elevation, slope) of the piece under each wheel at x: linear interpolation of its
        track's samples, flat beyond the ends."""
        r = np.empty(4)
        rp = np.empty(4)
        for k in (0, 1):
            w = self.wheels_on[k]
            px, pz, sl = self.px[k], self.pz[k], self.slope[k]
            xw = x[w]
            i = np.clip(np.searchsorted(px, xw, side="right") - 1, 0, sl.size - 1)
            inside = (xw >= px[0]) & (xw <= px[-1])
            r[w] = np.where(inside, pz[i] + sl[i] * (xw - px[i]),
                            np.where(xw < px[0], pz[0], pz[-1]))
            rp[w] = np.where(inside, sl[i], 0.0)
        return r, rp

    def road(self, x):
        """Elevation and slope under each wheel: the frozen pieces (``set_pieces``) or located."""
        if self.piece is not None:
            c0, sl = self.piece
            return c0 + sl * x, sl
        return self._line(x)

    def set_pieces(self, t_mid=None):
        """Freeze each wheel's linear piece of its track at time t_mid (None: unfreeze)."""
        if t_mid is None:
            self.piece = None
            return
        x = self.x0 + self.V * t_mid - self.tr.offsets
        r, rp = self._line(x)
        self.piece = (r - rp * x, rp)

    def contact(self, t, s):
        """Wheel positions, mode shapes, deck loads P and tire forces felt by the truck."""
        tr, N = self.tr, self.N
        q, qd, z, zd = s[:7], s[7:14], s[14:14 + N], s[14 + N:]
        x = self.x0 + self.V * t - tr.offsets
        phi, dphi = self.br.shapes(x)
        v = phi @ z
        vd = phi @ zd + self.V * (dphi @ z)
        r, rp = self.road(x)
        u = r - v
        ud = self.V * rp - vd
        TF = tr.kt * (tr.rows @ q - u) + tr.ct * (tr.rows @ qd - ud)
        if self.lift_off:
            TF = np.minimum(TF, tr.W)
        return x, phi, tr.W - TF, TF

    def rhs(self, t, s):
        self.n_rhs += 1
        N = self.N
        q, qd, z, zd = s[:7], s[7:14], s[14:14 + N], s[14 + N:]
        x, phi, P, TF = self.contact(t, s)
        out = np.empty_like(s)
        out[:7] = qd
        out[7:14] = -self.MinvK @ q - self.MinvC @ qd - self.MinvR @ TF
        out[14:14 + N] = zd
        out[14 + N:] = (P @ phi) / self.br.Mn - self.two_xi_w * zd - self.w2 * z
        return out

    def initial_state(self):
        """Static equilibrium on the two local profiles, bridge at rest."""
        tr = self.tr
        self.set_pieces()
        r, _ = self.road(self.x0 - tr.offsets)
        A = tr.stiffness + tr.rows.T @ (tr.kt[:, None] * tr.rows)
        b = tr.rows.T @ (tr.kt * r)
        s = np.zeros(14 + 2 * self.N)
        s[:7] = np.linalg.solve(A, b)
        return s

    def breakpoints(self, t_end):
        tr = self.tr
        ts = []
        for w in range(4):
            xs = np.concatenate([self.px[tr.track[w]][1:-1], [0.0, self.br.L]])
            tk = (xs - self.x0 + tr.offsets[w]) / self.V
            ts.append(tk[(tk > 0) & (tk < t_end)])
        return np.unique(np.concatenate(ts))


def reference_crossing_3d(truck, bridge, speed, profiles=(None, None), *, approach_length=20.0,
                          lift_off=True, lateral_position=0.0, dt=0.001, t_eval=None,
                          rtol=1e-10, atol=1e-12, max_step=1e-3, x_out=None) -> Ref3DResult:
    """One crossing of a 3-D RigidTruck by direct integration of the coupled equations.

    Parameters
    ----------
    truck : dlfkit.vehicles.RigidTruck
        ``model="3d"``, lumped groups, ``LinearSuspension``; public fields only are read.
    bridge : dlfkit.Bridge or dlfkit.bridges.Grillage
    speed : float
        [m/s].
    profiles : (left, right)
        Each ``(x, z)`` samples (x from the left support [m], elevation up [m]) or None (flat).
    approach_length : float
        Front axle before the left support at the start [m].
    lift_off : bool
        Clamp wheel loads at zero.
    lateral_position : float
        The truck's centre line across a grillage [m from the bridge axis].
    dt, t_eval
        Output grid: ``t_eval`` or ``k dt`` up to the rear axle leaving the deck.
    x_out : float, optional
        Where the deflection is reported [m]; default midspan.
    """
    t0 = time.perf_counter()
    tr = truck3d(truck)
    sy = _System(tr, bridge, speed, profiles, approach_length, lift_off, lateral_position)
    L = sy.br.L
    t_end = (approach_length + L + tr.offsets.max()) / float(speed)
    if t_eval is None:
        t_eval = np.arange(int(np.ceil(t_end / dt - 1e-9)) + 1) * dt
    t_eval = np.asarray(t_eval, float)
    t_stop = max(t_end, float(t_eval[-1]))
    edges = np.unique(np.concatenate([[0.0], sy.breakpoints(t_stop), [t_stop]]))
    # merge breakpoints closer than 1 ns (coincident knots of the two tracks / axles)
    edges = edges[np.concatenate([[True], np.diff(edges) > 1e-9])]
    edges[-1] = t_stop
    s = sy.initial_state()
    N = sy.N
    av = np.full(s.size, atol)
    av[7:14] *= 100.0
    av[14 + N:] *= 100.0
    Y = np.empty((t_eval.size, s.size))
    j = 0
    for a, b in zip(edges[:-1], edges[1:]):
        k = np.searchsorted(t_eval, b, side="right" if b == edges[-1] else "left")
        sy.set_pieces(0.5 * (a + b))
        te = None if k == j else (t_eval[j:k] if t_eval[k - 1] == b else
                                  np.append(t_eval[j:k], b))
        sol = solve_ivp(sy.rhs, (a, b), s, method="DOP853", rtol=rtol, atol=av,
                        max_step=max_step, t_eval=te, first_step=min(b - a, max_step))
        if sol.status != 0:
            raise RuntimeError(f"solve_ivp failed on [{a}, {b}]: {sol.message}")
        Y[j:k] = sol.y[:, :k - j].T
        j = k
        s = sol.y[:, -1]
    sy.set_pieces()
    z = Y[:, 14:14 + N]
    xo = 0.5 * L if x_out is None else float(x_out)
    xw = sy.x0 + float(speed) * t_eval[:, None] - tr.offsets[None, :]
    if isinstance(sy.br, _Beam):
        rows = np.sin(sy.br.kn * xo)[None, :]
        ei = float(bridge.flexural_rigidity)
        # static deflection at xo under a unit load at a (closed form, simple span)
        a_ = np.clip(xw, 0.0, L)
        lo, hi = np.minimum(a_, xo), np.maximum(a_, xo)
        g = lo * (L - hi) * (2 * L * hi - hi**2 - lo**2) / (6 * ei * L)
        infl = np.where((xw >= 0) & (xw <= L), g, 0.0)[:, :, None]      # (n_t, 4, 1)
    else:
        from dlfkit.responses import Deflection
        rows = sy.br.girder_rows(xo)
        yw = np.broadcast_to(sy.br.wheel_y, xw.shape)
        infl = np.stack([bridge.influence(Deflection(xo, girder=i), xw, yw)
                         for i in range(rows.shape[0])], axis=2)         # (n_t, 4, n_girders)
    static = np.einsum("tkr,k->tr", infl, tr.W)
    defl = z @ rows.T
    P = np.empty((t_eval.size, 4))
    TF = np.empty((t_eval.size, 4))
    F = np.empty((t_eval.size, N))
    for i, (t, y) in enumerate(zip(t_eval, Y)):
        _, phi, P[i], TF[i] = sy.contact(t, y)
        F[i] = P[i] @ phi
    # mode acceleration: the exact static deflection under the wheel loads of the moment plus
    # each mode's dynamic part z_n - F_n / (M_n w_n^2)
    defl_ma = np.einsum("tkr,tk->tr", infl, P) + (z - F / (sy.br.Mn * sy.w2)) @ rows.T
    return Ref3DResult(t=t_eval, deflection=defl, static=static,
                       dlf=defl.max(axis=0) / static.max(axis=0), contact_force=P,
                       tire_force=TF, q=Y[:, :7], qd=Y[:, 7:14],
                       lifted=(P.min(axis=0) <= 0.0) if lift_off else np.zeros(4, bool),
                       truck=tr, n_rhs=sy.n_rhs, wall_time=time.perf_counter() - t0,
                       deflection_ma=defl_ma, dlf_ma=defl_ma.max(axis=0) / static.max(axis=0),
                       extra=dict(z=z, n_chunks=edges.size - 1))
