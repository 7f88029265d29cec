"""What every figure of :mod:`dlfkit.ui.plotting` shares: sizes, palette, legends, hover, units.

A figure starts at :data:`FIG_WIDTH` and stretches between :data:`MIN_WIDTH` and
:data:`MAX_WIDTH` at a fixed height; :func:`finish_figure` puts its legend outside the plot
frame; its spec (labels, units, kind) sits in ``fig.tags[0]``, from which :func:`set_units`
relabels the axes and the hover tooltips; :func:`source_of` finds its named data sources again.
"""

from __future__ import annotations

import math

import numpy as np
from bokeh.models import ColumnDataSource, FixedTicker, HoverTool, Legend, LogScale, Range1d
from bokeh.palettes import Category10_10
from bokeh.plotting import figure

__all__ = ["FIG_WIDTH", "FIG_HEIGHT", "PALETTE", "MIN_WIDTH", "MAX_WIDTH", "LEGEND_PLACE",
           "finish_figure", "legend_inside", "source_of", "set_units", "log_ticks",
           "log_tick_label", "set_log_ticks"]

#: Nominal figure width [px]: the width a figure starts at; it then stretches to its container
#: between :data:`MIN_WIDTH` and :data:`MAX_WIDTH` (bokeh ``sizing_mode="stretch_width"``).
FIG_WIDTH = 640
#: Narrowest a figure gets [px] (two side by side fit a 900 px notebook column).
MIN_WIDTH = 360
#: Widest a figure gets [px] (a wide report page does not blow a plot up to the screen).
MAX_WIDTH = 980
#: Where legends go: outside the plot frame, to the ``"right"`` (default) or ``"below"``.
LEGEND_PLACE = "right"
#: Default figure height [px].
FIG_HEIGHT = 300
#: Colours of successive series.
PALETTE = tuple(Category10_10)
_TOOLS = "pan,box_zoom,wheel_zoom,reset,save"


# ----------------------------------------------------------------------------------- helpers
def _label(name: str, unit: str) -> str:
    return f"{name} [{unit}]" if unit else name


def _array(name, values) -> np.ndarray:
    a = np.asarray(values, dtype=float)
    if a.ndim != 1:
        raise ValueError(f"{name} must be a 1-D array, got shape {a.shape}")
    return a


def _spec(fig, **spec):
    fig.tags = [dict(spec)]
    return fig


def _new_figure(title, x_label, x_unit, y_label, y_unit, width, height, **kw):
    fig = figure(title=title, width=int(width), height=int(height), tools=_TOOLS,
                 x_axis_label=_label(x_label, x_unit), y_axis_label=_label(y_label, y_unit),
                 sizing_mode="stretch_width", min_width=min(MIN_WIDTH, int(width)),
                 max_width=max(MAX_WIDTH, int(width)), **kw)
    fig.toolbar.logo = None
    return fig


def finish_figure(fig, place: str | None = None):
    """Move every legend of ``fig`` out of the plot frame; clicking an entry hides its glyphs.

    Every builder of this module calls it last, and :func:`add_points` again, so no legend
    covers data. Idempotent.

    Parameters
    ----------
    fig : bokeh.plotting.figure
        The figure; modified and returned.
    place : {"right", "below"}, optional
        Side panel for the legend; default :data:`LEGEND_PLACE`, or the place the figure was
        finished with before.
    """
    spec = fig.tags[0] if fig.tags and isinstance(fig.tags[0], dict) else None
    place = place or (spec or {}).get("legend_place") or LEGEND_PLACE
    if place not in ("right", "below"):
        raise ValueError(f"place must be 'right' or 'below', got {place!r}")
    for side in ("center", "right", "below", "left", "above"):
        for lg in [r for r in getattr(fig, side) if isinstance(r, Legend)]:
            if side == place:
                continue
            setattr(fig, side, [r for r in getattr(fig, side) if r is not lg])
            fig.add_layout(lg, place)
    for lg in fig.legend:
        lg.location = "top_left" if place == "right" else "center"
        lg.orientation = "vertical" if place == "right" else "horizontal"
        lg.click_policy = "hide"
        lg.border_line_alpha = 0.0
        lg.label_text_font_size = "9pt"
        lg.spacing = 0 if place == "right" else 12
        if place == "below":              # rows of three: five modes' labels fit a narrow plot
            lg.ncols = 3
        lg.padding, lg.margin = 4, 4
    if spec is not None:
        spec["legend_place"] = place
    return fig


