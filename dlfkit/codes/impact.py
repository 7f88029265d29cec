"""Dynamic allowances of the design codes Hwang & Nowak (1989) compare their simulated DLF with.

Each code is a function returning the *allowance* (the fraction of the static live-load effect
added for dynamics; the dynamic factor is ``1 + allowance``): :func:`aashto_standard_impact`
(the paper's Eq 1, [P]; its 0.30 cap [S]), :func:`aashto_lrfd_im` (a constant IM per limit
state [S]) and :func:`ohbdc_1983_dla` (against the first flexural frequency, the paper's
Figure 1; the curve's breakpoints are **[R]**, in :data:`OHBDC_1983_BREAKPOINTS`).
:func:`dynamic_factor` dispatches on a code name and :func:`code_table` tabulates all three for
one bridge. See :mod:`dlfkit.codes` for units and source tags.
"""

from __future__ import annotations

from typing import Sequence

import numpy as np
import pandas as pd

from .._validate import finite_array, positive
from ..units import FT

__all__ = [
    "CODES",
    "CLAUSES",
    "SOURCE_TAGS",
    "AASHTO_STANDARD_CAP",
    "AASHTO_LRFD_IM",
    "OHBDC_1983_BREAKPOINTS",
    "aashto_standard_impact",
    "aashto_lrfd_im",
    "ohbdc_1983_dla",
    "dynamic_factor",
    "code_table",
]

#: Code names understood by :func:`dynamic_factor` and listed by :func:`code_table`, in table order.
CODES = ("aashto_standard", "aashto_lrfd", "ohbdc_1983")

#: Code name -> clause cited for its dynamic provision.
CLAUSES = {
    "aashto_standard": "AASHTO Standard Specifications Art. 3.8.2.1 (paper Eq 1)",
    "aashto_lrfd": "AASHTO LRFD Table 3.6.2.1-1",
    "ohbdc_1983": "OHBDC 1983 dynamic load allowance (paper Figure 1)",
}

#: Code name -> source tag of the numbers used. AASHTO Standard: Eq 1 is [P], the 0.30 cap [S];
#: AASHTO LRFD: [S]; OHBDC 1983: the curve's breakpoints are [R].
SOURCE_TAGS = {
    "aashto_standard": "[P]/[S]",
    "aashto_lrfd": "[S]",
    "ohbdc_1983": "[R]",
}

#: Upper limit of the AASHTO Standard impact fraction, Art. 3.8.2.1 [S] (not legible in the
#: paper's OCR; the standard rule, encoded the same way by open bridge-rating codes).
AASHTO_STANDARD_CAP = 0.30

#: AASHTO LRFD Table 3.6.2.1-1 dynamic load allowance IM by limit state [S]. "strength" and
#: "service" stand for "all other limit states" (truck/tandem only, not the lane load).
AASHTO_LRFD_IM = {
    "strength": 0.33,
    "service": 0.33,
    "fatigue": 0.15,
    "deck_joints": 0.75,
}

#: OHBDC 1983 dynamic load allowance curve as (first flexural frequency [Hz], DLA [-]) pairs,
#: interpolated linearly between points and held constant outside them:
#: 0.20 for f <= 1.0 Hz, rising to 0.40 at 2.5 Hz, 0.40 up to 4.5 Hz, falling to 0.25 at 6.0 Hz,
#: 0.25 above.
#: [R] EVERY value in this tuple is recalled, not sourced: the paper's Figure 1 is not legible in
#: the OCR (its axis ticks only suggest a 0-0.8 DLA axis) and the breakpoints could not be
#: confirmed in any stored source. Override with ``ohbdc_1983_dla(f, breakpoints=...)``.
OHBDC_1983_BREAKPOINTS: tuple[tuple[float, float], ...] = (
    (1.0, 0.20),  # [R]
    (2.5, 0.40),  # [R]
    (4.5, 0.40),  # [R]
    (6.0, 0.25),  # [R]
)


def _positive_values(name: str, value, unit: str) -> tuple[np.ndarray, bool]:
    """Check that ``value`` (scalar or array) is finite and > 0; return (array, was_scalar)."""
    if np.ndim(value) == 0:
        try:
            return np.asarray(positive(name, value, unit)), True
        except ValueError as exc:      # NaN / inf: state the allowed range too
            if "finite" in str(exc):
                raise ValueError(f"{exc}; allowed: finite and > 0 {unit}") from None
            raise
    try:
        arr = finite_array(name, value)
    except TypeError as exc:
        raise TypeError(f"{exc}; allowed: finite and > 0 {unit}") from None
    except ValueError as exc:
        if name in str(exc):
            raise ValueError(f"{exc}; allowed: finite and > 0 {unit}") from None
        raise TypeError(f"{name} must be an array of real numbers [{unit}]: {exc}") from None
    if arr.size and np.any(arr <= 0.0):
        raise ValueError(f"{name} must be > 0 {unit}, got minimum {arr.min()}")
    return arr, False


def _out(arr: np.ndarray, scalar: bool):
    return float(arr) if scalar else arr


