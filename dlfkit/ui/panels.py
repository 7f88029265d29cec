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
after a bump) and :func:`bridge_panel` (modes, influence line, moving force against Frýba).

Controls are built lazily: a panel computes and draws without ipywidgets until ``controls`` or
``widget`` is touched, so a report (``dlfkit report``) can show static bokeh figures with
``panel.show(static=True)`` and no widget state (whose JavaScript an offline HTML could not load).

The scenario helpers :class:`CrossingSettings` (every input of one crossing, SI) and
:func:`sweep` (a parameter study on common random numbers) are what the panels and notebook 05
compute with; :func:`dlfkit.bridges.fryba_midspan_deflection` is the closed-form moving-force reference of
docs/model.md §11.1 that the bridge panel compares the engine with.
"""

from __future__ import annotations

import dataclasses
import html
import math

import numpy as np

from ..bridges.simple import fryba_midspan_deflection
from ..data import load_table
from ..road import ISO8608_CLASSES, RoadProfile, profile_variance, psd_estimate
from ..scenario import CrossingSettings, time_step
from ..simulation import required_profile_range, simulate
from ..units import (CM2_PER_CYCLE_PER_M, INCH, KIP, MPH, to_display, to_si, unit_label,
                     unit_system)
from ..vehicles.models import MovingForce
from ..vehicles.paper_trucks import PAPER_TRUCKS
from ..vehicles.suspension import LeafSpring, leaf_spring_loop
from . import plotting as P

__all__ = ["Panel", "crossing_panel", "road_panel", "truck_panel", "bridge_panel"]

# =============================================================================== panels
#: Control specs: key -> (label, quantity, {"US": (min, max, step), "SI": (min, max, step)}).
_SLIDERS = {
    "gross_weight": ("gross weight", "force", {"US": (10.0, 90.0, 0.1), "SI": (45.0, 400.0, 0.5)}),
    "speed": ("speed", "speed", {"US": (5.0, 80.0, 0.5), "SI": (10.0, 130.0, 1.0)}),
    "span": ("span", "length", {"US": (30.0, 250.0, 1.0), "SI": (10.0, 76.0, 0.5)}),
    "damping_ratio": ("bridge damping", "percent", {"US": (0.0, 10.0, 0.1),
                                                    "SI": (0.0, 10.0, 0.1)}),
    "a": ("roughness a", "roughness", {"US": (0.0, 0.06, 0.0002), "SI": (0.0, 0.06, 0.0002)}),
    "n": ("roughness n", "exponent", {"US": (1.3, 2.5, 0.01), "SI": (1.3, 2.5, 0.01)}),
    "friction_ratio": ("leaf friction F_c/W", "ratio", {"US": (0.0, 0.3, 0.005),
                                                        "SI": (0.0, 0.3, 0.005)}),
    "decay_length": ("leaf decay β", "short", {"US": (0.02, 0.5, 0.005), "SI": (0.5, 12.5, 0.1)}),
    "suspension_damping_ratio": ("linear damper ζ", "ratio", {"US": (0.0, 0.5, 0.01),
                                                              "SI": (0.0, 0.5, 0.01)}),
    "spring_rate_front": ("spring rate front", "stiffness",
                          {"US": (1000.0, 20000.0, 100.0), "SI": (175.0, 3500.0, 25.0)}),
    "spring_rate_drive": ("spring rate drive", "stiffness",
                          {"US": (1000.0, 20000.0, 100.0), "SI": (175.0, 3500.0, 25.0)}),
    "spring_rate_trailer": ("spring rate trailer", "stiffness",
                            {"US": (1000.0, 20000.0, 100.0), "SI": (175.0, 3500.0, 25.0)}),
    "force": ("moving force", "force", {"US": (2.0, 110.0, 0.5), "SI": (10.0, 500.0, 1.0)}),
    "length": ("profile length", "length", {"US": (200.0, 6000.0, 50.0),
                                            "SI": (50.0, 2000.0, 10.0)}),
    "gamma_a": ("γa (band start)", "spatial_frequency", {"US": (0.01, 0.5, 0.01),
                                                         "SI": (0.01, 0.5, 0.01)}),
    "gamma_b": ("γb (band end)", "spatial_frequency", {"US": (1.0, 10.0, 0.1),
                                                       "SI": (1.0, 10.0, 0.1)}),
    "bump_height": ("bump height", "short", {"US": (0.1, 4.0, 0.05), "SI": (2.0, 100.0, 1.0)}),
    "amplitude": ("loop amplitude", "short", {"US": (0.01, 2.0, 0.01), "SI": (0.25, 50.0, 0.25)}),
    "second_gross_weight": ("follower weight", "force", {"US": (10.0, 90.0, 0.1),
                                                             "SI": (45.0, 400.0, 0.5)}),
    "gap": ("gap to the follower", "length", {"US": (15.0, 200.0, 1.0),
                                                  "SI": (5.0, 60.0, 0.5)}),
}
#: Choice controls: key -> (label, options as (text, value) pairs, style).
_CHOICES = {
    "truck": ("truck", [(t, t) for t in PAPER_TRUCKS], "dropdown"),
    "roughness": ("road", [("a·γ^-n (Table 4)", "psd"), ("ISO 8608", "iso"),
                           ("smooth", "smooth")], "toggle"),
    "iso_class": ("ISO class", [(c, c) for c in ISO8608_CLASSES], "dropdown"),
    "convention": ("amplitudes", [("√(4SΔγ) paper", "paper"), ("√(2SΔγ) one-sided", "one-sided")],
                   "toggle"),
    "psd_frequency": ("γ of Table 4 in", [("rad/m (calibrated)", "radians"),
                                          ("c/m (as printed)", "cycles")], "toggle"),
    "suspension": ("suspension", [("leaf (Fancher)", "leaf"), ("linear", "linear")], "toggle"),
    "group": ("spring", [("front", 0), ("drive", 1), ("trailer", 2)], "dropdown"),
    "bridge_type": ("bridge", [("simple span", "simple"), ("continuous", "continuous")],
                    "toggle"),
    "response": ("response", [("deflection, mid span 1", "deflection"),
                              ("moment, mid span 1", "moment"), ("shear, left end", "shear"),
                              ("moment over pier 1", "pier_moment")], "dropdown"),
    "tandems": ("tandems", [("lumped (paper)", "lumped"), ("walking beam", "walking_beam"),
                            ("independent axles", "independent")], "dropdown"),
    "second_truck": ("follower", [("none", "none")] + [(t, t) for t in PAPER_TRUCKS],
                     "dropdown"),
}
_INTS = {"n_modes": ("bridge modes", 1, 10), "seed": ("seed", 0, 999_999),
         "n_spans": ("spans", 2, 5),
         "n_profiles": ("profiles", 1, 40)}
#: Help of every control: key -> (what it is, source tag). The tooltip adds the unit. Tags:
#: [P] the paper gives it, [A] an assumption (dlfkit's choice where the paper is silent).
HELP = {
    "units": ("display units of every control, plot and summary; results are computed in SI",
              "[A]"),
    "truck": ("paper truck type (Figure 2): S2/S3 single units, T4/T5 tractor-semitrailers",
              "[P]"),
    "gross_weight": ("gross vehicle weight; the range is Table 2's minimum to maximum", "[P]"),
    "speed": ("constant vehicle speed (the paper does not state it; 55 mph default)", "[A]"),
    "span": ("span of the simply supported bridge; f1 follows Cantieni's Eq 22", "[P]"),
    "damping_ratio": ("modal damping ratio of every bridge mode (paper: 2 %)", "[P]"),
    "n_modes": ("bridge modes kept in the modal superposition (Eq 19)", "[A]"),
    "roughness": ("road model: a·γ^-n spectrum (Eq 17, Table 4), an ISO 8608 class, or a "
                  "smooth deck", "[P]"),
    "a": ("PSD coefficient a of S = a γ^-n (Table 4 mean 0.0098)", "[P]"),
    "n": ("PSD exponent n of S = a γ^-n (Table 4 mean 1.92)", "[P]"),
    "iso_class": ("ISO 8608 road class, A (very good) ... H (very poor)", "[A]"),
    "convention": ("amplitudes √(4 S Δγ) as Eq 15, or √(2 S Δγ) for a one-sided PSD", "[P]"),
    "psd_frequency": ("unit of γ in Table 4's spectrum: rad/m (dlfkit's calibrated reading) or "
                      "c/m (as printed)", "[A]"),
    "seed": ("seed of the random phases of the road profile (same seed, same road)", "[A]"),
    "suspension": ("Fancher multi-leaf springs with friction (the paper's) or linear springs "
                   "with viscous dampers", "[P]"),
    "friction_ratio": ("leaf-spring friction half-band F_c over the static load on the spring",
                       "[A]"),
    "decay_length": ("leaf-spring decay length β of the hysteresis (Fancher)", "[A]"),
    "suspension_damping_ratio": ("viscous damper of the linear suspension, fraction of "
                                 "critical", "[A]"),
    "spring_rate_front": ("suspension envelope rate per front axle", "[A]"),
    "spring_rate_drive": ("suspension envelope rate per drive axle (tandem lumped)", "[A]"),
    "spring_rate_trailer": ("suspension envelope rate per trailer axle (T4/T5 only)", "[A]"),
    "force": ("the moving constant force (Frýba's check of the bridge model)", "[A]"),
    "length": ("length of each generated road profile", "[A]"),
    "gamma_a": ("lowest spatial frequency γa of the generated band", "[A]"),
    "gamma_b": ("highest spatial frequency γb of the generated band", "[A]"),
    "bump_height": ("height of the half-cosine bump (1 m long) of the free-vibration test",
                    "[A]"),
    "amplitude": ("stroke amplitude of the largest drawn hysteresis loop", "[A]"),
    "group": ("the axle group whose spring loop is drawn", "[A]"),
    "n_profiles": ("independent profiles averaged in the PSD estimate", "[A]"),
    "bridge_type": ("a simple span (the paper's) or equal continuous spans of the same section",
                    "[A]"),
    "n_spans": ("number of equal continuous spans", "[A]"),
    "response": ("whose DLF: deflection or moment at mid span 1, shear at the left end, or the "
                 "hogging moment over the first pier (continuous only)", "[A]"),
    "tandems": ("tandem axles lumped into one (the paper's), on a walking beam, or independent",
                "[P]"),
    "second_truck": ("a second truck following in the same lane (a two-truck event)", "[A]"),
    "second_gross_weight": ("gross weight of the second truck", "[A]"),
    "gap": ("clear gap from the first truck's last axle to the second's front axle", "[A]"),
}
_PLAIN_UNITS = ("-", "")
#: SI units in error messages and their display quantity (see :meth:`Panel.display_message`).
_SI_IN_TEXT = {"m/s": "speed", "kN": None, "N/m": "stiffness", "mm": None, "m": "length",
               "N": "force"}


def _decimate(n: int, most: int = 4000) -> slice:
    return slice(None, None, max(1, math.ceil(n / most)))


def _engine_ready() -> bool:
    """Whether the next single crossing runs without compiling the engine first."""
    from ..simulation import engine_is_compiled
    return engine_is_compiled()


class Panel:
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
        #: True while the panel computes (the widget shows a busy state).
        self.busy = False
        #: The last message about a control (e.g. a typed value out of range), display units.
        self.message: str | None = None
        self.error: str | None = None
        self.summary: dict = {}
        self.figures: dict = {}
        self.sources: dict = {}
        self._build_figures()
        for fig in self.figures.values():      # panels sit two abreast: legends below
            P.finish_figure(fig, "below")
        from bokeh.models import Div
        self._div = Div(text="", width=P.FIG_WIDTH, sizing_mode="stretch_width",
                        min_width=P.MIN_WIDTH, max_width=2 * P.MAX_WIDTH)
        self.update()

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
        self._sync_controls()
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
        try:
            try:
                self._compute()
                self.error = None
            except (ValueError, TypeError) as exc:
                self.error = self.display_message(str(exc))
            self._render()
        finally:
            self._set_busy(False)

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
            what = "computing…" if _engine_ready() else \
                "compiling the engine once… (a few seconds, on a fresh install only)"
            text = f"<span class='dlf-busy-text' style='color:#8a5a00'>&#9203; {what}</span>"
        elif self.message:
            text = f"<span class='dlf-message' style='color:#b00'>{html.escape(self.message)}</span>"
        elif self.error:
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
        lines = self._summary_lines() if not self.error else []
        text = "<br>".join(lines)
        if self.error:
            text = (f"<span style='color:#b00'>cannot compute: {html.escape(self.error)}</span>"
                    + ("<br>" + text if text else ""))
        doc = self._div.document
        if doc is not None:
            doc.hold("combine")
        try:
            if not self.error:
                self._draw()
            self._div.text = f"<b>{self._TITLE}</b><br>{text}"
        finally:
            if doc is not None:
                doc.unhold()
        self._sync_applies()
        self._show_export()

    @property
    def layout(self):
        """The bokeh layout (figures and the summary), without ipywidgets."""
        from bokeh.layouts import column, row
        if getattr(self, "_layout", None) is None:
            figs = list(self.figures.values())
            rows = [row(*figs[i:i + 2], sizing_mode="stretch_width")
                    for i in range(0, len(figs), 2)]
            self._layout = column(self._div, *rows, sizing_mode="stretch_width")
        return self._layout

    # ------------------------------------------------------------------ widgets (lazy)
    @property
    def controls(self) -> dict:
        """The ipywidgets controls, keyed by setting name (plus ``"units"``)."""
        if self._controls is None:
            self._controls = self._make_controls()
        return self._controls

    def _make_controls(self) -> dict:
        import ipywidgets as W
        c = {"units": W.ToggleButtons(options=[("US: ft, kips, mph", "US"),
                                               ("SI: m, kN, km/h", "SI")],
                                      value=self._units, description="units",
                                      tooltip=self._tooltip("units"))}
        c["units"].observe(lambda ch: self.set_units(ch["new"]), names="value")
        style = {"description_width": "215px"}
        lay = W.Layout(width="470px")
        for keys in self._TABS.values():
            for key in keys:
                if key in _SLIDERS:
                    # no editable readout (it would clamp a typed value silently): the number
                    # is typed in the box beside the slider and checked against the range
                    w = W.FloatSlider(continuous_update=False, style=style, layout=lay,
                                      readout=False)
                    box = W.FloatText(layout=W.Layout(width="95px"))
                    box.add_class("dlf-entry")
                    box.observe(lambda ch, key=key: self._on_entry(key, ch["new"]),
                                names="value")
                    self._entries[key] = box
                elif key in _CHOICES:
                    label, options, kind = _CHOICES[key]
                    opts = [o for o in options if self._choice_allowed(key, o[1])]
                    cls = W.Dropdown if kind == "dropdown" else W.ToggleButtons
                    w = cls(options=opts, value=self._state[key], description=label, style=style)
                elif key in _INTS:
                    label, lo, hi = _INTS[key]
                    if key == "seed":
                        w = W.BoundedIntText(min=lo, max=hi, value=self._state[key],
                                             description=label, style=style)
                    else:
                        w = W.IntSlider(min=lo, max=hi, value=self._state[key],
                                        description=label, continuous_update=False,
                                        style=style, layout=lay)
                else:  # pragma: no cover - a panel lists a key nobody defined
                    raise KeyError(key)
                w.observe(lambda ch, key=key: self._on_control(key, ch["new"]), names="value")
                c[key] = w
        self._controls = c
        self._sync_controls()
        return c

    @property
    def entries(self) -> dict:
        """The number boxes beside the float sliders (display units), keyed by setting."""
        self.controls
        return self._entries

    def _tooltip(self, key) -> str:
        what, tag = HELP.get(key, ("", "[A]"))
        unit = ""
        if key in _SLIDERS:
            u = self._u(_SLIDERS[key][1])
            unit = f" Unit: {u}." if u not in _PLAIN_UNITS else " Unit: - (a ratio)."
            lo, hi, _ = self._slider_range(key)
            unit += f" Range {lo:g} to {hi:g}."
        return f"{what}.{unit} Source: {tag} ({'paper' if tag == '[P]' else 'assumption'})"

    def _label(self, key) -> str:
        if key in _SLIDERS:
            label, q, _ = _SLIDERS[key]
            u = self._u(q)
            return f"{label} [{u}]" if u not in _PLAIN_UNITS else label
        if key in _CHOICES:
            return _CHOICES[key][0]
        return _INTS[key][0]

    def applies(self, key) -> bool:
        """Whether a control acts on the current settings (else its widget is disabled).

        Road controls apply to their road model only (a, n, amplitudes, the γ reading and the
        band to ``a·γ^-n``, the class to ISO 8608, the seed to any rough road); leaf-spring
        constants to leaf springs, the damper to linear ones; the trailer spring to a
        tractor-semitrailer.

        Parameters
        ----------
        key : str
            A control key.
        """
        m = self._state
        road = m.get("roughness")
        if key in ("a", "n", "convention", "psd_frequency", "gamma_a", "gamma_b"):
            return road == "psd"
        if key == "iso_class":
            return road == "iso"
        if key == "seed":
            return road != "smooth"
        if key in ("friction_ratio", "decay_length"):
            return m.get("suspension") == "leaf"
        if key == "suspension_damping_ratio":
            return m.get("suspension") == "linear"
        if key == "spring_rate_trailer":
            return not str(m.get("truck", "T5")).startswith("S")
        if key == "n_spans":
            return m.get("bridge_type") == "continuous"
        if key in ("second_gross_weight", "gap"):
            return m.get("second_truck", "none") != "none"
        return True

    def _sync_applies(self) -> None:
        if self._controls is None:
            return
        for key, w in self._controls.items():
            if key == "units":
                continue
            off = not self.applies(key)
            w.disabled = off
            if key in self._entries:
                self._entries[key].disabled = off

    def _on_entry(self, key, value) -> None:
        """A number typed in a slider's box: applied if in range, else reported (not clamped)."""
        if self._syncing:
            return
        w = self._controls[key]
        lo, hi = w.min, w.max
        tol = 1e-9 * max(1.0, abs(lo), abs(hi))
        if value is None or not (lo - tol <= value <= hi + tol):
            unit = self._u(_SLIDERS[key][1])
            unit = "" if unit in _PLAIN_UNITS else f" {unit}"
            self.message = (f"{self._label(key)}: {value:g}{unit} is outside the range "
                            f"{lo:g}{unit} to {hi:g}{unit}; not applied, still {w.value:g}{unit}")
            self._syncing = True
            try:
                self._entries[key].value = w.value
            finally:
                self._syncing = False
            self._show_status()
            return
        self.message = None
        if w.value == value:
            self._show_status()
            return
        w.value = value            # fires _on_control

    def _choice_allowed(self, key, value) -> bool:
        return True

    def _slider_range(self, key):
        return _SLIDERS[key][2][self._units]

    def _sync_controls(self) -> None:
        """Show the SI settings in the controls (current units) without triggering updates."""
        if self._controls is None:
            return
        self._syncing = True
        try:
            c = self._controls
            c["units"].value = self._units
            for key, w in c.items():
                if key in _SLIDERS:
                    label, q, _ = _SLIDERS[key]
                    lo, hi, step = self._slider_range(key)
                    value = min(max(self._d(self._state[key], q), lo), hi)
                    if lo > w.max:        # keep min <= max at every step
                        w.max, w.min = hi, lo
                    else:
                        w.min, w.max = lo, hi
                    w.step, w.value = step, value
                    w.description = self._label(key)
                    box = self._entries.get(key)
                    if box is not None:
                        box.value = value
                        box.tooltip = self._tooltip(key)
                elif key in _CHOICES:
                    opts = [o for o in _CHOICES[key][1] if self._choice_allowed(key, o[1])]
                    if self._state[key] not in [v for _, v in opts]:
                        self._state[key] = self._FALLBACK.get(key, opts[0][1])
                    if list(w.options) != opts:
                        w.options = opts
                    if w.value != self._state[key]:
                        w.value = self._state[key]
                elif key in _INTS:
                    if w.value != self._state[key]:
                        w.value = self._state[key]
                if key != "units":
                    w.tooltip = self._tooltip(key)
        finally:
            self._syncing = False
        self._sync_applies()

    def _on_control(self, key, value) -> None:
        if self._syncing:
            return
        if key in _SLIDERS:
            box = self._entries.get(key)
            if box is not None and box.value != value:
                self._syncing = True
                try:
                    box.value = value
                finally:
                    self._syncing = False
            value = to_si(value, _SLIDERS[key][1], self._units)
        self.message = None
        self._state[key] = value
        self._on_change(key)
        self.update()

    def _on_change(self, key) -> None:
        """Hook: adjust dependent settings before recomputing (e.g. weight range per truck)."""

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
            self._download_button = W.Button(description="download data (CSV)", icon="download",
                                              tooltip="the plotted series as CSV, display units",
                                              layout=W.Layout(width="auto"))
            self._download_button.add_class("dlf-download-button")
            self._download_button.on_click(lambda _b: self.offer_download())
            self._download = W.HTML()
            self._download.add_class("dlf-download-link")
            self._widget = W.VBox([c["units"], tabs, self._status,
                                   BokehModel(self.layout, layout=W.Layout(width="100%")),
                                   W.HBox([self._download_button, self._download]),
                                   self._export], layout=W.Layout(width="100%"))
            self._widget.add_class("dlf-panel")
            self._show_status()
            self._show_export()
        return self._widget

    # ------------------------------------------------------------------ export
    def data_csv(self) -> str:
        """The plotted series as CSV (display units): figure, series, x, y, x_unit, y_unit.

        Multi-line sources give one series per curve (its label), the others one series per
        column against ``x``; the numbers are those the figures plot, written exactly.
        """
        import csv
        import io
        buf = io.StringIO()
        out = csv.writer(buf, lineterminator="\n")
        out.writerow(["figure", "series", "x", "y", "x_unit", "y_unit"])
        for name, fig in self.figures.items():
            spec = fig.tags[0] if fig.tags and isinstance(fig.tags[0], dict) else {}
            xu, yu = spec.get("x_unit", ""), spec.get("y_unit", "")
            done = set()
            for r in fig.renderers:
                src = getattr(r, "data_source", None)
                if src is None or src.name is None or src.id in done:
                    continue
                done.add(src.id)
                d = src.data
                if "xs" in d and "ys" in d:
                    for lab, xs, ys in zip(d.get("label", []), d["xs"], d["ys"]):
                        for x, y in zip(np.asarray(xs, float), np.asarray(ys, float)):
                            out.writerow([name, lab, repr(float(x)), repr(float(y)), xu, yu])
                elif "x" in d:
                    for col, vals in d.items():
                        arr = np.asarray(vals)
                        if col == "x" or arr.dtype.kind not in "fiu":
                            continue
                        series = col if src.name in (name, None) else f"{src.name}: {col}"
                        for x, y in zip(np.asarray(d["x"], float), arr.astype(float)):
                            out.writerow([name, series, repr(float(x)), repr(float(y)), xu, yu])
        return buf.getvalue()

    def to_code(self) -> str:
        """A Python snippet reproducing the panel's crossing with ``dlfkit.simulate``.

        See :meth:`dlfkit.scenario.CrossingSettings.to_code`; exec'd, it gives the crossing
        panel's DLF.
        """
        return self.settings.to_code()

    def _stem(self) -> str:
        return type(self).__name__.strip("_").lower().replace("panel", "") or "panel"

    def download_html(self) -> str:
        """HTML of a link to :meth:`data_csv` as a file (a data URL), clicked once on arrival."""
        import base64
        csv_b64 = base64.b64encode(self.data_csv().encode()).decode()
        return (f"<a class='dlf-download' download='dlfkit-{self._stem()}.csv' "
                f"href='data:text/csv;base64,{csv_b64}'>&#11015; dlfkit-{self._stem()}.csv</a>"
                "<img alt='' style='display:none' src='data:,' "
                "onerror=\"this.previousElementSibling.click(); this.remove();\">")

    def offer_download(self) -> None:
        """Make the CSV of the plotted series and hand it to the browser as a download."""
        if self._download is not None:
            self._download.value = ""
            self._download.value = self.download_html()

    def _export_html(self) -> str:
        import base64
        stem = self._stem()
        code = self.to_code()
        code_b64 = base64.b64encode(code.encode()).decode()
        copy_js = ("(function(b){const e=b.closest('.dlf-export');"
                   "const t=e.querySelector('pre.dlf-code').textContent;"
                   "e.querySelector('details').open=true;"
                   "if(navigator.clipboard){navigator.clipboard.writeText(t).then("
                   "()=>{b.textContent='copied';},()=>{b.textContent='select the code below';});}"
                   "})(this)")
        return (
            "<div class='dlf-export-bar' style='display:flex;gap:1em;align-items:center;"
            "flex-wrap:wrap'>"
            f"<a class='dlf-download-code' download='dlfkit-{stem}.py' "
            f"href='data:text/x-python;base64,{code_b64}'>&#11015; code (.py)</a>"
            "<button class='dlf-copy' type='button' title='copy a Python snippet that "
            f"reproduces this crossing with dlfkit.simulate' onclick=\"{copy_js}\">"
            "copy as code</button></div>"
            "<details><summary>code that reproduces this crossing</summary>"
            f"<pre class='dlf-code' style='font-size:85%;white-space:pre-wrap'>"
            f"{html.escape(code)}</pre></details>")

    def _show_export(self) -> None:
        if self._export is not None:
            self._export.value = self._export_html()
            self._download.value = ""            # a CSV made before this update is stale

    def show(self, static: bool = False) -> None:
        """Display in a notebook: the live widget, or (``static=True``) plain bokeh figures.

        Static figures need no widget JavaScript, so they show in an offline HTML report.

        Parameters
        ----------
        static : bool
            Show static bokeh figures (report mode) instead of the live widget.
        """
        if static:
            from bokeh.io import show
            from bokeh.io.state import curstate
            if not curstate().notebook:
                P.notebook_output()
            show(self.layout)
        else:
            from IPython.display import display
            display(self.widget)


