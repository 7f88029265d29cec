"""Independent reference solver for one vehicle crossing a simply supported girder bridge.

Written directly from the equations of docs/model.md (§2.2, §2.3,
§2.5, §2.6, §4.1, §6.1, §6.3, §7.1, §11.1, §11.2) and integrated with :func:`scipy.integrate.solve_ivp` at tight
tolerances. It shares nothing with the engine (``dlfkit._kernel``, ``dlfkit.simulation`` and the
matrix assembly in ``dlfkit.vehicles``) except the public parameters of the vehicle and bridge
dataclasses, which are the common inputs. Everything else - mass matrices (Eq 4 symmetric form,
Eq 7's c1..c6), static axle loads, the modal bridge, the leaf-spring ODE, the contact and lift-off
law, the static equilibrium start, the static influence line - is computed here.

Model (all vehicle DOFs upward from static equilibrium on a flat rigid road, no gravity):

* Bridge modes ``phi_n = sin(n pi x / L)``, ``M_n = m L / 2``,
  ``w_n = n^2 pi^2 sqrt(EI / (m L^4))``, ``z_n'' + 2 xi w_n z_n' + w_n^2 z_n = F_n / M_n``,
  ``F_n = sum_k P_k phi_n(x_k)`` over axle groups on the span; deflection ``v`` downward.
* Contact elevation ``u_k = r(x_k) - v(x_k, t)``; tire force increment
  ``TF_k = kt_k (y_k - u_k) + ct_k (y_k' - u_k')`` with
  ``u_k' = V r'(x_k) - sum_n [phi_n(x_k) z_n' + V phi_n'(x_k) z_n]``.
* Deck load ``P_k = W_k - TF_k`` clamped at 0 (lift-off): the axle then feels ``-W_k``.
* Suspension element between body point ``b`` and axle ``a``: compression
  ``delta = y_a - y_b``; force ``K delta + c delta' + h`` pushes the body up and the axle down;
  leaf springs (Fancher, docs/model.md §2.5) carry ``h' = |delta'| (F_c sign(delta') - h) / beta``.
* Start: static equilibrium on the profile with the leaf friction state at ``h0``; bridge at rest.
* DLF = max over the output grid of the midspan deflection / max over the same grid of the exact
  static midspan deflection ``sum_k W_k a (3 L^2 - 4 a^2) / (48 EI)``, ``a = min(x_k, L - x_k)``.

The profile is read by plain linear interpolation of the given samples (what
:func:`numpy.interp` does), ``r'`` being the slope of the current segment (flat beyond the ends).

Integration: DOP853, rtol 1e-10, atol 1e-13 m on displacements (x100 on velocities, F_c x 1e-10
on leaf friction states), max_step 0.5 ms. The right-hand side has kinks wherever an axle passes
a profile knot (its slope jumps), so by default the crossing is integrated chunk by chunk between
those times, each chunk on one fixed linear piece of the profile (smooth inside); this is 3-5x
cheaper than letting the step control shrink at every kink and agrees with it to ~1e-8.
The right-hand side exists twice: ``_System.rhs_plain`` (numpy, the readable one) and a scalar
transcription compiled with numba (``compiled=True``, default); the tests check they agree.
"""

from __future__ import annotations

import math
import time
from dataclasses import dataclass, field

import numpy as np
from scipy.integrate import solve_ivp

try:  # the compiled right-hand side is a transcription of _System.rhs_plain (checked in tests)
    import numba
except ImportError:  # pragma: no cover
    numba = None

G = 9.80665

__all__ = ["RefVehicle", "ReferenceResult", "reference_vehicle", "reference_crossing",
           "cosine_profile", "rigid_truck_mass_matrix", "tractor_trailer_mass_matrix",
           "static_midspan"]


# ---------------------------------------------------------------------------------------------
# Vehicle models, built from the paper's formulas
# ---------------------------------------------------------------------------------------------
def rigid_truck_mass_matrix(m1, iy, s, a1, m_front, m_rear):
    """4x4 mass matrix of Eq 4 in DOFs (y1, y2, y3, y4); body block in symmetric form (§1.3)."""
    a2 = 1.0 - a1
    j = iy / s**2
    M = np.zeros((4, 4))
    M[0, 0] = m1 * a2**2 + j
    M[0, 1] = M[1, 0] = m1 * a1 * a2 - j
    M[1, 1] = m1 * a1**2 + j
    M[2, 2] = m_front
    M[3, 3] = m_rear
    return M


def tractor_trailer_mass_matrix(m1, m2, i1, i2, s1, s2, a1, a3, a5, m3, m4, m5):
    """6x6 mass matrix of Eq 7 (c1..c6) in DOFs (y1, ..., y6) (docs/model.md §2.3)."""
    a2, a4, a6 = 1.0 - a1, 1.0 - a3, 1.0 - a5
    c1 = i2 * a4**2 / s2**2 + i1 / s1**2 + a2**2 * m1 + a4**2 * a6**2 * m2
    c2 = i2 * a3 * a4 / s2**2 - i1 / s1**2 + a1 * a2 * m1 + a3 * a4 * a6**2 * m2
    c3 = a4 * a5 * a6 * m2 - i2 * a4 / s2**2
    c4 = i2 * a3**2 / s2**2 + i1 / s1**2 + a1**2 * m1 + a3**2 * a6**2 * m2
    c5 = a3 * a5 * a6 * m2 - i2 * a3 / s2**2
    c6 = a5**2 * m2 + i2 / s2**2
    M = np.zeros((6, 6))
    M[:3, :3] = [[c1, c2, c3], [c2, c4, c5], [c3, c5, c6]]
    M[3, 3], M[4, 4], M[5, 5] = m3, m4, m5
    return M


