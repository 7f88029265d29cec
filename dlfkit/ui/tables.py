"""Tables for the workbench pages: formatted, as a reader expects them on paper.

:func:`table` turns a DataFrame into a pandas ``Styler`` with headers in words (units in
brackets), fixed decimals per column, no redundant index, "–" for a missing value and 0 for a
round-off residue such as -4.48e-08; :func:`quantities` does the same for a few named numbers
(a Series or a dict: one row per quantity). :func:`number` formats one number the same way for
a sentence, :func:`percent` a share in per cent from the digits its table shows and
:func:`decimals_given` the digits that show inputs as given, so that prose and the column
beside it agree. A page shows these instead of a pandas repr (``Name: ..., dtype: float64``).
:func:`paper_table` and :func:`truck_tables` show the paper's Tables 1-5 as the paper does
(kips, ft, per cent); :func:`truck_properties`, :func:`axle_groups`, :func:`modes` and
:func:`sweep` the package's frames of trucks, bridges and parameter studies in display units.
:func:`repr_artefacts` finds such repr text (a report-wide check of ``dlfkit report`` and the
tests).
"""

from __future__ import annotations

import math
import re

from ..units import FT, KIP
from .maths import math_html

__all__ = ["table", "quantities", "number", "percent", "decimals_given", "words", "calibration", "repr_artefacts",
           "REPR_PATTERNS", "paper_table", "truck_tables", "truck_properties", "axle_groups",
           "modes", "sweep", "assumptions", "PAPER_HEADERS", "MASS_US", "INERTIA_US",
           "LIFT_OFF_HEADER", "LIFT_OFF_DECIMALS"]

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

#: The one header of the lift-off column everywhere (issue #26: "crossings with a wheel
#: lift-off" held fractions with no unit beside "lift-off fraction" on another page): a share
#: of crossings, 0 to 1.
LIFT_OFF_HEADER = "share of crossings with a wheel lift-off"
#: Digits of the lift-off share in every table (:func:`sweep`, notebook 04's); a sentence
#: quoting the share as a percentage reads it from the same digits (:func:`percent`).
LIFT_OFF_DECIMALS = 2

