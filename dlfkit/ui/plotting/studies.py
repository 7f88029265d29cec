"""Figures of parameter studies: a mean with a +- one SD band against a parameter, mean and SD
per category (ISO classes, suspensions, assumptions), and scatter points (the simulated DLFs
on the code curves of Fig 1)."""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np
from bokeh.models import ColumnDataSource, FactorRange, HoverTool, LabelSet, Whisker

from .common import (FIG_HEIGHT, FIG_WIDTH, MAX_WIDTH, MIN_WIDTH, PALETTE, _array, _hover,
                     _new_figure, _spec, finish_figure)

__all__ = ["band_figure", "category_figure", "points_figure", "add_points"]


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