def _kinetic_energy_mass_matrix(jac_rows, masses):
    """J^T diag(masses) J: mass matrix from rigid-body velocity Jacobians (for self-checks)."""
    J = np.asarray(jac_rows, float)
    return J.T @ np.diag(masses) @ J


@dataclass
class RefVehicle:
    """A vehicle in the reference's own terms.

    ``mass`` (n x n); ``springs`` list of (body_dof, axle_dof, K, c, F_c, beta, h0) with
    ``F_c = 0`` for a linear element; contacts: ``contact_dof`` (-1 = no DOF, a moving force),
    ``kt``, ``ct``, static loads ``W`` and ``offsets`` behind the front axle.
    """

    mass: np.ndarray
    springs: list
    contact_dof: np.ndarray
    kt: np.ndarray
    ct: np.ndarray
    W: np.ndarray
    offsets: np.ndarray
    leaf: np.ndarray = field(default=None)  # bool per spring
    contact_rows: np.ndarray = field(default=None)   # (n_contacts, n): tire deflection rows

    def __post_init__(self):
        self.leaf = np.array([sp[4] > 0 or sp[6] != 0 for sp in self.springs], bool)
        if self.contact_rows is None:
            rows = np.zeros((self.W.size, self.mass.shape[0]))
            for k, d in enumerate(self.contact_dof):
                if d >= 0:
                    rows[k, d] = 1.0
            self.contact_rows = rows

    @property
    def n_dof(self):
        return self.mass.shape[0]


def _susp(s):
    """(K, c, F_c, beta, h0) of a LinearSuspension or LeafSpring, read from public fields."""
    name = type(s).__name__
    if name == "LinearSuspension":
        return float(s.stiffness), float(s.damping), 0.0, 1.0, 0.0
    if name == "LeafSpring":
        fc = float(s.friction)
        return (float(s.rate), float(s.shock_damping), fc, float(s.decay_length),
                float(s.initial_friction) * fc)
    raise TypeError(f"unknown suspension {name}")


def reference_vehicle(vehicle) -> RefVehicle:
    """Translate a dlfkit vehicle dataclass (public fields only) into a :class:`RefVehicle`."""
    name = type(vehicle).__name__
    if name == "MovingForce":
        W = np.asarray(vehicle.loads, float)
        offs = np.concatenate([[0.0], np.cumsum(np.asarray(vehicle.axle_spacings, float))])
        n = W.size
        return RefVehicle(np.zeros((0, 0)), [], np.full(n, -1), np.zeros(n), np.zeros(n), W,
                          offs)
    if name == "SprungMass":
        m = float(vehicle.mass)
        return RefVehicle(np.array([[m]]), [], np.array([0]), np.array([float(vehicle.stiffness)]),
                          np.array([float(vehicle.damping)]), np.array([m * G]), np.array([0.0]))
    if name == "RigidTruck":
        m1, iy, s, a1 = (vehicle.body_mass, vehicle.pitch_inertia, vehicle.axle_spacing,
                         vehicle.cg_fraction)
        mf, mr = vehicle.axle_masses
        M = rigid_truck_mass_matrix(m1, iy, s, a1, mf, mr)
        springs = [(0, 2) + _susp(vehicle.suspensions[0]), (1, 3) + _susp(vehicle.suspensions[1])]
        W = np.array([m1 * G * (1.0 - a1) + mf * G, m1 * G * a1 + mr * G])
        return RefVehicle(M, springs, np.array([2, 3]), np.asarray(vehicle.tire_stiffness, float),
                          np.asarray(vehicle.tire_damping, float), W, np.array([0.0, s]))
    if getattr(vehicle, "axle_groups", None) is not None and any(
            len(g.axle_offsets) > 1 for g in vehicle.axle_groups):
        return _walking_beam_vehicle(vehicle)
    if name == "TractorTrailer":
        v = vehicle
        m1, m2, i1, i2 = v.tractor_mass, v.trailer_mass, v.tractor_inertia, v.trailer_inertia
        s1, s2 = v.tractor_wheelbase, v.trailer_wheelbase
        a1, a3, a5 = v.tractor_cg_fraction, v.fifth_wheel_fraction, v.trailer_cg_fraction
        m3, m4, m5 = v.axle_masses
        M = tractor_trailer_mass_matrix(m1, m2, i1, i2, s1, s2, a1, a3, a5, m3, m4, m5)
        springs = [(0, 3) + _susp(v.suspensions[0]), (1, 4) + _susp(v.suspensions[1]),
                   (2, 5) + _susp(v.suspensions[2])]
        p0 = m2 * G * (1.0 - a5)
        W = np.array([m1 * G * (1.0 - a1) + p0 * (1.0 - a3) + m3 * G,
                      m1 * G * a1 + p0 * a3 + m4 * G,
                      m2 * G * a5 + m5 * G])
        return RefVehicle(M, springs, np.array([3, 4, 5]), np.asarray(v.tire_stiffness, float),
                          np.asarray(v.tire_damping, float), W,
                          np.array([0.0, s1, a3 * s1 + s2]))
    raise TypeError(f"reference solver does not know vehicle type {name}")


