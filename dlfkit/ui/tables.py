"""Tables for the workbench pages: formatted, as a reader expects them on paper.

:func:`table` turns a DataFrame into a pandas ``Styler`` with headers in words (units in
brackets), fixed decimals per column, no redundant index, "–" for a missing value and 0 for a
round-off residue such as -4.48e-08; :func:`quantities` does the same for a few named numbers
(a Series or a dict: one row per quantity). :func:`number` formats one number the same way for
a sentence. A page shows these instead of a pandas repr (``Name: ..., dtype: float64``).
:func:`repr_artefacts` finds such repr text (a report-wide check of ``dlfkit report`` and the
tests).
"""

from __future__ import annotations

import math
import re

__all__ = ["table", "quantities", "number", "words", "calibration", "repr_artefacts",
           "REPR_PATTERNS"]

#: Text that only a Python repr puts on a page: pandas Series and numpy reprs, bound methods,
#: default object reprs, dicts of settings, 9+ significant decimals, e-notation exponents.
REPR_PATTERNS = {
    "pandas Series repr": r"\bdtype: \w+",
    "pandas Series name": r"\bName: [^\n]*, dtype",
    "bound method": r"<bound method",
    "object repr": r"object at 0x[0-9a-fA-F]+",
    "numpy scalar repr": r"\bnp\.(?:float|int)\d*\(",
    "numpy array repr": r"\barray\(\[",
    "dict repr": r"\{'[A-Za-z_]\w*': ",
    "16-digit float": r"\d\.\d{9,}",
    "e-notation": r"\b\d(?:\.\d+)?e[-+]\d\d\b",
}
_REPR = {k: re.compile(v) for k, v in REPR_PATTERNS.items()}

#: Words for the column names the package's frames use.
_WORDS = {"sd": "SD", "p95": "95th percentile", "n": "crossings", "dlf": "DLF",
          "mean": "mean", "min": "min", "max": "max", "se": "standard error",
          "lift_off_fraction": "lift-off fraction", "paper_mean": "paper mean",
          "paper_sd": "paper SD", "mean_error": "mean − paper", "sd_error": "SD − paper"}


#: Column names that hold counts (shown without decimals even when stored as floats).
_COUNTS = {"count", "n", "n_samples", "crossings", "n_crossings"}


def words(name) -> str:
    """A column name in words: ``"lift_off_fraction"`` -> ``"lift-off fraction"``.

    Parameters
    ----------
    name : object
        The column name.
    """
    text = str(name)
    if text in _WORDS:
        return _WORDS[text]
    return text.replace("_", " ")


def number(value, decimals: int = 3) -> str:
    """One number with fixed decimals: "–" for NaN or None, "0" for a round-off residue.

    Parameters
    ----------
    value : float, int, bool or None
        The number.
    decimals : int
        Digits after the point (integers and booleans are shown as such).
    """
    if value is None:
        return "–"
    if isinstance(value, bool):
        return "yes" if value else "no"
    try:
        import numpy as np
        if isinstance(value, np.bool_):
            return "yes" if value else "no"
        if isinstance(value, np.integer):
            value = int(value)
        elif isinstance(value, np.floating):
            value = float(value)
    except ImportError:  # pragma: no cover
        pass
    if isinstance(value, int):
        return f"{value:,}" if abs(value) >= 10_000 else str(value)
    if not isinstance(value, float):
        return str(value)
    if math.isnan(value):
        return "–"
    if math.isinf(value):
        return "∞" if value > 0 else "−∞"
    text = f"{value:,.{decimals}f}" if abs(value) >= 10_000 else f"{value:.{decimals}f}"
    if float(text.replace(",", "")) == 0.0:
        return f"{0.0:.{decimals}f}"          # no "-0.000"
    return text.replace("-", "−")


def _decimals_of(decimals, column, default=3):
    if isinstance(decimals, dict):
        return decimals.get(column, decimals.get("*", default))
    return default if decimals is None else int(decimals)


