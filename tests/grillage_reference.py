"""Independent dense reference of the dlfkit grillage finite-element model.

Written from the model's written description only, element by element with dense numpy matrices,
for readability rather than speed; it imports nothing from dlfkit. It is meant to check the
engine's sparse grillage (its assembly, its modes and its static and moving-load responses).

The model (SI units; deflection ``w`` DOWNWARD positive)
--------------------------------------------------------
Geometry. ``x`` runs along the bridge from 0 to ``L = sum(spans)``, with supports at ``x = 0`` and
at every cumulative span end; ``y`` runs across from the bridge axis. The ``n_girders`` girder
lines are equally spaced by ``s``, at ``y_i = (i - (n_girders - 1) / 2) s`` (girder 0 at the most
negative y). The deck reaches ``e = overhang`` beyond the exterior girders; the overhang carries
no nodes and is rigid: beyond girder 0, ``w = w_0(x) + (y - y_0) wy_0(x)`` (the same beyond the
last girder).

Stations. Each span is cut into ``n_elements`` equal elements; a diaphragm position that is not
already a station becomes an extra one. There is one node per (station, girder line), with three
degrees of freedom: ``w``, ``wx = dw/dx`` and ``wy = dw/dy`` (slopes rather than rotation vectors,
so every element below has the textbook signs).

Elements.

* Girder element on line i between two stations (length h): Hermite-cubic bending with ``EI_i``
  on ``(w_a, wx_a, w_b, wx_b)``; linear torsion with ``GJ_i`` on ``(wy_a, wy_b)``, stiffness
  ``GJ/h [[1, -1], [-1, 1]]``; the Hermite consistent mass of ``m_i`` [kg/m] on the bending DOFs;
  optionally a polar inertia ``I_p`` [kg m^2/m] on ``(wy_a, wy_b)``, ``I_p h / 6 [[2, 1], [1, 2]]``.
  With ``I_p = 0`` (the default) the ``wy`` DOFs carry no mass.
* Deck strip at every station between adjacent girder lines (length s), with tributary length
  ``t`` = half the sum of the lengths of the two elements beside the station (half of the one
  element at the deck ends): Hermite bending in y with rigidity ``D t`` on
  ``(w_i, wy_i, w_j, wy_j)`` and linear torsion with rigidity ``T t`` on ``(wx_i, wx_j)``. No mass.
* Diaphragm at a station: an extra transverse member between every pair of adjacent girders with
  its own (not per length) ``EI_d`` and ``GJ_d``, of the same two forms as a deck strip.

Supports. At every support station every girder node has ``w = 0`` and ``wy = 0``; ``wx`` is free.

Interpolation and loads. Along a girder line, inside the element ``[x_a, x_b]`` with
``xi = (x - x_a) / h``, ``w_i(x)`` is the Hermite interpolation of ``(w_a, wx_a, w_b, wx_b)`` and
``wy_i(x)`` the linear one of ``(wy_a, wy_b)``. Across, between girders i and i+1 with
``eta = (y - y_i) / s``, ``w(x, y)`` is the Hermite interpolation in y (length s) of
``(w_i, wy_i, w_{i+1}, wy_{i+1})`` at x; on an overhang the rigid cantilever above, and with a
single girder ``w = w_0 + (y - y_0) wy_0``. A downward point load P at (x, y) is the nodal load
``P N(x, y)``, N being the row of interpolation weights (work-equivalent loads, so influence
values are reciprocal).

Responses of girder i (dlfkit's beam signs): the deflection ``w_i(x)`` (downward), the bending
moment ``M_i = -EI_i w_i''`` (sagging positive), the shear ``V_i = dM_i/dx``, and the UPWARD
force of the bearing of girder i at support j. The exact static value adds, for a load inside an
element of line i, the clamped-clamped beam solution of that element under the load's share on
the line (the transverse weight of ``w_i``: the y-Hermite weight of that girder's ``w``, or 1 on
an overhang or with one girder) to the deflection, moment and shear inside that element.

Modes. ``K phi = omega^2 M phi`` on the free DOFs, lowest modes first. Each mode is scaled so
that its largest ``|w|`` over the girder nodes is 1, that entry positive; the modal mass is
``M_n = phi_n^T M phi_n``. Damping is one modal damping ratio per mode.

How this module computes
------------------------
The free-DOF matrices ``K`` and ``M`` are dense. Free DOFs whose row of the mass matrix is zero
(the ``wy`` DOFs when ``polar_inertia = 0``) are removed by exact static condensation before the
dense generalized eigenproblem is solved with :func:`scipy.linalg.eigh`. A moving force is
integrated directly in time on the condensed model with :func:`scipy.integrate.solve_ivp`
(DOP853 by default, Radau with the exact Jacobian on request), one element crossing at a time
(the load's nodal weights are a cubic in time inside an element and only C1 across a station),
with the classical damping matrix ``C = M Phi diag(2 zeta omega_n / M_n) Phi^T M`` built from
EVERY mode of the condensed model. DOP853 is the default because without damping the highest
modes of the mesh keep whatever the load gave them, so even an implicit method has to follow
them within its tolerance; measured here, Radau was 5-10 times slower for the same answer.
The cost grows with (highest / lowest frequency) x (number of periods), i.e. with
``n_elements^2 / speed``: keep the meshes of moving-force checks coarse.

Responses during the crossing come from the nodal displacements plus the quasi-static local
correction of the element holding the force. The dynamic bearing force includes, by default,
the inertia force ``M_full[support, :] u''`` of the consistent mass at the support DOF (the
element's end force converges to the true bearing force only with it); pass
``reaction_inertia=False`` for the bare ``F - K u`` of the constrained DOF.
"""