def _walking_beam_vehicle(v) -> RefVehicle:
    """A tractor-semitrailer or single unit whose tandems are walking beams, in own terms.

    DOFs: the body DOFs of Eq 4 / Eq 7, then per group its bounce ``y_g`` (at the group
    centre, under the body point the suspension acts on) and, for a walking beam, its pitch
    ``theta_g``; axle ``j`` of a beam deflects its tires by ``y_g + e_j theta_g``. A beam's
    static axle loads follow from its moment balance about the centre (suspension and beam
    weight act there): ``P_1 = W e_2 / (e_2 - e_1)``, ``P_2 = -W e_1 / (e_2 - e_1)``.
    """
    groups = v.axle_groups
    for g in groups:
        if g.arrangement not in ("lumped", "walking_beam") or len(g.axle_offsets) > 2:
            raise TypeError("the reference knows lumped groups and two-axle walking beams")
    if type(v).__name__ == "TractorTrailer":
        m1, m2, i1, i2 = v.tractor_mass, v.trailer_mass, v.tractor_inertia, v.trailer_inertia
        s1, s2 = v.tractor_wheelbase, v.trailer_wheelbase
        a1, a3, a5 = v.tractor_cg_fraction, v.fifth_wheel_fraction, v.trailer_cg_fraction
        Mb = tractor_trailer_mass_matrix(m1, m2, i1, i2, s1, s2, a1, a3, a5, 1.0, 1.0, 1.0)[:3, :3]
        p0 = m2 * G * (1.0 - a5)
        group_w = [m1 * G * (1.0 - a1) + p0 * (1.0 - a3), m1 * G * a1 + p0 * a3, m2 * G * a5]
        centres = [0.0, s1, a3 * s1 + s2]
    else:
        m1, iy, s, a1 = v.body_mass, v.pitch_inertia, v.axle_spacing, v.cg_fraction
        Mb = rigid_truck_mass_matrix(m1, iy, s, a1, 1.0, 1.0)[:2, :2]
        group_w = [m1 * G * (1.0 - a1), m1 * G * a1]
        centres = [0.0, s]
    nb = Mb.shape[0]
    n = nb + sum(2 if len(g.axle_offsets) == 2 else 1 for g in groups)
    M = np.zeros((n, n))
    M[:nb, :nb] = Mb
    springs, rows, kt, ct, W, offs = [], [], [], [], [], []
    at = nb
    for gi, g in enumerate(groups):
        load = group_w[gi] + g.mass * G
        M[at, at] = g.mass
        springs.append((gi, at) + _susp(v.suspensions[gi]))
        if len(g.axle_offsets) == 1:
            r = np.zeros(n); r[at] = 1.0
            rows.append(r); kt.append(g.tire_stiffness); ct.append(g.tire_damping)
            W.append(load); offs.append(centres[gi])
            at += 1
            continue
        M[at + 1, at + 1] = g.pitch_inertia
        e1, e2 = g.axle_offsets
        for e, share in ((e1, e2 / (e2 - e1)), (e2, -e1 / (e2 - e1))):
            r = np.zeros(n); r[at], r[at + 1] = 1.0, e
            rows.append(r); kt.append(g.tire_stiffness); ct.append(g.tire_damping)
            W.append(load * share); offs.append(centres[gi] + e)
        at += 2
    offs = np.array(offs)
    order = np.argsort(offs, kind="stable")
    return RefVehicle(M, springs, np.full(len(W), -2), np.array(kt)[order], np.array(ct)[order],
                      np.array(W)[order], offs[order] - offs[order[0]],
                      contact_rows=np.array(rows)[order])


def static_midspan(bridge, positions, loads):
    """Exact static midspan deflection [m] under point loads (zero for loads off the span)."""
    L, ei = float(bridge.span), float(bridge.flexural_rigidity)
    x = np.asarray(positions, float)
    a = np.minimum(x, L - x)
    g = np.where((x >= 0) & (x <= L), a * (3 * L**2 - 4 * a**2) / (48 * ei), 0.0)
    return np.sum(g * np.asarray(loads, float), axis=-1)