def aashto_standard_impact(span):
    """AASHTO Standard Specifications impact fraction, ``I = 50 / (L + 125) <= 0.30``.

    AASHTO Standard Specifications for Highway Bridges (1983), Art. 3.8.2.1; the paper's Eq 1 [P].
    The 0.30 cap (:data:`AASHTO_STANDARD_CAP`) is [S]. The formula takes L in feet; this function
    takes the span in metres and converts internally. The cap governs for spans up to
    125/3 ft = 41.67 ft = 12.70 m.

    Parameters
    ----------
    span : float or array_like
        Span length L [m], finite and > 0.

    Returns
    -------
    float or numpy.ndarray
        Impact fraction I [-] of the live load, same shape as ``span``.

    Raises
    ------
    ValueError
        If ``span`` is not finite or not > 0.

    Examples
    --------
    >>> round(aashto_standard_impact(30.48), 4)   # 100 ft
    0.2222
    """
    arr, scalar = _positive_values("span", span, "m")
    span_ft = arr / FT
    impact = np.minimum(AASHTO_STANDARD_CAP, 50.0 / (span_ft + 125.0))
    return _out(impact, scalar)


def aashto_lrfd_im(limit_state: str = "strength") -> float:
    """AASHTO LRFD dynamic load allowance IM for a limit state.

    AASHTO LRFD Bridge Design Specifications, Table 3.6.2.1-1 [S]: 33 % for all limit states other
    than fatigue (applied to the design truck/tandem, not the lane load), 15 % for fatigue and
    fracture, 75 % for deck joints. Values in :data:`AASHTO_LRFD_IM`.

    Parameters
    ----------
    limit_state : {"strength", "service", "fatigue", "deck_joints"}, optional
        Limit state (case-insensitive). "strength" and "service" both give the
        "all other limit states" value. Default "strength".

    Returns
    -------
    float
        IM [-] as a fraction of the static live load.

    Raises
    ------
    ValueError
        If ``limit_state`` is not one of the allowed names (the message lists them).
    """
    allowed = ", ".join(repr(k) for k in AASHTO_LRFD_IM)
    key = limit_state.strip().lower() if isinstance(limit_state, str) else None
    if key not in AASHTO_LRFD_IM:
        raise ValueError(f"limit_state must be one of {allowed}, got {limit_state!r}")
    return AASHTO_LRFD_IM[key]


def _check_breakpoints(breakpoints) -> tuple[np.ndarray, np.ndarray]:
    """Validate a (frequency [Hz], DLA) breakpoint table; return (f, dla) arrays."""
    try:
        bp = finite_array("breakpoints", breakpoints, ndim=(2,))
    except (TypeError, ValueError) as exc:
        if "breakpoints" in str(exc):
            raise ValueError(f"{exc}; breakpoints must be a sequence of (f [Hz], dla) "
                             "pairs") from None
        raise ValueError("breakpoints must be a sequence of (f [Hz], dla) pairs of real "
                         f"numbers: {exc}") from None
    if bp.shape[1] != 2 or bp.shape[0] < 2:
        raise ValueError("breakpoints must be at least 2 (f [Hz], dla) pairs, i.e. shape (n>=2, 2), "
                         f"got shape {bp.shape}")
    f, dla = bp[:, 0], bp[:, 1]
    if np.any(f < 0.0) or np.any(np.diff(f) <= 0.0):
        raise ValueError("breakpoints frequencies must be >= 0 Hz and strictly increasing, "
                         f"got {f.tolist()}")
    if np.any(dla < 0.0):
        raise ValueError(f"breakpoints allowances must be >= 0, got {dla.tolist()}")
    return f, dla


def ohbdc_1983_dla(frequency, *, breakpoints: Sequence[Sequence[float]] | None = None):
    """Ontario (OHBDC 1983) dynamic load allowance against the first flexural frequency.

    Ontario Highway Bridge Design Code (1983), dynamic load allowance as drawn in the paper's
    Figure 1 and reconstructed in docs/model.md §10.3: 0.20 for f <= 1.0 Hz, linear to 0.40 at
    2.5 Hz, 0.40 up to 4.5 Hz, linear to 0.25 at 6.0 Hz, 0.25 above. The curve is piecewise linear
    between ``breakpoints`` and constant beyond the first and last ones.

    [R] The default breakpoints (:data:`OHBDC_1983_BREAKPOINTS`) are recalled, not sourced; pass
    ``breakpoints`` to use another reading of the figure or of the code.

    Parameters
    ----------
    frequency : float or array_like
        First flexural frequency f1 [Hz] of the bridge, finite and > 0.
    breakpoints : sequence of (float, float), optional
        (frequency [Hz], DLA [-]) pairs, at least two, frequencies >= 0 and strictly increasing,
        allowances >= 0. Default :data:`OHBDC_1983_BREAKPOINTS`.

    Returns
    -------
    float or numpy.ndarray
        Dynamic load allowance [-] (fraction of live load), same shape as ``frequency``.

    Raises
    ------
    ValueError
        If ``frequency`` is not finite or not > 0, or ``breakpoints`` is malformed.

    Examples
    --------
    >>> ohbdc_1983_dla(3.935)   # the paper's bridge, on the plateau
    0.4
    """
    arr, scalar = _positive_values("frequency", frequency, "Hz")
    f_bp, dla_bp = _check_breakpoints(
        OHBDC_1983_BREAKPOINTS if breakpoints is None else breakpoints)
    return _out(np.interp(arr, f_bp, dla_bp), scalar)


