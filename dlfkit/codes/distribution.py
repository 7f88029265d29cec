"""AASHTO LRFD live-load distribution (Art. 4.6.2.2): the factors of girders with a concrete
deck (cross-section types a, e, k), :func:`lrfd_distribution_factors`, which turn a one-lane
girder effect into the effect on one girder, and the rigid-section factor of an exterior
girder, :func:`lrfd_rigid_section`. See :mod:`dlfkit.codes` for units and source tags.
"""

from __future__ import annotations

import warnings
from dataclasses import dataclass

import numpy as np
import pandas as pd

from .._validate import as_float, finite_array, flag, integer, positive
from ..units import FT, INCH

__all__ = [
    "LRFD_DF_RANGE",
    "LRFDRangeWarning",
    "LRFDDistributionFactors",
    "lrfd_distribution_factors",
    "LRFDRigidSection",
    "lrfd_rigid_section",
    "LRFD_LANE_WIDTH",
    "LRFD_MULTIPLE_PRESENCE",
]


#: Range of applicability of the AASHTO LRFD distribution-factor formulas for cross-section types
#: a, e, k (Tables 4.6.2.2.2b-1, 4.6.2.2.2d-1, 4.6.2.2.3a-1, 4.6.2.2.3b-1) [S], in the code's US
#: units: parameter -> (low, high, US unit, SI value of one US unit, SI unit). ``None`` = no bound.
LRFD_DF_RANGE = {
    "girder_spacing": (3.5, 16.0, "ft", FT, "m"),
    "slab_thickness": (4.5, 12.0, "in", INCH, "m"),
    "span": (20.0, 240.0, "ft", FT, "m"),
    "n_girders": (4, None, "-", 1.0, "-"),
    "longitudinal_stiffness": (10_000.0, 7_000_000.0, "in^4", INCH**4, "m^4"),
    "overhang": (-1.0, 5.5, "ft", FT, "m"),
}


class LRFDRangeWarning(UserWarning):
    """An LRFD distribution-factor input lies outside the formulas' range of applicability."""


#: (field name, girder, action, lanes) of :class:`LRFDDistributionFactors`, in table order.
_DF_ROWS = (
    ("interior_moment_one_lane", "interior", "moment", "one"),
    ("interior_moment_multi_lane", "interior", "moment", "multi"),
    ("interior_shear_one_lane", "interior", "shear", "one"),
    ("interior_shear_multi_lane", "interior", "shear", "multi"),
    ("exterior_moment_one_lane", "exterior", "moment", "one"),
    ("exterior_moment_multi_lane", "exterior", "moment", "multi"),
    ("exterior_shear_one_lane", "exterior", "shear", "one"),
    ("exterior_shear_multi_lane", "exterior", "shear", "multi"),
)