from __future__ import annotations

import numpy as np
import scipy.integrate
import scipy.linalg

__all__ = ["DenseGrillage", "hermite", "clamped_clamped"]

W, WX, WY = 0, 1, 2          # position of each DOF within a node
KINDS = ("deflection", "moment", "shear", "reaction")


# --------------------------------------------------------------------------- element matrices

def beam_stiffness(EI: float, h: float) -> np.ndarray:
    """Hermite-cubic bending stiffness on (w_a, slope_a, w_b, slope_b) [N/m, N, N m]."""
    return EI / h**3 * np.array([[12.0, 6 * h, -12.0, 6 * h],
                                 [6 * h, 4 * h**2, -6 * h, 2 * h**2],
                                 [-12.0, -6 * h, 12.0, -6 * h],
                                 [6 * h, 2 * h**2, -6 * h, 4 * h**2]])


def torsion_stiffness(GJ: float, h: float) -> np.ndarray:
    """Linear torsion stiffness on (twist-slope_a, twist-slope_b) [N m]."""
    return GJ / h * np.array([[1.0, -1.0], [-1.0, 1.0]])


def beam_mass(m: float, h: float) -> np.ndarray:
    """Hermite consistent mass of a line mass m [kg/m] on (w_a, wx_a, w_b, wx_b)."""
    return m * h / 420.0 * np.array([[156.0, 22 * h, 54.0, -13 * h],
                                     [22 * h, 4 * h**2, 13 * h, -3 * h**2],
                                     [54.0, 13 * h, 156.0, -22 * h],
                                     [-13 * h, -3 * h**2, -22 * h, 4 * h**2]])


def polar_mass(Ip: float, h: float) -> np.ndarray:
    """Consistent polar inertia of Ip [kg m^2/m] on (wy_a, wy_b)."""
    return Ip * h / 6.0 * np.array([[2.0, 1.0], [1.0, 2.0]])


def hermite(xi: float, h: float, derivative: int = 0) -> np.ndarray:
    """Hermite cubic shape functions (N1, N2, N3, N4) or their x-derivatives at ``xi``.

    Parameters
    ----------
    xi : float
        Local coordinate (x - x_a) / h [-], 0..1.
    h : float
        Element length [m].
    derivative : int
        0, 1, 2 or 3: which x-derivative.
    """
    if derivative == 0:
        return np.array([1 - 3 * xi**2 + 2 * xi**3, h * (xi - 2 * xi**2 + xi**3),
                         3 * xi**2 - 2 * xi**3, h * (-xi**2 + xi**3)])
    if derivative == 1:
        return np.array([(-6 * xi + 6 * xi**2) / h, 1 - 4 * xi + 3 * xi**2,
                         (6 * xi - 6 * xi**2) / h, -2 * xi + 3 * xi**2])
    if derivative == 2:
        return np.array([(-6 + 12 * xi) / h**2, (-4 + 6 * xi) / h,
                         (6 - 12 * xi) / h**2, (-2 + 6 * xi) / h])
    if derivative == 3:
        return np.array([12 / h**3, 6 / h**2, -12 / h**3, 6 / h**2])
    raise ValueError(f"derivative must be 0, 1, 2 or 3, got {derivative!r}")


