"""The base of the workbench panels: settings, compute/draw, the busy state and status, layout.

:class:`Panel` is what every panel factory returns (see :mod:`dlfkit.ui.panels` for the
interface); :class:`_TruckWeight` is the gross-weight slider over Table 2's range of the chosen
truck that the crossing and truck panels share. A panel's controls are made by
:class:`~.inputs.PanelInputs` (:mod:`.inputs`) and its CSV and code by
:class:`~.export.PanelExport` (:mod:`.export`), both base classes of :class:`Panel`.
"""

from __future__ import annotations

import dataclasses
import html
import math

from ...data import load_table
from ...scenario import CrossingSettings
from ...units import KIP, to_display, unit_label, unit_system
from .. import plotting as P
from .controls import _SI_IN_TEXT
from .export import PanelExport
from .inputs import (CONTROLS_WIDTH, ENTRY_WIDTH, LABEL_WIDTH,  # noqa: F401 - old home
                     PanelInputs, _round_to_step)

__all__ = ["Panel", "prepare_engine", "DEBOUNCE", "COMPILE_SECONDS", "BUSY_CSS"]


#: The panel's busy state on the page: its figures dimmed (no transition, so the state shows
#: at once) and a progress cursor over them, wherever the student has scrolled.
BUSY_CSS = (".dlf-panel.dlf-busy .dlf-figures { opacity: 0.45; cursor: progress; }"
            " .dlf-panel .dlf-figures { transition: none; }")

#: Quiet time [s] a live panel waits after a control change before it recomputes: a run of
#: quick changes (keys held on a slider) gives one recompute, of the last value.
DEBOUNCE = 0.25
#: About how long the first crossing's compile takes on a fresh install [s] (README, Speed:
#: 3.5 s for the scalar loop on the reference machine; more on a busy one).
COMPILE_SECONDS = 10
#: The background compile started by :func:`prepare_engine` (one per process).
_WARM_UP = None


def _running_loop():
    """The event loop running in this thread (a Jupyter or Voilà kernel's), or None."""
    import asyncio
    try:
        return asyncio.get_running_loop()
    except RuntimeError:
        return None


def prepare_engine(batch: bool = False):
    """Start compiling the engine on a background thread, unless it is ready already.

    The notebooks call it when they open, so that the compile (several seconds on a fresh
    install, once) runs while the student reads; a panel made meanwhile shows "compiling the
    engine once…" and draws when it is done.

    Parameters
    ----------
    batch : bool
        Compile the Monte Carlo (lanes) loop too, after the single-crossing one.

    Returns
    -------
    threading.Thread or None
        The thread compiling (the one already running if any), or None when nothing needs it.
    """
    global _WARM_UP
    from ...simulation import engine_is_compiled, warm_up
    if _WARM_UP is not None and _WARM_UP.is_alive():
        return _WARM_UP
    if engine_is_compiled() and (not batch or engine_is_compiled(batch=True)):
        return None
    import threading

    def work():
        if not engine_is_compiled():
            warm_up()
        if batch and not engine_is_compiled(batch=True):
            warm_up(batch=True)
    _WARM_UP = threading.Thread(target=work, name="dlfkit-prepare-engine", daemon=True)
    _WARM_UP.start()
    return _WARM_UP


def _decimate(n: int, most: int = 4000) -> slice:
    return slice(None, None, max(1, math.ceil(n / most)))


def _engine_ready() -> bool:
    """Whether the next single crossing runs without compiling the engine first."""
    from ...simulation import engine_is_compiled
    return engine_is_compiled()


