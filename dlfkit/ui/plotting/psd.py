"""Road-profile spectra: a PSD estimate against its target ``a gamma^-n`` on log-log axes
(Eq 17), in a window the band of interest sets (:func:`psd_view_range`)."""

from __future__ import annotations

import numpy as np
from bokeh.models import ColumnDataSource, HoverTool, Range1d

from .common import (FIG_HEIGHT, FIG_WIDTH, PALETTE, _array, _label, _new_figure, _spec,
                     finish_figure, set_log_ticks)

__all__ = ["psd_view_range", "set_psd_range", "psd_figure"]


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
    """Clip a :func:`psd_figure` to its target band +- up to a decade (:func:`psd_view_range`)
    and tick its log axes for that window (:func:`~dlfkit.ui.plotting.common.set_log_ticks`).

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
    set_log_ticks(fig)              # 1-2-5 or decade labels in plain numbers (issue #26)


def _positive_pairs(x, y):
    x, y = _array("gamma", x), _array("psd", y)
    if x.shape != y.shape:
        raise ValueError(f"gamma has {x.size} points, psd has {y.size}")
    keep = (x > 0) & (y > 0) & np.isfinite(x) & np.isfinite(y)
    return {"x": x[keep], "psd": y[keep]}


def psd_data(gamma, psd) -> dict:
    """The ``data`` dict of a :func:`psd_figure` source: non-positive points dropped (log axes)."""
    return _positive_pairs(gamma, psd)


def psd_figure(gamma, psd, target_gamma=None, target_psd=None, *, psd_unit: str = "m³",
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
             legend_label="target a·γ⁻ⁿ")
    spec = dict(kind="psd", x_label="spatial frequency", x_unit=frequency_unit, y_label="PSD",
                y_unit=psd_unit, x_format="{0.000}", y_format="{0.00e}")
    _spec(fig, **spec)
    fig.add_tools(HoverTool(tooltips=[(_label("γ", frequency_unit), "@x{0.000}"),
                                      (_label("PSD", psd_unit), "@psd{0.00e}")]))
    set_psd_range(fig, target_gamma, target_psd, gamma, psd)
    return finish_figure(fig)
