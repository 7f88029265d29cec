"""The figures in a notebook: BokehJS from inline resources (no CDN, so executed notebooks show
their plots offline), and numbers and pandas tables as a reader wants them."""

from __future__ import annotations

import numpy as np

__all__ = ["BOKEH_COMPONENTS", "inline_resources", "notebook_output", "format_number",
           "tidy_tables"]


#: BokehJS bundles the figures here need (core plus widgets, for the summary Div); the GL,
#: tables and MathJax bundles would add 2.3 MB of JavaScript to every executed notebook.
BOKEH_COMPONENTS = ("bokeh", "bokeh-widgets")


def inline_resources():
    """Inline BokehJS resources with only :data:`BOKEH_COMPONENTS` (no CDN, works offline)."""
    from bokeh.resources import Resources
    return Resources(mode="inline", components=list(BOKEH_COMPONENTS))


def notebook_output(tables: bool = True) -> None:
    """Load BokehJS into the running notebook from inline resources (works offline, no CDN).

    Static figures are then shown with ``bokeh.io.show(fig)``; panels in a live session use
    ``jupyter_bokeh.BokehModel`` and need no call. ``dlfkit report`` replaces the inline copy
    by one shared local file per report.

    Parameters
    ----------
    tables : bool
        Also format pandas tables for reading (:func:`tidy_tables`).
    """
    from bokeh.io import output_notebook
    output_notebook(resources=inline_resources(), hide_banner=True)
    if tables:
        tidy_tables()


def format_number(value) -> str:
    """A number as a reader wants it: four significant digits, no exponent from 1e-3 to 1e15.

    ``0.012`` stays ``0.012`` (not ``1.2000e-02``), ``197545.52`` is ``197,546``, ``3.93518``
    is ``3.935``; tiny values keep an exponent (``2.4e-06``); NaN is an en dash.

    Parameters
    ----------
    value : float
        The number [any unit].
    """
    v = float(value)
    if not np.isfinite(v):
        return "–" if np.isnan(v) else ("∞" if v > 0 else "−∞")
    a = abs(v)
    if a == 0.0:
        return "0"
    if a >= 1e4:
        return f"{v:,.0f}"
    if a >= 1e-3:
        decimals = max(0, 3 - int(np.floor(np.log10(a))))
        text = f"{v:.{decimals}f}"
        return text.rstrip("0").rstrip(".") if "." in text else text
    return f"{v:.3g}"


def tidy_tables() -> None:
    """Format pandas tables with :func:`format_number` (no long decimals, no needless exponents).

    Sets ``display.float_format``; a notebook's later ``display.precision`` does not undo it.
    """
    import pandas as pd
    pd.set_option("display.float_format", format_number)