# ---------------------------------------------------------------------------------------------
# Road profile helper (deterministic, for the tests and the benchmark)
# ---------------------------------------------------------------------------------------------
def cosine_profile(start, end, dx=0.02, a=0.0098e-4, n=1.92, gamma=(0.05, 3.0), n_waves=50,
                   seed=0):
    """Sum of ``n_waves`` cosines, amplitudes ``sqrt(4 S(g) dg)`` with ``S = a g^-n`` [m^3].

    Spatial frequencies at the midpoints of ``n_waves`` equal bands of ``gamma`` (cycles/m),
    phases from ``numpy.random.default_rng(seed)``. Returns ``(x, z)`` sampled every ``dx``.
    """
    rng = np.random.default_rng(seed)
    dg = (gamma[1] - gamma[0]) / n_waves
    g = gamma[0] + dg * (np.arange(n_waves) + 0.5)
    amp = np.sqrt(4.0 * a * g**-n * dg)
    theta = rng.uniform(0.0, 2.0 * np.pi, n_waves)
    x = np.arange(int(round((end - start) / dx)) + 1) * dx + start
    z = (amp[:, None] * np.cos(2.0 * np.pi * g[:, None] * x[None, :] - theta[:, None])).sum(0)
    return x, z


# ---------------------------------------------------------------------------------------------
# The coupled system
# ---------------------------------------------------------------------------------------------
@dataclass
class ReferenceResult:
    """Output of :func:`reference_crossing` on the grid ``t``."""

    t: np.ndarray
    midspan: np.ndarray          # dynamic midspan deflection, downward [m]
    static: np.ndarray           # exact static midspan deflection at the same axle positions [m]
    dlf: float
    max_dynamic: float
    max_static: float
    contact_force: np.ndarray    # (n_t, n_axles) deck/road load P_k >= 0 (if lift_off) [N]
    vehicle_displacement: np.ndarray  # (n_t, n_dof) [m]
    lifted: np.ndarray           # (n_axles,) bool: P_k reached 0 at some output time
    min_contact_force: np.ndarray
    static_loads: np.ndarray
    n_rhs: int
    wall_time: float
    extra: dict = field(default_factory=dict)


