"""The road panel: profile generation (Eqs 8-16), its PSD against the target (Eq 17), IRI."""

from __future__ import annotations

import numpy as np

from ...road import ISO8608_CLASSES, RoadProfile, profile_variance, psd_estimate
from ...units import CM2_PER_CYCLE_PER_M
from .. import plotting as P
from .base import Panel, _decimate

__all__ = ["road_panel"]


class _RoadPanel(Panel):
    _TITLE = "Road profile and its PSD (Eqs 8-17)"
    _NEEDS_ENGINE = False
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
            raise ValueError("a smooth road has no spectrum; choose a·γ⁻ⁿ or ISO 8608")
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
                f"IRI {s['iri']:.2f} m/km; one-sided <i>G</i><sub>d</sub>(0.1 c/m) = {s['gd_n0'] * 1e6:.0f} × "
                f"10⁻⁶ m³ (ISO 8608 class {s['iso_class']}, whose unit it is)"]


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

