"""Bokeh figure builders for the workbench notebooks and panels.

Every builder is a pure function: it takes arrays (already in the units to display), returns a
``bokeh.plotting.figure`` that stretches to its container between :data:`MIN_WIDTH` and
:data:`MAX_WIDTH` at a fixed height, with its legend outside the plot frame
(:func:`finish_figure`, right or below; a click on an entry hides its curve), and puts its data
in named :class:`ColumnDataSource` objects that :func:`source_of` finds again. Panels (:mod:`dlfkit.ui.panels`) update a figure in place by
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
* :func:`set_log_ticks` - log axes ticked 1-2-5 a decade (decades on wide ones), labelled in
  plain numbers (:func:`log_ticks`); the PSD figures use it.

:func:`notebook_output` loads BokehJS into a notebook from inline resources (no CDN), so
executed notebooks and their HTML show the plots offline.

Modules, by figure family: :mod:`.common` (sizes, palette, legends outside the frame, hover,
data sources, units), :mod:`.curves` (line, deflection, multi-line, mode-shape and hysteresis
figures), :mod:`.psd` (road spectra on log-log axes), :mod:`.probability` (normal probability
paper), :mod:`.studies` (bands, categories, scatter points) and :mod:`.notebook` (BokehJS in a
notebook, number formats). Every name is also here, as before the split.
"""

from .common import (FIG_HEIGHT, FIG_WIDTH, LEGEND_PLACE, MAX_WIDTH, MIN_WIDTH,  # noqa: F401
                     PALETTE, _TOOLS, _array, _hover, _label, _new_figure, _place, _spec,
                     finish_figure, legend_inside, log_tick_label, log_ticks, set_log_ticks,
                     set_units, source_of)
from .curves import (_add_curve, _curve_legend, _curves, deflection_figure,  # noqa: F401
                     hysteresis_figure, line_figure, mode_shape_data, mode_shape_figure,
                     multi_line_data, multi_line_figure, set_multi_line)
from .notebook import (BOKEH_COMPONENTS, format_number, inline_resources,  # noqa: F401
                       notebook_output, tidy_tables)
from .probability import (PROBABILITY_TICKS_PERCENT, add_normal_points,  # noqa: F401
                          plotting_positions, probability_paper_data, probability_paper_figure,
                          probability_range, probability_ticks, set_probability_range)
from .psd import _positive_pairs, psd_data, psd_figure, psd_view_range, set_psd_range  # noqa: F401
from .studies import (add_points, band_data, band_figure, category_figure,  # noqa: F401
                      points_figure)

__all__ = [
    "FIG_WIDTH", "FIG_HEIGHT", "PALETTE", "PROBABILITY_TICKS_PERCENT", "plotting_positions",
    "probability_ticks", "source_of", "set_units", "line_figure", "deflection_figure",
    "multi_line_figure", "psd_figure", "mode_shape_figure", "hysteresis_figure",
    "probability_paper_figure", "band_figure", "category_figure", "add_points", "points_figure",
    "notebook_output", "inline_resources", "BOKEH_COMPONENTS", "MIN_WIDTH", "MAX_WIDTH",
    "LEGEND_PLACE", "finish_figure", "add_normal_points", "legend_inside", "psd_view_range",
    "probability_range",
    "format_number", "tidy_tables", "set_multi_line", "set_psd_range", "set_probability_range",
    "multi_line_data", "log_ticks", "log_tick_label", "set_log_ticks",
]