class _System:
    def __init__(self, rv: RefVehicle, bridge, speed, profile_x, profile_z, approach_length,
                 lift_off):
        self.rv = rv
        self.V = float(speed)
        self.N = int(bridge.n_modes)
        self.nvec = np.arange(1, self.N + 1, dtype=float)
        self.tab = None
        if type(bridge).__name__ == "SimplySupported":
            # sine modes from the beam's own data (not from dlfkit's mode functions)
            self.L = float(bridge.span)
            m, ei = float(bridge.mass_per_length), float(bridge.flexural_rigidity)
            self.w = self.nvec**2 * np.pi**2 * math.sqrt(ei / (m * self.L**4))
            self.Mn = 0.5 * m * self.L
            xi = np.broadcast_to(np.asarray(bridge.damping_ratio, float), (self.N,))
        else:
            # any other bridge: its modes tabulated on a fine grid and interpolated linearly
            # here (the engine evaluates them exactly), frequencies and modal masses as given
            self.L = float(bridge.length)
            xg = np.linspace(0.0, self.L, int(np.ceil(self.L / 0.005)) + 1)
            self.tab = (xg, np.asarray(bridge.mode_shapes(xg)), np.asarray(bridge.mode_slopes(xg)))
            self.w = np.asarray(bridge.angular_frequencies, float)
            self.Mn = np.asarray(bridge.modal_masses, float)
            xi = np.asarray(bridge.damping_ratios, float)
        self.two_xi_w = 2.0 * xi * self.w
        self.w2 = self.w**2
        self.kn = self.nvec * np.pi / self.L
        self.x0 = -float(approach_length)
        self.lift_off = bool(lift_off)
        self.n = rv.n_dof
        self.Minv = np.linalg.inv(rv.mass) if self.n else np.zeros((0, 0))
        sp = rv.springs
        self.sb = np.array([s[0] for s in sp], int)
        self.sa = np.array([s[1] for s in sp], int)
        self.sK = np.array([s[2] for s in sp], float)
        self.sc = np.array([s[3] for s in sp], float)
        self.sFc = np.array([s[4] for s in sp], float)
        self.sbeta = np.array([s[5] for s in sp], float)
        self.sh0 = np.array([s[6] for s in sp], float)
        self.leaf_idx = np.flatnonzero(rv.leaf)
        self.nl = self.leaf_idx.size
        self.cd = rv.contact_dof
        self.rows = rv.contact_rows
        self.has_dof = np.any(self.rows != 0, axis=1)
        self.cdv = self.cd[self.has_dof]
        self.unit_rows = bool(np.all(self.cd >= -1))    # every tire on one DOF
        if profile_x is None:
            self.px = np.array([-1e9, 1e9])
            self.pz = np.zeros(2)
        else:
            self.px = np.asarray(profile_x, float)
            self.pz = np.asarray(profile_z, float)
        self.slope = np.diff(self.pz) / np.diff(self.px)
        self.n_rhs = 0
        self.freeze_seg = np.zeros(rv.W.size, bool)
        self.freeze_on = np.zeros(rv.W.size, bool)
        self.seg = np.full(rv.W.size, -1, np.int64)
        self.onf = np.full(rv.W.size, -1, np.int64)
        self._args = self._fast_args()

    # layout of the state: q (n), qd (n), h (nl), z (N), zd (N)
    def split(self, s):
        n, nl, N = self.n, self.nl, self.N
        return (s[:n], s[n:2 * n], s[2 * n:2 * n + nl], s[2 * n + nl:2 * n + nl + N],
                s[2 * n + nl + N:])

    def locate(self, x):
        """Profile piece under each x: segment index, -2 before the samples, -3 after."""
        x = np.asarray(x, float)
        i = np.clip(np.searchsorted(self.px, x, side="right") - 1, 0, self.slope.size - 1)
        return np.where(x < self.px[0], -2, np.where(x > self.px[-1], -3, i))

    def road(self, x, seg=None):
        """Linear interpolation of the samples and the segment slope (flat beyond the ends).

        ``seg`` fixes the piece per axle (a chunk between breakpoints stays on one linear piece,
        also for x a rounding error beyond its end); None locates it from x.
        """
        seg = self.locate(x) if seg is None else seg
        i = np.clip(seg, 0, self.slope.size - 1)
        r = self.pz[i] + self.slope[i] * (x - self.px[i])
        rp = self.slope[i]
        r = np.where(seg == -2, self.pz[0], np.where(seg == -3, self.pz[-1], r))
        rp = np.where(seg < 0, 0.0, rp)
        return r, rp

    def pieces(self, t_mid):
        """Profile piece and on-span flag of each axle at the times t_mid, for the frozen axles
        (-1 elsewhere: located pointwise). Shapes (t_mid.size, n_axles)."""
        t_mid = np.atleast_1d(np.asarray(t_mid, float))
        x = self.x0 + self.V * t_mid[:, None] - self.rv.offsets[None, :]
        seg = np.where(self.freeze_seg, self.locate(x), -1).astype(np.int64)
        onf = np.where(self.freeze_on, (x >= 0.0) & (x <= self.L), -1).astype(np.int64)
        return seg, onf

    def set_piece(self, seg=None, onf=None):
        """Freeze the pieces for the next chunk (in place: the compiled arguments see it)."""
        self.seg[:] = -1 if seg is None else seg
        self.onf[:] = -1 if onf is None else onf

    def contact(self, t, s):
        """Axle positions, deck loads P, tire force increments felt by the vehicle, etc."""
        q, qd, h, z, zd = self.split(s)
        rv = self.rv
        x = self.x0 + self.V * t - rv.offsets
        on = np.where(self.onf >= 0, self.onf == 1, (x >= 0.0) & (x <= self.L))
        if self.tab is None:
            arg = np.outer(x, self.kn)                   # (na, N)
            phi = np.where(on[:, None], np.sin(arg), 0.0)
            dphi = np.where(on[:, None], np.cos(arg) * self.kn, 0.0)
        else:
            xg, shp, slp = self.tab
            xc = np.clip(x, 0.0, self.L)
            phi = np.where(on[:, None], np.array([np.interp(xc, xg, f) for f in shp]).T, 0.0)
            dphi = np.where(on[:, None], np.array([np.interp(xc, xg, f) for f in slp]).T, 0.0)
        v = phi @ z
        vdot = phi @ zd + self.V * (dphi @ z)
        r, rp = self.road(x, np.where(self.seg == -1, self.locate(x), self.seg))
        u = r - v
        ud = self.V * rp - vdot
        TF = np.zeros(rv.W.size)
        hd = self.has_dof
        y, yd = self.rows @ q, self.rows @ qd
        TF[hd] = rv.kt[hd] * (y[hd] - u[hd]) + rv.ct[hd] * (yd[hd] - ud[hd])
        if self.lift_off:
            TFe = np.minimum(TF, rv.W)
        else:
            TFe = TF
        P = rv.W - TFe
        return x, on, phi, P, TFe

    def rhs_plain(self, t, s):
        """Right-hand side written with numpy, term by term as in the module docstring."""
        self.n_rhs += 1
        q, qd, h, z, zd = self.split(s)
        x, on, phi, P, TFe = self.contact(t, s)
        out = np.empty_like(s)
        n, nl = self.n, self.nl
        if n:
            f = np.zeros(n)
            f -= self.rows.T @ np.where(self.has_dof, TFe, 0.0)
            if self.sb.size:
                delta = q[self.sa] - q[self.sb]
                ddot = qd[self.sa] - qd[self.sb]
                hh = np.zeros(self.sb.size)
                hh[self.leaf_idx] = h
                Fs = self.sK * delta + self.sc * ddot + hh
                np.add.at(f, self.sb, Fs)
                np.subtract.at(f, self.sa, Fs)
                if nl:
                    dl = ddot[self.leaf_idx]
                    out[2 * n:2 * n + nl] = (np.abs(dl) * (self.sFc[self.leaf_idx] * np.sign(dl) - h)
                                             / self.sbeta[self.leaf_idx])
            out[:n] = qd
            out[n:2 * n] = self.Minv @ f
        F = (P * on) @ phi                               # (N,)
        N0 = 2 * n + nl
        out[N0:N0 + self.N] = zd
        out[N0 + self.N:] = F / self.Mn - self.two_xi_w * zd - self.w2 * z
        return out

    def _fast_args(self):
        rv = self.rv
        leafpos = np.full(self.sb.size, -1, np.int64)
        leafpos[self.leaf_idx] = np.arange(self.nl)
        if self.tab is None:        # sine modes: the tables are not read
            tab_x, tab_phi, tab_dphi = np.zeros(2), np.zeros((self.N, 2)), np.zeros((self.N, 2))
        else:
            tab_x, tab_phi, tab_dphi = (np.ascontiguousarray(a, float) for a in self.tab)
        Mn = np.broadcast_to(np.asarray(self.Mn, float), (self.N,)).copy()
        return (self.n, self.nl, self.N, self.V, self.L, self.x0, rv.offsets.astype(float),
                rv.W.astype(float), rv.kt.astype(float), rv.ct.astype(float),
                np.ascontiguousarray(self.rows, float), self.has_dof.astype(np.bool_),
                np.ascontiguousarray(self.Minv, float),
                self.sb.astype(np.int64), self.sa.astype(np.int64), self.sK, self.sc, self.sFc,
                self.sbeta, leafpos, self.px, self.pz, self.slope, self.kn, self.two_xi_w,
                self.w2, Mn, self.lift_off, self.seg, self.onf, self.tab is not None, tab_x,
                tab_phi, tab_dphi)

    def rhs_fast(self, t, s):
        """The same right-hand side compiled with numba (about 30x faster); any bridge (sine
        modes or tabulated ones) and any tire rows (one DOF, or a walking beam's two)."""
        self.n_rhs += 1
        out = np.empty_like(s)
        _rhs_compiled(float(t), s, out, *self._args)
        return out

    def initial_state(self):
        """Static equilibrium on the profile at t = 0 (leaf friction at h0), bridge at rest."""
        n, rv = self.n, self.rv
        s = np.zeros(2 * n + self.nl + 2 * self.N)
        if n == 0:
            return s
        K = np.zeros((n, n))
        b = np.zeros(n)
        x = self.x0 - rv.offsets
        r, _ = self.road(x)
        for k in np.flatnonzero(self.has_dof):
            K += rv.kt[k] * np.outer(self.rows[k], self.rows[k])
            b += rv.kt[k] * r[k] * self.rows[k]
        for (ib, ia, kk, c, fc, beta, h0) in rv.springs:
            K[ib, ib] += kk
            K[ia, ia] += kk
            K[ib, ia] -= kk
            K[ia, ib] -= kk
            # the friction force h0 pushes the body up and the axle down
            b[ib] += h0
            b[ia] -= h0
        s[:n] = np.linalg.solve(K, b)
        s[2 * n:2 * n + self.nl] = self.sh0[self.leaf_idx]
        return s

    def atol(self, base):
        n, nl, N = self.n, self.nl, self.N
        a = np.empty(2 * n + nl + 2 * N)
        a[:n] = base
        a[n:2 * n] = base * 100.0           # velocities ~ 100 rad/s x displacement
        fc = self.sFc[self.leaf_idx]
        a[2 * n:2 * n + nl] = np.where(fc > 0, fc, 1.0) * base * 1e3  # h ~ F_c x (1e-10 rel)
        a[2 * n + nl:2 * n + nl + N] = base
        a[2 * n + nl + N:] = base * 100.0
        return a

    def breakpoints(self, t_end, mode):
        """Times where the right-hand side is not smooth, and which flags a chunk may freeze.

        "auto": under every axle with a tire, the profile knots (``r'`` jumps: a kink in the
        axle acceleration, a jump with tire damping) and the span ends; "span": only the span
        ends under damped tires (``v'`` jumps there). Within a chunk between breakpoints the
        profile piece (and the on-span flag) of those axles is fixed, so the right-hand side is
        smooth even where rounding puts x a hair across a knot.
        """
        rv = self.rv
        na = rv.W.size
        self.freeze_seg = np.zeros(na, bool)
        self.freeze_on = np.zeros(na, bool)
        bps = []
        for k in np.flatnonzero(self.has_dof):
            xs = []
            if mode == "auto":
                xs.append(self.px[1:-1])
                self.freeze_seg[k] = True
            if mode == "auto" or rv.ct[k] > 0:
                xs.append(np.array([0.0, self.L]))
                self.freeze_on[k] = True
            if not xs:
                continue
            tk = (np.concatenate(xs) - self.x0 + rv.offsets[k]) / self.V
            bps.append(tk[(tk > 0) & (tk < t_end)])
        if not bps:
            return np.zeros(0)
        return np.unique(np.concatenate(bps))