#: Code name -> (input it needs, keyword options it accepts).
_NEEDS = {
    "aashto_standard": ("span", ()),
    "aashto_lrfd": (None, ("limit_state",)),
    "ohbdc_1983": ("frequency", ("breakpoints",)),
}


def dynamic_factor(code: str, span=None, frequency=None, **kw):
    """Dynamic factor ``1 + allowance`` of a design code.

    Dispatches to :func:`aashto_standard_impact` (Art. 3.8.2.1, Eq 1; [P]/[S]),
    :func:`aashto_lrfd_im` (Table 3.6.2.1-1; [S]) or :func:`ohbdc_1983_dla`
    (OHBDC 1983, paper Figure 1; [R] breakpoints). Inputs a code does not use are ignored.

    Parameters
    ----------
    code : {"aashto_standard", "aashto_lrfd", "ohbdc_1983"}
        Design code (case-insensitive).
    span : float or array_like, optional
        Span length [m], > 0. Required for "aashto_standard".
    frequency : float or array_like, optional
        First flexural frequency [Hz], > 0. Required for "ohbdc_1983".
    **kw
        Passed on: ``limit_state`` for "aashto_lrfd", ``breakpoints`` for "ohbdc_1983".

    Returns
    -------
    float or numpy.ndarray
        Dynamic factor [-]; same shape as the input the code uses ("aashto_lrfd" returns a
        float, which broadcasts).

    Raises
    ------
    ValueError
        If ``code`` is unknown (the message lists the allowed names), the input the code needs
        is missing, or an input is out of range.
    TypeError
        If a keyword the chosen code does not accept is passed.
    """
    key = code.strip().lower() if isinstance(code, str) else None
    if key not in _NEEDS:
        raise ValueError(f"code must be one of {', '.join(map(repr, CODES))}, got {code!r}")
    needs, options = _NEEDS[key]
    extra = sorted(set(kw) - set(options))
    if extra:
        ok = ", ".join(options) if options else "none"
        raise TypeError(f"dynamic_factor(code={key!r}) got unexpected keyword(s) "
                        f"{', '.join(extra)}; accepted: {ok}")
    if key == "aashto_standard":
        if span is None:
            raise ValueError("span [m] is required for code='aashto_standard' "
                             "(AASHTO Eq 1 depends on the span)")
        allowance = aashto_standard_impact(span)
    elif key == "aashto_lrfd":
        allowance = aashto_lrfd_im(**kw)
    else:
        if frequency is None:
            raise ValueError("frequency [Hz] is required for code='ohbdc_1983' "
                             "(the OHBDC allowance depends on the first flexural frequency)")
        allowance = ohbdc_1983_dla(frequency, **kw)
    return 1.0 + allowance


def code_table(span, frequency, *, limit_state: str = "strength",
               breakpoints: Sequence[Sequence[float]] | None = None) -> pd.DataFrame:
    """Dynamic allowance and factor of every code in :data:`CODES` for one bridge.

    Parameters
    ----------
    span : float
        Span length [m], finite and > 0.
    frequency : float
        First flexural frequency [Hz], finite and > 0 (e.g. from Cantieni's Eq 22,
        ``dlfkit.bridge.cantieni_frequency``).
    limit_state : str, optional
        AASHTO LRFD limit state, see :func:`aashto_lrfd_im`. Default "strength".
    breakpoints : sequence of (float, float), optional
        OHBDC curve override, see :func:`ohbdc_1983_dla`.

    Returns
    -------
    pandas.DataFrame
        One row per code, columns ``code``, ``clause``, ``allowance`` [-], ``factor`` [-]
        (= 1 + allowance) and ``source_tag`` ([P]/[S]/[R], see :data:`SOURCE_TAGS`).

    Raises
    ------
    ValueError
        If ``span`` or ``frequency`` is not a finite number > 0, or an option is invalid.

    Examples
    --------
    >>> code_table(30.48, 3.935)["factor"].round(3).tolist()   # the paper's bridge
    [1.222, 1.33, 1.4]
    """
    span = positive("span", span, "m")
    frequency = positive("frequency", frequency, "Hz")
    allowances = {
        "aashto_standard": aashto_standard_impact(span),
        "aashto_lrfd": aashto_lrfd_im(limit_state),
        "ohbdc_1983": ohbdc_1983_dla(frequency, breakpoints=breakpoints),
    }
    clauses = dict(CLAUSES)
    clauses["aashto_lrfd"] += f", limit state {limit_state.strip().lower()!r}"
    rows = [{"code": c, "clause": clauses[c], "allowance": float(allowances[c]),
             "factor": 1.0 + float(allowances[c]), "source_tag": SOURCE_TAGS[c]}
            for c in CODES]
    return pd.DataFrame(rows, columns=["code", "clause", "allowance", "factor", "source_tag"])
