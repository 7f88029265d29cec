"""Normal probability paper (the paper's Figs 8-9): plotting positions, the y axis of standard
normal quantiles labelled in percent, samples and the paper's means and SDs on it."""

from __future__ import annotations

import numpy as np
from bokeh.models import ColumnDataSource, FixedTicker, Range1d
from scipy import stats

from .common import FIG_WIDTH, PALETTE, _array, _hover, _new_figure, _place, _spec, finish_figure

__all__ = ["PROBABILITY_TICKS_PERCENT", "plotting_positions", "probability_ticks",
           "probability_range", "set_probability_range", "probability_paper_figure",
           "add_normal_points"]

#: Probability-paper tick labels: non-exceedance probability [%].
PROBABILITY_TICKS_PERCENT = (0.1, 1.0, 5.0, 10.0, 25.0, 50.0, 75.0, 90.0, 95.0, 99.0, 99.9)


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