def reference_crossing(vehicle, bridge, speed, profile_x=None, profile_z=None,
                       approach_length=25.0, lift_off=True, rtol=1e-10, atol=1e-13,
                       t_eval=None, dt=0.001, max_step=5e-4, method="DOP853",
                       breakpoints="auto", compiled=True, x_out=None) -> ReferenceResult:
    """One crossing by direct integration of the coupled equations with ``solve_ivp``.

    Parameters
    ----------
    vehicle : dlfkit vehicle dataclass (MovingForce, SprungMass, RigidTruck, TractorTrailer)
        Only its public fields are read.
    bridge : dlfkit bridge
        A simple span: only span, flexural_rigidity, mass_per_length, damping_ratio and n_modes
        are read (sine modes written here). Any other bridge (ContinuousBeam, ModalBridge): its
        modes are tabulated every 5 mm and interpolated linearly, with its frequencies, modal
        masses and damping ratios.
    speed : float
        [m/s].
    profile_x, profile_z : array_like, optional
        Road samples (x from the left support, elevation up) [m]; None = smooth road.
    approach_length : float
        Front axle start before the left support [m].
    lift_off : bool
        Clamp deck loads at zero (tension-free contact).
    rtol, atol : float
        Solver tolerances; ``atol`` applies to displacements [m] (velocities x100, leaf friction
        scaled by F_c x 1e3).
    t_eval : array_like, optional
        Output grid; default the engine's grid ``k dt``, ``k = 0 .. ceil(t_end / dt)``.
    max_step : float
        Largest solver step [s] (resolves the profile sampling and lift-off episodes).
    breakpoints : "auto", "span", None or array
        Restart the integration at these times, where the right-hand side is not smooth.
        "auto": every profile knot and span end under every axle with a tire; "span": only the
        span ends under damped tires; None: no restart (see :meth:`_System.breakpoints`).
        Restarting there lets the solver keep long steps instead of shrinking them at every
        kink; the result is the same to within the tolerance (tests check it).
    compiled : bool
        Use the numba transcription of the right-hand side (default) or the plain numpy one.
    x_out : float, optional
        Where the deflection is reported on a bridge other than a simple span [m]; default
        the middle of the first span.
    """
    t0 = time.perf_counter()
    rv = reference_vehicle(vehicle)
    sys = _System(rv, bridge, speed, profile_x, profile_z, approach_length, lift_off)
    t_end = (approach_length + sys.L + rv.offsets.max()) / float(speed)
    if t_eval is None:
        n_steps = int(np.ceil(t_end / dt - 1e-9))
        t_eval = np.arange(n_steps + 1) * dt
    t_eval = np.asarray(t_eval, float)
    t_stop = max(t_end, float(t_eval[-1]))
    if isinstance(breakpoints, str):
        if breakpoints not in ("auto", "span"):
            raise ValueError(f"breakpoints must be 'auto', 'span', None or times, got {breakpoints}")
        bps = sys.breakpoints(t_stop, breakpoints)
    elif breakpoints is None:
        bps = np.zeros(0)
    else:
        bps = np.asarray(breakpoints, float)
    edges = np.unique(np.concatenate([[0.0], bps[(bps > 0) & (bps < t_stop)], [t_stop]]))
    fun = sys.rhs_fast if (compiled and numba is not None) else sys.rhs_plain
    chunked = edges.size > 2
    seg_all, onf_all = sys.pieces(0.5 * (edges[:-1] + edges[1:]))
    s = sys.initial_state()
    atol_v = sys.atol(atol)
    Y = np.empty((t_eval.size, s.size))
    j = 0
    for c, (a, b) in enumerate(zip(edges[:-1], edges[1:])):
        # output points in [a, b) (the last chunk also takes b), plus b to carry the state on
        k = np.searchsorted(t_eval, b, side="right" if b == edges[-1] else "left")
        sys.set_piece(seg_all[c], onf_all[c])
        if k == j:
            te = None       # no output here: skip the dense-output interpolant
        elif t_eval[k - 1] == b:
            te = t_eval[j:k]
        else:
            te = np.append(t_eval[j:k], b)
        sol = solve_ivp(fun, (a, b), s, method=method, rtol=rtol, atol=atol_v,
                        max_step=max_step, t_eval=te,
                        first_step=min(b - a, max_step) if chunked else None)
        if sol.status != 0:
            raise RuntimeError(f"solve_ivp failed on [{a}, {b}]: {sol.message}")
        Y[j:k] = sol.y[:, :k - j].T
        j = k
        s = sol.y[:, -1]
    # post-processing on the grid
    n, nl, N = sys.n, sys.nl, sys.N
    z = Y[:, 2 * n + nl:2 * n + nl + N]
    xk = sys.x0 + float(speed) * t_eval[:, None] - rv.offsets[None, :]
    if sys.tab is None:
        midspan = z @ np.sin(sys.nvec * np.pi / 2.0)
        static = static_midspan(bridge, xk, rv.W)
    else:
        # deflection at x_out (default mid first span) by plain modal superposition, and its
        # static curve from the bridge's influence line
        xo = 0.5 * (bridge.supports[0] + bridge.supports[1]) if x_out is None else float(x_out)
        xg, shp, _ = sys.tab
        midspan = z @ np.array([np.interp(xo, xg, f) for f in shp])
        from dlfkit.responses import Deflection
        static = np.sum(bridge.influence(Deflection(xo), xk) * rv.W, axis=-1)
    sys.set_piece()
    P = np.array([sys.contact(t, y)[3] for t, y in zip(t_eval, Y)])
    min_P = P.min(axis=0)
    lifted = min_P <= 0.0 if lift_off else np.zeros(rv.W.size, bool)
    res = ReferenceResult(
        t=t_eval, midspan=midspan, static=static, dlf=float(midspan.max() / static.max()),
        max_dynamic=float(midspan.max()), max_static=float(static.max()), contact_force=P,
        vehicle_displacement=Y[:, :n], lifted=lifted, min_contact_force=min_P,
        static_loads=rv.W.copy(), n_rhs=sys.n_rhs, wall_time=time.perf_counter() - t0,
        extra=dict(h=Y[:, 2 * n:2 * n + nl], z=z, n_chunks=len(edges) - 1))
    return res



