"""The truck panel: natural frequencies, leaf-spring loops, free vibration after a bump."""

from __future__ import annotations

import numpy as np

from ...scenario import bump_test
from ...units import INCH, MPH
from ...vehicles.suspension import LeafSpring, leaf_spring_loop
from .. import plotting as P
from .base import Panel, _TruckWeight

__all__ = ["truck_panel"]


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
                                                       "lockup": "leaf locked (lock-up rate)"},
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
        self.bump = bump_test(s, self.vehicle, height=float(m["bump_height"]),
                              length=m["bump_length"], window=float(m["window"]))
        f_dom = self.bump["frequency"]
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
            [n.replace("_", " ") for n in names]))           # legend in words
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

