"""Interactive panels of the workbench: ipywidgets controls driving bokeh figures.

Each panel factory returns a :class:`Panel` exposing

* ``controls`` - dict of ipywidgets controls, in engineer units chosen by the ``units`` toggle
  (``"US"``: ft, kips, mph, in; ``"SI"``: m, kN, km/h, mm), converted to SI at this edge;
* ``sources`` - dict of bokeh ``ColumnDataSource`` objects holding the plotted data (display
  units); a control change recomputes and assigns ``source.data``, so the figures (wrapped in a
  ``jupyter_bokeh.BokehModel``) update in place;
* ``widget`` - the ``ipywidgets.VBox`` to display; ``update()`` recomputes from the settings;
* ``settings`` (SI), ``summary`` (the headline numbers, SI) and ``show(static=...)``;
* feedback and export (issue #12): ``busy`` and a status line while computing, ``message`` for a
  typed value out of range (display units, not applied), ``applies(key)`` (controls that do not
  act on the chosen road model or suspension are disabled), a tooltip per control (:data:`HELP`:
  what, unit, [P]/[A]), ``data_csv()`` ("download data") and ``to_code()`` ("copy as code").

Panels: :func:`crossing_panel` (a truck crossing the bridge, Fig 7), :func:`road_panel` (profile
and PSD, Eqs 8-17, IRI), :func:`truck_panel` (frequencies, leaf-spring loops, free vibration
after a bump), :func:`bridge_panel` (modes, influence line, moving force against Frýba) and
:func:`lifetime_panel` (a traffic stream over the paper's girders: daily maxima and ADR).

Controls are built lazily: a panel computes and draws without ipywidgets until ``controls`` or
``widget`` is touched, so a report (``dlfkit report``) can show static bokeh figures with
``panel.show(static=True)`` and no widget state (whose JavaScript an offline HTML could not load).

The scenario helpers :class:`CrossingSettings` (every input of one crossing, SI) and
:func:`sweep` (a parameter study on common random numbers) are what the panels and notebook 05
compute with; :func:`dlfkit.bridges.fryba_midspan_deflection` is the closed-form moving-force reference of
docs/model.md §11.1 that the bridge panel compares the engine with.

Layout: :mod:`.controls` (the shared control specs and help), :mod:`.base` (:class:`Panel`:
settings, compute and draw, busy state, layout), :mod:`.inputs` (its ipywidgets controls),
:mod:`.export` (its CSV and code), and one module per panel: :mod:`.crossing`, :mod:`.road`,
:mod:`.truck`, :mod:`.bridge`, :mod:`.lifetime`.
"""

from .base import (COMPILE_SECONDS, DEBOUNCE, Panel, _decimate, _engine_ready,  # noqa: F401
                   _TruckWeight, prepare_engine)
from .bridge import _BridgePanel, bridge_panel  # noqa: F401
from .controls import _CHOICES, _INTS, _PLAIN_UNITS, _SI_IN_TEXT, _SLIDERS, HELP  # noqa: F401
from .crossing import _CrossingPanel, crossing_panel  # noqa: F401
from .lifetime import _LifetimePanel, lifetime_panel  # noqa: F401
from .road import _RoadPanel, road_panel  # noqa: F401
from .truck import _TruckPanel, truck_panel  # noqa: F401

__all__ = ["Panel", "crossing_panel", "road_panel", "truck_panel", "bridge_panel", "prepare_engine"]