def _place(legend_location):
    return legend_location if legend_location in ("right", "below") else None


def legend_inside(fig) -> bool:
    """True when a legend of ``fig`` sits inside its plot frame (what :func:`finish_figure` undoes).

    Parameters
    ----------
    fig : bokeh.plotting.figure
        Any bokeh figure.
    """
    return any(isinstance(r, Legend) for r in fig.center)


def _hover(fig, spec) -> None:
    """(Re)build the hover tooltips from the figure's spec (labels and units)."""
    x_fmt, y_fmt = spec.get("x_format", "{0.000}"), spec.get("y_format", "{0.000}")
    x_name = _label(spec["x_label"], spec["x_unit"])
    if spec["kind"] == "multi_line":
        tips = [("", "@label"), (x_name, f"$x{x_fmt}"),
                (_label(spec["y_label"], spec["y_unit"]), f"$y{y_fmt}")]
    elif spec["kind"] == "probability":
        tips = [("", "@series"), (x_name, f"@value{x_fmt}"),
                ("probability", "@probability{0.000%}"), ("z", "@z{0.00}")]
    else:
        tips = [(x_name, f"@x{x_fmt}")]
        tips += [(_label(lab, spec["y_unit"]), f"@{{{col}}}{y_fmt}")
                 for col, lab in spec["series"].items()]
    tools = [t for t in fig.tools if isinstance(t, HoverTool)]
    if tools:
        tools[0].tooltips = tips
        return
    glyphs = [r for r in fig.renderers
              if type(getattr(r, "glyph", None)).__name__ in ("Line", "Scatter", "MultiLine")]
    if spec["kind"] == "multi_line":       # curves come and go: every renderer answers
        fig.add_tools(HoverTool(tooltips=tips))
    elif spec["kind"] in ("line", "band"):
        # One renderer answers (its source holds every column), so each column shows once.
        fig.add_tools(HoverTool(tooltips=tips, mode="vline", renderers=glyphs[:1]))
    else:
        fig.add_tools(HoverTool(tooltips=tips, renderers=glyphs))


def source_of(fig, name: str | None = None) -> ColumnDataSource:
    """The ColumnDataSource named ``name`` behind a figure's renderers (the first if None).

    Parameters
    ----------
    fig : bokeh.plotting.figure
        A figure made by this module.
    name : str, optional
        Source name (e.g. ``"estimate"`` or ``"target"`` of :func:`psd_figure`).
    """
    for r in fig.renderers:
        src = getattr(r, "data_source", None)
        if isinstance(src, ColumnDataSource) and (name is None or src.name == name):
            return src
    raise KeyError(f"figure {fig.title.text!r} has no data source named {name!r}")


def set_units(fig, *, x_unit: str | None = None, y_unit: str | None = None,
              y_label: str | None = None, title: str | None = None) -> None:
    """Relabel a figure's axes and hover tooltips with new units (data are set separately).

    Parameters
    ----------
    fig : bokeh.plotting.figure
        A figure made by this module.
    x_unit, y_unit : str, optional
        New unit strings; None keeps the current one.
    y_label, title : str, optional
        A new y-axis name (e.g. another response) and title; None keeps them.
    """
    spec = dict(fig.tags[0])
    if x_unit is not None:
        spec["x_unit"] = x_unit
    if y_unit is not None:
        spec["y_unit"] = y_unit
    if y_label is not None:
        spec["y_label"] = y_label
    if title is not None:
        fig.title.text = title
    fig.tags = [spec]
    fig.xaxis.axis_label = _label(spec["x_label"], spec["x_unit"])
    if spec["kind"] != "probability":
        fig.yaxis.axis_label = _label(spec["y_label"], spec["y_unit"])
    _hover(fig, spec)


# ------------------------------------------------------------------------------- log axes
_SUPERSCRIPT = str.maketrans("-0123456789", "⁻⁰¹²³⁴⁵⁶⁷⁸⁹")
#: Widest log axis [decades] still ticked at 1, 2 and 5 times each power of ten; wider ones are
#: ticked at powers of ten (issue #26: three and a half decades give at most 12 labels).
LOG_125_DECADES = 3.5
#: Most labelled powers of ten on a wide log axis: beyond, every second, third ... decade.
LOG_MAX_DECADE_LABELS = 8