def table(frame, headers: dict | None = None, decimals=3, index: str | bool | None = None,
          caption: str | None = None):
    """A DataFrame as a formatted table (pandas ``Styler``) for a page.

    Parameters
    ----------
    frame : pandas.DataFrame or pandas.Series
        The data (a Series is shown as :func:`quantities`).
    headers : dict, optional
        Column -> header text (words and unit, e.g. ``{"speed": "speed [mph]"}``); other
        columns get :func:`words` of their name. The key ``"index"`` names the index column.
    decimals : int or dict
        Digits after the point: one for every float column, or column -> digits (``"*"`` for
        the rest).
    index : str or bool, optional
        Keep the index as a first column under this header (True: its own name). Default:
        kept when it is named or not a plain 0, 1, 2, ... range.
    caption : str, optional
        A caption above the table (what to notice).

    Returns
    -------
    pandas.io.formats.style.Styler
        Displays as an HTML table with class ``dlf-table``, no index column of its own.
    """
    import pandas as pd
    if isinstance(frame, pd.Series):
        return quantities(frame, decimals=decimals, caption=caption,
                          name=headers.get("index", "quantity") if headers else "quantity",
                          value=headers.get("value", frame.name or "value") if headers
                          else (frame.name or "value"))
    df = frame.copy()
    headers = dict(headers or {})
    plain = isinstance(df.index, pd.RangeIndex) and df.index.name is None
    keep = (not plain) if index is None else bool(index)
    if keep:
        label = index if isinstance(index, str) else headers.pop(
            "index", words(df.index.name) if df.index.name is not None else "")
        headers.pop("index", None)
        df = df.reset_index()
        df = df.rename(columns={df.columns[0]: "__index__"})
        headers["__index__"] = label
    else:
        df = df.reset_index(drop=True)
    df = df[[c for c in df.columns
             if not (df[c].dtype == object and df[c].map(_is_array).any())]]
    formats = {}
    for c in df.columns:
        if pd.api.types.is_bool_dtype(df[c]):
            formats[c] = lambda v: number(bool(v))
        elif pd.api.types.is_integer_dtype(df[c]):
            formats[c] = number
        elif pd.api.types.is_float_dtype(df[c]) and str(c) in _COUNTS and df[c].notna().all() \
                and (df[c] % 1 == 0).all():
            formats[c] = lambda v: number(int(v))          # a count stored as float
        elif pd.api.types.is_float_dtype(df[c]):
            formats[c] = (lambda d: (lambda v: number(v, d)))(_decimals_of(decimals, c))
        else:
            formats[c] = (lambda v: number(v, _decimals_of(decimals, None))
                          if isinstance(v, float) else "–" if v is None else str(v))
    names = {c: headers.get(c, words(c)) for c in df.columns}
    numeric = [c for c in df.columns if pd.api.types.is_numeric_dtype(df[c])
               and not pd.api.types.is_bool_dtype(df[c])]
    sty = (df.style.format(formats).hide(axis="index")
           .relabel_index([names[c] for c in df.columns], axis="columns")
           .set_table_attributes('class="dlf-table"')
           .set_table_styles([
               {"selector": "th", "props": "text-align: left; padding: .25rem .6rem; "
                                           "border-bottom: 1px solid #888;"},
               {"selector": "td", "props": "padding: .2rem .6rem; border-bottom: 1px solid #ddd;"},
               {"selector": "caption", "props": "caption-side: top; text-align: left; "
                                                "font-style: italic; padding-bottom: .3rem;"}]))
    if numeric:
        sty = sty.set_properties(subset=numeric, **{"text-align": "right",
                                                    "font-variant-numeric": "tabular-nums"})
    if caption:
        sty = sty.set_caption(caption)
    return sty


def _is_array(v) -> bool:
    return hasattr(v, "shape") and getattr(v, "ndim", 0) > 0


def quantities(values, decimals=3, caption: str | None = None, name: str = "quantity",
               value: str = "value", units: dict | None = None):
    """A few named numbers as a two-column table (``quantity | value``), for a page.

    Parameters
    ----------
    values : pandas.Series or dict
        Label -> number (or text).
    decimals : int or dict
        Digits after the point: one for all, or label -> digits (``"*"`` for the rest).
    caption : str, optional
        A caption above the table.
    name, value : str
        The two headers.
    units : dict, optional
        Label -> unit; adds a ``unit`` column.

    Returns
    -------
    pandas.io.formats.style.Styler
    """
    import pandas as pd
    items = list(values.items())
    rows = {name: [str(k) for k, _ in items],
            value: [number(v, _decimals_of(decimals, k)) for k, v in items]}
    if units:
        rows["unit"] = [units.get(k, "") for k, _ in items]
    df = pd.DataFrame(rows)
    sty = table(df, headers={name: name, value: value, "unit": "unit"}, index=False,
                caption=caption)
    return sty.set_properties(subset=[value], **{"text-align": "right",
                                                 "font-variant-numeric": "tabular-nums"})


def repr_artefacts(text: str) -> list[str]:
    """The pieces of ``text`` that look like a Python repr (see :data:`REPR_PATTERNS`).

    Parameters
    ----------
    text : str
        The visible text of a page or an output.

    Returns
    -------
    list of str
        ``"kind: ...context..."`` per hit (empty when the text reads like a document).
    """
    hits = []
    for kind, pat in _REPR.items():
        for m in pat.finditer(text):
            lo, hi = max(0, m.start() - 40), min(len(text), m.end() + 40)
            hits.append(f"{kind}: {text[lo:hi]!r}")
    return hits


#: SI unit of a calibration parameter -> the display quantity it converts as.
_SI_UNIT_QUANTITY = {"N/m": "stiffness", "m": "length", "N": "force", "m/s": "speed"}


def calibration(result, units: str = "US", decimals: int = 3):
    """A calibration's best parameter set as a table in display units, with its verdict.

    Parameters
    ----------
    result : dlfkit.calibration.CalibrationResult
        The calibration (its ``best``, ``parameters`` and ``reached``).
    units : {"US", "SI"}
        Display units of dimensioned parameters (spring rates in lb/in or kN/m).
    decimals : int
        Digits after the point.

    Returns
    -------
    pandas.io.formats.style.Styler
    """
    from ..units import to_display, unit_label
    by = {p.name: p for p in getattr(result, "parameters", [])}
    values, unit_of = {}, {}
    for name, v in result.best.items():
        si = getattr(by.get(name), "unit", "-") or "-"
        q = "short" if name == "decay_length" else _SI_UNIT_QUANTITY.get(si)
        label = words(name)
        if q is not None and isinstance(v, (int, float)):
            v, unit = float(to_display(v, q, units)), unit_label(q, units)
        else:
            unit = "" if si == "-" else si
        values[label], unit_of[label] = v, unit
    reached = "reached" if result.reached else "not reached"
    try:
        extremes = "; the extremes of the mean match" if result.extremes_match() else \
            "; the extremes of the mean do not match"
    except Exception:  # noqa: BLE001 - a result without the comparison
        extremes = ""
    digits = {k: (0 if abs(v) >= 100 else 1 if abs(v) >= 10 else decimals)
              for k, v in values.items() if isinstance(v, float)}
    return quantities(values, decimals={**digits, "*": decimals}, name="parameter",
                      value="best value",
                      units=unit_of, caption=f"Calibration target {reached}{extremes}")