def clamped_clamped(kind: str, z: float, a: float, h: float, EI: float) -> float:
    """Response of a clamped-clamped beam to a unit downward load.

    Parameters
    ----------
    kind : {"deflection", "moment", "shear"}
        Deflection [m/N] (downward), moment [m] (sagging positive) or shear [-] (dM/dz).
    z : float
        Where the response is wanted, from the left end [m], 0..h.
    a : float
        Where the load is, from the left end [m], 0 < a < h.
    h : float
        Beam length [m].
    EI : float
        Flexural rigidity [N m^2].
    """
    b = h - a
    RA = b**2 * (3 * a + b) / h**3              # upward end reactions
    RB = a**2 * (a + 3 * b) / h**3
    MA = -a * b**2 / h**2                       # hogging fixed-end moments
    MB = -a**2 * b / h**2
    if kind == "deflection":
        if z <= a:
            return b**2 * z**2 * (3 * a * h - z * (3 * a + b)) / (6 * EI * h**3)
        zr = h - z
        return a**2 * zr**2 * (3 * b * h - zr * (3 * b + a)) / (6 * EI * h**3)
    if kind == "moment":
        return MA + RA * z if z <= a else MB + RB * (h - z)
    if kind == "shear":
        return RA if z < a else -RB
    raise ValueError(f"kind must be deflection, moment or shear, got {kind!r}")


def _per_girder(name: str, value, n: int, allow_zero: bool) -> np.ndarray:
    arr = np.broadcast_to(np.asarray(value, dtype=float), (n,)).copy() \
        if np.ndim(value) == 0 else np.asarray(value, dtype=float)
    if arr.shape != (n,):
        raise ValueError(f"{name} must be a scalar or one value per girder ({n}), "
                         f"got shape {arr.shape}")
    if not np.all(np.isfinite(arr)) or np.any(arr < 0) or (not allow_zero and np.any(arr == 0)):
        raise ValueError(f"{name} must be finite and {'>= 0' if allow_zero else '> 0'}, "
                         f"got {arr.tolist()}")
    return arr


# --------------------------------------------------------------------------- the model