# ------------------------------------------------------------------------------- crossing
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


class _CrossingPanel(_TruckWeight):
    _TITLE = "Truck crossing (Figs 6-7)"
    _TABS = {
        "vehicle": ["truck", "gross_weight", "speed", "tandems", "second_truck",
                    "second_gross_weight", "gap"],
        "bridge": ["bridge_type", "n_spans", "span", "damping_ratio", "n_modes", "response"],
        "road": ["roughness", "a", "n", "iso_class", "convention", "psd_frequency", "seed"],
        "suspension": ["suspension", "friction_ratio", "decay_length",
                       "suspension_damping_ratio", "spring_rate_front", "spring_rate_drive",
                       "spring_rate_trailer"],
    }

    _FALLBACK = {"response": "moment"}

    def _choice_allowed(self, key, value):
        # a simple span has no pier
        return not (key == "response" and value == "pier_moment"
                    and self._state.get("bridge_type") != "continuous")

    def _on_change(self, key) -> None:
        super()._on_change(key)
        if key == "bridge_type" and self._state.get("bridge_type") != "continuous" \
                and self._state.get("response") == "pier_moment":
            self._state["response"] = self._FALLBACK["response"]
        if key == "bridge_type":
            self._sync_controls()

    def _build_figures(self):
        self.figures["deflection"] = P.deflection_figure([], [], [])
        self.figures["contact"] = P.multi_line_figure(
            [], [], [], title="Axle-group loads on road and deck", x_label="time", x_unit="s",
            y_label="contact force", name="contact")
        self.figures["profile"] = P.line_figure(
            [], {"elevation": []}, title="Road profile under the truck", x_label="position",
            y_label="elevation", name="profile")
        self.sources = {"deflection": P.source_of(self.figures["deflection"]),
                        "contact": P.source_of(self.figures["contact"]),
                        "profile": P.source_of(self.figures["profile"])}

    def _compute(self):
        s = self.settings
        self.bridge = s.bridge()
        self.vehicle = s.vehicle()
        self.profile = s.profiles()
        self.result = simulate(self.vehicle, self.bridge, s.speed, self.profile,
                               approach_length=s.approach_length,
                               dt=s.time_step(self.bridge, self.vehicle),
                               responses=s.response_spec(self.bridge))
        r = self.result
        f1 = float(self.bridge.natural_frequencies[0])
        self.summary = {"dlf": r.dlf, "max_dynamic": float(r.max_dynamic[0]),
                        "max_static": float(r.max_static[0]), "lifted_off": r.lifted_off,
                        "response": r.responses[0].name,
                        "f1": f1, "alpha": s.speed / (2 * f1 * s.span),
                        "vehicle_frequencies": self.vehicle.natural_frequencies()}

    #: response -> (quantity, y-axis label, sign shown): moments and shears as computed,
    #: deflection downward positive.
    _RESPONSE_AXIS = {"deflection": ("deflection", "midspan deflection (down)",
                                     "Midspan deflection (Fig 7)"),
                      "moment": ("moment", "bending moment (sagging +)",
                                 "Bending moment at mid span 1"),
                      "shear": ("force", "shear", "Shear at the left end"),
                      "pier_moment": ("moment", "bending moment (sagging +)",
                                      "Moment over the first pier")}

    def _draw(self):
        r = self.result
        q, label, title = self._RESPONSE_AXIS[self.settings.response]
        rr = r.responses[0]
        self.sources["deflection"].data = {
            "x": self._d(r.front_axle_position, "length"),
            "dynamic": self._d(rr.dynamic, q), "static": self._d(rr.static, q)}
        P.set_units(self.figures["deflection"], x_unit=self._u("length"), y_unit=self._u(q),
                    y_label=label, title=title)
        n = r.contact_force.shape[1]
        names = ["front", "drive", "trailer"] if n == 3 else \
            ["front", "rear"] if n == 2 else [f"axle {k + 1}" for k in range(n)]
        P.set_multi_line(self.figures["contact"], P.multi_line_data(
            [r.t] * len(names),
            [self._d(r.contact_force[:, k], "force") for k in range(len(names))],
            names))
        P.set_units(self.figures["contact"], y_unit=self._u("force"))
        if self.profile is None:
            x = np.array([r.front_axle_position[0], self.settings.span])
            z = np.zeros(2)
        else:
            x, z = self.profile.x, self.profile.elevation
        k = _decimate(x.size)
        self.sources["profile"].data = {"x": self._d(x[k], "length"),
                                        "elevation": self._d(z[k], "elevation")}
        P.set_units(self.figures["profile"], x_unit=self._u("length"),
                    y_unit=self._u("elevation"))

    def _summary_lines(self):
        s, m = self.summary, self._state
        q = self._RESPONSE_AXIS[self.settings.response][0]
        fv = ", ".join(f"{f:.2f}" for f in s["vehicle_frequencies"][:3])
        return [f"{m['truck']}, {self._d(m['gross_weight'], 'force'):.1f} {self._u('force')} at "
                f"{self._d(m['speed'], 'speed'):.1f} {self._u('speed')} on a "
                f"{self._d(m['span'], 'length'):.1f} {self._u('length')} span "
                f"(f1 = {s['f1']:.3f} Hz, α = v/(2 f1 L) = {s['alpha']:.3f})",
                f"<b>DLF = {s['dlf']:.3f}</b> ({s['response']}) &nbsp; extreme dynamic "
                f"{self._d(s['max_dynamic'], q):.3f} {self._u(q)}, "
                f"static {self._d(s['max_static'], q):.3f} "
                f"{self._u(q)}; wheel lift-off: {'yes' if s['lifted_off'] else 'no'}",
                f"truck body frequencies (leaf envelope): {fv} Hz"]