@dataclass(frozen=True)
class LRFDDistributionFactors:
    """AASHTO LRFD live-load distribution factors of one girder bridge, in lanes per girder [-].

    Every value is the fraction of one lane's live-load effect (moment or shear) carried by one
    girder, multiple presence included (the formulas contain it; the one-lane lever rule has the
    factor applied explicitly). Built by :func:`lrfd_distribution_factors`.

    Attributes
    ----------
    interior_moment_one_lane, interior_moment_multi_lane : float
        Interior girder, moment, Table 4.6.2.2.2b-1 [lanes].
    interior_shear_one_lane, interior_shear_multi_lane : float
        Interior girder, shear, Table 4.6.2.2.3a-1 [lanes].
    exterior_moment_multi_lane : float
        Exterior girder, moment, two or more lanes: ``e`` times the interior value,
        Table 4.6.2.2.2d-1 [lanes].
    exterior_shear_multi_lane : float
        Exterior girder, shear, two or more lanes: ``e`` times the interior value,
        Table 4.6.2.2.3b-1 [lanes].
    exterior_moment_one_lane, exterior_shear_one_lane : float
        Exterior girder, one lane: lever rule times the one-lane multiple-presence factor; the
        same value for moment and shear [lanes].
    """

    interior_moment_one_lane: float
    interior_moment_multi_lane: float
    interior_shear_one_lane: float
    interior_shear_multi_lane: float
    exterior_moment_multi_lane: float
    exterior_shear_multi_lane: float
    exterior_moment_one_lane: float
    exterior_shear_one_lane: float

    def to_frame(self) -> pd.DataFrame:
        """The factors as a table, one row per (girder, action, lanes).

        Returns
        -------
        pandas.DataFrame
            Columns ``girder`` ("interior"/"exterior"), ``action`` ("moment"/"shear"),
            ``lanes`` ("one"/"multi") and ``"distribution factor [lanes]"``.
        """
        rows = [{"girder": g, "action": a, "lanes": n,
                 "distribution factor [lanes]": float(getattr(self, name))}
                for name, g, a, n in _DF_ROWS]
        return pd.DataFrame(rows, columns=["girder", "action", "lanes",
                                           "distribution factor [lanes]"])

    def governing(self, girder: str, action: str) -> float:
        """The larger of the one-lane and the multi-lane factor of one girder and action.

        Parameters
        ----------
        girder : {"interior", "exterior"}
            Which girder (case-insensitive).
        action : {"moment", "shear"}
            Which load effect (case-insensitive).

        Returns
        -------
        float
            Governing distribution factor [lanes].

        Raises
        ------
        ValueError
            If ``girder`` or ``action`` is not one of the allowed names.
        """
        g = girder.strip().lower() if isinstance(girder, str) else None
        a = action.strip().lower() if isinstance(action, str) else None
        if g not in ("interior", "exterior"):
            raise ValueError(f"girder must be 'interior' or 'exterior', got {girder!r}")
        if a not in ("moment", "shear"):
            raise ValueError(f"action must be 'moment' or 'shear', got {action!r}")
        return max(getattr(self, f"{g}_{a}_one_lane"), getattr(self, f"{g}_{a}_multi_lane"))


def _check_lrfd_range(name: str, value_us: float, value_si: float, check_range: bool) -> None:
    """Raise (check_range) or warn when a value is outside :data:`LRFD_DF_RANGE`."""
    lo, hi, unit_us, to_si, unit_si = LRFD_DF_RANGE[name]
    # a range end given in SI (-1 ft = -0.3048 m) must not fail on the round trip ft -> m -> ft
    slack = 1e-12 * max(abs(lo), abs(hi or 0.0))
    if (value_us >= lo - slack) and (hi is None or value_us <= hi + slack):
        return
    if unit_si == "-":                            # a count: no units to convert
        rng, got = f">= {lo:g}", f"{value_si:g}"
    elif hi is None:
        rng = f">= {lo * to_si:.6g} {unit_si} ({lo:g} {unit_us})"
    else:
        rng = (f"in [{lo * to_si:.6g}, {hi * to_si:.6g}] {unit_si} "
               f"([{lo:g}, {hi:g}] {unit_us})")
    if unit_si != "-":
        got = f"{value_si:.6g} {unit_si}"
    msg = (f"{name} = {got} is outside the range of applicability of the AASHTO LRFD "
           f"distribution-factor formulas: {name} must be {rng}")
    if check_range:
        raise ValueError(msg + " (pass check_range=False to compute anyway, with a warning)")
    warnings.warn(msg + "; the formula's value is returned", LRFDRangeWarning, stacklevel=3)