class DenseGrillage:
    """Dense grillage of ``n_girders`` girders and a deck, straight from the model description.

    Parameters
    ----------
    spans : sequence of float
        Span lengths [m], each > 0.
    n_girders : int
        Number of girder lines, >= 1.
    girder_spacing : float
        Distance between adjacent girder lines s [m], > 0 (unused with one girder).
    girder_flexural_rigidity : float or sequence of float
        EI of each girder [N m^2], > 0.
    girder_torsional_rigidity : float or sequence of float
        GJ of each girder [N m^2], >= 0.
    girder_mass_per_length : float or sequence of float
        m of each girder line [kg/m], >= 0 (all the bridge's mass).
    deck_flexural_rigidity : float
        D [N m^2 per m of bridge length], >= 0.
    deck_torsional_rigidity : float
        T [N m^2 per m of bridge length], >= 0.
    n_elements : int
        Elements per span, >= 1.
    overhang : float
        Rigid deck overhang e beyond each exterior girder [m], >= 0.
    diaphragms : sequence of (float, float, float)
        (x [m], EI_d [N m^2], GJ_d [N m^2]) of each diaphragm line.
    polar_inertia : float
        Polar inertia of every girder line I_p [kg m^2/m], >= 0.

    Attributes
    ----------
    stations : numpy.ndarray
        x of the node stations [m].
    girder_y : numpy.ndarray
        y of each girder line [m].
    supports : numpy.ndarray
        Station index of each support.
    dof_index : numpy.ndarray
        (n_stations, n_girders, 3) global DOF number of (station, girder, w/wx/wy).
    free_index : numpy.ndarray
        Same shape: the DOF's row in ``K``/``M``, -1 for a constrained DOF.
    K, M : numpy.ndarray
        Dense stiffness and mass of the free DOFs.
    K_full, M_full : numpy.ndarray
        Dense stiffness and mass of all DOFs (constrained ones included).
    """

    def __init__(self, spans, n_girders, girder_spacing, girder_flexural_rigidity,
                 girder_torsional_rigidity, girder_mass_per_length, deck_flexural_rigidity,
                 deck_torsional_rigidity, n_elements, overhang=0.0, diaphragms=(),
                 polar_inertia=0.0):
        spans = np.atleast_1d(np.asarray(spans, dtype=float))
        if spans.ndim != 1 or spans.size == 0 or not np.all(np.isfinite(spans)) \
                or np.any(spans <= 0):
            raise ValueError(f"spans must be one or more finite lengths > 0 m, got {spans}")
        if int(n_girders) != n_girders or n_girders < 1:
            raise ValueError(f"n_girders must be a whole number >= 1, got {n_girders!r}")
        if int(n_elements) != n_elements or n_elements < 1:
            raise ValueError(f"n_elements must be a whole number >= 1, got {n_elements!r}")
        ng = int(n_girders)
        s = float(girder_spacing)
        if ng > 1 and not (np.isfinite(s) and s > 0):
            raise ValueError(f"girder_spacing must be finite and > 0 m, got {girder_spacing!r}")
        for name, v in (("deck_flexural_rigidity", deck_flexural_rigidity),
                        ("deck_torsional_rigidity", deck_torsional_rigidity),
                        ("overhang", overhang), ("polar_inertia", polar_inertia)):
            if not (np.isfinite(v) and v >= 0):
                raise ValueError(f"{name} must be finite and >= 0, got {v!r}")
        self.spans = spans
        self.length = float(spans.sum())
        self.n_girders = ng
        self.girder_spacing = s
        self.EI = _per_girder("girder_flexural_rigidity", girder_flexural_rigidity, ng, False)
        self.GJ = _per_girder("girder_torsional_rigidity", girder_torsional_rigidity, ng, True)
        self.mass = _per_girder("girder_mass_per_length", girder_mass_per_length, ng, True)
        self.D = float(deck_flexural_rigidity)
        self.T = float(deck_torsional_rigidity)
        self.overhang = float(overhang)
        self.polar_inertia = float(polar_inertia)
        self.diaphragms = [tuple(map(float, d)) for d in diaphragms]
        for xd, EId, GJd in self.diaphragms:
            if not (0 <= xd <= self.length) or EId < 0 or GJd < 0:
                raise ValueError(f"diaphragm (x, EI, GJ) must have 0 <= x <= {self.length} m "
                                 f"and rigidities >= 0, got {(xd, EId, GJd)}")
        self.girder_y = (np.arange(ng) - (ng - 1) / 2.0) * s if ng > 1 else np.zeros(1)

        # stations: the span grids, then the diaphragms that are not already on one
        ends = np.concatenate([[0.0], np.cumsum(spans)])
        xs = [np.linspace(ends[j], ends[j + 1], int(n_elements) + 1) for j in range(spans.size)]
        stations = np.unique(np.concatenate(xs))
        self._tol = 1e-9 * self.length
        for xd, _, _ in self.diaphragms:
            if np.min(np.abs(stations - xd)) > self._tol:
                stations = np.sort(np.append(stations, xd))
        self.stations = stations
        self.supports = np.array([int(np.argmin(np.abs(stations - e))) for e in ends])
        self.n_stations = stations.size

        n_dof = 3 * self.n_stations * ng
        self.dof_index = np.arange(n_dof).reshape(self.n_stations, ng, 3)
        self.K_full, self.M_full = self._assemble(n_dof)

        constrained = np.zeros(n_dof, dtype=bool)
        for k in self.supports:
            constrained[self.dof_index[k, :, W]] = True
            constrained[self.dof_index[k, :, WY]] = True
        self.constrained = constrained
        self.free_dofs = np.flatnonzero(~constrained)
        self.free_index = np.full(n_dof, -1)
        self.free_index[self.free_dofs] = np.arange(self.free_dofs.size)
        self.free_index = self.free_index.reshape(self.dof_index.shape)
        self.K = self.K_full[np.ix_(self.free_dofs, self.free_dofs)]
        self.M = self.M_full[np.ix_(self.free_dofs, self.free_dofs)]
        try:                                           # a mechanism would make every solve fail
            self._K_cho = scipy.linalg.cho_factor(self.K)
        except np.linalg.LinAlgError:
            raise ValueError("the stiffness matrix of the free DOFs is singular (a mechanism): "
                             "e.g. one girder needs girder_torsional_rigidity > 0") from None
        self._condense()
        self._modes = None

    # ----------------------------------------------------------------- assembly

    def _assemble(self, n_dof: int) -> tuple[np.ndarray, np.ndarray]:
        K = np.zeros((n_dof, n_dof))
        M = np.zeros((n_dof, n_dof))
        d = self.dof_index
        lengths = np.diff(self.stations)
        for i in range(self.n_girders):
            for e, h in enumerate(lengths):
                bend = [d[e, i, W], d[e, i, WX], d[e + 1, i, W], d[e + 1, i, WX]]
                tors = [d[e, i, WY], d[e + 1, i, WY]]
                K[np.ix_(bend, bend)] += beam_stiffness(self.EI[i], h)
                K[np.ix_(tors, tors)] += torsion_stiffness(self.GJ[i], h)
                M[np.ix_(bend, bend)] += beam_mass(self.mass[i], h)
                M[np.ix_(tors, tors)] += polar_mass(self.polar_inertia, h)
        if self.n_girders > 1:
            s = self.girder_spacing
            padded = np.concatenate([[0.0], lengths, [0.0]])
            tributary = 0.5 * (padded[:-1] + padded[1:])
            transverse = [(k, self.D * tributary[k], self.T * tributary[k])
                          for k in range(self.n_stations)]
            for xd, EId, GJd in self.diaphragms:
                k = int(np.argmin(np.abs(self.stations - xd)))
                transverse.append((k, EId, GJd))
            for k, EIt, GJt in transverse:
                for i in range(self.n_girders - 1):
                    j = i + 1
                    bend = [d[k, i, W], d[k, i, WY], d[k, j, W], d[k, j, WY]]
                    tors = [d[k, i, WX], d[k, j, WX]]
                    K[np.ix_(bend, bend)] += beam_stiffness(EIt, s)
                    K[np.ix_(tors, tors)] += torsion_stiffness(GJt, s)
        return K, M

    def _condense(self) -> None:
        """Split the free DOFs into those with mass (kept) and without (condensed out)."""
        # a DOF is massless when its whole row of the mass matrix is zero (constrained columns
        # included, so no inertia force reaches a support from it)
        massless = np.all(self.M_full[self.free_dofs] == 0.0, axis=1)
        self.massed = np.flatnonzero(~massless)        # indices into the free DOFs
        self.massless = np.flatnonzero(massless)
        m, s = self.massed, self.massless
        Kmm = self.K[np.ix_(m, m)]
        Kms = self.K[np.ix_(m, s)]
        Kss = self.K[np.ix_(s, s)]
        # u_s = Kss^-1 (F_s - K_sm u_m): the recovery matrix R = -Kss^-1 K_sm
        self._R = -np.linalg.solve(Kss, Kms.T) if s.size else np.zeros((0, m.size))
        self._Kss = Kss
        self.Kc = Kmm + Kms @ self._R
        self.Kc = 0.5 * (self.Kc + self.Kc.T)           # symmetric up to round-off
        self.Mc = self.M[np.ix_(m, m)]

    def _expand(self, q: np.ndarray, F_free: np.ndarray | None = None) -> np.ndarray:
        """Free-DOF vector from the kept DOFs q (and the load on the massless ones)."""
        u = np.zeros(self.free_dofs.size)
        u[self.massed] = q
        if self.massless.size:
            u[self.massless] = self._R @ q
            if F_free is not None:
                u[self.massless] += np.linalg.solve(self._Kss, F_free[self.massless])
        return u

    def _full(self, u_free: np.ndarray) -> np.ndarray:
        u = np.zeros(self.K_full.shape[0])
        u[self.free_dofs] = u_free
        return u

    # ----------------------------------------------------------------- geometry helpers

    def _element(self, x: float, side: str = "right") -> int:
        """Index of the element containing x; at a station the one on ``side`` (if it exists)."""
        if not (-self._tol <= x <= self.length + self._tol):
            raise ValueError(f"x must be in [0, {self.length:g}] m, got {x!r}")
        n_el = self.n_stations - 1
        k = self._station_at(x)
        if k is None:
            return int(np.searchsorted(self.stations, x) - 1)
        e = k if side == "right" else k - 1
        return min(max(e, 0), n_el - 1)               # deck ends: the only element there

    def _station_at(self, x: float):
        k = int(np.argmin(np.abs(self.stations - x)))
        return k if abs(self.stations[k] - x) <= self._tol else None

    def _transverse(self, y: float) -> list[tuple[int, float, float]]:
        """(girder line, weight of its w, weight of its wy) for a point at y."""
        y0, y1, e = self.girder_y[0], self.girder_y[-1], self.overhang
        tol = 1e-9 * max(1.0, abs(y1 - y0) + 2 * e)
        if not (y0 - e - tol <= y <= y1 + e + tol):
            raise ValueError(f"y must be on the deck, in [{y0 - e:g}, {y1 + e:g}] m, got {y!r}")
        if self.n_girders == 1:
            return [(0, 1.0, y - y0)]
        if y <= y0:
            return [(0, 1.0, y - y0)]                    # rigid overhang on girder 0
        if y >= y1:
            return [(self.n_girders - 1, 1.0, y - y1)]
        s = self.girder_spacing
        i = min(int(np.floor((y - y0) / s)), self.n_girders - 2)
        Mw = hermite((y - self.girder_y[i]) / s, s)
        return [(i, Mw[0], Mw[1]), (i + 1, Mw[2], Mw[3])]

    def _share(self, girder: int, y: float) -> float:
        """The load's share on a girder line: the transverse weight of that line's w."""
        return sum(c for i, c, _ in self._transverse(y) if i == girder)

    # ----------------------------------------------------------------- loads

    def load_vector(self, x: float, y: float, free: bool = True) -> np.ndarray:
        """Nodal weights N(x, y) of a unit downward load at (x, y).

        Parameters
        ----------
        x : float
            Position along the bridge [m], 0..L.
        y : float
            Position across from the bridge axis [m], on the deck.
        free : bool
            True: the entries of the free DOFs (the rows of ``K``); False: all DOFs.
        """
        e = self._element(x)
        a, b = self.stations[e], self.stations[e + 1]
        N = self._element_load(e, min(max((x - a) / (b - a), 0.0), 1.0), y)
        return N[self.free_dofs] if free else N

    def _element_load(self, e: int, xi: float, y: float) -> np.ndarray:
        """N(x, y) over all DOFs for a load at local coordinate xi of element e."""
        N = np.zeros(self.K_full.shape[0])
        h = self.stations[e + 1] - self.stations[e]
        Nx = hermite(xi, h)
        Lx = np.array([1.0 - xi, xi])
        d = self.dof_index
        for i, cw, cy in self._transverse(y):
            N[[d[e, i, W], d[e, i, WX], d[e + 1, i, W], d[e + 1, i, WX]]] += cw * Nx
            N[[d[e, i, WY], d[e + 1, i, WY]]] += cy * Lx
        return N

    # ----------------------------------------------------------------- responses

    def _check_kind(self, kind: str, x, girder: int):
        if kind not in KINDS:
            raise ValueError(f"kind must be one of {KINDS}, got {kind!r}")
        if not (0 <= int(girder) < self.n_girders) or int(girder) != girder:
            raise ValueError(f"girder must be 0..{self.n_girders - 1}, got {girder!r}")
        if kind == "reaction" and not (int(x) == x and 0 <= x < self.supports.size):
            raise ValueError(f"for kind='reaction' x is the support index 0..{self.supports.size - 1}, "
                             f"got {x!r}")

    def _element_value(self, kind: str, e: int, x: float, girder: int, u_full: np.ndarray,
                       load) -> float:
        """Response of one element of a girder line at x, from u plus the local correction."""
        d = self.dof_index
        xa, xb = self.stations[e], self.stations[e + 1]
        h = xb - xa
        xi = min(max((x - xa) / h, 0.0), 1.0)
        ue = u_full[[d[e, girder, W], d[e, girder, WX], d[e + 1, girder, W],
                     d[e + 1, girder, WX]]]
        EI = self.EI[girder]
        if kind == "deflection":
            value = hermite(xi, h) @ ue
        elif kind == "moment":
            value = -EI * hermite(xi, h, 2) @ ue
        else:
            value = -EI * hermite(xi, h, 3) @ ue
        if load is not None:                     # (x, y, P) of a load, for the local correction
            lx, ly, P = load
            a = lx - xa
            if self._tol < a < h - self._tol:    # strictly inside this element
                share = self._share(girder, ly)
                if share != 0.0:
                    value += P * share * clamped_clamped(kind, x - xa, a, h, EI)
        return float(value)

    def _response(self, kind: str, x, girder: int, u_full: np.ndarray, load, side: str,
                  accel_full: np.ndarray | None = None) -> float:
        """Response of girder ``girder`` from the full displacement vector (and the load)."""
        if kind == "reaction":
            c = self.dof_index[self.supports[int(x)], girder, W]
            F_c = 0.0
            if load is not None:
                lx, ly, P = load
                F_c = P * self.load_vector(lx, ly, free=False)[c]
            # the bearing pushes up: K u + M u'' = F + (downward support force)
            inertia = 0.0 if accel_full is None else self.M_full[c] @ accel_full
            return float(F_c - self.K_full[c] @ u_full - inertia)
        x = float(x)
        k = self._station_at(x)
        if kind == "moment" and k is not None and 0 < k < self.n_stations - 1:
            # the deck's torsion lumps moments at the stations: the girder moment jumps there
            return 0.5 * (self._element_value(kind, k - 1, x, girder, u_full, load)
                          + self._element_value(kind, k, x, girder, u_full, load))
        return self._element_value(kind, self._element(x, side), x, girder, u_full, load)

    def static_displacements(self, load_x: float, load_y: float) -> np.ndarray:
        """Free-DOF displacements under a unit downward load at (load_x, load_y).

        Parameters
        ----------
        load_x : float
            Load position along the bridge [m].
        load_y : float
            Load position across [m].
        """
        return scipy.linalg.cho_solve(self._K_cho, self.load_vector(load_x, load_y))

    def static_response(self, kind: str, x, girder: int, load_x: float, load_y: float,
                        side: str = "right") -> float:
        """Exact static response of a girder to a unit downward load.

        Parameters
        ----------
        kind : {"deflection", "moment", "shear", "reaction"}
            Deflection [m/N] (down), moment [m] (sagging), shear [-] or upward reaction [-].
        x : float or int
            Position along the girder [m]; for "reaction" the support index.
        girder : int
            Girder line 0..n_girders-1.
        load_x, load_y : float
            Where the unit load is [m].
        side : {"right", "left"}
            Which element gives the shear exactly at a station.
        """
        self._check_kind(kind, x, girder)
        u = self._full(self.static_displacements(load_x, load_y))
        return self._response(kind, x, girder, u, (load_x, load_y, 1.0), side)

    # ----------------------------------------------------------------- modes

    def _solve_modes(self):
        if self._modes is None:
            lam, q = scipy.linalg.eigh(self.Kc, self.Mc)
            phi = np.column_stack([self._expand(q[:, n]) for n in range(lam.size)])
            w_rows = self.free_index[:, :, W].ravel()      # (station, girder) order
            for n in range(lam.size):
                w = np.array([phi[r, n] if r >= 0 else 0.0 for r in w_rows])
                big = np.abs(w).max()
                # the first node (station-major order) within round-off of the largest |w|
                j = int(np.flatnonzero(np.abs(w) >= big * (1 - 1e-9))[0])
                phi[:, n] /= w[j]
            modal_mass = np.einsum("in,ij,jn->n", phi, self.M, phi)
            self._modes = (np.sqrt(np.maximum(lam, 0.0)), phi, modal_mass)
        return self._modes

    def frequencies(self, n: int) -> np.ndarray:
        """Natural frequencies of the lowest n modes [Hz].

        Parameters
        ----------
        n : int
            Number of modes, 1..(number of DOFs with mass).
        """
        omega, _, _ = self._solve_modes()
        return omega[:n] / (2 * np.pi)

    def mode_shapes(self, n: int) -> np.ndarray:
        """w of the lowest n modes at the girder nodes, shape (n, n_stations, n_girders).

        Parameters
        ----------
        n : int
            Number of modes.
        """
        _, phi, _ = self._solve_modes()
        rows = self.free_index[:, :, W]
        out = np.zeros((n, self.n_stations, self.n_girders))
        ok = rows >= 0
        out[:, ok] = phi[rows[ok], :n].T
        return out

    def modal_masses(self, n: int) -> np.ndarray:
        """Modal masses phi^T M phi of the lowest n modes (scaled as in mode_shapes) [kg].

        Parameters
        ----------
        n : int
            Number of modes.
        """
        return self._solve_modes()[2][:n]

    # ----------------------------------------------------------------- moving force

    def moving_force_response(self, force: float, speed: float, y: float, kind: str, x,
                              girder: int, damping_ratio: float, t_end: float | None = None,
                              n_out: int = 2000, side: str = "right", method: str = "DOP853",
                              rtol: float = 1e-9, atol_factor: float = 1e-9,
                              reaction_inertia: bool = True):
        """Response history of a girder to a constant downward force crossing the bridge.

        The force enters at x = 0 at t = 0 and moves along the line ``y`` at ``speed``; after
        ``L / speed`` it has left the deck (free vibration). Direct time integration of the
        condensed model with classical damping of ``damping_ratio`` in every mode.

        Parameters
        ----------
        force : float
            Downward force [N].
        speed : float
            Speed [m/s], > 0.
        y : float
            Transverse position of the path [m].
        kind : {"deflection", "moment", "shear", "reaction"}
            Response, as in :meth:`static_response`.
        x : float or int
            Position along the girder [m]; for "reaction" the support index.
        girder : int
            Girder line.
        damping_ratio : float
            Modal damping ratio of every mode [-], >= 0.
        t_end : float, optional
            End of the history [s]; default L / speed.
        n_out : int
            Number of output times, evenly spaced from 0 to t_end.
        side : {"right", "left"}
            Which element gives the shear exactly at a station.
        method : {"DOP853", "Radau"}
            Integrator of :func:`scipy.integrate.solve_ivp` (Radau gets the exact Jacobian).
        rtol : float
            Relative tolerance of the integrator.
        atol_factor : float
            Absolute tolerance as a fraction of the largest static nodal displacement under the
            force at midspan (times omega_1 for the velocities).
        reaction_inertia : bool
            For "reaction": include the consistent-mass inertia force at the support DOF
            (default) or give the bare ``F - K u`` of the constrained DOF.

        Returns
        -------
        times : numpy.ndarray
            Output times [s].
        dynamic : numpy.ndarray
            The response at those times [m, N m, N].
        static : numpy.ndarray
            The static response to the force at its position at those times (0 off the deck).
        """
        self._check_kind(kind, x, girder)
        if not speed > 0:
            raise ValueError(f"speed must be > 0 m/s, got {speed!r}")
        L = self.length
        t_cross = L / speed
        t_end = t_cross if t_end is None else float(t_end)
        times = np.linspace(0.0, t_end, int(n_out))

        omega, phi, Mn = self._solve_modes()
        Phi = phi[self.massed]                         # modes on the kept DOFs
        Mc, Kc = self.Mc, self.Kc
        C = Mc @ Phi @ np.diag(2 * damping_ratio * omega / Mn) @ Phi.T @ Mc
        Minv = np.linalg.inv(Mc)
        n = Mc.shape[0]
        A = np.block([[np.zeros((n, n)), np.eye(n)], [-Minv @ Kc, -Minv @ C]])
        R = self._R

        def load(t):
            """(free-DOF load, condensed load) at t; (None, 0) once the force has left."""
            xp = speed * t
            if xp > L + self._tol:
                return None, np.zeros(n)
            F = force * self.load_vector(min(xp, L), y)
            return F, condensed(F)

        def condensed(F):
            return F[self.massed] + (R.T @ F[self.massless] if self.massless.size else 0.0)

        # static deflection scale for the absolute tolerance
        u_ref = np.abs(scipy.linalg.cho_solve(self._K_cho, force * self.load_vector(L / 2, y)))
        scale = max(u_ref.max(), 1e-300)
        w1 = omega[0] if omega.size else 1.0
        atol = np.concatenate([np.full(n, atol_factor * scale),
                               np.full(n, atol_factor * scale * w1)])

        # Integrate element by element: while the force is in element e its condensed load is a
        # cubic in xi = (v t - x_a) / h (Hermite weights, fixed transverse weights), smooth
        # inside and only C1 across stations. The cubic is fitted exactly through 4 samples.
        Vinv = np.linalg.inv(np.vander(np.linspace(0.0, 1.0, 4), 4, increasing=True))
        z = np.zeros(2 * n)
        states = np.zeros((times.size, 2 * n))
        pieces = [(self.stations[e] / speed, self.stations[e + 1] / speed, e)
                  for e in range(self.n_stations - 1)] + [(t_cross, max(t_end, t_cross), None)]
        for t0, t1, e in pieces:
            t1 = min(t1, t_end)
            if t1 <= t0:
                break
            if e is None:
                coef = np.zeros((n, 4))
                xa, h = 0.0, 1.0
            else:
                xa, h = self.stations[e], self.stations[e + 1] - self.stations[e]
                samples = np.column_stack([
                    condensed(force * self._element_load(e, xi, y)[self.free_dofs])
                    for xi in np.linspace(0.0, 1.0, 4)])
                coef = Minv @ samples @ Vinv.T        # M^-1 F_c(xi) = coef @ [1, xi, xi^2, xi^3]

            def rhs(t, zz, coef=coef, xa=xa, h=h):
                xi = (speed * t - xa) / h
                f = coef @ np.array([1.0, xi, xi * xi, xi * xi * xi])
                return A @ zz + np.concatenate([np.zeros(n), f])

            kw = {"jac": A} if method in ("Radau", "BDF", "LSODA") else {}
            sol = scipy.integrate.solve_ivp(rhs, (t0, t1), z, method=method, rtol=rtol,
                                            atol=atol, dense_output=True, **kw)
            if not sol.success:
                raise RuntimeError(f"integration failed on [{t0}, {t1}]: {sol.message}")
            inside = (times >= t0) & (times <= t1)
            if inside.any():
                states[inside] = sol.sol(times[inside]).T
            z = sol.y[:, -1]
        states[0] = 0.0

        dynamic = np.zeros(times.size)
        static = np.zeros(times.size)
        for j, t in enumerate(times):
            F, Fc = load(t)
            q, qd = states[j, :n], states[j, n:]
            u = self._full(self._expand(q, F))
            on_deck = F is not None
            ld = (min(speed * t, L), y, force) if on_deck else None
            acc = None
            if kind == "reaction" and reaction_inertia:
                qdd = Minv @ (Fc - C @ qd - Kc @ q)
                acc = self._full(self._expand_accel(qdd))
            dynamic[j] = self._response(kind, x, girder, u, ld, side, acc)
            if on_deck:
                static[j] = force * self.static_response(kind, x, girder, ld[0], y, side)
        return times, dynamic, static

    def _expand_accel(self, qdd: np.ndarray) -> np.ndarray:
        """Free-DOF accelerations; the massless ones do not enter any inertia force."""
        a = np.zeros(self.free_dofs.size)
        a[self.massed] = qdd
        return a