def crossing_panel(units: str = "US", **settings) -> Panel:
    """A truck crossing the bridge: midspan deflection vs front-axle position (Fig 7).

    Controls: truck type, gross weight, speed, span, bridge damping and modes, roughness
    (a and n, ISO class or smooth; amplitude convention; seed), suspension type and constants.
    Sources: ``"deflection"`` (x, dynamic, static), ``"contact"`` (axle-group loads against
    time, multi-line), ``"profile"`` (x, elevation).

    Parameters
    ----------
    units : {"US", "SI"}
        Display units.
    **settings
        Initial :class:`CrossingSettings` fields (SI).
    """
    return _CrossingPanel(units, **settings)


# ------------------------------------------------------------------------------- road
class _RoadPanel(Panel):
    _TITLE = "Road profile and its PSD (Eqs 8-17)"
    _TABS = {"spectrum": ["roughness", "a", "n", "iso_class", "convention", "psd_frequency"],
             "sampling": ["length", "n_profiles", "gamma_a", "gamma_b", "seed"]}
    _EXTRA = {"length": 400.0, "n_profiles": 4, "gamma_a": 0.05, "gamma_b": 3.0}

    def _choice_allowed(self, key, value):
        return not (key == "roughness" and value == "smooth")

    def _build_figures(self):
        self.figures["profile"] = P.line_figure([], {"elevation": []}, title="Profile (first)",
                                                x_label="position", y_label="elevation",
                                                name="profile")
        self.figures["psd"] = P.psd_figure([], [], psd_unit="cm²/(c/m)")
        self.sources = {"profile": P.source_of(self.figures["profile"]),
                        "estimate": P.source_of(self.figures["psd"], "estimate"),
                        "target": P.source_of(self.figures["psd"], "target")}

    def _spectrum(self):
        """(a [m^3], n, convention, band) of the current settings."""
        m = self._state
        if m["roughness"] == "iso":
            gd = ISO8608_CLASSES[str(m["iso_class"]).upper()][1]
            return gd * 0.1**2, 2.0, "one-sided", (0.011, 2.83)
        a = self.settings.replace(a=m["a"], n=m["n"]).psd_coefficient()
        return a, m["n"], m["convention"], (m["gamma_a"], m["gamma_b"])

    def _compute(self):
        m = self._state
        if m["roughness"] == "smooth":
            raise ValueError("a smooth road has no spectrum; choose a·γ^-n or ISO 8608")
        a, n, conv, band = self._spectrum()
        seed, count = int(m["seed"]), int(m["n_profiles"])
        length = float(m["length"])
        if m["roughness"] == "iso":
            self.profile = RoadProfile.iso8608(m["iso_class"], start=0.0, end=length,
                                               n_profiles=count, seed=seed)
        else:
            self.profile = RoadProfile.from_psd(a, n, start=0.0, end=length, gamma_range=band,
                                                convention=conv, method="fft",
                                                n_profiles=count, seed=seed)
        self.gamma, self.psd = psd_estimate(self.profile, convention=conv)
        self.target_gamma = np.geomspace(band[0], band[1], 200)
        self.target_psd = a * self.target_gamma ** (-n)
        in_band = (self.gamma >= band[0]) & (self.gamma <= band[1]) & (self.gamma > 0)
        ratio = self.psd[in_band] / (a * self.gamma[in_band] ** (-n)) if a > 0 else np.nan
        rms = float(np.sqrt(np.mean(np.var(self.profile.as_batch(), axis=1))))
        factor = 2.0 if conv == "paper" else 1.0          # one-sided G = 2 S for the paper
        gd_n0 = factor * a * 0.1 ** (-n)
        iso = next((k for k, (lo, _, hi) in ISO8608_CLASSES.items() if lo <= gd_n0 < hi),
                   "A" if gd_n0 < ISO8608_CLASSES["A"][0] else "H")
        self.summary = {"rms": rms, "rms_theory": float(np.sqrt(profile_variance(
            a, n, band, conv))), "iri": float(np.mean(self.profile.iri())),
            "psd_ratio_median": float(np.median(ratio)), "gd_n0": gd_n0, "iso_class": iso,
            "a": a, "n": n, "convention": conv}

    def _draw(self):
        x, z = self.profile.x, self.profile.as_batch()[0]
        k = _decimate(x.size)
        self.sources["profile"].data = {"x": self._d(x[k], "length"),
                                        "elevation": self._d(z[k], "elevation")}
        P.set_units(self.figures["profile"], x_unit=self._u("length"),
                    y_unit=self._u("elevation"))
        self.sources["estimate"].data = P.psd_data(self.gamma, self._d(self.psd, "psd"))
        self.sources["target"].data = P.psd_data(self.target_gamma,
                                                 self._d(self.target_psd, "psd"))
        P.set_psd_range(self.figures["psd"], self.target_gamma, self._d(self.target_psd, "psd"),
                        self.gamma, self._d(self.psd, "psd"))

    def _summary_lines(self):
        s = self.summary
        m = self._state
        per = ("Table 4's a read per rad/m" if m["psd_frequency"] == "radians"
               and m["roughness"] == "psd" else "per cycle/m")
        return [f"a' = {s['a'] / CM2_PER_CYCLE_PER_M:.4g} cm²/(c/m) ({per}), n = {s['n']:.3g}, "
                f"{s['convention']} amplitudes",
                f"rms elevation {self._d(s['rms'], 'elevation'):.3f} {self._u('elevation')} "
                f"(theory {self._d(s['rms_theory'], 'elevation'):.3f}); median PSD "
                f"estimate/target {s['psd_ratio_median']:.3f}",
                f"IRI {s['iri']:.2f} m/km; one-sided G_d(0.1 c/m) = {s['gd_n0'] * 1e6:.0f}e-6 m³ "
                f"(ISO 8608 class {s['iso_class']})"]