def _lever_rule(spacing: float, overhang: float, wheel_from_curb: float,
                track_width: float) -> float:
    """Exterior-girder reaction [lanes] of one truck by the lever rule (all lengths in feet).

    The deck is hinged at the first interior girder; the exterior girder sits at distance 0, the
    first interior girder at ``spacing`` inward. A wheel at distance ``a`` outward of the first
    interior girder gives the exterior girder ``a / spacing`` of itself (``a > spacing`` is on the
    overhang, a cantilever, so more than the wheel); a wheel beyond the hinge (``a < 0``) loads
    the next panel and gives nothing. Each wheel is half a lane.
    """
    outer = overhang - wheel_from_curb            # outward of the exterior girder
    reactions = 0.0
    for offset in (outer, outer - track_width):   # outer wheel, inner wheel
        a = spacing + offset                      # distance outward of the first interior girder
        reactions += 0.5 * max(a, 0.0) / spacing
    return reactions


def lrfd_distribution_factors(girder_spacing, span, slab_thickness, longitudinal_stiffness,
                              overhang, n_girders, *, wheel_from_curb=0.6096,
                              track_width=1.8288, multiple_presence_one_lane=1.2,
                              check_range=True) -> LRFDDistributionFactors:
    """AASHTO LRFD live-load distribution factors for moment and shear of a girder bridge.

    AASHTO LRFD Bridge Design Specifications, Art. 4.6.2.2, cross-section types a, e, k (concrete
    deck on steel or concrete girders) [S]. The formulas are in US units (ft, in, in^4); this
    function takes SI and converts inside:

    * interior moment (Table 4.6.2.2.2b-1), one lane
      ``0.06 + (S/14)^0.4 (S/L)^0.3 (Kg / (12 L ts^3))^0.1``, two or more lanes
      ``0.075 + (S/9.5)^0.6 (S/L)^0.2 (Kg / (12 L ts^3))^0.1``;
    * interior shear (Table 4.6.2.2.3a-1), one lane ``0.36 + S/25``, two or more lanes
      ``0.2 + S/12 - (S/35)^2``;
    * exterior, two or more lanes: moment ``(0.77 + de/9.1)`` (Table 4.6.2.2.2d-1) and shear
      ``(0.6 + de/10)`` (Table 4.6.2.2.3b-1) times the interior multi-lane value;
    * exterior, one lane: the lever rule (one truck, wheels ``track_width`` apart, the outer wheel
      ``wheel_from_curb`` from the curb, the deck hinged at the first interior girder, each wheel
      half a lane) times ``multiple_presence_one_lane``; the same for moment and shear.

    Not included: the skew corrections (Tables 4.6.2.2.2e-1, 4.6.2.2.3c-1), the rigid-section
    check of exterior girders with diaphragms (Art. 4.6.2.2.2d) and the three-girder rule.

    Parameters
    ----------
    girder_spacing : float
        Girder spacing S [m], > 0; formula range 3.5-16 ft (1.0668-4.8768 m).
    span : float
        Span length L [m], > 0; formula range 20-240 ft (6.096-73.152 m).
    slab_thickness : float
        Deck slab depth ts [m], > 0; formula range 4.5-12 in (0.1143-0.3048 m).
    longitudinal_stiffness : float
        Longitudinal stiffness parameter ``Kg = n (I + A eg^2)`` [m^4], > 0; formula range
        10,000-7,000,000 in^4 (0.00416231-2.91362 m^4).
    overhang : float
        de [m]: distance from the web centreline of the exterior girder to the inside of the curb
        or barrier, positive when the curb is outward of the girder; formula range -1.0-5.5 ft
        (-0.3048-1.6764 m).
    n_girders : int
        Number of girders Nb [-], >= 2; formula range >= 4.
    wheel_from_curb : float, optional
        Distance from the curb to the outer wheel for the lever rule [m], >= 0. Default 2 ft.
    track_width : float, optional
        Distance between the truck's two wheel lines for the lever rule [m], > 0. Default 6 ft.
    multiple_presence_one_lane : float, optional
        Multiple presence factor applied to the one-lane lever rule [-], > 0 (AASHTO LRFD
        Table 3.6.1.1.2-1). Default 1.2.
    check_range : bool, optional
        True (default): an input outside the formulas' range of applicability raises a
        ValueError. False: it gives an :class:`LRFDRangeWarning` and the formula's value.

    Returns
    -------
    LRFDDistributionFactors
        The eight factors [lanes].

    Raises
    ------
    ValueError
        If an input is not finite, a length or stiffness is not > 0, ``n_girders`` < 2, or (with
        ``check_range``) an input is outside the range of applicability; the message names the
        parameter, its value in SI and the allowed range in SI and US units.
    TypeError
        If an input is not a number (``n_girders`` not a whole number).

    Examples
    --------
    >>> from dlfkit.units import FT, INCH
    >>> df = lrfd_distribution_factors(8 * FT, 151 * FT, 7.5 * INCH,
    ...                                1.54 * (960951.2 + 977.359 * 46.587**2) * INCH**4,
    ...                                2 * FT, 6)
    >>> round(df.interior_moment_multi_lane, 4), round(df.exterior_moment_one_lane, 4)
    (0.6767, 0.75)
    """
    S_si = positive("girder_spacing", girder_spacing, "m")
    L_si = positive("span", span, "m")
    ts_si = positive("slab_thickness", slab_thickness, "m")
    Kg_si = positive("longitudinal_stiffness", longitudinal_stiffness, "m^4")
    de_si = as_float("overhang", overhang, "in m")
    nb = integer("n_girders", n_girders, lo=2)
    wc_si = as_float("wheel_from_curb", wheel_from_curb, ">= 0 m")
    if wc_si < 0.0:
        raise ValueError(f"wheel_from_curb must be >= 0 m, got {wc_si:g}")
    tw_si = positive("track_width", track_width, "m")
    mp = positive("multiple_presence_one_lane", multiple_presence_one_lane)
    check_range = flag("check_range", check_range)

    # The code's formulas are dimensional: S, L, de in feet, ts in inches, Kg in in^4.
    S, L, de = S_si / FT, L_si / FT, de_si / FT
    ts, Kg = ts_si / INCH, Kg_si / INCH**4
    for name, us, si in (("girder_spacing", S, S_si), ("slab_thickness", ts, ts_si),
                         ("span", L, L_si), ("n_girders", nb, nb),
                         ("longitudinal_stiffness", Kg, Kg_si), ("overhang", de, de_si)):
        _check_lrfd_range(name, us, si, check_range)

    stiff = (Kg / (12.0 * L * ts**3)) ** 0.1
    m1 = 0.06 + (S / 14.0) ** 0.4 * (S / L) ** 0.3 * stiff
    m2 = 0.075 + (S / 9.5) ** 0.6 * (S / L) ** 0.2 * stiff
    v1 = 0.36 + S / 25.0
    v2 = 0.2 + S / 12.0 - (S / 35.0) ** 2
    lever = mp * _lever_rule(S, de, wc_si / FT, tw_si / FT)
    return LRFDDistributionFactors(
        interior_moment_one_lane=float(m1),
        interior_moment_multi_lane=float(m2),
        interior_shear_one_lane=float(v1),
        interior_shear_multi_lane=float(v2),
        exterior_moment_multi_lane=float((0.77 + de / 9.1) * m2),
        exterior_shear_multi_lane=float((0.6 + de / 10.0) * v2),
        exterior_moment_one_lane=float(lever),
        exterior_shear_one_lane=float(lever),
    )