#: Words for the column names the package's frames use.
_WORDS = {"sd": "SD", "p95": "95th percentile", "n": "crossings", "dlf": "DLF",
          "mean": "mean", "min": "min", "max": "max", "se": "standard error",
          "lift_off_fraction": LIFT_OFF_HEADER, "paper_mean": "paper mean",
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


def percent(fraction, decimals: int = 3) -> str:
    """A share in per cent for a sentence, read from the digits a table shows it with.

    ``percent(0.975, 2)`` is ``"97 %"`` because a table with two decimals shows ``0.97``
    (``number(0.975, 2)``; the float 0.975 lies just below the half), where ``f"{0.975:.0%}"``
    says ``98 %``: prose and the column beside it disagreed (issue #26). The percentage is the
    table's text with the point moved two places, so the two always agree.

    Parameters
    ----------
    fraction : float
        The share [-] (0.25 is 25 %).
    decimals : int
        Digits after the point of the share in the table (``decimals - 2`` remain in per cent;
        at least 0).

    Returns
    -------
    str
        ``"97 %"``, ``"4.2 %"``; "–" for NaN or None.
    """
    text = number(fraction if fraction is None else float(fraction), decimals)
    if text == "–":
        return text
    shown = float(text.replace("−", "-").replace(",", ""))
    return number(round(100.0 * shown, max(0, decimals - 2)), max(0, decimals - 2)) + " %"


def decimals_given(values, most: int = 4) -> int:
    """The fewest decimals that show every value as it was given (``[0.1, 0.5, 1.0]`` -> 1).

    For a column of inputs (a parameter's values) that a sentence or a title quotes as given:
    ``α = 0.1`` beside a table printing ``0.1000`` disagreed in form (issue #26).

    Parameters
    ----------
    values : iterable of float
        The values.
    most : int
        The most decimals to use.

    Returns
    -------
    int
        Between 0 and ``most``.
    """
    for d in range(most + 1):
        if all(abs(round(float(v), d) - float(v)) <= 1e-12 * max(1.0, abs(float(v)))
               for v in values):
            return d
    return most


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
        Column -> header text (words and unit, e.g. ``{"speed": "speed [mph]"}``; maths
        between single dollars is typeset, :func:`dlfkit.ui.maths.math_html`); other
        columns get :func:`words` of their name. The key ``"index"`` names the index column.
    decimals : int or dict
        Digits after the point: one for every float column, or column -> digits (``"*"`` for
        the rest, ``"index"`` for a kept index).
    index : str or bool, optional
        Keep the index as a first column under this header (True: its own name). Default:
        kept when it is named or not a plain 0, 1, 2, ... range.
    caption : str, optional
        A caption above the table (what to notice; maths between single dollars typeset).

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
        if isinstance(decimals, dict) and "index" in decimals:
            decimals = {**decimals, "__index__": decimals["index"]}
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
    names = {c: _typeset(headers.get(c, words(c))) for c in df.columns}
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
    text = [c for c in df.columns if c not in numeric]
    if text:                          # words read from the left (a page's CSS may say right)
        sty = sty.set_properties(subset=text, **{"text-align": "left"})
    if caption:
        sty = sty.set_caption(_typeset(caption))
    return sty


def _typeset(text):
    """A header or caption with inline TeX (``$...$``) as HTML with MathML (else unchanged)."""
    return math_html(text) if isinstance(text, str) and text.count("$") >= 2 else text


def _is_array(v) -> bool:
    return hasattr(v, "shape") and getattr(v, "ndim", 0) > 0


def quantities(values, decimals=3, caption: str | None = None, name: str = "quantity",
               value: str = "value", units: dict | None = None):
    """A few named numbers as a two-column table (``quantity | value``), for a page.

    Parameters
    ----------
    values : pandas.Series or dict
        Label -> number (or text); maths between single dollars in a label is typeset.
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
    rows = {name: [_typeset(str(k)) for k, _ in items],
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


# ------------------------------------------------------------------------- the paper's tables
#: A mass of 1 kip s²/ft [kg] (a weight of 1 kip per g, in ft/s²): masses on US pages.
MASS_US = KIP / FT
#: A pitch inertia of 1 kip ft s² [kg m²]: inertias on US pages.
INERTIA_US = KIP * FT

#: Headers of the paper's tables (``dlfkit.data.load_table(name)``), in the paper's units.
PAPER_HEADERS = {
    "occurrence": {"index": "truck", "description": "type",
                   "frequency_percent": "share of trucks [%]"},
    "gross_weight": {"index": "truck", "mean_kips": "mean [kips]", "sd_kips": "SD [kips]",
                     "distribution": "distribution", "min_kips": "min [kips]",
                     "max_kips": "max [kips]"},
    "axles": {"index": "truck", "front_percent": "front axle [% of W]",
              "middle_percent": "middle axle [% of W]", "rear_percent": "rear axle [% of W]",
              "distance1_ft": "axle distance 1 [ft]", "distance2_ft": "axle distance 2 [ft]"},
    "unsprung": {"index": "axle group", "weight_lb": "unsprung weight [lb]"},
    "roughness": {"index": "parameter", "mean": "mean", "sd": "SD",
                  "distribution": "distribution", "min": "min", "max": "max", "unit": "unit"},
    "dlf": {"index": "truck", "mean": "mean DLF", "sd": "SD"},
}
_PAPER_DECIMALS = {"occurrence": 0, "unsprung": 0, "dlf": 3,
                   "gross_weight": {"mean_kips": 2, "sd_kips": 2, "*": 1},
                   "axles": {"middle_percent": 0, "*": 1}}
_PAPER_CAPTIONS = {
    "occurrence": "Table 1: frequency of occurrence of the truck types",
    "gross_weight": "Table 2: gross weight W (normal, truncated at min and max)",
    "axles": "Table 3: share of the gross weight per axle group, and the axle distances",
    "unsprung": "Unsprung weight per axle (p. 87, from Fancher & Ervin)",
    "roughness": "Table 4: roughness coefficient a and exponent n of S(γ) = a γ⁻ⁿ (Eq 17)",
    "dlf": "Table 5: mean and standard deviation of the DLF",
}
#: Table 4's digits per parameter (the paper's: a to 0.0001 cm²/(c/m), n to 0.001).
_ROUGHNESS_DECIMALS = {"a": 4, "n": 3}
_UNIT_TEXT = {"cm^2/(c/m)": "cm²/(c/m)", "-": "–"}


def _right(sty, columns):
    return sty.set_properties(subset=list(columns), **{"text-align": "right",
                                                      "font-variant-numeric": "tabular-nums"})


def paper_table(name: str, caption: str | bool = True):
    """One of the paper's tables as the paper prints it: units in the headers, its digits.

    Parameters
    ----------
    name : {"occurrence", "gross_weight", "axles", "unsprung", "roughness", "dlf"}
        The table (``dlfkit.data.load_table(name)``): Tables 1-5 and the unsprung weights.
    caption : str or bool
        A caption of your own, the table's number and title (True) or none (False).

    Returns
    -------
    pandas.io.formats.style.Styler
    """
    from ..data import load_table
    frame = load_table(name)
    cap = _PAPER_CAPTIONS[name] if caption is True else (caption or None)
    if name == "roughness":           # per-row digits: a and n differ by two orders
        df = frame.copy().astype(object)
        for row in df.index:
            d = _ROUGHNESS_DECIMALS.get(row, 3)
            for c in ("mean", "sd", "min", "max"):
                df.loc[row, c] = number(float(frame.loc[row, c]), d)
        df["unit"] = [_UNIT_TEXT.get(str(u), str(u)) for u in frame["unit"]]
        sty = table(df, PAPER_HEADERS[name], index=True, caption=cap)
        return _right(sty, ["mean", "sd", "min", "max"])
    return table(frame, PAPER_HEADERS[name], decimals=_PAPER_DECIMALS[name], index=True,
                 caption=cap)


def truck_tables():
    """Tables 1-3 side by side, one row per truck: share, gross weight, axle loads and distances.

    Returns
    -------
    pandas.io.formats.style.Styler
        Headers in words with the paper's units (%, kips, ft); a missing axle group "–".
    """
    import pandas as pd
    from ..data import load_table
    occ, gw, ax = load_table("occurrence"), load_table("gross_weight"), load_table("axles")
    df = pd.concat([occ[["frequency_percent"]], gw.drop(columns="distribution"), ax], axis=1)
    headers = {"index": "truck", "frequency_percent": "share of trucks [%]",
               "mean_kips": "mean weight [kips]", "sd_kips": "SD of weight [kips]",
               "min_kips": "min weight [kips]", "max_kips": "max weight [kips]",
               **{k: v for k, v in PAPER_HEADERS["axles"].items() if k != "index"}}
    decimals = {"mean_kips": 2, "sd_kips": 2, "middle_percent": 0, "*": 1}
    return table(df, headers, decimals=decimals, index=True,
                 caption="Table 1 (share of trucks), Table 2 (gross weight W: normal, truncated "
                         "at min and max) and Table 3 (share of W per axle group, axle "
                         "distances) side by side")


# ------------------------------------------------------------------ the package's frames
def _quantity(name: str, units: str):
    """(label, factor to divide an SI value by, decimals) of a ``truck_properties`` row."""
    import re
    from ..units import unit_label, to_display
    us = units == "US"
    m = re.match(r"axle_load_(\d+)_n$", name)
    if m:
        return (f"load on axle group {int(m.group(1)) + 1} [{unit_label('force', units)}]",
                1.0 / float(to_display(1.0, "force", units)), 2)
    m = re.match(r"body_mode_(\d+)(_locked)?_hz$", name)
    if m:
        return (f"body mode {m.group(1)}{', leaves locked' if m.group(2) else ''} [Hz]", 1.0, 2)
    m = re.match(r"axle_hop_(\d+)_hz$", name)
    if m:
        return f"axle hop {m.group(1)} [Hz]", 1.0, 2
    stem = name.rsplit("_", 1)[0] if "_" in name else name
    if name.endswith("_kg_m2"):
        stem = name[:-len("_kg_m2")]
        return ((f"{words(stem)} [kip·ft·s²]", INERTIA_US, 2) if us
                else (f"{words(stem)} [kg·m²]", 1.0, 0))
    if name.endswith("_kg"):
        return ((f"{words(stem)} [kip·s²/ft]", MASS_US, 3) if us
                else (f"{words(stem)} [kg]", 1.0, 0))
    if name.endswith("_n"):
        return (f"{words(stem)} [{unit_label('force', units)}]",
                1.0 / float(to_display(1.0, "force", units)), 2)
    if name.endswith("_m"):
        return (f"{words(stem)} [{unit_label('length', units)}]",
                1.0 / float(to_display(1.0, "length", units)), 2)
    if name.endswith("_hz"):
        return f"{words(stem)} [Hz]", 1.0, 2
    if name.endswith("_kips"):
        return f"{words(stem)} [kips]", 1.0, 2
    return f"{words(name)} [–]", 1.0, 3


_RANKS = ("gross_weight", "axle_load", "_kg", "_kg_m2", "fraction", "wheelbase", "body_mode",
          "axle_hop")


def _rank(name: str) -> int:
    hits = [k for k, key in enumerate(_RANKS) if key in name or name.endswith(key)]
    return hits[-1] if hits else len(_RANKS)


def truck_properties(props, units: str = "US", caption: str | None = None):
    """``scenario.truck_properties`` of several trucks (columns) as a table in display units.

    Parameters
    ----------
    props : pandas.DataFrame or pandas.Series
        Rows named as ``truck_properties`` names them (``gross_weight_n``, ``..._kg``,
        ``..._kg_m2``, ``..._m``, ``..._hz``, fractions), SI values; one column per truck.
    units : {"US", "SI"}
        Display units: forces in kips or kN, masses in kip·s²/ft or kg, inertias in
        kip·ft·s² or kg·m², lengths in ft or m; frequencies in Hz.
    caption : str, optional
        A caption above the table.

    Returns
    -------
    pandas.io.formats.style.Styler
        One row per quantity (its name in words with its unit), "–" where a truck has none.
    """
    import pandas as pd
    frame = props.to_frame() if isinstance(props, pd.Series) else props
    frame = frame.loc[sorted(frame.index, key=lambda n: (_rank(str(n)), str(n)))]
    rows, labels = [], []
    for name, row in frame.iterrows():
        label, factor, d = _quantity(str(name), units)
        labels.append(label)
        rows.append([number(float(v) / factor if pd.notna(v) else float("nan"), d)
                     for v in row.to_numpy()])
    df = pd.DataFrame(rows, columns=[str(c) for c in frame.columns],
                      index=pd.Index(labels, name="quantity"))
    return _right(table(df, index="quantity", caption=caption), list(df.columns))


def axle_groups(vehicle, units: str = "US", caption: str | None = None):
    """A vehicle's axle groups (``vehicle.to_frame()``) in display units.

    Parameters
    ----------
    vehicle : dlfkit.vehicles.Vehicle
        The truck.
    units : {"US", "SI"}
        Offsets in ft or m, loads in kips or kN, tire rates in lb/in or kN/m, tire damping
        in lb·s/in or kN·s/m.
    caption : str, optional
        A caption above the table.

    Returns
    -------
    pandas.io.formats.style.Styler
    """
    from ..units import INCH, LB, to_display, unit_label
    f = vehicle.to_frame()
    us = units == "US"
    damp = (LB / INCH) if us else 1e3                      # N s/m per lb s/in or kN s/m
    df = f.assign(group=range(1, len(f) + 1),
                  offset=to_display(f["axle_offset_m"].to_numpy(), "length", units),
                  load=to_display(f["static_load_n"].to_numpy(), "force", units),
                  rate=to_display(f["tire_stiffness_n_m"].to_numpy(), "stiffness", units),
                  damping=f["tire_damping_n_s_m"].to_numpy() / damp)
    df = df[["group", "offset", "load", "rate", "damping"]]
    headers = {"group": "axle group",
               "offset": f"behind the front axle [{unit_label('length', units)}]",
               "load": f"static load [{unit_label('force', units)}]",
               "rate": f"tire rate [{unit_label('stiffness', units)}]",
               "damping": f"tire damping [{'lb·s/in' if us else 'kN·s/m'}]"}
    return table(df, headers, decimals={"offset": 2, "load": 2, "rate": 0, "damping": 1},
                 index=False, caption=caption)


def modes(bridge, units: str = "US", caption: str | None = None):
    """A beam's modes (``bridge.to_frame()``): frequency, damping and modal mass.

    Parameters
    ----------
    bridge : dlfkit.Bridge
        The bridge.
    units : {"US", "SI"}
        Modal mass in kip·s²/ft or kg.
    caption : str, optional
        A caption above the table.

    Returns
    -------
    pandas.io.formats.style.Styler
    """
    f = bridge.to_frame()
    us = units == "US"
    df = f.assign(mass=f["modal_mass_kg"] / (MASS_US if us else 1.0),
                  damping=100.0 * f["damping_ratio"])
    df = df[["mode", "frequency_hz", "angular_frequency_rad_s", "damping", "mass"]]
    headers = {"mode": "mode", "frequency_hz": "frequency [Hz]",
               "angular_frequency_rad_s": "angular frequency [rad/s]",
               "damping": "damping [% of critical]",
               "mass": f"modal mass [{'kip·s²/ft' if us else 'kg'}]"}
    return table(df, headers, decimals={"frequency_hz": 3, "angular_frequency_rad_s": 2,
                                        "damping": 1, "mass": 3 if us else 0},
                 index=False, caption=caption)


#: Headers of the statistics of ``scenario.sweep`` and ``dlf_spectrum(...).summary()``.
_SWEEP_HEADERS = {"mean": "mean DLF", "sd": "SD", "min": "min", "max": "max",
                  "p95": "95th percentile", "lift_off_fraction": LIFT_OFF_HEADER,
                  "n": "crossings"}


def sweep(frame, value: str, headers: dict | None = None, decimals=None,
          caption: str | None = None):
    """A parameter study (``dlfkit.scenario.sweep``) as a table: one row per point.

    Parameters
    ----------
    frame : pandas.DataFrame
        The study (``value``, ``mean``, ``sd``, ``min``, ``max``, ``p95``,
        ``lift_off_fraction``, ``n`` and the per-crossing ``dlf`` arrays, which are left out);
        other columns are kept.
    value : str
        Header of the studied value (e.g. ``"speed [mph]"``).
    headers : dict, optional
        Headers of the other columns (column -> text).
    decimals : int or dict, optional
        Digits (default 3; the lift-off share 2, a numeric studied value 1).
    caption : str, optional
        A caption above the table.

    Returns
    -------
    pandas.io.formats.style.Styler
    """
    df = frame.drop(columns=[c for c in ("dlf",) if c in frame.columns]).reset_index(drop=True)
    if isinstance(decimals, dict):
        digits = {"value": 1, "lift_off_fraction": LIFT_OFF_DECIMALS, "*": 3, **decimals}
    else:
        digits = {"value": 1, "lift_off_fraction": LIFT_OFF_DECIMALS,
                  "*": 3 if decimals is None else decimals}
    return table(df, {**_SWEEP_HEADERS, "value": value, **(headers or {})}, decimals=digits,
                 index=False, caption=caption)


#: The display quantity (``dlfkit.units``) of each dimensioned truck assumption (SI inside).
_ASSUMPTION_QUANTITY = {"spring_rate_front": "stiffness", "spring_rate_drive": "stiffness",
                        "spring_rate_trailer": "stiffness", "tire_rate": "stiffness",
                        "decay_length": "short", "unsprung_front": "force",
                        "unsprung_mid": "force", "unsprung_rear": "force",
                        "tandem_spread": "length", "track_width": "length",
                        "body_roll_gyration": "length", "axle_roll_gyration": "length",
                        "suspension_spread": "length", "fifth_wheel_roll_stiffness": "moment"}


def assumptions(values, units: str = "US", caption: str | None = None):
    """Open modelling choices (``TruckAssumptions().table()``: name, value, default; SI) in
    display units, one row per choice with its unit.

    Parameters
    ----------
    values : pandas.DataFrame or dataclass
        A frame with ``name``, ``value`` and ``default`` columns, or an object with a
        ``table()`` method giving one (e.g. ``dlfkit.vehicles.paper_trucks.TruckAssumptions``).
    units : {"US", "SI"}
        Spring and tire rates in lb/in or kN/m, β in in or mm, weights in kips or kN, lengths
        in ft or m, the fifth wheel's roll stiffness in kip ft/rad or kN m/rad.
    caption : str, optional
        A caption above the table.

    Returns
    -------
    pandas.io.formats.style.Styler
    """
    import pandas as pd
    from ..units import to_display, unit_label
    from .plotting import format_number
    frame = values.table() if hasattr(values, "table") else values
    rows = []
    for _, r in frame.iterrows():
        q = _ASSUMPTION_QUANTITY.get(r["name"])
        unit = unit_label(q, units) + ("/rad" if r["name"].endswith("roll_stiffness") else "") \
            if q else ""

        def show(v):
            if isinstance(v, bool) or not isinstance(v, (int, float)):
                return ", ".join(map(str, v)) if isinstance(v, tuple) else str(v)
            v = float(to_display(v, q, units)) if q else v
            return number(int(v)) if isinstance(v, int) else format_number(v)
        rows.append({"name": words(r["name"]), "value": show(r["value"]),
                     "default": show(r["default"]), "unit": unit})
    sty = table(pd.DataFrame(rows), {"name": "assumption"}, index=False, caption=caption)
    return _right(sty, ["value", "default"])