def road_panel(units: str = "US", **settings) -> Panel:
    """Road profile generation (Eqs 8-16) and its PSD against the target (Eq 17), with IRI.

    Controls: roughness model (a and n or ISO class), amplitude convention, profile length,
    number of profiles, PSD band and seed. Sources: ``"profile"`` (x, elevation of the first
    profile), ``"estimate"`` (Welch PSD, batch average) and ``"target"`` (a γ^-n), the PSD in
    cm²/(c/m).

    Parameters
    ----------
    units : {"US", "SI"}
        Display units.
    **settings
        Initial settings (SI): :class:`CrossingSettings` fields and ``length`` [m],
        ``n_profiles``, ``gamma_a``, ``gamma_b`` [c/m].
    """
    return _RoadPanel(units, **settings)


# ------------------------------------------------------------------------------- truck
def _bump_profile(height, length, x_bump, start, end, dx=0.02) -> RoadProfile:
    x = np.arange(start, end + 0.5 * dx, dx)
    u = (x - x_bump) / length
    z = np.where((u >= 0) & (u <= 1), 0.5 * height * (1 - np.cos(2 * np.pi * u)), 0.0)
    return RoadProfile(x, z)


class _TruckPanel(_TruckWeight):
    _TITLE = "Truck model (Eqs 2-7): frequencies, leaf springs, free vibration"
    _TABS = {"truck": ["truck", "gross_weight", "suspension", "group", "amplitude"],
             "suspension": ["friction_ratio", "decay_length", "suspension_damping_ratio",
                            "spring_rate_front", "spring_rate_drive", "spring_rate_trailer"],
             "bump test": ["bump_height", "speed"]}
    _EXTRA = {"group": 0, "amplitude": 0.5 * INCH, "bump_height": 20e-3, "bump_length": 1.0,
              "window": 4.0}

    def __init__(self, units="US", **settings):
        settings.setdefault("speed", 10.0 * MPH)
        super().__init__(units, **settings)

    def _choice_allowed(self, key, value):
        # A single unit has no trailer spring.
        return not (key == "group" and self._state["truck"].startswith("S") and value == 2)

    _FALLBACK = {"group": 1}

    def _build_figures(self):
        self.figures["frequencies"] = P.line_figure(
            [], {"envelope": [], "lockup": []}, legend={"envelope": "leaf at envelope rate K",
                                                       "lockup": "leaf locked, K + F_c/β"},
            markers=True, title="Natural frequencies on a rigid road", x_label="mode",
            y_label="frequency", y_unit="Hz", width=420, name="frequencies")
        self.figures["hysteresis"] = P.hysteresis_figure([], [], [])
        self.figures["free_vibration"] = P.multi_line_figure(
            [], [], [], title="Free vibration after a bump", x_label="time", x_unit="s",
            y_label="displacement (up)", name="free_vibration", width=P.FIG_WIDTH)
        self.sources = {k: P.source_of(f) for k, f in self.figures.items()}

    def _compute(self):
        m = self._state
        s = self.settings
        self.vehicle = s.vehicle()
        f_env = self.vehicle.natural_frequencies("envelope")
        f_lock = self.vehicle.natural_frequencies("lockup")
        # Hysteresis: two cycles of compression A sin, for A/10, A/3 and A; show the second.
        susp = self.vehicle.suspensions
        group = min(int(m["group"]), len(susp) - 1)
        spring = susp[group]
        A = float(m["amplitude"])
        phase = np.linspace(0.0, 4.0 * np.pi, 801)
        loops = []
        for amp in (A / 10, A / 3, A):
            d = amp * np.sin(phase)
            if isinstance(spring, LeafSpring):
                f = leaf_spring_loop(spring, d)
            else:  # linear spring and damper at 2 Hz
                w = 2 * np.pi * 2.0
                f = spring.stiffness * d + spring.damping * w * amp * np.cos(phase)
            loops.append((d[400:], f[400:], f"±{self._d(amp, 'short'):.3g}"))
        # Bump test on the approach: the response before the front axle reaches the bridge.
        length = self.vehicle.length
        v = s.speed
        approach = 2.0 + length + v * float(m["window"]) + m["bump_length"]
        lo, hi = required_profile_range(length, s.span, v, approach)
        prof = _bump_profile(float(m["bump_height"]), m["bump_length"], -approach + 2.0,
                             lo - 1.0, hi + 1.0)
        b = s.bridge()
        res = simulate(self.vehicle, b, v, prof, approach_length=approach,
                       dt=s.time_step(b, self.vehicle))
        keep = res.front_axle_position <= 0.0
        self.bump = {"t": res.t[keep], "q": res.vehicle_displacement[keep],
                     "names": res.dof_names, "lifted_off": bool(np.any(
                         np.isfinite(res.lift_off_time)))}
        # Dominant frequency of the body after the last axle has passed the bump.
        t_last = (2.0 + m["bump_length"] + length) / v
        after = self.bump["t"] >= t_last
        body = self.bump["q"][after, 0]
        f_dom = np.nan
        if body.size > 64:
            dt = res.dt
            n_fft = 1 << (int(body.size * 8) - 1).bit_length()
            spec = np.abs(np.fft.rfft((body - body.mean()) * np.hanning(body.size), n_fft))
            freq = np.fft.rfftfreq(n_fft, dt)
            band = (freq > 0.3) & (freq < 30)
            f_dom = float(freq[band][np.argmax(spec[band])])
        self.loops, self.f_env, self.f_lock = loops, f_env, f_lock
        self.spring = spring
        self.summary = {"f_envelope": f_env, "f_lockup": f_lock, "free_vibration_frequency": f_dom,
                        "spring": spring, "lifted_off": self.bump["lifted_off"],
                        "gross_weight": self.vehicle.gross_weight,
                        "axle_loads": self.vehicle.static_axle_loads}

    def _draw(self):
        modes = np.arange(1, self.f_env.size + 1)
        self.sources["frequencies"].data = {"x": modes.astype(float), "envelope": self.f_env,
                                            "lockup": self.f_lock}
        P.set_multi_line(self.figures["hysteresis"], P.multi_line_data(
            [self._d(d, "short") for d, _, _ in self.loops],
            [self._d(f, "force") for _, f, _ in self.loops],
            [lab.replace("±", "±") + f" {self._u('short')}" for _, _, lab in self.loops]))
        P.set_units(self.figures["hysteresis"], x_unit=self._u("short"),
                    y_unit=self._u("force"))
        q, names = self.bump["q"], self.bump["names"]
        P.set_multi_line(self.figures["free_vibration"], P.multi_line_data(
            [self.bump["t"]] * len(names), [self._d(q[:, j], "short") for j in range(len(names))],
            list(names)))
        P.set_units(self.figures["free_vibration"], y_unit=self._u("short"))

    def _summary_lines(self):
        s = self.summary
        fe = ", ".join(f"{f:.2f}" for f in s["f_envelope"])
        fl = ", ".join(f"{f:.2f}" for f in s["f_lockup"])
        loads = ", ".join(f"{self._d(w, 'force'):.2f}" for w in s["axle_loads"])
        return [f"axle-group loads {loads} {self._u('force')}",
                f"frequencies [Hz], envelope: {fe}", f"frequencies [Hz], locked leaves: {fl}",
                f"bump test: dominant body frequency {s['free_vibration_frequency']:.2f} Hz; "
                f"wheel lift-off: {'yes' if s['lifted_off'] else 'no'}"]