#: Design lane width, 12 ft [m] [S: AASHTO LRFD 3.6.1.1.1].
LRFD_LANE_WIDTH = 12.0 * FT
#: Multiple presence factor by loaded lanes (4 and more: 0.65) [-] [S: AASHTO LRFD Table
#: 3.6.1.1.2-1].
LRFD_MULTIPLE_PRESENCE = {1: 1.2, 2: 1.0, 3: 0.85}


@dataclass(frozen=True)
class LRFDRigidSection:
    """The rigid-section distribution factor of an exterior girder (AASHTO LRFD Art. 4.6.2.2.2d).

    Attributes
    ----------
    exterior_one_lane, exterior_multi_lane : float
        ``m R`` with one loaded lane, and the largest with two or more [lanes] (on a roadway
        of one lane, the one-lane value, with ``lanes_multi`` 1).
    lanes_multi : int
        Loaded lanes that give ``exterior_multi_lane``.
    by_lanes : tuple of float
        ``m R`` for 1, 2, ... loaded lanes [lanes].
    """

    exterior_one_lane: float
    exterior_multi_lane: float
    lanes_multi: int
    by_lanes: tuple


def lrfd_rigid_section(girder_positions, roadway_width, *, track_width=1.8288,
                       wheel_from_lane_edge=0.6096) -> LRFDRigidSection:
    """AASHTO LRFD Eq. C4.6.2.2.2d-1: the exterior girder's share if the section stays rigid.

    ``R = N_L / N_b + X_ext sum(e) / sum(x^2)`` with the design lanes (12 ft) laid from the
    curb on the exterior girder's side and a truck in each, its outer wheel
    ``wheel_from_lane_edge`` (2 ft) from its lane's outer edge (AASHTO LRFD 3.6.1.3.1); times
    the multiple-presence factor of ``N_L`` lanes (Table 3.6.1.1.2-1). Required for steel
    girders with diaphragms or cross-frames, for moment (4.6.2.2.2d) and shear (4.6.2.2.3b).

    Parameters
    ----------
    girder_positions : sequence of float
        The girders' positions across [m], at least 2 (the exterior one is the largest).
    roadway_width : float
        Curb to curb, centred on the girders' centroid [m], > 0.
    track_width : float
        The truck's wheel spacing [m], > 0. Default 6 ft.
    wheel_from_lane_edge : float
        Outer wheel from the lane's edge [m], >= 0. Default 2 ft.

    Returns
    -------
    LRFDRigidSection
        The factors [lanes].

    Examples
    --------
    Five girders 8 ft apart, 36 ft curb to curb: 0.750 with two lanes loaded.

    >>> r = lrfd_rigid_section([(i - 2) * 8 * FT for i in range(5)], 36 * FT)
    >>> round(r.exterior_multi_lane, 3), r.lanes_multi
    (0.75, 2)
    """
    x = finite_array("girder_positions", girder_positions, ndim=(1,))
    if x.size < 2:
        raise ValueError(f"girder_positions must hold at least 2 girders [m], got {x.size}")
    road = positive("roadway_width", roadway_width, "m")
    tw = positive("track_width", track_width, "m")
    wl = as_float("wheel_from_lane_edge", wheel_from_lane_edge, ">= 0 m")
    if wl < 0:
        raise ValueError(f"wheel_from_lane_edge must be >= 0 m, got {wl:g}")
    xc = x - x.mean()
    sx2 = float(np.sum(xc ** 2))
    if sx2 <= 0:
        raise ValueError("girder_positions must not all be the same [m]")
    X = float(xc.max())
    n_lanes = int(np.floor(road / LRFD_LANE_WIDTH + 1e-9))
    if n_lanes < 1 or tw + 2 * wl > LRFD_LANE_WIDTH + 1e-9:
        raise ValueError(f"roadway_width = {road:g} m holds no 12 ft lane with a {tw:g} m truck "
                         f"{wl:g} m from its edges")
    edge = 0.5 * road                              # the curb on the exterior girder's side
    by = []
    e_sum = 0.0
    for k in range(n_lanes):
        e_sum += edge - k * LRFD_LANE_WIDTH - wl - 0.5 * tw    # truck k's centre line
        R = (k + 1) / x.size + X * e_sum / sx2
        by.append(LRFD_MULTIPLE_PRESENCE.get(k + 1, 0.65) * R)
    multi = by[1:] or by[:1]
    j = int(np.argmax(multi))
    return LRFDRigidSection(exterior_one_lane=float(by[0]), exterior_multi_lane=float(multi[j]),
                            lanes_multi=j + (2 if len(by) > 1 else 1), by_lanes=tuple(by))
