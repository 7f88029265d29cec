"""The panel's inputs as ipywidgets, built lazily: :class:`PanelInputs`, the part of
:class:`~dlfkit.ui.panels.base.Panel` that makes and syncs its controls.

A float setting is a slider with a number box beside it (a typed value is checked against the
range and reported, never clamped); a choice is a dropdown or toggle buttons; a whole number an
int slider or box. Each control has a tooltip (what, unit, range, source) and is disabled when
it does not act on the current settings (:meth:`PanelInputs.applies`). The specs of the
controls are in :mod:`.controls`.
"""

from __future__ import annotations

import math

from ...units import to_si
from .controls import _CHOICES, _INTS, _PLAIN_UNITS, _SLIDERS, HELP

__all__ = ["PanelInputs", "CONTROLS_WIDTH"]

#: The live widget's column of controls [px], its labels and the number boxes beside sliders;
#: the figures take the rest of the row beside it (below it when the row is narrower).
CONTROLS_WIDTH = 510
LABEL_WIDTH = 200
ENTRY_WIDTH = 90


def _entry_text(value) -> str:
    """A slider's value as its box shows it (``55``, ``0.0098``, ``15.3``)."""
    return f"{float(value):g}"


def _round_to_step(value: float, step: float) -> float:
    """``value`` on the control's grid of ``step``, written with the step's decimals."""
    if not step or not math.isfinite(value):
        return value
    decimals = max(0, -math.floor(math.log10(step) + 1e-9)) + (0 if step >= 1 else 1)
    return round(round(value / step) * step, decimals)


class PanelInputs:
    """The controls of a :class:`~dlfkit.ui.panels.base.Panel` (a base class of it): made on
    first use, kept in sync with the SI settings in the current units."""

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
        # widths that hold the longest label ("spring rate trailer [lb/in]") and option
        # ("deflection, mid span 1") whole, in a column of CONTROLS_WIDTH beside the plots
        style = {"description_width": f"{LABEL_WIDTH}px"}
        lay = W.Layout(width=f"{CONTROLS_WIDTH - ENTRY_WIDTH - 10}px")
        wide = W.Layout(width=f"{CONTROLS_WIDTH - 10}px")
        for keys in self._TABS.values():
            for key in keys:
                if key in _SLIDERS:
                    # no editable readout (it would clamp a typed value silently): the number
                    # is typed in the box beside the slider and checked against the range
                    w = W.FloatSlider(continuous_update=False, style=style, layout=lay,
                                      readout=False)
                    # a text box: the browser's FloatText puts the old number back in an
                    # emptied box and tells the kernel nothing, so the old out-of-range
                    # message stayed (issue #26, seen in Chromium); the kernel parses the text
                    box = W.Text(layout=W.Layout(width=f"{ENTRY_WIDTH}px"),
                                 continuous_update=False)
                    box.add_class("dlf-entry")
                    box.observe(lambda ch, key=key: self._on_entry(key, ch["new"]),
                                names="value")
                    self._entries[key] = box
                elif key in _CHOICES:
                    label, options, kind = _CHOICES[key]
                    opts = [o for o in options if self._choice_allowed(key, o[1])]
                    if kind == "dropdown":
                        w = W.Dropdown(options=opts, value=self._state[key], description=label,
                                       style=style, layout=wide)
                    else:
                        w = W.ToggleButtons(options=opts, value=self._state[key],
                                            description=label, layout=wide,
                                            style={**style, "button_width": "auto"})
                elif key in _INTS:
                    label, lo, hi = _INTS[key]
                    if key == "seed":
                        w = W.BoundedIntText(min=lo, max=hi, value=self._state[key],
                                             description=label, style=style,
                                             layout=W.Layout(width=f"{LABEL_WIDTH + 120}px"))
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
        if key in ("n_girders", "girder_spacing", "girder", "lateral_position",
                   "grillage_modes"):
            return m.get("bridge_type") == "grillage"
        if key == "n_modes":
            return m.get("bridge_type", "simple") != "grillage"
        if key in ("second_gross_weight", "gap"):
            return m.get("second_truck", "none") != "none"
        if key == "second_beside":
            return m.get("second_truck", "none") != "none" and m.get("bridge_type") == "grillage"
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
        unit = self._u(_SLIDERS[key][1])
        unit = "" if unit in _PLAIN_UNITS else f" {unit}"
        if isinstance(value, str):                    # the box's text
            text = value.strip().replace("\u2212", "-")
            try:
                value = float(text) if text else None
            except ValueError:
                return self._keep_entry(key, f"{self._label(key)}: {text!r} is not a number; "
                                             f"not applied, still {w.value:g}{unit}")
        if value is None:
            # an emptied box is no value: the old out-of-range message no longer applies, and
            # the box shows the value in force again (issue #26)
            return self._keep_entry(key, None)
        if not (lo - tol <= value <= hi + tol):
            return self._keep_entry(
                key, f"{self._label(key)}: {value:g}{unit} is outside the range {lo:g}{unit} to "
                     f"{hi:g}{unit}; not applied, still {w.value:g}{unit}")
        self.message = None
        if w.value == value:
            self._show_status()
            return
        w.value = value            # fires _on_control

    def _keep_entry(self, key, message) -> None:
        """Apply nothing: show ``message`` (None: none) and the value in force in the box."""
        self.message = message
        self._set_entry(key, self._controls[key].value)
        self._show_status()

    def _set_entry(self, key, value) -> None:
        """Show ``value`` in the slider's box without acting on it."""
        self._syncing = True
        try:
            self._entries[key].value = _entry_text(value)
        finally:
            self._syncing = False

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
                    value = _round_to_step(min(max(self._d(self._state[key], q), lo), hi),
                                           step)
                    if lo > w.max:        # keep min <= max at every step
                        w.max, w.min = hi, lo
                    else:
                        w.min, w.max = lo, hi
                    w.step, w.value = step, value
                    w.description = self._label(key)
                    box = self._entries.get(key)
                    if box is not None:
                        box.value = _entry_text(value)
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
            if box is not None and box.value != _entry_text(value):
                self._syncing = True
                try:
                    box.value = _entry_text(value)
                finally:
                    self._syncing = False
            value = to_si(value, _SLIDERS[key][1], self._units)
        self.message = None
        self._state[key] = value
        self._on_change(key)
        self.request_update()

    def _on_change(self, key) -> None:
        """Hook: adjust dependent settings before recomputing (e.g. weight range per truck)."""