def truck_panel(units: str = "US", **settings) -> Panel:
    """A paper truck: natural frequencies, a leaf-spring hysteresis loop, free vibration.

    Controls: truck type, gross weight, suspension type and constants, the spring whose loop is
    drawn and its amplitude, a bump's height and the speed over it. Sources: ``"frequencies"``
    (x = mode, envelope and lock-up frequencies), ``"hysteresis"`` (loops at A/10, A/3, A),
    ``"free_vibration"`` (every vehicle DOF against time after a half-cosine bump of 1 m length
    on the approach, until the front axle reaches the bridge).

    Parameters
    ----------
    units : {"US", "SI"}
        Display units.
    **settings
        Initial settings (SI): :class:`CrossingSettings` fields and ``group`` (0 front,
        1 drive, 2 trailer), ``amplitude`` [m], ``bump_height`` [m], ``bump_length`` [m],
        ``window`` [s]. The speed defaults to 10 mph.
    """
    return _TruckPanel(units, **settings)


# ------------------------------------------------------------------------------- bridge
class _BridgePanel(Panel):
    _TITLE = "Bridge (Eqs 18-22): modes, influence line, moving force vs Frýba"
    _TABS = {"bridge": ["span", "damping_ratio", "n_modes"], "moving force": ["force", "speed"]}
    _EXTRA = {"force": 20.0 * KIP, "n_speeds": 40}

    def _build_figures(self):
        self.figures["modes"] = P.mode_shape_figure([], np.zeros((0, 0)), [])
        self.figures["influence"] = P.line_figure(
            [], {"exact": [], "modal": []}, legend={"exact": "exact (beam formula)",
                                                    "modal": "modal series (n modes)"},
            dashes={"modal": "dashed"}, title="Midspan deflection under the force at x",
            x_label="force position", y_label="midspan deflection (down)", name="influence")
        self.figures["moving_force"] = P.line_figure(
            [], {"engine": [], "fryba": [], "static": []},
            legend={"engine": "dlfkit.simulate", "fryba": "Frýba closed form",
                    "static": "static"}, dashes={"fryba": "dashed", "static": "dotted"},
            title="Moving constant force: midspan deflection", x_label="force position",
            y_label="midspan deflection (down)", name="moving_force")
        self.figures["daf"] = P.line_figure(
            [], {"engine": [], "fryba": []}, legend={"engine": "dlfkit.simulate",
                                                     "fryba": "Frýba closed form"},
            dashes={"fryba": "dashed"}, title="Moving-force amplification vs speed",
            x_label="speed", y_label="max dynamic / max static", name="daf")
        self.sources = {k: P.source_of(f) for k, f in self.figures.items()}
        self._daf_key = None

    def _moving_force(self, bridge, force, speed):
        f1 = bridge.natural_frequencies[0]
        load = MovingForce([force])
        res = simulate(load, bridge, speed, approach_length=0.0, free_vibration=2.0 / f1,
                       dt=time_step(bridge, load))
        return res, fryba_midspan_deflection(res.t, force, speed, bridge)

    def _compute(self):
        m = self._state
        b = self.settings.bridge()
        force, speed = float(m["force"]), float(m["speed"])
        self.bridge = b
        self.x = np.linspace(0.0, b.span, 201)
        self.shapes = b.mode_shapes(self.x)
        self.infl_exact = b.midspan_influence(self.x) * force
        self.infl_modal = b.modal_static_midspan_deflection(self.x[:, None], force)
        self.mf, self.mf_ref = self._moving_force(b, force, speed)
        f1 = float(b.natural_frequencies[0])
        key = (b.span, b.damping_ratio, b.n_modes)
        if key != self._daf_key:      # the amplification curve depends on the bridge only
            v_cr = 2 * f1 * b.span
            speeds = np.linspace(0.02, 1.2, int(m["n_speeds"])) * v_cr
            eng, ref = [], []
            for v in speeds:
                r, y = self._moving_force(b, 1.0, v)
                eng.append(r.dlf)
                ref.append(y.max() / r.max_static[0])
            self.daf = (speeds, np.array(eng), np.array(ref))
            self._daf_key = key
        err = np.max(np.abs(self.mf.midspan_deflection - self.mf_ref)) / self.mf_ref.max()
        self.summary = {"f1": f1, "frequencies": b.natural_frequencies, "ei": b.flexural_rigidity,
                        "alpha": speed / (2 * f1 * b.span), "critical_speed": 2 * f1 * b.span,
                        "dlf": self.mf.dlf, "dlf_fryba": float(self.mf_ref.max()
                                                               / self.mf.max_static[0]),
                        "max_relative_error": float(err)}

    def _draw(self):
        L = self._d(self.x, "length")
        P.set_multi_line(self.figures["modes"], P.multi_line_data(*P.mode_shape_data(
            L, self.shapes, self.bridge.natural_frequencies)))
        P.set_units(self.figures["modes"], x_unit=self._u("length"))
        self.sources["influence"].data = {"x": L,
                                          "exact": self._d(self.infl_exact, "deflection"),
                                          "modal": self._d(self.infl_modal, "deflection")}
        r = self.mf
        self.sources["moving_force"].data = {
            "x": self._d(r.front_axle_position, "length"),
            "engine": self._d(r.midspan_deflection, "deflection"),
            "fryba": self._d(self.mf_ref, "deflection"),
            "static": self._d(r.midspan_static, "deflection")}
        speeds, eng, ref = self.daf
        self.sources["daf"].data = {"x": self._d(speeds, "speed"), "engine": eng, "fryba": ref}
        for k in ("influence", "moving_force"):
            P.set_units(self.figures[k], x_unit=self._u("length"), y_unit=self._u("deflection"))
        P.set_units(self.figures["daf"], x_unit=self._u("speed"))

    def _summary_lines(self):
        s = self.summary
        fs = ", ".join(f"{f:.2f}" for f in s["frequencies"])
        return [f"f_n = {fs} Hz (f1 from Cantieni's Eq 22); EI = {s['ei']:.4g} N m²",
                f"speed parameter α = v/(2 f1 L) = {s['alpha']:.3f}; α = 1 at "
                f"{self._d(s['critical_speed'], 'speed'):.0f} {self._u('speed')}",
                f"moving force: DAF {s['dlf']:.4f} (Frýba {s['dlf_fryba']:.4f}), largest "
                f"difference {100 * s['max_relative_error']:.3f} % of the peak"]


def bridge_panel(units: str = "US", **settings) -> Panel:
    """The bridge: mode shapes, midspan influence line, a moving force against Frýba.

    Controls: span, damping, number of modes, the force and its speed. Sources: ``"modes"``
    (multi-line), ``"influence"`` (x, exact, modal), ``"moving_force"`` (x = force position,
    engine, fryba, static) and ``"daf"`` (x = speed, engine, fryba amplification up to
    α = 1.2).

    Parameters
    ----------
    units : {"US", "SI"}
        Display units.
    **settings
        Initial settings (SI): :class:`CrossingSettings` fields and ``force`` [N],
        ``n_speeds`` (points of the amplification curve).
    """
    return _BridgePanel(units, **settings)
