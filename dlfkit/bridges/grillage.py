"""A girder bridge in plan: :class:`Grillage`, girders and deck as a finite-element grillage.

The paper's bridge is one beam: "the static and dynamic load distribution factors are the same".
A grillage (Hambly, *Bridge Deck Behaviour*) keeps the girders apart: ``n_girders``
longitudinal beams with bending and torsion, joined by transverse deck strips with a bending
and a torsional rigidity per metre of bridge length, plus optional diaphragms. It is solved
once, when the bridge is made, for its lowest modes (``scipy.sparse.linalg.eigsh``,
shift-invert about 0) and for the exact static influence surfaces of the responses asked of
it (one sparse LU factorisation of the stiffness); the engine then reads mode shapes and
influence values along each wheel's path, exactly as for a beam (docs/model.md §5.5).

The model (docs/model.md §5.5 gives every formula; ``tests/grillage_reference.py`` is an
independent dense implementation of it):

* nodes at every station along each girder line; stations cut each span into ``n_elements``
  equal elements, with diaphragm positions inserted; three DOFs a node, ``w`` (downward),
  ``wx = dw/dx`` and ``wy = dw/dy`` (slopes, so every element has its textbook signs);
* girder elements: Hermite bending (``EI``) on ``(w, wx)``, linear torsion (``GJ``) on ``wy``,
  consistent translational mass ``m``, optional polar inertia on ``wy`` (default 0);
* deck strips at every station between adjacent girders, rigidities ``D t`` and ``T t`` for a
  tributary length ``t``: Hermite bending on ``(w, wy)`` across, linear torsion on ``wx``;
  massless (all mass is on the girder lines [A]);
* overhangs as rigid cantilevers on the exterior girders [A];
* every girder end (every support of a continuous bridge) vertically supported with its
  torsion restrained;
* a point on the deck moves with the girder lines' Hermite interpolation along ``x`` and the
  deck strip's Hermite interpolation across; a wheel load is the work-equivalent nodal load,
  so influence surfaces are reciprocal (Maxwell), and a load inside an element also gets that
  element's clamped-clamped solution, so one girder is exactly the Euler-Bernoulli beam.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import NamedTuple

import numpy as np
import pandas as pd
import scipy.sparse as sp
import scipy.sparse.linalg as spla

from .. import _validate as V
from ..responses import Deflection, Moment, Reaction, Response, Shear
from ..units import FT
from .base import BeamBridge, damping_array
from .simple import PAPER_FLEXURAL_RIGIDITY, PAPER_SPAN

__all__ = ["Grillage", "Diaphragm", "WheelPath", "DEFAULT_N_ELEMENTS", "DEFAULT_GRILLAGE_MODES",
           "LANE_WIDTH", "MAX_DOFS"]

#: Elements per span along the girders [-] [A]: on the paper's bridge the 20 modes' frequencies
#: are within 0.031 % (the first within 2e-7) and the static girder shares of the midspan
#: moment within 0.00045 of a mesh 8 times finer; the error falls as h^2, since the deck strips
#: are lumped at the stations (docs/scripts/grillage_convergence.py, docs/model.md §5.5).
#: A multiple of 4, so the middle and the quarter points of every span are stations.
DEFAULT_N_ELEMENTS = 24
#: Default number of modes kept [-] [A]: bending, torsion and transverse modes up to about
#: four times the first frequency on the paper's bridge (docs/model.md §5.5).
DEFAULT_GRILLAGE_MODES = 20
#: Design lane width, 12 ft [m] [S: AASHTO LRFD 3.6.1.1.1].
LANE_WIDTH = 12.0 * FT
#: Most degrees of freedom a grillage may have [-]: the assembly and the factorisation stay
#: well below a second and 100 MB under it.
MAX_DOFS = 60_000
#: Largest static share of a far girder's response below which its DLF is flagged (a ratio of
#: two small numbers) [-] [A].
SMALL_SHARE = 0.05


@dataclass(frozen=True)
class Diaphragm:
    """A transverse diaphragm (cross-frame) joining all girders at one position.

    Parameters
    ----------
    x : float
        Position from the left end [m]; it becomes a station of the mesh.
    flexural_rigidity : float
        Bending rigidity of the diaphragm across the bridge ``EI_d`` [N m^2], >= 0.
    torsional_rigidity : float
        Its torsional rigidity ``GJ_d`` [N m^2], >= 0. Default 0.
    """

    x: float
    flexural_rigidity: float
    torsional_rigidity: float = 0.0

    def __post_init__(self):
        object.__setattr__(self, "x", V.as_float("x", self.x, "a position [m]"))
        object.__setattr__(self, "flexural_rigidity", V.nonnegative(
            "flexural_rigidity", self.flexural_rigidity, "N m^2"))
        object.__setattr__(self, "torsional_rigidity", V.nonnegative(
            "torsional_rigidity", self.torsional_rigidity, "N m^2"))


# ---------------------------------------------------------------------------------------------
# shape functions
# ---------------------------------------------------------------------------------------------
def _hermite(xi, h, order=0):
    """The four cubic Hermite functions of an element of length ``h`` at ``xi`` in [0, 1]
    (``order``-th derivative with respect to the physical coordinate), stacked last."""
    if order == 0:
        return np.stack([1 - 3 * xi**2 + 2 * xi**3, h * (xi - 2 * xi**2 + xi**3),
                         3 * xi**2 - 2 * xi**3, h * (-xi**2 + xi**3)], axis=-1)
    if order == 1:
        return np.stack([(-6 * xi + 6 * xi**2) / h, 1 - 4 * xi + 3 * xi**2,
                         (6 * xi - 6 * xi**2) / h, -2 * xi + 3 * xi**2], axis=-1)
    if order == 2:
        return np.stack([(-6 + 12 * xi) / h**2, (-4 + 6 * xi) / h,
                         (6 - 12 * xi) / h**2, (-2 + 6 * xi) / h], axis=-1)
    one = np.ones_like(xi)
    return np.stack([12 / h**3 * one, 6 / h**2 * one, -12 / h**3 * one, 6 / h**2 * one], axis=-1)


def _linear(xi, h, order=0):
    if order == 0:
        return np.stack([1 - xi, xi], axis=-1)
    if order == 1:
        one = np.ones_like(xi) / h
        return np.stack([-one, one], axis=-1)
    return np.zeros(np.shape(xi) + (2,))


def _beam_k(EI, h):
    return EI / h**3 * np.array([[12, 6 * h, -12, 6 * h], [6 * h, 4 * h**2, -6 * h, 2 * h**2],
                                 [-12, -6 * h, 12, -6 * h], [6 * h, 2 * h**2, -6 * h, 4 * h**2]])


def _beam_m(m, h):
    return m * h / 420 * np.array([[156, 22 * h, 54, -13 * h], [22 * h, 4 * h**2, 13 * h, -3 * h**2],
                                   [54, 13 * h, 156, -22 * h], [-13 * h, -3 * h**2, -22 * h, 4 * h**2]])


def _clamped(a, s, h, order):
    """Clamped-clamped beam of length ``h`` under a unit downward load at ``a``: deflection
    times ``EI`` (order 0), sagging moment (2) or shear (3) at ``s`` (arrays broadcast).
    Shear at ``s == a`` is the limit from the right."""
    b = h - a
    if order == 0:
        left = b**2 * s**2 * (3 * a * h - (3 * a + b) * s)
        t = h - s
        right = a**2 * t**2 * (3 * b * h - (3 * b + a) * t)
        return np.where(s <= a, left, right) / (6 * h**3)
    ma = a * b**2 / h**2
    ra = b**2 * (3 * a + b) / h**3
    if order == 2:
        return -ma + ra * s - np.maximum(s - a, 0.0)
    return ra - (s >= a)


# ---------------------------------------------------------------------------------------------
# the bridge
# ---------------------------------------------------------------------------------------------
class _FE:
    """What the grillage computes once: mesh, DOF maps, matrices, modes, a factorised K."""


class _Points(NamedTuple):
    """Deck points located on the mesh (flat), shared by every field evaluated there."""

    shape: tuple           # the points' array shape
    x: np.ndarray          # positions along [m]
    e: np.ndarray          # element along
    xi: np.ndarray         # local coordinate in it [-]
    h: np.ndarray          # its length [m]
    on: np.ndarray         # on the deck (0 <= x <= L)
    i0: np.ndarray         # girder line on the left of the bay across
    i1: np.ndarray         # and on the right
    Hy: np.ndarray         # weights of (w, wy) of i0 and of i1, (P, 4)


@dataclass(frozen=True)
class Grillage(BeamBridge):
    """Girders and deck as a finite-element grillage, analysed by modal superposition.

    Parameters
    ----------
    span : float, optional
        Span of a simply supported bridge [m], > 0; or give ``spans``.
    spans : sequence of float, optional
        Span lengths of a bridge continuous over its piers [m], each > 0.
    n_girders : int
        Number of girders [-], 1-20. Default 5.
    girder_spacing : float
        Centre-to-centre distance of adjacent girders [m], > 0 (ignored with one girder).
    girder_flexural_rigidity : float or sequence of float
        ``EI`` of each girder (one value for all, or one per girder, girder 0 first) [N m^2], > 0.
    girder_torsional_rigidity : float or sequence of float
        ``GJ`` of each girder, including the deck's share of the longitudinal torsion [N m^2],
        > 0.
    girder_mass_per_length : float or sequence of float
        Mass per length on each girder line, the deck's share included [kg/m], > 0.
    deck_flexural_rigidity : float
        Transverse bending rigidity of the deck per metre of bridge length ``D`` [N m^2/m],
        >= 0 (a slab: ``E t^3 / (12 (1 - nu^2))``).
    deck_torsional_rigidity : float
        Torsional rigidity of the deck's transverse strips per metre of length [N m^2/m], >= 0.
    damping_ratio : float or sequence of float
        Modal damping ratio, one for all or one per mode [-], >= 0. Default 0.02 [P].
    n_modes : int
        Modes kept [-]. Default 20 [A].
    overhang : float
        Deck beyond each exterior girder [m], >= 0, a rigid cantilever [A]. Default 0.
    diaphragms : sequence of Diaphragm
        Transverse diaphragms. Default none.
    roadway_width : float, optional
        Width wheels may use, centred on the bridge axis [m]; default the whole deck
        (``(n_girders - 1) girder_spacing + 2 overhang``).
    lane_centres : sequence of float, optional
        Lane centre lines [m across, from the bridge axis], lane 0 first. Default: as many
        12-ft lanes as fit the roadway, side by side and centred on it [S: AASHTO LRFD 3.6.1.1.1].
    lane_width : float
        Width of a lane [m], > 0. Default 12 ft.
    girder_polar_inertia : float
        Polar mass moment of inertia of each girder line about its axis per length
        [kg m^2/m], >= 0. Default 0 [A].
    n_elements : int
        Elements per span along the girders [-], 2-400. Default 24 [A].

    Notes
    -----
    ``girder_positions`` are measured across from the bridge axis, girder 0 at the most
    negative ``y``; the same ``y`` places trucks (``simulate(..., lateral_position=y)``).
    """

    span: float | None = None
    spans: tuple | None = None
    n_girders: int = 5
    girder_spacing: float = 2.4384
    girder_flexural_rigidity: float | tuple = 0.0
    girder_torsional_rigidity: float | tuple = 0.0
    girder_mass_per_length: float | tuple = 0.0
    deck_flexural_rigidity: float = 0.0
    deck_torsional_rigidity: float = 0.0
    damping_ratio: float | tuple = 0.02
    n_modes: int = DEFAULT_GRILLAGE_MODES
    overhang: float = 0.0
    diaphragms: tuple = ()
    roadway_width: float | None = None
    lane_centres: tuple | None = None
    lane_width: float = LANE_WIDTH
    girder_polar_inertia: float = 0.0
    n_elements: int = DEFAULT_N_ELEMENTS
    _fe: _FE = field(init=False, repr=False, compare=False)
    _xi: np.ndarray = field(init=False, repr=False, compare=False)

    def __reduce__(self):
        # rebuilt from its parameters in another process (the factorised stiffness and the
        # modes are solved again there; they do not pickle)
        import dataclasses
        return (_rebuild, (type(self), {f.name: getattr(self, f.name)
                                        for f in dataclasses.fields(self) if f.init}))

    # ------------------------------------------------------------------ validation
    def __post_init__(self):
        set_ = lambda name, value: object.__setattr__(self, name, value)
        if (self.span is None) == (self.spans is None):
            raise ValueError("give span (a simple span) or spans (continuous spans), not both "
                             "or neither")
        spans = (self.span,) if self.spans is None else tuple(np.ravel(self.spans).tolist())
        if not spans:
            raise ValueError("spans must hold at least one span [m]")
        spans = tuple(V.positive(f"spans[{i}]" if self.spans is not None else "span", s, "m")
                      for i, s in enumerate(spans))
        if self.span is not None:
            set_("span", spans[0])
        else:
            set_("spans", spans)
        ng = V.integer("n_girders", self.n_girders, 1, 20)
        set_("n_girders", ng)
        set_("girder_spacing", V.positive("girder_spacing", self.girder_spacing, "m"))
        for name, unit in (("girder_flexural_rigidity", "N m^2"),
                           ("girder_torsional_rigidity", "N m^2"),
                           ("girder_mass_per_length", "kg/m")):
            set_(name, _per_girder(name, getattr(self, name), ng, unit))
        set_("deck_flexural_rigidity", V.nonnegative(
            "deck_flexural_rigidity", self.deck_flexural_rigidity, "N m^2/m"))
        set_("deck_torsional_rigidity", V.nonnegative(
            "deck_torsional_rigidity", self.deck_torsional_rigidity, "N m^2/m"))
        set_("overhang", V.nonnegative("overhang", self.overhang, "m"))
        set_("girder_polar_inertia", V.nonnegative(
            "girder_polar_inertia", self.girder_polar_inertia, "kg m^2/m"))
        set_("n_elements", V.integer("n_elements", self.n_elements, 2, 400))
        set_("lane_width", V.positive("lane_width", self.lane_width, "m"))
        L = float(sum(spans))
        ds = tuple(self.diaphragms)
        for i, d in enumerate(ds):
            if not isinstance(d, Diaphragm):
                raise TypeError(f"diaphragms[{i}] must be a dlfkit.bridges.Diaphragm, got "
                                f"{type(d).__name__}")
            if not 0.0 <= d.x <= L:
                raise ValueError(f"diaphragms[{i}].x = {d.x:g} m is off the deck [0, {L:g}] m")
        set_("diaphragms", ds)
        deck = self.deck_width
        road = deck if self.roadway_width is None else V.positive(
            "roadway_width", self.roadway_width, "m")
        if road > deck + 1e-9:
            raise ValueError(f"roadway_width = {road:g} m is wider than the deck, "
                             f"{deck:g} m ((n_girders - 1) girder_spacing + 2 overhang)")
        set_("roadway_width", float(road))
        set_("lane_centres", self._lanes(road))
        n_modes = V.integer("n_modes", self.n_modes, 1, 1000)
        set_("n_modes", n_modes)
        set_("_xi", damping_array(self.damping_ratio, n_modes))
        set_("damping_ratio", self.damping_ratio if np.ndim(self.damping_ratio) == 0
             else tuple(np.ravel(self.damping_ratio).tolist()))
        set_("_fe", self._solve())

    def _lanes(self, road):
        w, half = self.lane_width, 0.5 * road
        if self.lane_centres is None:
            n = int(np.floor(road / w + 1e-9))     # none fit a narrow deck: lanes unused
            return tuple(((np.arange(n) - (n - 1) / 2) * w).tolist())
        c = V.finite_array("lane_centres", self.lane_centres, ndim=(0, 1)).ravel()
        if c.size == 0:
            raise ValueError("lane_centres must hold one or more positions [m]")
        for i, y in enumerate(c):
            if y - w / 2 < -half - 1e-9 or y + w / 2 > half + 1e-9:
                raise ValueError(f"lane_centres[{i}] = {y:g} m: a {w:g} m lane there does not fit "
                                 f"the roadway [{-half:g}, {half:g}] m")
        if np.any(np.diff(c) < w - 1e-9):
            raise ValueError(f"lane_centres must ascend at least lane_width = {w:g} m apart "
                             "(lanes may not overlap)")
        return tuple(c.tolist())

    # ------------------------------------------------------------------ geometry
    @property
    def span_lengths(self) -> tuple:
        """The span lengths [m] (``(span,)`` for a simple span)."""
        return (self.span,) if self.spans is None else self.spans

    @property
    def length(self) -> float:
        """Deck length [m]."""
        return float(sum(self.span_lengths))

    @property
    def supports(self) -> np.ndarray:
        """Support positions along the bridge [m]."""
        return np.concatenate([[0.0], np.cumsum(self.span_lengths)])

    @property
    def girder_positions(self) -> np.ndarray:
        """Girder centre lines [m across, from the bridge axis], girder 0 first."""
        return (np.arange(self.n_girders) - (self.n_girders - 1) / 2) * self.girder_spacing

    @property
    def deck_width(self) -> float:
        """Deck width, edge to edge [m]."""
        return (self.n_girders - 1) * self.girder_spacing + 2 * self.overhang

    @property
    def stations(self) -> np.ndarray:
        """The mesh's node positions along the bridge [m]."""
        return self._fe.x

    @property
    def n_dofs(self) -> int:
        """Free degrees of freedom of the finite-element model [-]."""
        return int(self._fe.free.size)

    # ------------------------------------------------------------------ BeamBridge
    @property
    def angular_frequencies(self) -> np.ndarray:
        """Circular natural frequencies [rad/s], ascending."""
        return self._fe.w

    @property
    def damping_ratios(self) -> np.ndarray:
        """Damping ratio of each mode [-]."""
        return self._xi

    @property
    def modal_masses(self) -> np.ndarray:
        """Modal masses ``phi^T M phi`` [kg] (shapes scaled to a largest girder deflection of 1)."""
        return self._fe.Mn

    def mode_shapes(self, x, y=0.0) -> np.ndarray:
        """Mode shapes (downward deflection) at deck points ``(x, y)`` [-], zero off the deck.

        Parameters
        ----------
        x : array_like
            Positions along the bridge [m].
        y : array_like
            Positions across, from the bridge axis [m], broadcast against ``x``; each within
            the deck's edges. Default 0.

        Returns
        -------
        numpy.ndarray
            ``(n_modes,) + shape``.
        """
        return np.moveaxis(self._field(self._fe.modes, x, y, 0), -1, 0)

    def mode_slopes(self, x, y=0.0) -> np.ndarray:
        """``d phi_n / dx`` at deck points ``(x, y)`` [1/m], ``(n_modes,) + shape``.

        Parameters
        ----------
        x : array_like
            Positions along the bridge [m].
        y : array_like
            Positions across [m], broadcast against ``x``. Default 0.
        """
        return np.moveaxis(self._field(self._fe.modes, x, y, 1), -1, 0)

    def influence(self, response: Response, positions, y=0.0) -> np.ndarray:
        """Exact static ``response`` per unit downward load at deck points ``(positions, y)``.

        Parameters
        ----------
        response : Response
            A :mod:`dlfkit.responses` response on this bridge (``girder=i`` or the section).
        positions : array_like
            Load positions along the bridge [m], any shape (0 off the deck).
        y : array_like
            Load positions across [m], broadcast against ``positions``. Default 0.

        Returns
        -------
        numpy.ndarray
            Response per newton [response unit / N].
        """
        (response,) = self.check_responses(response)
        x = V.finite_array("positions", positions)
        yy = V.finite_array("y", y)
        x, yy = np.broadcast_arrays(x, yy)
        return self._influence_many((response,), x, yy)[..., 0]

    def modal_coefficients(self, response: Response) -> np.ndarray:
        """Response of each mode shape at unit modal amplitude, ``(n_modes,)``.

        Parameters
        ----------
        response : Response
            A :mod:`dlfkit.responses` response on this bridge.
        """
        (response,) = self.check_responses(response)
        fe = self._fe
        hit = fe.coef_cache.get(response)
        if hit is None:
            # r_n = w_n^2 int m phi_n I_r: the response of the mode's own inertia load (the
            # influence exact, so the element's clamped-clamped part of that load counts too)
            hit = self._functional(response, fe.modes_full, inertia=True) \
                + fe.w ** 2 * self._local_inertia(response)
            hit.flags.writeable = False
            fe.coef_cache[response] = hit
        return hit

    def default_response(self) -> Deflection:
        """The paper's response on a grillage: the mean girder deflection at mid first span."""
        a, b = self.first_span
        return Deflection(0.5 * (a + b))

    # ------------------------------------------------------------------ helpers for users
    def girder_responses(self, response: Response) -> tuple:
        """``response`` for every girder, girder 0 first (e.g. ``Moment(15.24)`` per girder).

        Parameters
        ----------
        response : Response
            A response (its ``girder`` is replaced).
        """
        import dataclasses
        return tuple(dataclasses.replace(response, girder=i) for i in range(self.n_girders))

    def lane_centre(self, lane: int) -> float:
        """Centre line of lane ``lane`` [m across].

        Parameters
        ----------
        lane : int
            Lane index, 0 first (on the side of girder 0).
        """
        n = len(self.lane_centres)
        if n == 0:
            raise ValueError(f"lane={lane!r}: no {self.lane_width:g} m lane fits this "
                             f"{self.roadway_width:g} m roadway")
        if isinstance(lane, bool) or not isinstance(lane, (int, np.integer)) or not 0 <= lane < n:
            raise ValueError(f"lane must be a lane index in 0..{n - 1} (this roadway has {n} "
                             f"lanes of {self.lane_width:g} m), got {lane!r}")
        return float(self.lane_centres[lane])

    def wheel_path(self, wheels) -> "WheelPath":
        """The deck as the engine sees it under contacts whose wheels run at ``wheels``.

        Parameters
        ----------
        wheels : sequence of sequence of float
            For each contact (axle), the lateral positions of its wheels [m across], each
            carrying an equal share of the axle's force; every wheel on the roadway.
        """
        return WheelPath(self, tuple(tuple(float(v) for v in w) for w in wheels))

    def check_wheels(self, wheels, name="lateral_position") -> None:
        """Raise ValueError if a wheel is off the roadway (naming ``name``).

        Parameters
        ----------
        wheels : array_like
            Wheel positions across [m].
        name : str
            The parameter to name in the error.
        """
        half = 0.5 * self.roadway_width
        w = np.asarray(wheels, float)
        bad = np.abs(w) > half + 1e-9
        if np.any(bad):
            raise ValueError(f"{name}: a wheel at y = {w[bad].flat[0]:.3f} m is off the roadway "
                             f"[{-half:.3f}, {half:.3f}] m (bridge axis y = 0, girder 0 at "
                             f"{self.girder_positions[0]:.3f} m)")

    def to_frame(self) -> pd.DataFrame:
        """One row per mode: frequency, damping, modal mass, and the mode's kind across
        (``bending``: all girders in phase; ``torsion`` and higher: nodal lines across)."""
        df = super().to_frame()
        df["nodal_lines_across"] = self._fe.across
        df["half_waves_along"] = self._fe.along
        return df

    # ------------------------------------------------------------------ the FE model
    def _solve(self) -> _FE:
        fe = _FE()
        ng, spans = self.n_girders, self.span_lengths
        sup = np.concatenate([[0.0], np.cumsum(spans)])
        xs = np.concatenate([a + (b - a) * np.arange(self.n_elements) / self.n_elements
                             for a, b in zip(sup[:-1], sup[1:])] + [[sup[-1]]])
        extra = [d.x for d in self.diaphragms]
        xs = np.unique(np.concatenate([xs, extra])) if extra else xs
        # a diaphragm within a hair of a station is that station
        keep = np.concatenate([[True], np.diff(xs) > 1e-9 * self.length])
        xs = xs[keep]
        ns = xs.size
        nd = 3 * ns * ng
        if nd > MAX_DOFS:
            raise ValueError(f"the mesh would have {nd:,} DOFs (n_elements={self.n_elements} per "
                             f"span, {ng} girders); at most {MAX_DOFS:,}: lower n_elements")
        fe.x, fe.y, fe.ns, fe.ng = xs, self.girder_positions, ns, ng
        h = np.diff(xs)
        fe.h = h
        dof = lambda s, i, c: 3 * (s * ng + i) + c          # c: 0 w, 1 wx, 2 wy
        rows, cols, kv, mv_r, mv_c, mv = [], [], [], [], [], []

        def add(idx, k, target_r, target_c, target_v):
            idx = np.asarray(idx)
            target_r.append(np.repeat(idx, idx.size))
            target_c.append(np.tile(idx, idx.size))
            target_v.append(np.asarray(k).ravel())

        EI, GJ, m = (np.asarray(getattr(self, n), float) * np.ones(ng) for n in (
            "girder_flexural_rigidity", "girder_torsional_rigidity", "girder_mass_per_length"))
        Ip = self.girder_polar_inertia
        for e in range(ns - 1):
            for i in range(ng):
                b = [dof(e, i, 0), dof(e, i, 1), dof(e + 1, i, 0), dof(e + 1, i, 1)]
                add(b, _beam_k(EI[i], h[e]), rows, cols, kv)
                add(b, _beam_m(m[i], h[e]), mv_r, mv_c, mv)
                t = [dof(e, i, 2), dof(e + 1, i, 2)]
                add(t, GJ[i] / h[e] * np.array([[1, -1], [-1, 1]]), rows, cols, kv)
                if Ip > 0:
                    add(t, Ip * h[e] / 6 * np.array([[2, 1], [1, 2]]), mv_r, mv_c, mv)
        trib = np.zeros(ns)
        trib[:-1] += h / 2
        trib[1:] += h / 2
        dia_d, dia_t = np.zeros(ns), np.zeros(ns)
        for d in self.diaphragms:
            s = int(np.argmin(np.abs(xs - d.x)))
            dia_d[s] += d.flexural_rigidity
            dia_t[s] += d.torsional_rigidity
        bs = self.girder_spacing
        for s in range(ns):
            D = self.deck_flexural_rigidity * trib[s] + dia_d[s]
            T = self.deck_torsional_rigidity * trib[s] + dia_t[s]
            for i in range(ng - 1):
                b = [dof(s, i, 0), dof(s, i, 2), dof(s, i + 1, 0), dof(s, i + 1, 2)]
                if D > 0:
                    add(b, _beam_k(D, bs), rows, cols, kv)
                if T > 0:
                    add([dof(s, i, 1), dof(s, i + 1, 1)], T / bs * np.array([[1, -1], [-1, 1]]),
                        rows, cols, kv)
        cat = lambda parts: np.concatenate(parts) if parts else np.zeros(0)
        K = sp.coo_matrix((cat(kv), (cat(rows), cat(cols))), shape=(nd, nd)).tocsc()
        M = sp.coo_matrix((cat(mv), (cat(mv_r), cat(mv_c))), shape=(nd, nd)).tocsc()
        sup_st = [int(np.argmin(np.abs(xs - p))) for p in sup]
        fixed = np.array(sorted({dof(s, i, c) for s in sup_st for i in range(ng)
                                 for c in (0, 2)}), dtype=np.int64)
        free = np.setdiff1d(np.arange(nd), fixed)
        fe.nd, fe.free, fe.fixed, fe.sup_st = nd, free, fixed, sup_st
        fe.dof = dof
        Kff = K[free][:, free].tocsc()
        Mff = M[free][:, free].tocsc()
        fe.Kcf = K[fixed][:, free].tocsr()
        fe.Mcf = M[fixed][:, free].tocsr()
        fe.fixed_index = {int(d): j for j, d in enumerate(fixed)}
        try:
            fe.lu = spla.splu(Kff)
        except RuntimeError as err:              # singular: a mechanism
            raise ValueError("the grillage is a mechanism (its stiffness is singular): give "
                             "girder_torsional_rigidity > 0 and a deck that joins the girders "
                             f"({err})") from None
        n_mass = int(np.count_nonzero(Mff.diagonal() > 0))
        limit = max(1, n_mass // 3)
        if self.n_modes > limit:
            raise ValueError(f"n_modes={self.n_modes} exceeds what this mesh resolves ({limit} "
                             f"for n_elements={self.n_elements} per span and {ng} girders): "
                             "raise n_elements or keep fewer modes")
        # a start in the range of K^-1 M (no part on the massless slopes, which ARPACK's
        # M-inner product cannot see)
        v0 = fe.lu.solve(Mff @ np.ones(free.size))
        v0 /= np.linalg.norm(v0)
        # shift-invert about 0: the lowest modes, with K's factorisation; the massless slopes
        # across (no rotary inertia) only make M semi-definite, which shift-invert allows
        op = spla.LinearOperator(Kff.shape, matvec=fe.lu.solve, dtype=float)
        # the Krylov space lives in the range of K^-1 M, of dimension n_mass at most
        ncv = min(n_mass, max(2 * self.n_modes + 1, 20))
        lam, vec = spla.eigsh(Kff, k=self.n_modes, M=Mff, sigma=0.0, which="LM", v0=v0,
                              OPinv=op, tol=0.0, ncv=ncv)
        order = np.argsort(lam)
        lam, vec = lam[order], vec[:, order]
        if np.any(lam <= 0) or not np.all(np.isfinite(lam)):
            raise ValueError("the grillage has a zero-frequency mode (a mechanism): check the "
                             "supports and the rigidities")
        full = np.zeros((nd, self.n_modes))
        full[free] = vec
        wdofs = np.arange(0, nd, 3)
        for n in range(self.n_modes):            # largest girder deflection 1, positive
            j = int(np.argmax(np.abs(full[wdofs, n])))
            full[:, n] /= full[wdofs[j], n]
        fe.modes_full = full
        fe.modes = full.reshape(ns, ng, 3, self.n_modes)
        fe.w = np.sqrt(lam)
        fe.Mn = np.einsum("in,in->n", full[free], Mff @ full[free])
        fe.across, fe.along = _mode_kinds(fe.modes[:, :, 0, :])
        for a in (fe.w, fe.Mn, fe.modes_full):
            a.flags.writeable = False
        fe.cache, fe.coef_cache = {}, {}
        return fe

    # ------------------------------------------------------------------ interpolation
    def _locate_x(self, x):
        """Element index, local coordinate, length and on-deck mask of positions ``x``."""
        xs, h = self._fe.x, self._fe.h
        on = (x >= 0.0) & (x <= self.length)
        e = np.clip(np.searchsorted(xs, x, side="right") - 1, 0, xs.size - 2)
        xi = np.clip((x - xs[e]) / h[e], 0.0, 1.0)
        return e, xi, h[e], on

    def _across(self, y):
        """For positions across ``y``: the two girder lines either side and the weights of
        their ``w`` and ``wy`` (Hermite across a bay; a rigid cantilever on an overhang)."""
        yg, ng = self.girder_positions, self.n_girders
        y = np.asarray(y, float)
        edge = 0.5 * self.deck_width
        if np.any(np.abs(y) > edge + 1e-9):
            bad = y[np.abs(y) > edge + 1e-9].flat[0]
            raise ValueError(f"y = {bad:.4g} m is off the deck [{-edge:.4g}, {edge:.4g}] m")
        if ng == 1:
            z = np.zeros(y.shape, np.int64)
            one, zero = np.ones(y.shape), np.zeros(y.shape)
            return z, z, np.stack([one, y - yg[0], zero, zero], axis=-1)
        s = self.girder_spacing
        i = np.clip(np.floor((y - yg[0]) / s).astype(np.int64), 0, ng - 2)
        eta = (y - yg[i]) / s
        H = _hermite(np.clip(eta, 0.0, 1.0), s)
        below, above = y < yg[0], y > yg[-1]
        one, zero = np.ones(y.shape), np.zeros(y.shape)
        # overhangs: the exterior girder alone, rigidly
        H = np.where(below[..., None], np.stack([one, y - yg[0], zero, zero], axis=-1), H)
        H = np.where(above[..., None], np.stack([zero, zero, one, y - yg[-1]], axis=-1), H)
        return i, i + 1, H

    def _points(self, x, y):
        """Deck points ``(x, y)`` located once for any number of fields (:class:`_Points`).
        ``y`` may be one value per position of x's last axis (a contact's wheels)."""
        x = V.finite_array("x", x)
        y = np.asarray(y, float)
        shape = np.broadcast_shapes(x.shape, y.shape)
        if y.ndim == 1 and shape[-1:] == y.shape and y.size < np.prod(shape):
            # one lateral position per contact: locate across once per contact
            i0, i1, Hy = self._across(y)
            reps = int(np.prod(shape[:-1]))
            i0, i1 = np.tile(i0, reps), np.tile(i1, reps)
            Hy = np.tile(Hy, (reps, 1))
        else:
            i0, i1, Hy = self._across(np.broadcast_to(y, shape).ravel())
        xf = np.broadcast_to(x, shape).ravel()
        e, xi, h, on = self._locate_x(xf)
        return _Points(shape, xf, e, xi, h, on, i0, i1, Hy)

    def _field_at(self, fld, p, order):
        """A nodal field ``(ns, ng, 3, C)`` at located points ``p``: ``p.shape + (C,)``
        (``order`` 0: the deflection, 1: its slope along x)."""
        Hx, Lx = _hermite(p.xi, p.h, order), _linear(p.xi, p.h, order)
        out = 0.0
        e = p.e
        for line, (cw, cy) in ((p.i0, (0, 1)), (p.i1, (2, 3))):
            a, b = fld[e, line], fld[e + 1, line]                 # (P, 3, C)
            wl = (Hx[:, 0, None] * a[:, 0] + Hx[:, 1, None] * a[:, 1]
                  + Hx[:, 2, None] * b[:, 0] + Hx[:, 3, None] * b[:, 1])
            tl = Lx[:, 0, None] * a[:, 2] + Lx[:, 1, None] * b[:, 2]
            out = out + p.Hy[:, cw, None] * wl + p.Hy[:, cy, None] * tl
        out = np.where(p.on[:, None], out, 0.0)
        return out.reshape(p.shape + (fld.shape[-1],))

    def _combine(self, fld, wheels):
        """Per contact, the girder lines' fields combined across at its wheels (equal shares):
        ``(K, ns, C)`` arrays of the ``w``, ``wx`` and ``wy`` parts (see :mod:`._plan_kernel`)."""
        K = len(wheels)
        ns, C = fld.shape[0], fld.shape[-1]
        A, B, T = (np.zeros((K, ns, C)) for _ in range(3))
        for k, ys in enumerate(wheels):
            i0, i1, Hy = self._across(np.asarray(ys, float))
            for j in range(len(ys)):
                wt = 1.0 / len(ys)
                for line, cw, cy in ((i0[j], 0, 1), (i1[j], 2, 3)):
                    A[k] += wt * Hy[j, cw] * fld[:, line, 0]
                    B[k] += wt * Hy[j, cw] * fld[:, line, 1]
                    T[k] += wt * Hy[j, cy] * fld[:, line, 2]
        return A, B, T

    def _along_contacts(self, fld, x, wheels, slope=False):
        """A nodal field along the contacts' wheel paths: ``x`` has the contacts on its last
        axis; returns ``x.shape + (C,)`` values (and x-slopes)."""
        from ._plan_kernel import eval_lines
        x = np.asarray(x, float)
        shape = x.shape
        xf = np.ascontiguousarray(x.ravel())
        e, xi, h, on = self._locate_x(xf)
        contact = np.ascontiguousarray(np.broadcast_to(np.arange(shape[-1]), shape).ravel())
        A, B, T = self._combine(fld, wheels)
        C = fld.shape[-1]
        val = np.empty((xf.size, C))
        slo = np.empty((xf.size, C)) if slope else np.empty((1, C))
        eval_lines(e.astype(np.int64), xi, h, on, contact.astype(np.int64), A, B, T, slope,
                   val, slo)
        val = val.reshape(shape + (C,))
        return (val, slo.reshape(shape + (C,))) if slope else val

    def _field(self, fld, x, y, order):
        """:meth:`_field_at` at deck points ``(x, y)``."""
        return self._field_at(fld, self._points(x, y), order)

    # ------------------------------------------------------------------ responses
    def _girders_of(self, response):
        return range(self.n_girders) if response.girder is None else (response.girder,)

    def _element_at(self, x, side):
        """Element holding ``x`` (a station: the one on ``side``) and the local coordinate."""
        xs = self._fe.x
        e = int(np.clip(np.searchsorted(xs, x, side="right") - 1, 0, xs.size - 2))
        if side == "left" and e > 0 and np.isclose(x, xs[e], rtol=0, atol=1e-12 * self.length):
            e -= 1
        return e, (x - xs[e]) / self._fe.h[e]

    def _moment_elements(self, x):
        """A moment at a station is the mean of its two elements' (the grillage lumps the deck
        strips' torsion at stations, so a girder's moment steps there); elsewhere its own."""
        xs = self._fe.x
        j = int(np.argmin(np.abs(xs - x)))
        if abs(xs[j] - x) <= 1e-12 * self.length and 0 < j < xs.size - 1:
            return ((j - 1, 1.0, 0.5), (j, 0.0, 0.5))
        e, xi = self._element_at(x, "right")
        return ((e, xi, 1.0),)

    def _local_inertia(self, response):
        """``int m phi_n(a) local_r(a) da`` over the response's element(s), per mode (the
        clamped-clamped part of the mode's inertia load; Gauss-Legendre either side of the
        response point, exact for these polynomials)."""
        fe = self._fe
        out = np.zeros(self.n_modes)
        if isinstance(response, Reaction):
            return out
        EI = np.asarray(self.girder_flexural_rigidity, float) * np.ones(fe.ng)
        m = np.asarray(self.girder_mass_per_length, float) * np.ones(fe.ng)
        side = "right"
        if isinstance(response, Moment):
            parts = self._moment_elements(response.x)
            order = 2
        else:
            if isinstance(response, Shear):
                side = "left" if response.x >= self.length else response.side
            e, xi = self._element_at(response.x, side)
            parts = ((e, xi, 1.0),)
            order = 0 if isinstance(response, Deflection) else 3
        gx, gw = np.polynomial.legendre.leggauss(10)
        for g in self._girders_of(response):
            for e, xi, wgt in parts:
                he = fe.h[e]
                s = xi * he
                for lo, hi in ((0.0, s), (s, he)):
                    if hi - lo <= 0:
                        continue
                    a = lo + (hi - lo) * (gx + 1) / 2
                    w = gw * (hi - lo) / 2
                    H = _hermite(a / he, he, 0)                           # (q, 4)
                    phi = (H[:, 0, None] * fe.modes[e, g, 0] + H[:, 1, None] * fe.modes[e, g, 1]
                           + H[:, 2, None] * fe.modes[e + 1, g, 0]
                           + H[:, 3, None] * fe.modes[e + 1, g, 1])        # (q, n_modes)
                    loc = _clamped(a, s, he, order)
                    if order == 0:
                        loc = loc / EI[g]
                    out += wgt * m[g] * np.sum((w * loc)[:, None] * phi, axis=0)
        if isinstance(response, Deflection) and response.girder is None:
            out /= fe.ng
        return out

    def _functional(self, response, vec, inertia=False):
        """``response`` of nodal fields ``vec`` ``(nd, C)`` (no local load term): ``(C,)``.
        With ``inertia``, ``vec`` are modes and a reaction includes their inertia load on the
        bearing (``w^2 (M phi)`` at the support DOF)."""
        fe = self._fe
        f = vec.reshape(fe.ns, fe.ng, 3, -1)
        EI = np.asarray(self.girder_flexural_rigidity, float) * np.ones(fe.ng)
        total = 0.0
        for g in self._girders_of(response):
            if isinstance(response, Reaction):
                st = fe.sup_st[response.support]
                j = fe.fixed_index[fe.dof(st, g, 0)]
                val = vec[fe.dof(st, g, 0)] - fe.Kcf[j] @ vec[fe.free]
                if inertia:
                    val = val + fe.w ** 2 * (fe.Mcf[j] @ vec[fe.free])
            elif isinstance(response, Deflection):
                e, xi = self._element_at(response.x, "right")
                H = _hermite(np.array(xi), fe.h[e], 0)
                val = _line(H, f[e, g], f[e + 1, g])
            elif isinstance(response, Moment):
                val = 0.0
                for e, xi, wgt in self._moment_elements(response.x):
                    H = _hermite(np.array(xi), fe.h[e], 2)
                    val = val - wgt * EI[g] * _line(H, f[e, g], f[e + 1, g])
            elif isinstance(response, Shear):
                side = "left" if response.x >= self.length else response.side
                e, xi = self._element_at(response.x, side)
                H = _hermite(np.array(xi), fe.h[e], 3)
                val = -EI[g] * _line(H, f[e, g], f[e + 1, g])
            else:
                raise TypeError(f"Grillage has no {type(response).__name__} response")
            total = total + np.ravel(val)
        if isinstance(response, Deflection) and response.girder is None:
            total = total / fe.ng
        return np.asarray(total, float)

    def _adjoint(self, response):
        """The nodal field ``h`` with ``response(load at p) = N(p) . h`` (+ the local term):
        ``K^-1`` applied to the response's functional (Maxwell), remembered per response."""
        fe = self._fe
        hit = fe.cache.get(response)
        if hit is not None:
            return hit
        c = np.zeros(fe.nd)
        if isinstance(response, Reaction):
            st = fe.sup_st[response.support]
            for g in self._girders_of(response):
                d = fe.dof(st, g, 0)
                c[d] = 1.0                        # a load right on the bearing goes into it
                j = fe.fixed_index[d]
                row = fe.Kcf[j].toarray().ravel()
                c[fe.free] -= fe.lu.solve(row)
        else:
            # the functional's row over the DOFs, from unit fields on the few it reads
            row = np.zeros(fe.nd)
            for d in self._touched_dofs(response):
                probe = np.zeros((fe.nd, 1))
                probe[d, 0] = 1.0
                row[d] = self._functional(response, probe)[0]
            c[fe.free] = fe.lu.solve(row[fe.free])
        c = c.reshape(fe.ns, fe.ng, 3, 1)
        c.flags.writeable = False
        if len(fe.cache) > 256:
            fe.cache.clear()
        fe.cache[response] = c
        return c

    def _touched_dofs(self, response):
        """The DOFs a deflection, moment or shear reads (those of its element(s))."""
        fe = self._fe
        if isinstance(response, Moment):
            elems = [e for e, _, _ in self._moment_elements(response.x)]
        else:
            side = "left" if (isinstance(response, Shear) and (response.side == "left" or
                                                               response.x >= self.length)) \
                else "right"
            elems = [self._element_at(response.x, side)[0]]
        out = []
        for g in self._girders_of(response):
            for e in elems:
                out += [fe.dof(e, g, 0), fe.dof(e, g, 1), fe.dof(e + 1, g, 0), fe.dof(e + 1, g, 1)]
        return sorted(set(out))

    def _local_at(self, response, p):
        """The clamped-clamped part of a load inside the response's element(s), per newton,
        at located points ``p`` (flat)."""
        out = np.zeros(p.x.shape)
        if isinstance(response, Reaction):
            return out
        fe = self._fe
        EI = np.asarray(self.girder_flexural_rigidity, float) * np.ones(fe.ng)
        side = "right"
        if isinstance(response, Moment):
            parts = self._moment_elements(response.x)
        else:
            if isinstance(response, Shear):
                side = "left" if response.x >= self.length else response.side
            e, xi = self._element_at(response.x, side)
            parts = ((e, xi, 1.0),)
        xs = fe.x
        for e, xi, wgt in parts:
            he = fe.h[e]
            a = p.x - xs[e]
            sel = np.flatnonzero((a >= 0) & (a <= he))
            if sel.size == 0:
                continue
            aa = np.clip(a[sel], 0.0, he)
            s = xi * he
            if isinstance(response, Deflection):
                val = _clamped(aa, s, he, 0)
            elif isinstance(response, Moment):
                val = _clamped(aa, s, he, 2)
            else:
                val = _clamped(aa, s, he, 3)                         # V(x+) under the load
                if side == "left":                                   # V(x-): it is right of x
                    val = np.where(aa == s, val + 1.0, val)
            i0, i1, Hy = p.i0[sel], p.i1[sel], p.Hy[sel]
            for g in self._girders_of(response):
                # the load's share on girder line g (the w weight of its line across)
                share = Hy[:, 0] if fe.ng == 1 else (np.where(i0 == g, Hy[:, 0], 0.0)
                                                     + np.where(i1 == g, Hy[:, 2], 0.0))
                scale = 1.0 / EI[g] if isinstance(response, Deflection) else 1.0
                out[sel] += wgt * scale * share * val
        if isinstance(response, Deflection) and response.girder is None:
            out /= fe.ng
        return out

    def _influence_at(self, responses, p):
        """Influence values of several responses at located points: ``p.shape + (R,)``."""
        fields = np.concatenate([self._adjoint(r) for r in responses], axis=-1)
        val = self._field_at(fields, p, 0).reshape(-1, len(responses))
        for k, r in enumerate(responses):
            val[:, k] += np.where(p.on, self._local_at(r, p), 0.0)
        return val.reshape(p.shape + (len(responses),))

    def _influence_many(self, responses, x, y):
        """Influence values of several responses at deck points: ``x.shape + (R,)``."""
        return self._influence_at(responses, self._points(x, y))

    # ------------------------------------------------------------------ the paper's bridge
    @classmethod
    def paper_example(cls, n_girders: int = 5, girder_spacing: float = 8.0 * FT,
                      **kw) -> "Grillage":
        """The paper's bridge as girders: 100 ft, the paper's total EI and mass (f1 = 3.935 Hz).

        The paper gives one beam; its girders are assumed [A] (docs/model.md §5.5): five steel
        girders 8 ft apart sharing the paper's total ``EI`` and mass equally (so the first,
        in-phase bending mode is the paper's 3.935 Hz); a 7.5 in concrete deck,
        ``D = E t^3 / (12 (1 - nu^2))`` with E = 25 GPa, nu = 0.2, and twisting rigidity
        ``D (1 - nu)`` per metre; each girder's torsion the deck's twisting rigidity over its
        8 ft of deck (the open steel section's own is neglected); 3 ft overhangs and a 36 ft
        roadway between 1 ft barriers (three 12 ft lanes, the wheels' outer limit 2 ft from
        the exterior girders, as in the LRFD example of ``dlfkit.codes``).

        Parameters
        ----------
        n_girders : int
            Number of girders [-]. Default 5 [A].
        girder_spacing : float
            Girder spacing [m]. Default 8 ft [A].
        **kw
            Any other :class:`Grillage` parameter (e.g. ``n_modes``, ``n_elements``).
        """
        from .simple import SimplySupported
        beam = SimplySupported.paper_example()
        n_girders = V.integer("n_girders", n_girders, 1, 20)
        EI = PAPER_FLEXURAL_RIGIDITY / n_girders
        m = beam.mass_per_length / n_girders
        t, E, nu = 7.5 * 0.0254, 25e9, 0.2
        D = E * t**3 / (12 * (1 - nu**2))
        args = dict(span=PAPER_SPAN, n_girders=n_girders, girder_spacing=girder_spacing,
                    girder_flexural_rigidity=EI,
                    girder_torsional_rigidity=D * (1 - nu) * girder_spacing,
                    girder_mass_per_length=m, deck_flexural_rigidity=D,
                    deck_torsional_rigidity=D * (1 - nu), overhang=3.0 * FT,
                    roadway_width=(n_girders - 1) * girder_spacing + 4.0 * FT)
        args.update(kw)
        return cls(**args)


def _rebuild(cls, kwargs):
    """A Grillage from its parameters (unpickling)."""
    return cls(**kwargs)


def _per_girder(name, value, n, unit):
    arr = V.finite_array(name, value, ndim=(0, 1))
    if arr.ndim == 1 and arr.size != n:
        raise ValueError(f"{name} must be one value or n_girders={n} values [{unit}], got "
                         f"{arr.size}")
    if np.any(arr <= 0):
        raise ValueError(f"{name} must be > 0 [{unit}] for every girder")
    return float(arr) if arr.ndim == 0 else tuple(arr.tolist())


def _line(H, a, b):
    """A girder line's value from its element's end fields ``a, b`` ``(3, C)`` and Hermite
    weights ``H`` (4,)."""
    return H[0] * a[0] + H[1] * a[1] + H[2] * b[0] + H[3] * b[1]


def _mode_kinds(w):
    """Nodal lines across and half-waves along of each mode, from the girder deflections
    ``(ns, ng, n_modes)``: sign changes of the largest cross-section and the largest line."""
    across, along = [], []
    for n in range(w.shape[-1]):
        shape = w[:, :, n]
        s = int(np.argmax(np.abs(shape).sum(axis=1)))
        row = shape[s]
        tol = 1e-6 * np.abs(row).max()
        sig = np.sign(row[np.abs(row) > tol])
        across.append(int(np.count_nonzero(np.diff(sig))))
        g = int(np.argmax(np.abs(shape).max(axis=0)))
        col = shape[1:-1, g]
        tol = 1e-6 * np.abs(col).max()
        sig = np.sign(col[np.abs(col) > tol])
        along.append(int(np.count_nonzero(np.diff(sig))) + 1)
    return np.array(across), np.array(along)


@dataclass(frozen=True)
class WheelPath(BeamBridge):
    """A :class:`Grillage` seen along the wheel paths of a vehicle's contacts (the engine's view).

    Contact ``k`` (the last axis of every position array the engine passes) has its wheels at
    the lateral positions ``wheels[k]``, each carrying ``1 / len(wheels[k])`` of its force; the
    deck under a contact moves with the mean of its wheels' deflections. With that, the
    grillage is a beam to the engine: mode shapes, slopes and influence values per contact.

    Parameters
    ----------
    deck : Grillage
        The bridge.
    wheels : tuple of tuple of float
        Lateral wheel positions of each contact [m across], on the roadway.
    """

    deck: Grillage
    wheels: tuple

    def __post_init__(self):
        if not isinstance(self.deck, Grillage):
            raise TypeError("deck must be a dlfkit.bridges.Grillage")
        flat = [v for w in self.wheels for v in w]
        if not flat or any(len(w) == 0 for w in self.wheels):
            raise ValueError("wheels must give one or more wheel positions per contact")
        self.deck.check_wheels(flat)

    # what the engine needs, from the deck
    length = property(lambda self: self.deck.length, doc="Deck length [m].")
    supports = property(lambda self: self.deck.supports, doc="Support positions [m].")
    n_modes = property(lambda self: self.deck.n_modes, doc="Modes kept.")
    angular_frequencies = property(lambda self: self.deck.angular_frequencies,
                                   doc="Circular natural frequencies [rad/s].")
    damping_ratios = property(lambda self: self.deck.damping_ratios, doc="Damping ratios [-].")
    modal_masses = property(lambda self: self.deck.modal_masses, doc="Modal masses [kg].")

    @property
    def n_girders(self) -> int:
        """Number of girders of the deck."""
        return self.deck.n_girders

    def check_responses(self, responses) -> tuple:
        """Validated responses on the deck.

        Parameters
        ----------
        responses : Response, sequence of Response or None
            What to compute.
        """
        return self.deck.check_responses(responses)

    def default_response(self) -> Deflection:
        """The deck's default response."""
        return self.deck.default_response()

    def modal_coefficients(self, response: Response) -> np.ndarray:
        """The deck's modal coefficients of ``response``.

        Parameters
        ----------
        response : Response
            A response on the deck.
        """
        return self.deck.modal_coefficients(response)

    def _wheel_points(self, x):
        """Each wheel row ``j``: its located points and each contact's weight (``1 / n`` of
        its ``n`` wheels; 0 where a contact has fewer wheels)."""
        x = np.asarray(x, float)
        K = len(self.wheels)
        if x.shape[-1:] != (K,):
            raise ValueError(f"positions must have the contacts ({K}) on their last axis, got "
                             f"shape {x.shape}")
        out = []
        for j in range(max(len(w) for w in self.wheels)):
            y = np.array([w[j] if j < len(w) else w[0] for w in self.wheels])
            wt = np.array([1.0 / len(w) if j < len(w) else 0.0 for w in self.wheels])
            out.append((self.deck._points(x, y), wt))
        return out

    def _mean_field(self, fld, x, order):
        self._check_contacts(x)
        val = self.deck._along_contacts(fld, x, self.wheels, slope=order == 1)
        return val[1] if order == 1 else val

    def _check_contacts(self, x):
        K = len(self.wheels)
        if np.shape(x)[-1:] != (K,):
            raise ValueError(f"positions must have the contacts ({K}) on their last axis, got "
                             f"shape {np.shape(x)}")

    def mode_shapes(self, x) -> np.ndarray:
        """Mean mode shape under each contact's wheels, ``(n_modes,) + x.shape``.

        Parameters
        ----------
        x : array_like
            Positions along the bridge [m], contacts on the last axis.
        """
        return np.moveaxis(self._mean_field(self.deck._fe.modes, x, 0), -1, 0)

    def mode_slopes(self, x) -> np.ndarray:
        """Mean ``d phi / dx`` under each contact's wheels [1/m].

        Parameters
        ----------
        x : array_like
            Positions along the bridge [m], contacts on the last axis.
        """
        return np.moveaxis(self._mean_field(self.deck._fe.modes, x, 1), -1, 0)

    def influence(self, response: Response, positions) -> np.ndarray:
        """Exact static ``response`` per newton on a contact (shared by its wheels).

        Parameters
        ----------
        response : Response
            A response on the deck.
        positions : array_like
            Positions along the bridge [m], contacts on the last axis.
        """
        (response,) = self.check_responses(response)
        return self.influence_many((response,), positions)[..., 0]

    def influence_many(self, responses, positions) -> np.ndarray:
        """:meth:`influence` of several responses at once, ``positions.shape + (R,)``.

        Parameters
        ----------
        responses : sequence of Response
            Responses on the deck (checked).
        positions : array_like
            Positions along the bridge [m], contacts on the last axis.
        """
        responses = tuple(responses)
        self._check_contacts(positions)
        deck = self.deck
        fields = np.concatenate([deck._adjoint(r) for r in responses], axis=-1)
        val = deck._along_contacts(fields, positions, self.wheels)
        # the clamped-clamped term of loads inside a response's element, per wheel
        for p, wt in self._wheel_points(positions):
            on = p.on
            for k, r in enumerate(responses):
                if isinstance(r, Reaction):
                    continue
                loc = np.where(on, deck._local_at(r, p), 0.0).reshape(p.shape)
                val[..., k] += loc * wt
        return val

    def _modes_on_grid(self, x0, step, n_points, offsets, slope_scale=1.0):
        pos = (x0 + step * np.arange(n_points))[None, :, None] - offsets[:, None, :]
        phi, dphi = self.deck._along_contacts(self.deck._fe.modes, pos, self.wheels, slope=True)
        if slope_scale != 1.0:
            dphi *= slope_scale
        return phi, dphi
