"""The grillage itself: :class:`Grillage` and :class:`Diaphragm` (see :mod:`dlfkit.bridges.grillage`).

Where a point sits on the deck and the nodal fields there are :mod:`.deck_points`' (a base class
of :class:`Grillage`).
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from ... import _validate as V
from ...responses import Deflection, Moment, Response
from ...units import FT
from ..base import BeamBridge, damping_array
from ..simple import PAPER_FLEXURAL_RIGIDITY, PAPER_SPAN
from .assembly import MAX_DOFS, _FE, solve  # noqa: F401 - MAX_DOFS re-exported
from .deck_points import _DeckPoints, _Points  # noqa: F401 - _Points's old home
from .influence import _Responses
from .wheel_path import WheelPath

__all__ = ["Grillage", "Diaphragm", "DEFAULT_N_ELEMENTS", "DEFAULT_GRILLAGE_MODES",
           "LANE_WIDTH", "MAX_DOFS", "SMALL_SHARE", "TRUCK_GAP", "WHEEL_FROM_CURB",
           "SPAN_RANGE", "GIRDER_SPACING_RANGE", "MAX_OVERHANG", "LANE_WIDTH_RANGE",
           "FREQUENCY_RANGE", "MAX_STIFFNESS_RATIO", "RIGID_STIFFNESS_RATIO",
           "MAX_TORSION_RATIO", "MAX_DAMPING_RATIO"]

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
#: Nearest a wheel's centre comes to the roadway's edge, 2 ft [m] [S: AASHTO LRFD 3.6.1.3.1].
WHEEL_FROM_CURB = 2.0 * FT
#: Least distance between the wheels of two vehicles abreast (in different lanes), 4 ft [m]
#: [S: AASHTO LRFD 3.6.1.3.1, design trucks in adjacent lanes]: ``simulate`` refuses closer.
TRUCK_GAP = 4.0 * FT
#: Span lengths a grillage takes [m] [A]: road bridges' girder spans, with room either side
#: (the model's validity, not its numerics, sets the ends).
SPAN_RANGE = (1.0, 1000.0)
#: Girder spacings [m] [A].
GIRDER_SPACING_RANGE = (0.3, 10.0)
#: Largest deck overhang beyond an exterior girder [m] [A] (a rigid cantilever).
MAX_OVERHANG = 5.0
#: Lane widths [m] [A] (LRFD's is 12 ft, 3.658 m).
LANE_WIDTH_RANGE = (1.0, 10.0)
#: Range of each girder's own first bending frequency as a simple beam over the longest span,
#: ``pi / (2 L^2) sqrt(EI / m)`` [Hz] [A]: outside it the masses or rigidities are not of a
#: bridge (mass 1e-300 kg/m, EI 1e300 N m^2), and the eigen-solver's numbers would mean nothing.
FREQUENCY_RANGE = (1e-3, 1e4)
#: Largest ratio of a transverse element's stiffness (deck strip, diaphragm) to the girder
#: element's that double precision resolves [-]: the girders' moments under a centred load
#: lose symmetry as about ratio^2 x 1e-16 (measured on the paper's bridge, relative
#: |M0 - M4| / mean: 1.6e-7 at 6.4e5, 4.9e-5 at 6.4e7, 5.8 % at 6.4e10; the rigid limit is
#: reached well before: tests/test_girder_results.py), so beyond 1e6 a result would be wrong
#: unnoticed.
MAX_STIFFNESS_RATIO = 1e6
#: A transverse element this much stiffer than the girder element is rigid for every practical
#: purpose [-]: the value suggested for a rigid deck or diaphragm.
RIGID_STIFFNESS_RATIO = 1e4
#: Largest modal damping ratio [-] [A]: 10 times critical already holds a moving force's DLF on
#: the paper's grillage at 0.59 (1e3: 0.02, 1e300: 0.0); larger is taken for a slip of units
#: (a percentage for a ratio) and refused. Overdamped modes up to it are accepted (§5.4).
MAX_DAMPING_RATIO = 10.0
#: Largest girder torsional over flexural rigidity, GJ / EI [-] [A] (closed boxes reach a few).
MAX_TORSION_RATIO = 1e3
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


@dataclass(frozen=True)
class Grillage(_Responses, _DeckPoints, BeamBridge):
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
        Modal damping ratio, one for all or one per mode [-], in [0, 10]. Default 0.02 [P].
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
        spans = tuple(V.in_range(f"spans[{i}]" if self.spans is not None else "span", s,
                                 *SPAN_RANGE, unit="m") for i, s in enumerate(spans))
        if self.span is not None:
            set_("span", spans[0])
        else:
            set_("spans", spans)
        ng = V.integer("n_girders", self.n_girders, 1, 20)
        set_("n_girders", ng)
        set_("girder_spacing", V.in_range("girder_spacing", self.girder_spacing,
                                          *GIRDER_SPACING_RANGE, unit="m"))
        for name, unit in (("girder_flexural_rigidity", "N m^2"),
                           ("girder_torsional_rigidity", "N m^2"),
                           ("girder_mass_per_length", "kg/m")):
            set_(name, _per_girder(name, getattr(self, name), ng, unit))
        set_("deck_flexural_rigidity", V.nonnegative(
            "deck_flexural_rigidity", self.deck_flexural_rigidity, "N m^2/m"))
        set_("deck_torsional_rigidity", V.nonnegative(
            "deck_torsional_rigidity", self.deck_torsional_rigidity, "N m^2/m"))
        set_("overhang", V.in_range("overhang", self.overhang, 0.0, MAX_OVERHANG, unit="m"))
        set_("girder_polar_inertia", V.nonnegative(
            "girder_polar_inertia", self.girder_polar_inertia, "kg m^2/m"))
        set_("n_elements", V.integer("n_elements", self.n_elements, 2, 400))
        set_("lane_width", V.in_range("lane_width", self.lane_width, *LANE_WIDTH_RANGE, unit="m"))
        L = float(sum(spans))
        ds = tuple(self.diaphragms)
        for i, d in enumerate(ds):
            if not isinstance(d, Diaphragm):
                raise TypeError(f"diaphragms[{i}] must be a dlfkit.bridges.Diaphragm, got "
                                f"{type(d).__name__}")
            if not 0.0 <= d.x <= L:
                raise ValueError(f"diaphragms[{i}].x = {d.x:g} m is off the deck [0, {L:g}] m")
        set_("diaphragms", ds)
        _check_scales(self)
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
        xi = damping_array(self.damping_ratio, n_modes)
        if np.any(xi > MAX_DAMPING_RATIO):
            raise ValueError(f"damping_ratio must be in [0, {MAX_DAMPING_RATIO:g}] in every mode "
                             f"(a ratio, not a percentage: 2 % is 0.02), got {xi.max():g}")
        set_("_xi", xi)
        set_("damping_ratio", self.damping_ratio if np.ndim(self.damping_ratio) == 0
             else tuple(np.ravel(self.damping_ratio).tolist()))
        set_("_fe", solve(self))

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

    def check_responses(self, responses) -> tuple:
        """Validated responses on this bridge (default :meth:`default_response`); a moment at
        an end support is refused, as on a beam (it is zero there: what the mesh gives is an
        artefact of the deck strips' torsion lumped at the end station).

        Parameters
        ----------
        responses : Response, sequence of Response or None
            What to compute.
        """
        out = super().check_responses(responses)
        ends = (0.0, self.length)
        for r in out:
            if isinstance(r, Moment) and any(abs(r.x - e) <= 1e-9 * self.length for e in ends):
                raise ValueError(f"responses: {r.name} is at an end support, where a moment is "
                                 "zero, so it has no DLF; move it off the support (x in (0, "
                                 f"{self.length:g}) m)")
        return out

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
        if not np.all(np.isfinite(w)):
            raise ValueError(f"{name}: a wheel position is not finite "
                             f"({w[~np.isfinite(w)].flat[0]}); wheels must be on the roadway "
                             f"[{-half:.3f}, {half:.3f}] m")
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
        from ..simple import SimplySupported
        beam = SimplySupported.paper_example()
        n_girders = V.integer("n_girders", n_girders, 1, 20)
        # checked before any arithmetic with it (issue #25: "2.4" and None)
        girder_spacing = V.in_range("girder_spacing", girder_spacing, *GIRDER_SPACING_RANGE,
                                    unit="m")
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


def _check_scales(g) -> None:
    """Refuse masses, rigidities and stiffness ratios no double-precision solve resolves
    (issue #25), naming the parameter, its value and the allowed range - before the
    eigen-solver meets them (where they read as "a mechanism" or an ARPACK error)."""
    ng = g.n_girders
    EI = np.asarray(g.girder_flexural_rigidity, float) * np.ones(ng)
    GJ = np.asarray(g.girder_torsional_rigidity, float) * np.ones(ng)
    m = np.asarray(g.girder_mass_per_length, float) * np.ones(ng)
    L = max(g.span_lengths)
    lo, hi = FREQUENCY_RANGE
    with np.errstate(over="ignore"):
        f = np.pi / (2 * L * L) * np.sqrt(EI / m)
    for i in range(ng):
        if not (lo <= f[i] <= hi):
            raise ValueError(
                f"girder {i}: girder_flexural_rigidity = {EI[i]:.4g} N m^2 and "
                f"girder_mass_per_length = {m[i]:.4g} kg/m over a {L:g} m span give a girder "
                f"frequency pi/(2 L^2) sqrt(EI/m) = {f[i]:.4g} Hz; it must be in [{lo:g}, {hi:g}] "
                "Hz for a bridge (check the units: EI in N m^2, mass in kg/m)")
        if GJ[i] > MAX_TORSION_RATIO * EI[i]:
            raise ValueError(f"girder_torsional_rigidity = {GJ[i]:.4g} N m^2 (girder {i}) must be "
                             f"at most {MAX_TORSION_RATIO:g} x girder_flexural_rigidity = "
                             f"{MAX_TORSION_RATIO * EI[i]:.4g} N m^2")
    Ip = g.girder_polar_inertia
    r_max = max(g.deck_width, g.girder_spacing)
    if Ip > m.min() * r_max ** 2:
        raise ValueError(f"girder_polar_inertia = {Ip:.4g} kg m^2/m must be at most "
                         f"girder_mass_per_length x deck_width^2 = {m.min() * r_max ** 2:.4g} "
                         "kg m^2/m (a radius of gyration within the deck's width)")
    if ng == 1:
        return
    h = min(g.span_lengths) / g.n_elements            # the shortest girder element [m]
    bs = g.girder_spacing
    k_girder = float(EI.min()) / h ** 3               # 12 EI / h^3 without the 12 [N/m]
    r_girder = float(EI.min()) / h                    # 4 EI / h without the 4 [N m]
    # (name, value, unit, the element's stiffness, of w or of a rotation)
    parts = [("deck_flexural_rigidity", g.deck_flexural_rigidity, "N m^2/m",
              g.deck_flexural_rigidity * h / bs ** 3, k_girder, h / bs ** 3),
             ("deck_torsional_rigidity", g.deck_torsional_rigidity, "N m^2/m",
              g.deck_torsional_rigidity * h / bs, r_girder, h / bs)]
    for i, d in enumerate(g.diaphragms):
        parts.append((f"diaphragms[{i}].flexural_rigidity", d.flexural_rigidity, "N m^2",
                      d.flexural_rigidity / bs ** 3, k_girder, 1.0 / bs ** 3))
        parts.append((f"diaphragms[{i}].torsional_rigidity", d.torsional_rigidity, "N m^2",
                      d.torsional_rigidity / bs, r_girder, 1.0 / bs))
    for name, value, unit, k, ref, per in parts:
        ratio = k / ref
        if ratio > MAX_STIFFNESS_RATIO:
            top, rigid = MAX_STIFFNESS_RATIO * ref / per, RIGID_STIFFNESS_RATIO * ref / per
            raise ValueError(
                f"{name} = {value:.4g} {unit} makes its elements {ratio:.3g} times as stiff as "
                f"the girders' (n_elements={g.n_elements}); beyond {MAX_STIFFNESS_RATIO:g} double "
                f"precision cannot resolve the girders beside it (their moments lose symmetry as "
                f"about ratio^2 x 1e-16). It must be at most {top:.4g} {unit}; for a rigid "
                f"{'deck' if name.startswith('deck') else 'diaphragm'}, {rigid:.4g} {unit} "
                f"({RIGID_STIFFNESS_RATIO:g} times the girders') is the rigid limit")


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
