"""The bridge panel: modes, influence line, a moving force against Frýba's closed form."""

from __future__ import annotations

import numpy as np

from ...scenario import moving_force_amplification, moving_force_crossing
from ...units import KIP, LB_IN2
from .. import plotting as P
from .base import Panel

__all__ = ["bridge_panel"]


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

    def _compute(self):
        m = self._state
        b = self.settings.bridge()
        force, speed = float(m["force"]), float(m["speed"])
        self.bridge = b
        self.x = np.linspace(0.0, b.span, 201)
        self.shapes = b.mode_shapes(self.x)
        self.infl_exact = b.midspan_influence(self.x) * force
        self.infl_modal = b.modal_static_midspan_deflection(self.x[:, None], force)
        self.mf, self.mf_ref = moving_force_crossing(b, force, speed)
        f1 = float(b.natural_frequencies[0])
        key = (b.span, b.damping_ratio, b.n_modes)
        if key != self._daf_key:      # the amplification curve depends on the bridge only
            v_cr = 2 * f1 * b.span
            speeds = np.linspace(0.02, 1.2, int(m["n_speeds"])) * v_cr
            self.daf = (speeds, *moving_force_amplification(b, speeds))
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
        # EI in the panel's units: the paper's lb in² in US (4.867e12 for its bridge)
        ei = (f"{s['ei'] / LB_IN2:.4g} lb in²" if self._units == "US" else
              f"{s['ei']:.4g} N m²")
        return [f"<i>f</i><sub>n</sub> = {fs} Hz (<i>f</i><sub>1</sub> from Cantieni's Eq 22); EI = {ei}",
                f"speed parameter α = <i>v</i>/(2<i>f</i><sub>1</sub><i>L</i>) = {s['alpha']:.3f}; α = 1 at "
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