class Panel(PanelInputs, PanelExport):
    """Base of the workbench panels (see the module docstring for the interface).

    Parameters
    ----------
    units : {"US", "SI"}
        Display units. Default "US" (the paper's).
    **settings
        Initial settings in SI (fields of the panel's settings).
    """

    #: Keys of the panel's controls, grouped into tabs: tab title -> keys.
    _TABS: dict = {}
    #: Default settings (SI) beyond CrossingSettings'.
    _EXTRA: dict = {}
    _TITLE = ""
    #: Choice to fall back on when a setting's value is not allowed (e.g. no trailer spring).
    _FALLBACK: dict = {}
    #: Whether the panel runs dlfkit.simulate (and so waits for the engine's first compile).
    _NEEDS_ENGINE = True
    #: Quiet time [s] after a control change before a live panel recomputes.
    DEBOUNCE = DEBOUNCE

    def __init__(self, units: str = "US", **settings):
        unit_system(units)
        self._units = units
        base = {f.name: getattr(CrossingSettings(), f.name)
                for f in dataclasses.fields(CrossingSettings)}
        base.update(self._EXTRA)
        unknown = set(settings) - set(base)
        if unknown:
            raise TypeError(f"{type(self).__name__} got unknown settings {sorted(unknown)}; "
                            f"known: {sorted(base)}")
        base.update(settings)
        self._state = base
        self._controls = None
        self._entries = {}
        self._widget = None
        self._status = None
        self._export = None
        self._download = None
        self._syncing = False
        #: True while the panel computes or a recompute is due (the widget shows a busy state).
        self.busy = False
        #: The last message about a control (e.g. a typed value out of range), display units.
        self.message: str | None = None
        #: Recomputes done (:meth:`update` calls), and changes asked for (one per control change).
        self.recomputes = 0
        self._generation = 0
        self._timer = None
        self._pending_first = False
        self._warm = None
        self._bokeh = None                 # the jupyter_bokeh widget, once shown
        self._error: str | None = None
        self._summary: dict = {}
        self.figures: dict = {}
        self._sources: dict = {}
        self._build_figures()
        for fig in self.figures.values():      # panels sit two abreast: legends below
            P.finish_figure(fig, "below")
        from bokeh.models import Div
        self._div = Div(text="", width=P.FIG_WIDTH, sizing_mode="stretch_width",
                        min_width=P.MIN_WIDTH, max_width=2 * P.MAX_WIDTH)
        self._loop = _running_loop()
        if self._NEEDS_ENGINE and self._loop is not None and not _engine_ready():
            # a live session on a fresh install: the panel shows at once and says it waits
            # for the compile (background thread); it draws when the engine is ready
            self._pending_first = True
            self._warm = prepare_engine()
            self._div.text = f"<b>{self._TITLE}</b><br>{self._compile_text()}"
            self.busy = True
            self._loop.call_later(0.2, self._poll_first)
        else:
            self.update()

    # ------------------------------------------------------------------ first run
    def _compile_text(self) -> str:
        return (f"compiling the engine once (~{COMPILE_SECONDS} s, on a fresh install only); "
                "the plots follow")

    def _poll_first(self) -> None:
        if not self._pending_first:
            return
        if self._warm is not None and self._warm.is_alive():
            self._loop.call_later(0.2, self._poll_first)
            return
        self._ensure_ready()

    def _ensure_ready(self) -> None:
        """Finish the first run now if it is waiting for the engine's compile."""
        if not self._pending_first:
            return
        if self._warm is not None:
            self._warm.join()
        self._pending_first = False
        self.update()
        if self._bokeh is not None:
            # The first draw came after the figures were shown, perhaps while the notebook
            # still ran (a later cell read the results): Voilà's page connects its widgets
            # only once the notebook has run, and misses the bokeh patches sent before. The
            # whole document in the widget's own state reaches any page, whenever it connects.
            self._bokeh.update_from_model(self.layout)

    @property
    def summary(self) -> dict:
        """The headline numbers of the last computation (SI)."""
        self._ensure_ready()
        return self._summary

    @summary.setter
    def summary(self, value):
        self._summary = value

    @property
    def error(self) -> str | None:
        """Why the settings could not be computed (display units), or None."""
        self._ensure_ready()
        return self._error

    @error.setter
    def error(self, value):
        self._error = value

    @property
    def sources(self) -> dict:
        """The bokeh ``ColumnDataSource`` objects of the figures, by name (display units)."""
        self._ensure_ready()
        return self._sources

    @sources.setter
    def sources(self, value):
        self._sources = value

    # ------------------------------------------------------------------ settings
    @property
    def units(self) -> str:
        """Current display unit system ("US" or "SI")."""
        return self._units

    @property
    def state(self) -> dict:
        """All settings in SI (a copy)."""
        return dict(self._state)

    @property
    def settings(self) -> CrossingSettings:
        """The crossing settings (SI) behind the panel."""
        names = {f.name for f in dataclasses.fields(CrossingSettings)}
        return CrossingSettings(**{k: v for k, v in self._state.items() if k in names})

    def set(self, **settings) -> None:
        """Change settings (SI values), sync the controls, recompute and redraw.

        Parameters
        ----------
        **settings
            Setting names (see :attr:`state`) and SI values.
        """
        unknown = set(settings) - set(self._state)
        if unknown:
            raise TypeError(f"unknown settings {sorted(unknown)}")
        self._state.update(settings)
        self._sync_controls()
        self._ensure_ready()
        self.update()

    def set_units(self, units: str) -> None:
        """Switch the display units; the SI settings and results do not change.

        Parameters
        ----------
        units : {"US", "SI"}
            The new unit system.
        """
        unit_system(units)
        self._units = units
        self.message = None        # it spoke of values in the old units
        self._sync_controls()
        self._show_status()
        if not self._pending_first:
            self._render()

    def _u(self, quantity):
        return unit_label(quantity, self._units)

    def _d(self, value, quantity):
        return to_display(value, quantity, self._units)

    # ------------------------------------------------------------------ compute and draw
    def update(self) -> None:
        """Recompute from the settings and assign the figures' data and the summary together.

        While it computes, :attr:`busy` is True and the widget shows "computing…" (the first
        crossing also compiles the engine, some seconds).
        """
        self._set_busy(True)
        self.recomputes += 1
        try:
            try:
                self._compute()
                self._error = None
            except (ValueError, TypeError) as exc:
                self._error = self.display_message(str(exc))
            self._render()
        finally:
            self._set_busy(False)

    def request_update(self) -> None:
        """Recompute for the latest settings: the latest change wins.

        Without an event loop (a script, the tests) at once. In a live session (a Jupyter or
        Voilà kernel) after :attr:`DEBOUNCE` seconds without another change: the panel turns
        busy at once, and a run of quick changes gives one recompute, of the last settings
        (a scheduled recompute that a newer change overtook is dropped).
        """
        self._generation += 1
        loop = _running_loop()
        if loop is None:
            if self._pending_first:
                self._ensure_ready()
            else:
                self.update()
            return
        if self._pending_first:         # the first run waits for the compile, then uses the
            self._show_status()         # latest settings
            return
        self._set_busy(True)
        if self._timer is not None:
            self._timer.cancel()
        self._timer = loop.call_later(self.DEBOUNCE, self._run_scheduled, self._generation)

    def _run_scheduled(self, generation: int) -> None:
        self._timer = None
        if generation != self._generation:
            return                      # overtaken by a newer change
        try:
            self.update()
        except Exception as exc:  # noqa: BLE001 - a loop callback has nobody to raise to
            self._error = self.display_message(f"{type(exc).__name__}: {exc}")
            self._set_busy(False)
            self._render()

    def _set_busy(self, busy: bool) -> None:
        self.busy = bool(busy)
        if self._widget is not None:
            if busy:
                self._widget.add_class("dlf-busy")
            else:
                self._widget.remove_class("dlf-busy")
        self._show_status()

    def _show_status(self) -> None:
        if self._status is None:
            return
        if self.busy:
            # a fresh install compiles the crossing loop on its first call (issue #11)
            what = "computing…" if not self._NEEDS_ENGINE or (
                not self._pending_first and _engine_ready()) else \
                f"{self._compile_text()}…"
            text = f"<span class='dlf-busy-text' style='color:#8a5a00'>{what}</span>"
        elif self.message:
            text = f"<span class='dlf-message' style='color:#b00'>{html.escape(self.message)}</span>"
        elif self._error:
            text = "<span class='dlf-message' style='color:#b00'>cannot compute (see below)</span>"
        else:
            text = "<span class='dlf-ready' style='color:#080'>&#10003; up to date</span>"
        self._status.value = text

    def display_message(self, text: str) -> str:
        """An (SI) error message with its SI quantities also given in the display units.

        ``"speed must be > 0 m/s, got -1 m/s"`` reads ``"... -1 m/s (-2.24 mph)"`` in US units.

        Parameters
        ----------
        text : str
            The message.
        """
        import re
        if self._units == "SI":
            return text
        number = r"(-?\d+(?:\.\d+)?(?:[eE][-+]?\d+)?)"

        def sub(m):
            value, unit = float(m.group(1)), m.group(2)
            q = _SI_IN_TEXT.get(unit)
            if q is None:
                return m.group(0)
            return f"{m.group(0)} ({self._d(value, q):.4g} {self._u(q)})"
        return re.sub(number + r" ?(m/s|N/m|m|N)\b", sub, text)

    def _compute(self):  # pragma: no cover - every panel overrides it
        raise NotImplementedError

    def _build_figures(self):  # pragma: no cover
        raise NotImplementedError

    def _draw(self):  # pragma: no cover
        raise NotImplementedError

    def _summary_lines(self) -> list[str]:
        return []

    def _render(self) -> None:
        # The summary text is made before anything is assigned, and the data and the text go
        # out in one batch (document hold), so the DLF line never lags the plot.
        lines = self._summary_lines() if not self._error else []
        text = "<br>".join(lines)
        if self._error:
            text = (f"<span style='color:#b00'>cannot compute: {html.escape(self._error)}</span>"
                    + ("<br>" + text if text else ""))
        doc = self._div.document
        if doc is not None:
            doc.hold("combine")
        try:
            if not self._error:
                self._draw()
            self._div.text = f"<b>{self._TITLE}</b><br>{text}"
        finally:
            if doc is not None:
                doc.unhold()
        self._sync_applies()
        self._show_export()

    @property
    def layout(self):
        """The bokeh layout (the summary and the figures), without ipywidgets.

        Two figures abreast (a report page), or one column when the live :attr:`widget` was
        made first (the figures sit in a column beside the controls there).
        """
        from bokeh.layouts import column, row
        if getattr(self, "_layout", None) is None:
            figs = list(self.figures.values())
            if self._widget_layout:
                rows = figs
            else:
                rows = [row(*figs[i:i + 2], sizing_mode="stretch_width")
                        for i in range(0, len(figs), 2)]
            self._layout = column(self._div, *rows, sizing_mode="stretch_width")
        return self._layout

    _widget_layout = False

    # ------------------------------------------------------------------ the live widget
    @property
    def widget(self):
        """The ``ipywidgets.VBox``: units toggle, tabs of controls, the bokeh figures."""
        if self._widget is None:
            import ipywidgets as W
            from jupyter_bokeh import BokehModel
            c = self.controls

            def item(k):
                return W.HBox([c[k], self._entries[k]]) if k in self._entries else c[k]
            tabs = W.Tab(children=[W.VBox([item(k) for k in keys])
                                   for keys in self._TABS.values()], titles=list(self._TABS))
            self._status = W.HTML(layout=W.Layout(min_height="1.6em"))
            self._status.add_class("dlf-status")
            self._export = W.HTML()
            self._export.add_class("dlf-export")
            # the CSV is made when asked for (a data URL of every update would be megabytes)
            self._download_button = W.Button(description="⬇ download data (CSV)",
                                              tooltip="the plotted series as CSV, display units",
                                              layout=W.Layout(width="auto"))
            self._download_button.add_class("dlf-download-button")
            self._download_button.on_click(lambda _b: self.offer_download())
            self._download = W.HTML()
            self._download.add_class("dlf-download-link")
            # the figures beside the controls (below them in a narrow column): a slider and
            # the plot it moves are on the screen together at 1366x768
            self._widget_layout = getattr(self, "_layout", None) is None
            left = W.VBox([tabs, W.HBox([self._download_button, self._download]),
                           self._export],
                          layout=W.Layout(width=f"{CONTROLS_WIDTH}px",
                                          flex=f"0 0 {CONTROLS_WIDTH}px"))
            left.add_class("dlf-controls")
            self._bokeh = BokehModel(self.layout, layout=W.Layout(width="100%"))
            right = W.VBox([self._bokeh],
                           layout=W.Layout(flex=f"1 1 {P.MIN_WIDTH + 40}px",
                                           min_width=f"{P.MIN_WIDTH}px"))
            right.add_class("dlf-figures")
            head = W.HBox([c["units"], self._status],
                          layout=W.Layout(align_items="center", flex_flow="row wrap"))
            body = W.HBox([left, right], layout=W.Layout(width="100%", flex_flow="row wrap",
                                                         align_items="flex-start"))
            # busy: the figures dim at once, so a student scrolled down to them sees that
            # they are being recomputed, not only the status line at the top (issue #26)
            style = W.HTML(f"<style>{BUSY_CSS}</style>", layout=W.Layout(display="none"))
            self._widget = W.VBox([head, body, style], layout=W.Layout(width="100%"))
            self._widget.add_class("dlf-panel")
            self._show_status()
            self._show_export()
        return self._widget

    def show(self, static: bool = False) -> None:
        """Display in a notebook: the live widget, or (``static=True``) plain bokeh figures.

        Static figures need no widget JavaScript, so they show in an offline HTML report.

        Parameters
        ----------
        static : bool
            Show static bokeh figures (report mode) instead of the live widget.
        """
        if static:
            self._ensure_ready()
            from bokeh.io import show
            from bokeh.io.state import curstate
            if not curstate().notebook:
                P.notebook_output()
            show(self.layout)
        else:
            from IPython.display import display
            display(self.widget)


class _TruckWeight(Panel):
    """Gross-weight slider spanning Table 2's range of the chosen truck."""

    def _slider_range(self, key):
        if key == "gross_weight":
            row = load_table("gross_weight").loc[self._state["truck"]]
            lo, hi = row.min_kips * KIP, row.max_kips * KIP
            step = 0.1 if self._units == "US" else 0.5
            return self._d(lo, "force"), self._d(hi, "force"), step
        return super()._slider_range(key)

    def _on_change(self, key):
        if key == "truck":   # a new truck starts at its Table 2 mean weight
            self._state["gross_weight"] = load_table("gross_weight").loc[
                self._state["truck"], "mean_kips"] * KIP
            self._sync_controls()

