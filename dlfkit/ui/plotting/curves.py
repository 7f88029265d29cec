"""Curves: several series on one x (time histories, influence lines, Fig 7's deflection) and
any number of curves each with its own x (contact forces, mode shapes, leaf-spring loops)."""

from __future__ import annotations

from collections.abc import Mapping, Sequence

import numpy as np
from bokeh.models import CDSView, ColumnDataSource, IndexFilter, Legend, LegendItem

from .common import (FIG_HEIGHT, FIG_WIDTH, PALETTE, _array, _hover, _new_figure, _place,
                     _spec, finish_figure, source_of)

__all__ = ["line_figure", "deflection_figure", "multi_line_figure", "set_multi_line",
           "multi_line_data", "mode_shape_figure", "hysteresis_figure"]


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