def _rhs_compiled_py(t, s, out, n, nl, N, V, L, x0, offs, W, kt, ct, rows, hasdof, Minv, sb, sa,
                     sK, sc,
                     sFc, sbeta, leafpos, px, pz, slope, kn, two_xi_w, w2, Mn, lift_off, seg,
                     onf, use_tab, tab_x, tab_phi, tab_dphi):
    """Scalar-loop transcription of :meth:`_System.rhs_plain` (compiled with numba below)."""
    na = W.size
    ns = sb.size
    z0 = 2 * n + nl
    f = np.zeros(n)
    F = np.zeros(N)
    ph = np.zeros(N)            # mode shapes under the axle (tabulated bridges)
    npx = px.size
    ng = tab_x.size
    for k in range(na):
        x = x0 + V * t - offs[k]
        if onf[k] >= 0:
            on = onf[k] == 1
        else:
            on = (x >= 0.0) and (x <= L)
        # bridge deflection and its total time derivative under the axle
        v = 0.0
        vdot = 0.0
        if on and use_tab:
            # linear interpolation of the tables at x clipped to the deck, as np.interp
            xc = min(max(x, 0.0), L)
            g = np.searchsorted(tab_x, xc, side="right") - 1
            if g > ng - 2:
                g = ng - 2
            if g < 0:
                g = 0
            w = (xc - tab_x[g]) / (tab_x[g + 1] - tab_x[g])
            for j in range(N):
                p = tab_phi[j, g] + (tab_phi[j, g + 1] - tab_phi[j, g]) * w
                dp = tab_dphi[j, g] + (tab_dphi[j, g + 1] - tab_dphi[j, g]) * w
                ph[j] = p
                v += p * s[z0 + j]
                vdot += p * s[z0 + N + j] + V * dp * s[z0 + j]
        elif on:
            for j in range(N):
                sj = math.sin(kn[j] * x)
                cj = math.cos(kn[j] * x)
                v += sj * s[z0 + j]
                vdot += sj * s[z0 + N + j] + V * kn[j] * cj * s[z0 + j]
        # road: linear piece (fixed per chunk, or located here), flat beyond the samples
        i = seg[k]
        if i == -1:
            if x < px[0]:
                i = -2
            elif x > px[npx - 1]:
                i = -3
            else:
                i = np.searchsorted(px, x, side="right") - 1
                if i > npx - 2:
                    i = npx - 2
        if i == -2:
            r = pz[0]
            rp = 0.0
        elif i == -3:
            r = pz[npx - 1]
            rp = 0.0
        else:
            r = pz[i] + slope[i] * (x - px[i])
            rp = slope[i]
        u = r - v
        ud = V * rp - vdot
        # the tire's vehicle end y = rows[k] . q (one DOF, or a walking beam's two)
        tf = 0.0
        if hasdof[k]:
            y = 0.0
            yd = 0.0
            for j in range(n):
                y += rows[k, j] * s[j]
                yd += rows[k, j] * s[n + j]
            tf = kt[k] * (y - u) + ct[k] * (yd - ud)
        if lift_off and tf > W[k]:
            tf = W[k]
        P = W[k] - tf
        if hasdof[k]:
            for j in range(n):
                f[j] -= rows[k, j] * tf
        if on and use_tab:
            for j in range(N):
                F[j] += P * ph[j]
        elif on:
            for j in range(N):
                F[j] += P * math.sin(kn[j] * x)
    for e in range(ns):
        b = sb[e]
        a = sa[e]
        delta = s[a] - s[b]
        ddot = s[n + a] - s[n + b]
        fs = sK[e] * delta + sc[e] * ddot
        lp = leafpos[e]
        if lp >= 0:
            h = s[2 * n + lp]
            fs += h
            sg = 1.0 if ddot > 0.0 else (-1.0 if ddot < 0.0 else 0.0)
            out[2 * n + lp] = abs(ddot) * (sFc[e] * sg - h) / sbeta[e]
        f[b] += fs
        f[a] -= fs
    for i in range(n):
        out[i] = s[n + i]
        acc = 0.0
        for j in range(n):
            acc += Minv[i, j] * f[j]
        out[n + i] = acc
    for j in range(N):
        out[z0 + j] = s[z0 + N + j]
        out[z0 + N + j] = F[j] / Mn[j] - two_xi_w[j] * s[z0 + N + j] - w2[j] * s[z0 + j]


_rhs_compiled = numba.njit(cache=True)(_rhs_compiled_py) if numba is not None else None
