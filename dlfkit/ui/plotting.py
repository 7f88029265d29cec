"""Bokeh figure builders for the workbench notebooks and panels.

Every builder is a pure function: it takes arrays (already in the units to display), returns a
``bokeh.plotting.figure`` that stretches to its container between :data:`MIN_WIDTH` and
:data:`MAX_WIDTH` at a fixed height, with its legend outside the plot frame
(:func:`finish_figure`, right or below; a click on an entry hides its curve), and puts its data
in named :class:`ColumnDataSource` objects that :func:`source_of` finds again. Panels (:mod:`dlfkit.widgets`) update a figure in place by
assigning ``source.data``; :func:`set_units` relabels its axes and hover tooltips after a change
of unit system. Nothing here computes physics.

Builders
--------
* :func:`line_figure` - curves sharing one x column (time histories, influence lines, Fig 7).
* :func:`deflection_figure` - dynamic and static midspan deflection vs front-axle position (Fig 7).
* :func:`multi_line_figure` - any number of curves with their own x (contact forces, loops).
* :func:`psd_figure` - a PSD estimate against its target on log-log axes (Eq 17).
* :func:`mode_shape_figure` - bridge mode shapes (Eq 20).
* :func:`hysteresis_figure` - leaf-spring force against compression (Fancher loops).
* :func:`probability_paper_figure` - samples on normal probability paper (Figs 8-9): the y axis
  is the standard normal quantile ``z = Phi^-1(p)`` labelled with ``p`` in percent.
* :func:`band_figure` - a mean with a +- one standard deviation band against a parameter.
* :func:`category_figure` - a mean with +- one standard deviation whiskers per category.
* :func:`add_points` - scatter markers added to a figure (e.g. simulated DLFs on Fig 1).

:func:`notebook_output` loads BokehJS into a notebook from inline resources (no CDN), so
executed notebooks and their HTML show the plots offline.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence

import numpy as np
from bokeh.models import (CDSView, ColumnDataSource, FactorRange, FixedTicker, HoverTool,
                          IndexFilter, LabelSet, Legend, LegendItem, Range1d, Whisker)
from bokeh.palettes import Category10_10
from bokeh.plotting import figure
from scipy import stats

__all__ = [
    "FIG_WIDTH", "FIG_HEIGHT", "PALETTE", "PROBABILITY_TICKS_PERCENT", "plotting_positions",
    "probability_ticks", "source_of", "set_units", "line_figure", "deflection_figure",
    "multi_line_figure", "psd_figure", "mode_shape_figure", "hysteresis_figure",
    "probability_paper_figure", "band_figure", "category_figure", "add_points", "points_figure",
    "notebook_output", "inline_resources", "BOKEH_COMPONENTS", "MIN_WIDTH", "MAX_WIDTH",
    "LEGEND_PLACE", "finish_figure", "add_normal_points", "legend_inside", "psd_view_range",
    "probability_range",
    "format_number", "tidy_tables", "set_multi_line", "set_psd_range", "set_probability_range",
    "multi_line_data",
]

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
#: Probability-paper tick labels: non-exceedance probability [%].
PROBABILITY_TICKS_PERCENT = (0.1, 1.0, 5.0, 10.0, 25.0, 50.0, 75.0, 90.0, 95.0, 99.0, 99.9)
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


# ------------------------------------------------------------------------------ plot ranges
def psd_view_range(band, psd=None) -> tuple[float, float, float, float]:
    """The PSD plot window: the band of interest +- up to a decade, and every PSD value in it.

    A PSD estimate spans 20 or more decades (down to round-off beyond the band of a generated
    profile). The window is the band widened by up to a decade each way, but only as far as
    the PSD stays within a decade below its lowest value in the band: where an estimate drops
    off a cliff (the band's edge) the window ends, so no curve runs out of the frame through
    its top or bottom. The y range then holds every value inside the window.

    Parameters
    ----------
    band : (float, float)
        Lowest and highest spatial frequency of the band [c/m] (any frequency unit).
    psd : (array_like, array_like), optional
        ``(gamma, S)`` pairs [c/m], [any PSD unit] whose values set the window's extent
        beyond the band and the y range; without it the window is the band +- one decade and
        the y range is left to bokeh (returned as NaN).

    Returns
    -------
    (x_lo, x_hi, y_lo, y_hi) : tuple of float
        Window [c/m] and PSD range [PSD unit] (y NaN when not known).
    """
    lo, hi = float(band[0]), float(band[1])
    if not (0 < lo < hi):
        raise ValueError(f"band must be 0 < low < high, got {band!r}")
    x_lo, x_hi = lo / 10.0, hi * 10.0
    y_lo = y_hi = float("nan")
    if psd is not None:
        g, S = (np.asarray(a, dtype=float) for a in psd)
        ok = (S > 0) & np.isfinite(S) & np.isfinite(g) & (g > 0)
        g, S = g[ok], S[ok]
        inside = (g >= lo) & (g <= hi)
        if inside.any():
            floor = float(S[inside].min()) / 10.0
            order = np.argsort(g)
            g, S = g[order], S[order]
            low = np.flatnonzero((g > hi) & (S < floor))     # the first drop above the band
            if low.size:
                x_hi = max(hi, min(x_hi, float(g[low[0] - 1])))
            low = np.flatnonzero((g < lo) & (S < floor))     # the last drop below it
            if low.size:
                x_lo = min(lo, max(x_lo, float(g[low[-1] + 1])))
            keep = (g >= x_lo) & (g <= x_hi)
            y_lo = float(S[keep].min()) / 2.0
            y_hi = float(S[keep].max()) * 2.0
    return x_lo, x_hi, y_lo, y_hi


def set_psd_range(fig, target_gamma, target_psd, gamma=None, psd=None) -> None:
    """Clip a :func:`psd_figure` to its target band +- up to a decade (:func:`psd_view_range`).

    Parameters
    ----------
    fig : bokeh.plotting.figure
        A PSD figure; its x and y ranges are set (nothing happens without a target).
    target_gamma, target_psd : array_like
        The target spectrum; its frequency extent is the band [c/m], [PSD unit].
    gamma, psd : array_like, optional
        The estimate, also considered for the y range.
    """
    t = _positive_pairs(np.asarray(target_gamma if target_gamma is not None else [], float),
                        np.asarray(target_psd if target_psd is not None else [], float))
    if t["x"].size < 2:
        return
    g, S = t["x"], t["psd"]
    if gamma is not None and psd is not None and np.size(gamma):
        e = _positive_pairs(gamma, psd)
        g, S = np.concatenate([g, e["x"]]), np.concatenate([S, e["psd"]])
    x_lo, x_hi, y_lo, y_hi = psd_view_range((t["x"].min(), t["x"].max()), (g, S))
    fig.x_range = Range1d(x_lo, x_hi)
    if np.isfinite(y_lo):
        fig.y_range = Range1d(y_lo, y_hi)


def probability_range(z) -> tuple[float, float]:
    """The y range of probability paper: 0.05 % ... 99.95 %, widened to the extreme samples.

    Parameters
    ----------
    z : array_like
        Standard normal quantiles of the plotted points [-].
    """
    z = np.asarray(z, dtype=float)
    z = z[np.isfinite(z)]
    lo, hi = float(stats.norm.ppf(0.0005)), float(stats.norm.ppf(0.9995))
    if z.size:
        lo, hi = min(lo, float(z.min()) - 0.25), max(hi, float(z.max()) + 0.25)
    return lo, hi


def set_probability_range(fig, z) -> None:
    """Set a probability-paper figure's y range to :func:`probability_range` of ``z``.

    Parameters
    ----------
    fig : bokeh.plotting.figure
        A :func:`probability_paper_figure`.
    z : array_like
        The points' standard normal quantiles [-].
    """
    lo, hi = probability_range(z)
    fig.y_range = Range1d(lo, hi)


# ------------------------------------------------------------------ probability paper support
def plotting_positions(n: int, method: str = "hazen") -> np.ndarray:
    """Plotting positions of the sorted sample of size ``n`` [-].

    Parameters
    ----------
    n : int
        Sample size, >= 1.
    method : {"hazen", "weibull"}
        ``(i - 0.5) / n`` (Hazen; the one :func:`dlfkit.montecarlo.probability_paper` uses) or
        ``i / (n + 1)`` (Weibull).
    """
    if isinstance(n, bool) or int(n) != n or n < 1:
        raise ValueError(f"n must be a whole number >= 1, got {n!r}")
    i = np.arange(1, int(n) + 1)
    if method == "hazen":
        return (i - 0.5) / n
    if method == "weibull":
        return i / (n + 1.0)
    raise ValueError(f"method must be 'hazen' or 'weibull', got {method!r}")


def probability_ticks() -> tuple[np.ndarray, dict]:
    """Probability-paper ticks: positions ``z = Phi^-1(p)`` and labels ``p`` in percent."""
    z = stats.norm.ppf(np.asarray(PROBABILITY_TICKS_PERCENT) / 100.0)
    labels = {float(zi): f"{p:g}" for zi, p in zip(z, PROBABILITY_TICKS_PERCENT)}
    return z, labels


# ----------------------------------------------------------------------------------- builders
def line_figure(x, series: Mapping[str, Sequence[float]], *,
                legend: Mapping[str, str] | None = None,
                title: str = "", x_label: str = "x", x_unit: str = "", y_label: str = "y",
                y_unit: str = "", x_axis_type: str = "linear", y_axis_type: str = "linear",
                dashes: Mapping[str, str] | None = None, markers: bool = False,
                legend_location: str = "top_left", width: int = FIG_WIDTH,
                height: int = FIG_HEIGHT, name: str = "lines"):
    """Curves sharing one x column, one ColumnDataSource (columns ``x`` and the series keys).

    Parameters
    ----------
    x : array_like, shape (n,)
        Abscissa, in display units.
    series : mapping of str to array_like, shape (n,)
        Column name -> ordinate values, in display units.
    legend : mapping of str to str, optional
        Column name -> legend label (default the column name).
    title, x_label, x_unit, y_label, y_unit : str
        Title, axis names and units (axes read "name [unit]").
    x_axis_type, y_axis_type : {"linear", "log"}
        Axis scales.
    dashes : mapping of str to str, optional
        Column name -> bokeh line dash ("dashed", "dotted", ...).
    markers : bool
        Draw markers instead of lines (discrete values such as natural frequencies).
    legend_location : str
        ``"right"`` or ``"below"``: the side of the plot frame the legend goes to; any other
        (a bokeh inside location such as "top_left") means :data:`LEGEND_PLACE`. Legends never
        sit inside the frame.
    width, height : int
        Nominal size [px]; the width stretches to the container (see :data:`MIN_WIDTH`).
    name : str
        Name of the data source.
    """
    xv = _array("x", x)
    data = {"x": xv}
    for k, v in series.items():
        if k == "x":
            raise ValueError("a series may not be called 'x'")
        v = _array(k, v)
        if v.shape != xv.shape:
            raise ValueError(f"series {k!r} has {v.size} points, x has {xv.size}")
        data[k] = v
    legend = dict(legend or {})
    dashes = dict(dashes or {})
    fig = _new_figure(title, x_label, x_unit, y_label, y_unit, width, height,
                      x_axis_type=x_axis_type, y_axis_type=y_axis_type)
    src = ColumnDataSource(data, name=name)
    for i, k in enumerate(series):
        color = PALETTE[i % len(PALETTE)]
        if markers:
            fig.scatter("x", k, source=src, color=color, size=9, legend_label=legend.get(k, k),
                        marker=("circle", "triangle", "square", "diamond")[i % 4])
        else:
            fig.line("x", k, source=src, color=color, line_width=2,
                     line_dash=dashes.get(k, "solid"), legend_label=legend.get(k, k))
    spec = dict(kind="line", x_label=x_label, x_unit=x_unit, y_label=y_label, y_unit=y_unit,
                series={k: legend.get(k, k) for k in series})
    _spec(fig, **spec)
    _hover(fig, spec)
    return finish_figure(fig, _place(legend_location))


def deflection_figure(position, dynamic, static, *, length_unit: str = "m",
                      deflection_unit: str = "mm", title: str = "Midspan deflection (Fig 7)",
                      width: int = FIG_WIDTH, height: int = FIG_HEIGHT):
    """Dynamic and static midspan deflection against the front-axle position (the paper's Fig 7).

    Parameters
    ----------
    position : array_like
        Front-axle position from the left support [length_unit].
    dynamic, static : array_like
        Downward midspan deflection, dynamic and static [deflection_unit].
    length_unit, deflection_unit : str
        Unit labels.
    title : str
        Figure title.
    width, height : int
        Size [px].
    """
    return line_figure(position, {"dynamic": dynamic, "static": static},
                       legend={"dynamic": "dynamic", "static": "static (influence line)"},
                       dashes={"static": "dashed"}, title=title,
                       x_label="front axle position", x_unit=length_unit,
                       y_label="midspan deflection (down)", y_unit=deflection_unit,
                       width=width, height=height, name="deflection")


def multi_line_figure(xs: Sequence, ys: Sequence, labels: Sequence[str], *, title: str = "",
                      x_label: str = "x", x_unit: str = "", y_label: str = "y", y_unit: str = "",
                      x_axis_type: str = "linear", y_axis_type: str = "linear",
                      width: int = FIG_WIDTH, height: int = FIG_HEIGHT, name: str = "curves"):
    """Any number of curves, each with its own x, in one source (columns xs, ys, label, color).

    Parameters
    ----------
    xs, ys : sequence of array_like
        One x and one y array per curve, in display units.
    labels : sequence of str
        Legend label of each curve.
    title, x_label, x_unit, y_label, y_unit : str
        Title, axis names and units.
    x_axis_type, y_axis_type : {"linear", "log"}
        Axis scales.
    width, height : int
        Size [px].
    name : str
        Name of the data source.
    """
    data = multi_line_data(xs, ys, labels)
    fig = _new_figure(title, x_label, x_unit, y_label, y_unit, width, height,
                      x_axis_type=x_axis_type, y_axis_type=y_axis_type)
    src = ColumnDataSource(data, name=name)
    # an invisible renderer holds the source while there are no curves (panels start empty)
    fig.multi_line("xs", "ys", source=src, visible=False, name="source")
    for i in range(len(data["xs"])):
        _add_curve(fig, src, i)
    _curve_legend(fig)
    spec = dict(kind="multi_line", x_label=x_label, x_unit=x_unit, y_label=y_label,
                y_unit=y_unit)
    _spec(fig, **spec)
    _hover(fig, spec)
    return finish_figure(fig)


def _curves(fig) -> list:
    return [r for r in fig.renderers if str(r.name or "").startswith("curve-")]


def _add_curve(fig, src, i):
    # one renderer per curve (a view on row i of the shared source), so that a click on a
    # legend entry hides that curve only
    return fig.multi_line("xs", "ys", source=src, view=CDSView(filter=IndexFilter([i])),
                          line_color="color", line_width=2, name=f"curve-{i}")


def _curve_legend(fig):
    curves = _curves(fig)
    labels = list(source_of(fig).data.get("label", []))
    items = [LegendItem(label=str(labels[i]), renderers=[r])
             for i, r in enumerate(curves) if i < len(labels)]
    if fig.legend:
        fig.legend[0].items = items
    elif items:
        fig.add_layout(Legend(items=items))
        finish_figure(fig)


def set_multi_line(fig, data: Mapping) -> None:
    """Assign new curves to a :func:`multi_line_figure` (in place, for live panels).

    Adds or removes the per-curve renderers and relabels the legend, so that each entry still
    hides its own curve; renderers are removed before the data shrink and added after they
    grow, so the browser never sees a curve without its row.

    Parameters
    ----------
    fig : bokeh.plotting.figure
        A figure made by :func:`multi_line_figure` (or a builder using it).
    data : mapping
        Columns ``xs``, ``ys``, ``label``, ``color`` (:func:`multi_line_data`), display units.
    """
    src = source_of(fig)
    n = len(data["xs"])
    curves = _curves(fig)
    if len(curves) > n:
        drop = set(id(r) for r in curves[n:])
        if fig.legend:
            fig.legend[0].items = [it for it in fig.legend[0].items
                                   if not any(id(r) in drop for r in it.renderers)]
        fig.renderers = [r for r in fig.renderers if id(r) not in drop]
    src.data = dict(data)
    for i in range(len(curves), n):
        _add_curve(fig, src, i)
    _curve_legend(fig)


def multi_line_data(xs, ys, labels) -> dict:
    """The ``data`` dict of a :func:`multi_line_figure` source (for :func:`set_multi_line`).

    Parameters
    ----------
    xs, ys : sequence of array_like
        One x and one y array per curve, in display units.
    labels : sequence of str
        Legend label of each curve.
    """
    xs = [_array("xs[i]", x) for x in xs]
    ys = [_array("ys[i]", y) for y in ys]
    labels = [str(s) for s in labels]
    if not (len(xs) == len(ys) == len(labels)):
        raise ValueError(f"xs, ys and labels must have equal lengths, got {len(xs)}, {len(ys)}, "
                         f"{len(labels)}")
    for i, (x, y) in enumerate(zip(xs, ys)):
        if x.shape != y.shape:
            raise ValueError(f"curve {i}: x has {x.size} points, y has {y.size}")
    return {"xs": xs, "ys": ys, "label": labels,
            "color": [PALETTE[i % len(PALETTE)] for i in range(len(xs))]}


def _positive_pairs(x, y):
    x, y = _array("gamma", x), _array("psd", y)
    if x.shape != y.shape:
        raise ValueError(f"gamma has {x.size} points, psd has {y.size}")
    keep = (x > 0) & (y > 0) & np.isfinite(x) & np.isfinite(y)
    return {"x": x[keep], "psd": y[keep]}


def psd_data(gamma, psd) -> dict:
    """The ``data`` dict of a :func:`psd_figure` source: non-positive points dropped (log axes)."""
    return _positive_pairs(gamma, psd)


def psd_figure(gamma, psd, target_gamma=None, target_psd=None, *, psd_unit: str = "m^3",
               frequency_unit: str = "c/m", title: str = "Road profile PSD (Eq 17)",
               width: int = FIG_WIDTH, height: int = FIG_HEIGHT):
    """A PSD estimate (source ``"estimate"``) and its target (source ``"target"``), log-log.

    Points with a non-positive frequency or PSD are left out (they have no place on log axes).

    Parameters
    ----------
    gamma, psd : array_like
        Estimated PSD against spatial frequency [frequency_unit], [psd_unit].
    target_gamma, target_psd : array_like, optional
        The target spectrum ``a gamma^-n`` on its own grid.
    psd_unit, frequency_unit : str
        Unit labels.
    title : str
        Figure title.
    width, height : int
        Size [px].
    """
    fig = _new_figure(title, "spatial frequency", frequency_unit, "PSD", psd_unit, width, height,
                      x_axis_type="log", y_axis_type="log")
    est = ColumnDataSource(psd_data(gamma, psd), name="estimate")
    fig.line("x", "psd", source=est, color=PALETTE[0], line_width=1.5, legend_label="estimate")
    if target_gamma is None:
        target_gamma, target_psd = [], []
    tgt = ColumnDataSource(psd_data(target_gamma, target_psd), name="target")
    fig.line("x", "psd", source=tgt, color=PALETTE[3], line_width=2.5, line_dash="dashed",
             legend_label="target a γ^-n")
    spec = dict(kind="psd", x_label="spatial frequency", x_unit=frequency_unit, y_label="PSD",
                y_unit=psd_unit, x_format="{0.000}", y_format="{0.00e}")
    _spec(fig, **spec)
    fig.add_tools(HoverTool(tooltips=[(_label("γ", frequency_unit), "@x{0.000}"),
                                      (_label("PSD", psd_unit), "@psd{0.00e}")]))
    set_psd_range(fig, target_gamma, target_psd, gamma, psd)
    return finish_figure(fig)


def mode_shape_figure(x, shapes, frequencies, *, length_unit: str = "m",
                      title: str = "Mode shapes sin(nπx/L) (Eq 20)", width: int = FIG_WIDTH,
                      height: int = FIG_HEIGHT):
    """Mode shapes against position, one curve per mode labelled with its frequency.

    Parameters
    ----------
    x : array_like, shape (n,)
        Positions [length_unit].
    shapes : array_like, shape (n_modes, n)
        Mode shape values [-].
    frequencies : array_like, shape (n_modes,)
        Natural frequencies [Hz].
    length_unit : str
        Unit label of x.
    title : str
        Figure title.
    width, height : int
        Size [px].
    """
    xs, ys, labels = mode_shape_data(x, shapes, frequencies)
    return multi_line_figure(xs, ys, labels, title=title, x_label="position", x_unit=length_unit,
                             y_label="mode shape", y_unit="", width=width, height=height,
                             name="modes")


def mode_shape_data(x, shapes, frequencies):
    """``(xs, ys, labels)`` of :func:`mode_shape_figure`."""
    x = _array("x", x)
    shapes = np.atleast_2d(np.asarray(shapes, dtype=float))
    f = np.atleast_1d(np.asarray(frequencies, dtype=float))
    if shapes.shape != (f.size, x.size):
        raise ValueError(f"shapes must have shape (n_modes, n) = ({f.size}, {x.size}), "
                         f"got {shapes.shape}")
    labels = [f"mode {i + 1}: {fi:.2f} Hz" for i, fi in enumerate(f)]
    return [x] * f.size, list(shapes), labels


def hysteresis_figure(compressions, forces, labels, *, compression_unit: str = "mm",
                      force_unit: str = "kN", title: str = "Leaf-spring hysteresis (Fancher)",
                      width: int = 420, height: int = FIG_HEIGHT):
    """Spring force against compression, one loop per curve.

    Parameters
    ----------
    compressions, forces : sequence of array_like
        Compression (axle minus body) [compression_unit] and force increment [force_unit] of
        each loop.
    labels : sequence of str
        Legend label of each loop.
    compression_unit, force_unit : str
        Unit labels.
    title : str
        Figure title.
    width, height : int
        Size [px].
    """
    return multi_line_figure(compressions, forces, labels, title=title, x_label="compression",
                             x_unit=compression_unit, y_label="spring force increment",
                             y_unit=force_unit, width=width, height=height, name="hysteresis")


def probability_paper_data(samples) -> dict:
    """The ``data`` dict of a :func:`probability_paper_figure` source.

    Parameters
    ----------
    samples : mapping of str to array_like or DataFrame
        Series name -> sample values (Hazen plotting positions are computed), or a DataFrame
        with columns ``probability`` and ``z`` and a value column (``dlf`` or ``value``) that
        already carries its positions (e.g. :func:`dlfkit.montecarlo.traffic_mix`).
    """
    cols = {"value": [], "probability": [], "z": [], "series": [], "color": []}
    for i, (name, s) in enumerate(samples.items()):
        if hasattr(s, "columns") and {"probability", "z"} <= set(s.columns):
            vcol = "dlf" if "dlf" in s.columns else "value"
            order = np.argsort(s[vcol].to_numpy(dtype=float), kind="stable")
            v = s[vcol].to_numpy(dtype=float)[order]
            p = s["probability"].to_numpy(dtype=float)[order]
            z = s["z"].to_numpy(dtype=float)[order]
        else:
            v = np.sort(_array(f"samples[{name!r}]", s))
            if v.size == 0:
                raise ValueError(f"samples[{name!r}] is empty")
            if not np.all(np.isfinite(v)):
                raise ValueError(f"samples[{name!r}] holds NaN or inf")
            p = plotting_positions(v.size)
            z = stats.norm.ppf(p)
        cols["value"].append(v)
        cols["probability"].append(p)
        cols["z"].append(z)
        cols["series"] += [str(name)] * v.size
        cols["color"] += [PALETTE[i % len(PALETTE)]] * v.size
    for k in ("value", "probability", "z"):
        cols[k] = np.concatenate(cols[k]) if cols[k] else np.zeros(0)
    return cols


def probability_paper_figure(samples, *, x_label: str = "DLF", x_unit: str = "",
                             title: str = "Normal probability paper", width: int = FIG_WIDTH,
                             height: int = 420, legend_location: str = "bottom_right"):
    """Samples on normal probability paper (the paper's Figs 8-9).

    The y coordinate of the i-th smallest of n values is ``z = Phi^-1((i - 0.5) / n)``, the
    standard normal quantile of its Hazen plotting position; the y axis is ticked at
    ``z = Phi^-1(p)`` for ``p`` = 0.1, 1, 5, ..., 99.9 % and labelled with ``p``. A normal sample
    plots on a straight line whose slope is 1/sd.

    Parameters
    ----------
    samples : mapping of str to array_like or DataFrame
        Series name -> values; see :func:`probability_paper_data`.
    x_label, x_unit : str
        Name and unit of the values.
    title : str
        Figure title.
    width, height : int
        Size [px].
    legend_location : str
        ``"right"`` or ``"below"`` (the side of the frame for the legend); other values mean
        :data:`LEGEND_PLACE`.
    """
    fig = _new_figure(title, x_label, x_unit, "probability", "%", width, height)
    src = ColumnDataSource(probability_paper_data(samples), name="points")
    fig.scatter("value", "z", source=src, color="color", legend_field="series", size=5,
                alpha=0.7)
    ticks, labels = probability_ticks()
    fig.yaxis.ticker = FixedTicker(ticks=list(ticks))
    fig.yaxis.major_label_overrides = labels
    fig.yaxis.axis_label = "non-exceedance probability [%] (normal scale)"
    fig.y_range = Range1d(*probability_range(src.data["z"]))
    fig.ygrid.ticker = FixedTicker(ticks=list(ticks))
    spec = dict(kind="probability", x_label=x_label, x_unit=x_unit, y_label="probability",
                y_unit="%")
    _spec(fig, **spec)
    _hover(fig, spec)
    set_probability_range(fig, src.data["z"])
    return finish_figure(fig, _place(legend_location))


def add_normal_points(fig, stats, *, label: str = "paper", marker: str = "diamond",
                      size: int = 12):
    """Means and SDs (e.g. the paper's Table 5) as points on a :func:`probability_paper_figure`.

    A normal distribution is a straight line on probability paper: its mean is at z = 0
    (50 %) and mean ∓ SD at z = ∓1 (15.9 % and 84.1 %). Each row of ``stats`` gives these three
    points, in the colour of the figure's series of the same name (black if none).

    Parameters
    ----------
    fig : bokeh.plotting.figure
        A probability-paper figure.
    stats : pandas.DataFrame
        Columns ``mean`` and ``sd`` [unit of the x axis], index the series names.
    label : str
        The legend entry (one for all rows).
    marker : str
        Bokeh marker type.
    size : int
        Marker size [px].
    """
    colors = {}
    for r in fig.renderers:
        d = getattr(r.data_source, "data", {})
        if r.data_source.name == "points" and "series" in d:
            for name, c in zip(d["series"], d["color"]):
                colors.setdefault(str(name), c)
    x, z, series, color = [], [], [], []
    for name, row in stats.iterrows():
        m, s = float(row["mean"]), float(row["sd"])
        for k in (-1.0, 0.0, 1.0):
            x.append(m + k * s)
            z.append(k)
            series.append(str(name))
            color.append(colors.get(str(name), "black"))
    src = ColumnDataSource({"x": np.array(x), "z": np.array(z), "series": series,
                            "color": color}, name=label)
    fig.scatter("x", "z", source=src, marker=marker, size=size, fill_color="color",
                line_color="black", line_width=1.2, legend_label=label)
    return finish_figure(fig)


def band_data(x, mean, sd) -> dict:
    """The ``data`` dict of a :func:`band_figure` source (columns x, mean, sd, lower, upper)."""
    x, m, s = _array("x", x), _array("mean", mean), _array("sd", sd)
    if not (x.shape == m.shape == s.shape):
        raise ValueError("x, mean and sd must have equal lengths")
    return {"x": x, "mean": m, "sd": s, "lower": m - s, "upper": m + s}


def band_figure(x, mean, sd, *, title: str = "", x_label: str = "x", x_unit: str = "",
                y_label: str = "DLF", y_unit: str = "", width: int = FIG_WIDTH,
                height: int = FIG_HEIGHT):
    """A mean curve with a +- one standard deviation band (parameter studies).

    Parameters
    ----------
    x, mean, sd : array_like, shape (n,)
        Parameter values [x_unit], mean and standard deviation of the response [y_unit].
    title, x_label, x_unit, y_label, y_unit : str
        Title, axis names and units.
    width, height : int
        Size [px].
    """
    fig = _new_figure(title, x_label, x_unit, y_label, y_unit, width, height)
    src = ColumnDataSource(band_data(x, mean, sd), name="band")
    fig.varea("x", "lower", "upper", source=src, fill_alpha=0.2, color=PALETTE[0],
              legend_label="mean ± sd")
    fig.line("x", "mean", source=src, color=PALETTE[0], line_width=2, legend_label="mean")
    fig.scatter("x", "mean", source=src, color=PALETTE[0], size=6)
    spec = dict(kind="band", x_label=x_label, x_unit=x_unit, y_label=y_label, y_unit=y_unit,
                series={"mean": "mean", "sd": "sd"})
    _spec(fig, **spec)
    _hover(fig, spec)
    return finish_figure(fig)


def category_figure(categories: Sequence[str], mean, sd, *, title: str = "",
                    x_label: str = "", y_label: str = "DLF", y_unit: str = "",
                    width: int = FIG_WIDTH, height: int = FIG_HEIGHT,
                    horizontal: bool | None = None, reference=None,
                    reference_label: str = "reference", label: str = "mean"):
    """Mean +- one standard deviation per category (ISO classes, suspension types, assumptions).

    Parameters
    ----------
    categories : sequence of str
        Category names (x factors).
    mean, sd : array_like
        Mean and standard deviation per category [y_unit].
    title, x_label, y_label, y_unit : str
        Title, axis names and unit.
    width, height : int
        Size [px]; a horizontal chart grows to 26 px per category.
    horizontal : bool, optional
        A dot chart with the categories down the left (their names read whole) and the value
        along the bottom. Default: when a name is longer than 12 characters (rotated names
        would take the plot's height).
    reference : array_like, optional
        A value per category to compare with (e.g. the paper's), drawn as diamonds.
    reference_label, label : str
        Legend entries of the reference and of the means with their bars.
    """
    cats = [str(c) for c in categories]
    d = band_data(np.arange(len(cats)), mean, sd)
    d["x"] = cats
    longest = max(map(len, cats), default=0)
    if horizontal is None:
        horizontal = longest > 12
    if horizontal:
        fig = _new_figure(title, y_label, y_unit, x_label, "", width,
                          max(int(height), 90 + 26 * len(cats)),
                          y_range=FactorRange(*reversed(cats)))
        fig.min_width = min(MAX_WIDTH, MIN_WIDTH + 6 * longest)   # the names take their room
        fig.width = max(fig.width, fig.min_width)
        glyph = dict(x="mean", y="x")
        whisker = dict(dimension="width")
        ends = [dict(x=end, y="x") for end in ("lower", "upper")]
    else:
        fig = _new_figure(title, x_label, "", y_label, y_unit, width, height,
                          x_range=FactorRange(*cats))
        glyph = dict(x="x", y="mean")
        whisker = {}
        ends = [dict(x="x", y=end) for end in ("lower", "upper")]
    src = ColumnDataSource(d, name="categories")
    fig.scatter(source=src, size=10, color=PALETTE[0], legend_label=label, **glyph)
    if reference is not None:
        ref = ColumnDataSource({"x": cats, "mean": _array("reference", reference)},
                               name="reference")
        fig.scatter(source=ref, size=12, marker="diamond", color=PALETTE[3],
                    legend_label=reference_label, **glyph)
    fig.add_layout(Whisker(source=src, base="x", lower="lower", upper="upper",
                           line_color=PALETTE[0], **whisker))
    for end in ends:                    # invisible, so the automatic range holds the whiskers
        fig.scatter(source=src, size=0, alpha=0.0, **end)
    if not horizontal:
        fig.xaxis.major_label_orientation = 0.6 if longest > 6 else 0.0
    spec = dict(kind="category", x_label=x_label, x_unit="", y_label=y_label, y_unit=y_unit,
                series={"mean": "mean", "sd": "sd"})
    _spec(fig, **spec)
    fig.add_tools(HoverTool(tooltips=[("", "@x"), ("mean", "@mean{0.000}"),
                                      ("sd", "@sd{0.000}")]))
    return finish_figure(fig)


def points_figure(groups: dict, *, title: str = "", x_label: str = "", x_unit: str = "",
                  y_label: str = "", y_unit: str = "", width: int = FIG_WIDTH,
                  height: int = FIG_HEIGHT, size: int = 6):
    """Scatter plot of several groups of points (e.g. DLF against gross weight per truck).

    Parameters
    ----------
    groups : dict
        Legend label -> ``(x, y)`` arrays [x_unit, y_unit].
    title, x_label, x_unit, y_label, y_unit : str
        Title, axis names and units.
    width, height : int
        Size [px].
    size : int
        Marker size [px].
    """
    fig = _new_figure(title, x_label, x_unit, y_label, y_unit, width, height)
    for k, (label, (x, y)) in enumerate(groups.items()):
        add_points(fig, x, y, str(label), color=PALETTE[k % len(PALETTE)], size=size,
                   name=f"points: {label}")
    _spec(fig, kind="points", x_label=x_label, x_unit=x_unit, y_label=y_label, y_unit=y_unit)
    return finish_figure(fig)


def add_points(fig, x, y, label: str, *, color: str | None = None, marker: str = "circle",
               size: int = 9, name: str | None = None, labels: Sequence[str] | None = None):
    """Add scatter markers to a figure (e.g. simulated DLFs on the code curves of Fig 1).

    Parameters
    ----------
    fig : bokeh.plotting.figure
        The figure; modified and returned.
    x, y : array_like
        Marker coordinates in the figure's units.
    label : str
        Legend label.
    color : str, optional
        Marker colour (default the next palette colour).
    marker : str
        Bokeh marker type.
    size : int
        Marker size [px].
    name : str, optional
        Source name (default ``label``).
    labels : sequence of str, optional
        A text beside each marker (e.g. the truck of each simulated DLF); column ``text``.
    """
    x, y = np.atleast_1d(_array("x", np.atleast_1d(x))), _array("y", np.atleast_1d(y))
    color = color or PALETTE[(len(fig.renderers) + 2) % len(PALETTE)]
    data = {"x": x, "y": y}
    if labels is not None:
        labels = [str(t) for t in labels]
        if len(labels) != x.size:
            raise ValueError(f"{len(labels)} labels for {x.size} points")
        data["text"] = labels
    src = ColumnDataSource(data, name=name or label)
    fig.scatter("x", "y", source=src, marker=marker, size=size, color=color, legend_label=label)
    if labels is not None:
        fig.add_layout(LabelSet(x="x", y="y", text="text", source=src, x_offset=7, y_offset=-6,
                                text_font_size="8pt", text_color=color))
    return finish_figure(fig)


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