def log_tick_label(value) -> str:
    """A log axis's tick label as an engineer reads it: a plain number from 1e-4 to 1e5
    (``0.005``, ``2``, ``20000``), a power of ten beyond (``10⁻⁶``, ``2×10⁻⁶``).

    Parameters
    ----------
    value : float
        The tick [any unit], finite and > 0.
    """
    v = float(value)
    if not (math.isfinite(v) and v > 0.0):
        raise ValueError(f"value must be finite and > 0, got {value!r}")
    if 1e-4 <= v < 1e5:
        return f"{v:.6g}"
    mantissa, exponent = f"{v:.0e}".split("e")
    power = "10" + str(int(exponent)).translate(_SUPERSCRIPT)
    return power if mantissa == "1" else f"{mantissa}×{power}"


def log_ticks(lo, hi) -> tuple[list, list, dict]:
    """Major and minor ticks of a log axis from ``lo`` to ``hi``, and the major ticks' labels.

    Up to :data:`LOG_125_DECADES` decades the major ticks are 1, 2 and 5 times each power of
    ten (every mantissa 1-9 on an axis too short to hold three of those), beyond that the
    powers of ten (at most :data:`LOG_MAX_DECADE_LABELS` of them); minor ticks at the other
    mantissas, or the other decades. The ticks go on a decade beyond each end, so an axis
    zoomed out a little still has them. Labels by :func:`log_tick_label`.

    Parameters
    ----------
    lo, hi : float
        The axis range [any unit], finite and ``0 < lo < hi``.

    Returns
    -------
    major, minor : list of float
        Tick positions [unit of lo], ascending.
    labels : dict
        Major tick -> its label.
    """
    lo, hi = float(lo), float(hi)
    if not (math.isfinite(lo) and math.isfinite(hi) and 0.0 < lo < hi):
        raise ValueError(f"lo, hi must be finite and 0 < lo < hi, got {lo!r}, {hi!r}")
    k0, k1 = math.floor(math.log10(lo)) - 1, math.ceil(math.log10(hi)) + 1
    decades = math.log10(hi / lo)

    def at(mantissas, every=1):
        # written out and parsed, so that 5e-2 is the float 0.05 the label names
        return [float(f"{m}e{k}") for k in range(k0, k1 + 1) if k % every == 0
                for m in mantissas]

    if decades <= LOG_125_DECADES:
        major = at((1, 2, 5))
        if sum(lo <= t <= hi for t in major) < 3:
            major = at(range(1, 10))
        minor = [t for t in at(range(1, 10)) if t not in set(major)]
    else:
        every = max(1, math.ceil(decades / LOG_MAX_DECADE_LABELS))
        major = at((1,), every)
        minor = at(range(2, 10)) if every == 1 else [t for t in at((1,)) if t not in set(major)]
    return major, minor, {t: log_tick_label(t) for t in major}


def set_log_ticks(fig) -> None:
    """Tick each log axis of ``fig`` with :func:`log_ticks` of its range (and its grid lines).

    Bokeh's own log ticks read badly on a plot's few decades: under two decades they are
    linear (0.05, 0.1, 0.15, ... bunched at one end), beyond it one ``10^k`` a decade. An
    axis whose range is not a fixed :class:`~bokeh.models.Range1d` keeps bokeh's ticks.

    Parameters
    ----------
    fig : bokeh.plotting.figure
        The figure; its log axes are modified.
    """
    for scale, rng, axes, grids in ((fig.x_scale, fig.x_range, fig.xaxis, fig.xgrid),
                                    (fig.y_scale, fig.y_range, fig.yaxis, fig.ygrid)):
        if not isinstance(scale, LogScale) or not isinstance(rng, Range1d):
            continue
        lo, hi = sorted((float(rng.start), float(rng.end)))
        if not (math.isfinite(lo) and math.isfinite(hi) and 0.0 < lo < hi):
            continue
        major, minor, labels = log_ticks(lo, hi)
        ticker = FixedTicker(ticks=major, minor_ticks=minor)
        for axis in axes:
            axis.ticker = ticker
            axis.major_label_overrides = labels
        for grid in grids:
            grid.ticker = ticker
