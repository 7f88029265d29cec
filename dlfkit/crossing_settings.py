"""One crossing's settings: :class:`CrossingSettings` holds every input of one truck crossing in
SI with the paper's defaults and builds the bridge, truck, profiles and time step from them;
:func:`time_step` is the paper's 0.001 s shortened when the bridge or truck needs it. What the
panels and notebooks compute with; :mod:`dlfkit.scenario` gathers it with the studies
(:mod:`dlfkit.scenario_studies`).
"""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass, field

import numpy as np
import pandas as pd

from . import _validate as V
from .bridges.continuous import ContinuousBeam
from .bridges.grillage import Grillage
from .bridges.simple import PAPER_SPAN, Bridge
from .responses import Deflection, Moment, Shear
from .road import (DEFAULT_FADE_IN_LENGTH, DEFAULT_GAMMA_RANGE, ISO8608_CLASSES, TABLE4_MEAN_A,
                   TABLE4_MEAN_N, RoadProfile, coefficient_per_cycle)
from .simulation import (DEFAULT_APPROACH_LENGTH, DEFAULT_DT, largest_time_step,
                         required_profile_range, simulate)
from .units import FT, G, KIP, MPH
from .vehicles.models import Convoy
from .vehicles.paper_trucks import PAPER_TRUCKS, TruckAssumptions, paper_truck

#: Bridge types of :class:`CrossingSettings`.
BRIDGE_TYPES = ("simple", "continuous", "grillage")
#: Responses of :class:`CrossingSettings`.
RESPONSES = ("deflection", "moment", "shear", "pier_moment")

__all__ = ["BRIDGE_TYPES", "RESPONSES", "CrossingSettings", "time_step", "PAPER_MASS_PER_LENGTH"]

#: Mass per length of the paper's bridge [kg/m] (implied by its EI and f1, docs/model.md §4.2 [C]);
#: the panels keep it when the span changes and take f1 from Cantieni's Eq 22.
PAPER_MASS_PER_LENGTH = Bridge.paper_example().mass_per_length

_ROUGHNESS = ("psd", "iso", "smooth")


def _text_number(name, value, kind):
    """A number given as text (papermill parameters, a text box) read strictly, else as is."""
    if not isinstance(value, str):
        return value
    try:
        return kind(value.strip())
    except ValueError:
        raise TypeError(f"{name} must be a number, got {value!r}") from None


def _number(name, value) -> float:
    """Coerce to float as the panels need, but never a flag: float(True) is no speed."""
    return V.as_float(name, _text_number(name, value, float))


def _whole(name, value, lo=None, hi=None) -> int:
    """Coerce to int, refusing what int() would truncate: 2.7 modes, seed 1.9, True."""
    return V.integer(name, _text_number(name, value, int), lo, hi)


def time_step(bridge: Bridge, vehicle=None) -> float:
    """The paper's 0.001 s, shortened when the top bridge mode or the truck needs it [s].

    Parameters
    ----------
    bridge : Bridge
        The bridge (its highest mode kept sets one limit).
    vehicle : vehicle model, optional
        The vehicle (its highest frequency with leaf springs locked up sets the other).
    """
    # 0.9: stay clear of the limit, which the check compares with no margin
    return float(min(DEFAULT_DT, 0.9 * largest_time_step(bridge, vehicle)))


@dataclass(frozen=True)
class CrossingSettings:
    """Every input of one truck crossing, in SI, with the paper's defaults.

    Values are coerced (papermill injects ``55`` as an int, a widget gives floats).

    Parameters
    ----------
    truck : {"S2", "S3", "T4", "T5"}
        Paper truck type. Default "T5".
    gross_weight : float
        Gross weight [N]. Default 44.41 kips (Table 2's T5 mean).
    speed : float
        Speed [m/s]. Default 55 mph [A].
    span : float
        Span [m]; the bridge's f1 follows Cantieni's Eq 22 with the paper's mass per length.
        Default 100 ft.
    damping_ratio : float
        Modal damping of every bridge mode [-]. Default 0.02 [P].
    n_modes : int
        Bridge modes kept. Default 5.
    roughness : {"psd", "iso", "smooth"}
        Road: ``a gamma^-n`` (Eq 17), an ISO 8608 class, or a smooth deck. Default "psd".
    a : float
        PSD coefficient [m^3]. Default 0.0098 cm^2/(c/m) (Table 4's mean).
    n : float
        PSD exponent [-]. Default 1.92 (Table 4's mean).
    iso_class : str
        ISO 8608 class "A" ... "H" (with ``roughness="iso"``). Default "B".
    convention : {"paper", "one-sided"}
        Amplitudes ``sqrt(4 S dg)`` (Eq 15) or ``sqrt(2 S dg)`` (``roughness="psd"`` only).
    psd_frequency : {"radians", "cycles"}
        Unit of the spatial frequency in ``a gamma^-n`` (``roughness="psd"`` only): "radians"
        reads Eqs 15-17 per rad/m, i.e. ``a (2 pi)^(1 - n) gamma^-n`` per cycle/m (the
        calibrated default of :class:`dlfkit.montecarlo.SpectrumOptions`, docs/calibration.md);
        "cycles" reads Table 4 as printed [A].
    gamma_range : (float, float)
        PSD band [cycles/m]. Default (0.05, 3.0) [A].
    seed : int
        Seed of the road profile(s). Default 1.
    suspension : {"leaf", "linear"}
        Suspension type. Default "leaf" [P].
    friction_ratio, decay_length, suspension_damping_ratio : float
        Leaf friction half-band over static load [-], leaf ``beta`` [m], linear damper fraction
        of critical [-] (see :class:`~dlfkit.paper_trucks.TruckAssumptions`).
    spring_rate_front, spring_rate_drive, spring_rate_trailer : float
        Suspension rate per axle [N/m].
    approach_length : float
        Front axle start before the bridge [m]. Default 50 [A].
    fade_in_length : float
        The random profile rises from flat over its first metres (raised cosine,
        :meth:`RoadProfile.faded_in`) so the truck, started in static equilibrium, is not kicked
        by the slope under it [m]. Default 10, as :class:`~dlfkit.montecarlo.SpectrumOptions`.
    mass_per_length : float
        Bridge mass per length [kg/m]. Default the paper's (2579 kg/m).
    extra_assumptions : dict
        Further :class:`~dlfkit.paper_trucks.TruckAssumptions` fields, e.g.
        ``{"initial_friction": 1.0}`` or ``{"t4_axles": (1, 2, 1)}``.
    bridge_type : {"simple", "continuous", "grillage"}
        A simple span (the paper's), ``n_spans`` equal continuous spans of ``span`` each,
        with the simple span's EI and mass [A], or the simple span as a grillage of
        ``n_girders`` girders sharing that EI and mass under a concrete deck
        (:meth:`dlfkit.bridges.Grillage.paper_example`) [A]. Default "simple".
    n_spans : int
        Spans of the continuous bridge, 2 to 5. Default 2.
    response : {"deflection", "moment", "shear", "pier_moment"}
        Whose DLF: deflection or bending moment at the middle of the first span, shear at the
        left end, or the (hogging) moment over the first pier (continuous bridges only).
        Default "deflection" [P].
    tandems : {"lumped", "walking_beam", "independent"}
        How tandem axles are modelled (:class:`~dlfkit.vehicles.paper_trucks.TruckAssumptions`).
        Default "lumped" [P].
    second_truck : {"none", "S2", "S3", "T4", "T5"}
        A second truck following in the same lane (a two-truck event). Default "none".
    second_gross_weight : float
        Its gross weight [N]. Default 30 kips.
    gap : float
        Clear gap from the first truck's last axle to the second's front axle [m]. Default 15.
    n_girders : int
        Girders of the grillage, 2 to 10. Default 5 [A].
    girder_spacing : float
        Their spacing [m]. Default 8 ft [A].
    girder : int
        Whose response on the grillage: a girder index (0 first, on the negative side of the
        axis), or -1 for the whole cross-section (the paper's beam). Default -1.
    lateral_position : float
        The truck's centre line across the grillage's deck [m from the bridge axis]. Default 0.
    grillage_modes : int
        Modes of the grillage, 4 to 40. Default 20 [A].
    truck_model : {"planar", "3d"}
        The paper's planar trucks, or three-dimensional ones that roll, on two coherent wheel
        tracks (:class:`dlfkit.tracks.ParallelTracks`). Default "planar" [P].
    second_beside : bool
        On a grillage: the second truck runs beside the first, in the next lane (12 ft over),
        its front axle ``gap`` behind the first's, on a road of its own (the next seed)
        [A]; else it follows in the same lane. Default False.
    """

    truck: str = "T5"
    gross_weight: float = 44.41 * KIP
    speed: float = 55.0 * MPH
    span: float = PAPER_SPAN
    damping_ratio: float = 0.02
    n_modes: int = 5
    roughness: str = "psd"
    a: float = TABLE4_MEAN_A
    n: float = TABLE4_MEAN_N
    iso_class: str = "B"
    convention: str = "paper"
    psd_frequency: str = "radians"
    gamma_range: tuple = DEFAULT_GAMMA_RANGE
    seed: int = 1
    suspension: str = "leaf"
    friction_ratio: float = TruckAssumptions.friction_ratio
    decay_length: float = TruckAssumptions.decay_length
    suspension_damping_ratio: float = TruckAssumptions.damping_ratio
    spring_rate_front: float = TruckAssumptions.spring_rate_front
    spring_rate_drive: float = TruckAssumptions.spring_rate_drive
    spring_rate_trailer: float = TruckAssumptions.spring_rate_trailer
    approach_length: float = DEFAULT_APPROACH_LENGTH
    fade_in_length: float = DEFAULT_FADE_IN_LENGTH
    mass_per_length: float = PAPER_MASS_PER_LENGTH
    extra_assumptions: dict = field(default_factory=dict)
    bridge_type: str = "simple"
    n_spans: int = 2
    response: str = "deflection"
    tandems: str = "lumped"
    second_truck: str = "none"
    second_gross_weight: float = 30.0 * KIP
    gap: float = 15.0
    n_girders: int = 5
    girder_spacing: float = 8.0 * FT
    girder: int = -1
    lateral_position: float = 0.0
    grillage_modes: int = 20
    truck_model: str = "planar"
    second_beside: bool = False

    def __post_init__(self):
        if self.truck not in PAPER_TRUCKS:
            raise ValueError(f"truck must be one of {PAPER_TRUCKS}, got {self.truck!r}")
        if self.roughness not in _ROUGHNESS:
            raise ValueError(f"roughness must be one of {_ROUGHNESS}, got {self.roughness!r}")
        if self.psd_frequency not in ("radians", "cycles"):
            raise ValueError(f"psd_frequency must be 'radians' or 'cycles', "
                             f"got {self.psd_frequency!r}")
        if str(self.iso_class).upper() not in ISO8608_CLASSES:
            raise ValueError(f"iso_class must be one of {list(ISO8608_CLASSES)}, "
                             f"got {self.iso_class!r}")
        object.__setattr__(self, "iso_class", str(self.iso_class).upper())
        for name in ("gross_weight", "speed", "span", "damping_ratio", "a", "n",
                     "friction_ratio", "decay_length", "suspension_damping_ratio",
                     "spring_rate_front", "spring_rate_drive", "spring_rate_trailer",
                     "approach_length", "fade_in_length", "mass_per_length"):
            object.__setattr__(self, name, _number(name, getattr(self, name)))
        object.__setattr__(self, "n_modes", _whole("n_modes", self.n_modes, 1))
        object.__setattr__(self, "seed", _whole("seed", self.seed, 0))
        g = self.gamma_range
        if isinstance(g, (str, bytes)) or np.ndim(g) != 1 or len(g) != 2:
            raise TypeError(f"gamma_range must be two numbers (low, high) [cycles/m], got {g!r}")
        object.__setattr__(self, "gamma_range",
                           tuple(_number(f"gamma_range[{i}]", x) for i, x in enumerate(g)))
        if not isinstance(self.extra_assumptions, dict):
            raise TypeError(f"extra_assumptions must be a dict of TruckAssumptions fields, got "
                            f"{type(self.extra_assumptions).__name__}")
        object.__setattr__(self, "extra_assumptions", dict(self.extra_assumptions))
        for name, allowed in (("bridge_type", BRIDGE_TYPES), ("response", RESPONSES),
                              ("second_truck", ("none",) + PAPER_TRUCKS)):
            if getattr(self, name) not in allowed:
                raise ValueError(f"{name} must be one of {allowed}, got {getattr(self, name)!r}")
        n_spans = _whole("n_spans", self.n_spans, 2, 5)
        object.__setattr__(self, "n_spans", n_spans)
        if self.response == "pier_moment" and self.bridge_type != "continuous":
            raise ValueError("response='pier_moment' needs bridge_type='continuous' (a simple "
                             "span has no pier)")
        for name, lo, hi in (("n_girders", 2, 10), ("grillage_modes", 4, 40)):
            v = getattr(self, name)
            if isinstance(v, bool) or int(v) != v or not lo <= int(v) <= hi:
                raise ValueError(f"{name} must be a whole number from {lo} to {hi}, got {v!r}")
            object.__setattr__(self, name, int(v))
        g = self.girder
        if isinstance(g, bool) or int(g) != g or not -1 <= int(g) < self.n_girders:
            raise ValueError(f"girder must be -1 (the whole section) or a girder index 0.."
                             f"{self.n_girders - 1}, got {g!r}")
        object.__setattr__(self, "girder", int(g))
        object.__setattr__(self, "girder_spacing", _number("girder_spacing", self.girder_spacing))
        object.__setattr__(self, "lateral_position",
                           _number("lateral_position", self.lateral_position))
        if not self.girder_spacing > 0:
            raise ValueError(f"girder_spacing must be > 0 m, got {self.girder_spacing}")
        if self.truck_model not in ("planar", "3d"):
            raise ValueError(f"truck_model must be 'planar' or '3d', got {self.truck_model!r}")
        if not isinstance(self.second_beside, (bool, np.bool_)):
            raise TypeError(f"second_beside must be True or False, got {self.second_beside!r}")
        object.__setattr__(self, "second_beside", bool(self.second_beside))
        if self.second_beside and self.bridge_type != "grillage":
            raise ValueError("second_beside=True needs bridge_type='grillage' (trucks side by "
                             "side need a deck with lanes)")
        object.__setattr__(self, "second_gross_weight",
                           _number("second_gross_weight", self.second_gross_weight))
        object.__setattr__(self, "gap", _number("gap", self.gap))
        if self.gap <= 0:
            raise ValueError(f"gap must be > 0 m, got {self.gap}")
        self.assumptions()          # fail early on a bad assumption

    def replace(self, **changes) -> "CrossingSettings":
        """A copy with some fields changed.

        Parameters
        ----------
        **changes
            Fields and their new values (SI).
        """
        return dataclasses.replace(self, **changes)

    # ------------------------------------------------------------------ sharing
    def to_code(self) -> str:
        """A Python snippet that reproduces this crossing with the public API only.

        It builds the truck (``dlfkit.paper_truck``), the bridge (``dlfkit.Bridge.from_span``),
        the road (``dlfkit.RoadProfile.from_psd(...).faded_in(...)`` or ``iso8608``) and runs
        ``dlfkit.simulate``; exec'd, it leaves the result in ``result`` and prints its DLF,
        which equals :meth:`simulate`'s to round-off. Numbers are written with ``repr`` (exact).
        """
        r = repr
        base = TruckAssumptions()
        changed = {f.name: getattr(self.assumptions(), f.name)
                   for f in dataclasses.fields(TruckAssumptions)
                   if getattr(self.assumptions(), f.name) != getattr(base, f.name)}
        truck_kw = "".join(f", {k}={r(v)}" for k, v in changed.items())
        lines = ["import dlfkit", "",
                 f"# {self.truck} at {self.gross_weight / KIP:.2f} kips, "
                 f"{self.speed / MPH:.1f} mph, span {self.span / 0.3048:.1f} ft",
                 f"truck = dlfkit.paper_truck({r(self.truck)}, {r(self.gross_weight)}"
                 f"{truck_kw})  # gross weight [N]"]
        if self.second_truck != "none":
            follow = (f"({r(self.gap)},), lanes=(0, 1))  # beside, front axle to front axle [m]"
                      if self.second_beside else
                      f"(truck.length + {r(self.gap)},))  # front axle to front axle [m]")
            lines += [f"second = dlfkit.paper_truck({r(self.second_truck)}, "
                      f"{r(self.second_gross_weight)}{truck_kw})",
                      f"truck = dlfkit.vehicles.Convoy((truck, second), {follow}"]
        lines.append(f"bridge = dlfkit.Bridge.from_span({r(self.span)}, {r(self.mass_per_length)}, "
                     f"damping_ratio={r(self.damping_ratio)}, n_modes={r(self.n_modes)})"
                     "  # span [m], mass [kg/m]")
        if self.bridge_type == "continuous":
            lines.append(f"bridge = dlfkit.bridges.ContinuousBeam(spans=({r(self.span)},) * "
                         f"{self.n_spans}, flexural_rigidity=bridge.flexural_rigidity,\n"
                         f"    mass_per_length={r(self.mass_per_length)}, "
                         f"damping_ratio={r(self.damping_ratio)}, n_modes={r(self.n_modes)})")
        if self.bridge_type == "grillage":
            n = self.n_girders
            lines.append(f"bridge = dlfkit.bridges.Grillage.paper_example(n_girders={n}, "
                         f"girder_spacing={r(self.girder_spacing)}, span={r(self.span)},\n"
                         f"    girder_flexural_rigidity=bridge.flexural_rigidity / {n}, "
                         f"girder_mass_per_length={r(self.mass_per_length)} / {n},\n"
                         f"    damping_ratio={r(self.damping_ratio)}, "
                         f"n_modes={r(self.grillage_modes)})  # [m], [N m^2], [kg/m]")
        resp = self.response_spec()
        girder = "" if resp.girder is None else f", girder={resp.girder}"
        lines.append(f"response = dlfkit.responses.{type(resp).__name__}({r(resp.x)}{girder})")
        lo, hi = self.profile_range()
        beside = self.second_beside and self.second_truck != "none"
        if self.roughness != "smooth" and (self.truck_model == "3d" or beside):
            lines += self._roads_code(lo, hi, beside)
        elif self.roughness == "smooth":
            lines.append("road = None  # a smooth deck")
        elif self.roughness == "iso":
            lines.append(f"road = dlfkit.RoadProfile.iso8608({r(self.iso_class)}, "
                         f"start={r(lo - 1.0)}, end={r(hi + 1.0)}, n_profiles=1, "
                         f"seed={r(self.seed)}).faded_in({r(self.fade_in_length)})")
        else:
            lines.append(f"road = dlfkit.RoadProfile.from_psd({r(self.psd_coefficient())}, "
                         f"{r(self.n)}, start={r(lo - 1.0)}, end={r(hi + 1.0)},\n"
                         f"    gamma_range={r(self.gamma_range)}, convention={r(self.convention)}, "
                         f"method='fft', n_profiles=1, seed={r(self.seed)},\n"
                         f").faded_in({r(self.fade_in_length)})"
                         "  # a' [m^3] of S = a' gamma^-n, gamma [c/m]; positions [m]")
        dt = self.time_step()
        lines += [f"result = dlfkit.simulate(truck, bridge, {r(self.speed)}, road, "
                  f"approach_length={r(self.approach_length)}, dt={r(dt)},\n"
                  "                         responses=response"
                  + (f", lateral_position={r(self.lateral())}"
                     if self.bridge_type == "grillage" else "")
                  + ")  # speed [m/s], [m], [s]",
                  'print(f"DLF = {result.dlf:.4f}")']
        return "\n".join(lines) + "\n"

    def _roads_code(self, lo, hi, beside) -> list:
        """to_code's lines for a list of lanes (3-D tracks, a second truck's own road)."""
        r = repr
        lines = ["road = []"]
        for k in range(2 if beside else 1):
            seed = self.seed + k
            if self.truck_model == "planar":
                if self.roughness == "iso":
                    expr = (f"[dlfkit.RoadProfile.iso8608({r(self.iso_class)}, start={r(lo - 1.0)}, "
                            f"end={r(hi + 1.0)}, n_profiles=1, seed={r(seed)})"
                            f".faded_in({r(self.fade_in_length)})]")
                else:
                    expr = (f"[dlfkit.RoadProfile.from_psd({r(self.psd_coefficient())}, {r(self.n)}, "
                            f"start={r(lo - 1.0)}, end={r(hi + 1.0)},\n"
                            f"    gamma_range={r(self.gamma_range)}, convention={r(self.convention)}, "
                            f"method='fft', n_profiles=1, seed={r(seed)},\n"
                            f").faded_in({r(self.fade_in_length)})]")
            else:
                spacing = r(self.assumptions().track_width)
                if self.roughness == "iso":
                    expr = (f"dlfkit.tracks.ParallelTracks.iso8608({r(self.iso_class)}, "
                            f"track_spacing={spacing}, start={r(lo - 1.0)}, end={r(hi + 1.0)}, "
                            f"n_profiles=1, seed={r(seed)}).faded_in({r(self.fade_in_length)})"
                            ".as_lanes()")
                else:
                    expr = (f"dlfkit.tracks.ParallelTracks.from_psd({r(self.psd_coefficient())}, "
                            f"{r(self.n)}, track_spacing={spacing},\n"
                            f"    start={r(lo - 1.0)}, end={r(hi + 1.0)}, "
                            f"gamma_range={r(self.gamma_range)}, convention={r(self.convention)},\n"
                            f"    method='fft', n_profiles=1, seed={r(seed)},\n"
                            f").faded_in({r(self.fade_in_length)}).as_lanes()  # two wheel tracks")
            lines.append(f"road += {expr}")
        return lines

    def to_frame(self, units: str = "US") -> pd.DataFrame:
        """The settings as a table: name, value in display units, unit.

        Parameters
        ----------
        units : {"US", "SI"}
            Display units of the values.
        """
        from .units import to_display, unit_label
        quantities = {"gross_weight": "force", "speed": "speed", "span": "length",
                      "damping_ratio": "percent", "a": "roughness",
                      "spring_rate_front": "stiffness", "spring_rate_drive": "stiffness",
                      "spring_rate_trailer": "stiffness", "approach_length": "length",
                      "second_gross_weight": "force", "gap": "length",
                      "fade_in_length": "length", "decay_length": "short",
                      "girder_spacing": "length", "lateral_position": "length"}
        rows = []
        for f in dataclasses.fields(self):
            v = getattr(self, f.name)
            q = quantities.get(f.name)
            if q is not None:
                rows.append((f.name, to_display(v, q, units), unit_label(q, units)))
            elif f.name == "gamma_range":            # the PSD band, in cycles/m as given
                rows.append((f.name, v, "cycles/m"))
            elif f.name == "mass_per_length":        # US: as a weight per length, kip/ft
                rows.append((f.name, v * G / (KIP / FT), "kip/ft (weight)") if units == "US"
                            else (f.name, v, "kg/m"))
            else:
                rows.append((f.name, v, "–" if isinstance(v, float) else ""))
        return pd.DataFrame(rows, columns=["setting", "value", "unit"]).set_index("setting")

    def _repr_html_(self):
        # drawn by the UI (dlfkit.ui.presenters): the settings do not import it
        from ._display import show
        return show("crossing_settings_html", self)

    # ------------------------------------------------------------------ the model parts
    def bridge(self):
        """The bridge: span, Cantieni frequency (Eq 22), damping and modes; continuous spans
        of the same section if ``bridge_type="continuous"``."""
        simple = Bridge.from_span(self.span, self.mass_per_length,
                                  damping_ratio=self.damping_ratio, n_modes=self.n_modes)
        if self.bridge_type == "simple":
            return simple
        if self.bridge_type == "grillage":
            n = self.n_girders
            return Grillage.paper_example(
                n_girders=n, girder_spacing=self.girder_spacing, span=self.span,
                girder_flexural_rigidity=simple.flexural_rigidity / n,
                girder_mass_per_length=self.mass_per_length / n,
                damping_ratio=self.damping_ratio, n_modes=self.grillage_modes)
        return ContinuousBeam(spans=(self.span,) * self.n_spans,
                              flexural_rigidity=simple.flexural_rigidity,
                              mass_per_length=self.mass_per_length,
                              damping_ratio=self.damping_ratio, n_modes=self.n_modes)

    def response_spec(self, bridge=None):
        """The :mod:`dlfkit.responses` response of ``response`` on the bridge.

        Parameters
        ----------
        bridge : BeamBridge, optional
            Default :meth:`bridge`.
        """
        b = bridge or self.bridge()
        mid = 0.5 * (b.supports[0] + b.supports[1])
        g = None if self.bridge_type != "grillage" or self.girder < 0 else self.girder
        return {"deflection": Deflection(mid, girder=g), "moment": Moment(mid, girder=g),
                "shear": Shear(0.0, girder=g),
                "pier_moment": Moment(float(b.supports[1]))}[self.response]

    def lateral(self):
        """The trucks' lateral positions for :func:`dlfkit.simulate` [m] (None on a beam): the
        second truck beside the first 12 ft over, towards the deck's axis."""
        if self.bridge_type != "grillage":
            return None
        if self.second_beside and self.second_truck != "none":
            y = self.lateral_position
            return (y, y + 12.0 * FT if y <= 0 else y - 12.0 * FT)
        return self.lateral_position

    def assumptions(self) -> TruckAssumptions:
        """The truck assumptions these settings override."""
        return TruckAssumptions(**{
            "suspension": self.suspension, "friction_ratio": self.friction_ratio,
            "decay_length": self.decay_length, "damping_ratio": self.suspension_damping_ratio,
            "spring_rate_front": self.spring_rate_front,
            "spring_rate_drive": self.spring_rate_drive,
            "spring_rate_trailer": self.spring_rate_trailer, "tandems": self.tandems,
            "model": self.truck_model, **self.extra_assumptions})

    def vehicle(self, gross_weight: float | None = None):
        """The paper truck of these settings, followed by ``second_truck`` if any (a Convoy).

        Parameters
        ----------
        gross_weight : float, optional
            Gross weight of the (first) truck [N]; default the settings' ``gross_weight``.
        """
        first = paper_truck(self.truck, self.gross_weight if gross_weight is None
                            else gross_weight, self.assumptions())
        if self.second_truck == "none":
            return first
        second = paper_truck(self.second_truck, self.second_gross_weight, self.assumptions())
        if self.second_beside:
            return Convoy((first, second), (self.gap,), lanes=(0, 1))
        return Convoy((first, second), (first.length + self.gap,))

    def profile_range(self, vehicle=None) -> tuple[float, float]:
        """The stretch of road [m] the crossing drives over.

        Parameters
        ----------
        vehicle : vehicle model, optional
            Default :meth:`vehicle`.
        """
        v = vehicle or self.vehicle()
        length = self.span * (self.n_spans if self.bridge_type == "continuous" else 1)
        return required_profile_range(v.length, length, self.speed, self.approach_length)

    def psd_coefficient(self) -> float:
        """The coefficient of ``S(gamma) = a' gamma^-n`` with gamma in cycles/m [m^3].

        ``a`` itself for ``psd_frequency="cycles"``; ``a (2 pi)^(1 - n)`` for "radians"
        (``S_gamma(gamma) = 2 pi S_Omega(2 pi gamma)``).
        """
        return coefficient_per_cycle(self.a, self.n, self.psd_frequency)

    def profiles(self, n_profiles: int = 1, seed: int | None = None, *, start=None, end=None):
        """Road profile(s) of these settings over the crossing's stretch (None if smooth).

        Faded in from flat over ``fade_in_length`` at the start of the stretch.

        Parameters
        ----------
        n_profiles : int
            Number of independent profiles.
        seed : int, optional
            Seed of the phases; default the settings' ``seed``.
        start, end : float, optional
            First and last x [m]; default the crossing's stretch with 1 m to spare.
        """
        if self.roughness == "smooth":
            return None
        lo, hi = self.profile_range()
        start = lo - 1.0 if start is None else start
        end = hi + 1.0 if end is None else end
        seed = self.seed if seed is None else int(seed)
        if self.roughness == "iso":
            prof = RoadProfile.iso8608(self.iso_class, start=start, end=end,
                                       n_profiles=n_profiles, seed=seed)
        else:
            prof = RoadProfile.from_psd(self.psd_coefficient(), self.n, start=start, end=end,
                                        gamma_range=self.gamma_range,
                                        convention=self.convention, method="fft",
                                        n_profiles=n_profiles, seed=seed)
        return prof.faded_in(self.fade_in_length)

    def time_step(self, bridge=None, vehicle=None) -> float:
        """The paper's 0.001 s, shortened if the bridge's top mode or the truck needs it [s].

        Parameters
        ----------
        bridge : Bridge, optional
            Default :meth:`bridge`.
        vehicle : vehicle model, optional
            Default :meth:`vehicle`.
        """
        return time_step(bridge or self.bridge(), vehicle or self.vehicle())

    def roads(self):
        """The road as :func:`dlfkit.simulate` takes it: None (smooth), the profile, or a list
        of lanes - a 3-D truck's two coherent wheel tracks (the first the profile itself), and
        a second truck beside it on its own road (the next seed)."""
        if self.roughness == "smooth":
            return None
        beside = self.second_beside and self.second_truck != "none"
        if self.truck_model == "planar" and not beside:
            return self.profiles()
        out = []
        for k in range(2 if beside else 1):
            if self.truck_model == "planar":
                out.append(self.profiles(seed=self.seed + k))
            else:
                out += self._tracks(self.seed + k).as_lanes()
        return out

    def _tracks(self, seed):
        from .tracks import ParallelTracks
        lo, hi = self.profile_range()
        spacing = self.assumptions().track_width
        if self.roughness == "iso":
            t = ParallelTracks.iso8608(self.iso_class, track_spacing=spacing, start=lo - 1.0,
                                       end=hi + 1.0, n_profiles=1, seed=seed)
        else:
            t = ParallelTracks.from_psd(self.psd_coefficient(), self.n, track_spacing=spacing,
                                        start=lo - 1.0, end=hi + 1.0,
                                        gamma_range=self.gamma_range,
                                        convention=self.convention, method="fft",
                                        n_profiles=1, seed=seed)
        return t.faded_in(self.fade_in_length)

    def simulate(self, *, history: bool = True):
        """One crossing with these settings (:func:`dlfkit.simulate`).

        Parameters
        ----------
        history : bool
            Keep the time histories (default True).
        """
        b, v = self.bridge(), self.vehicle()
        return simulate(v, b, self.speed, self.roads(), approach_length=self.approach_length,
                        dt=self.time_step(b, v), history=history,
                        responses=self.response_spec(b), lateral_position=self.lateral())

    def run_batch(self, n_samples: int, seed: int | None = None):
        """``n_samples`` crossings at the settings' weight on independent profiles.

        The profiles come from one seed, phase set by phase set, so two settings with the same
        seed, spectrum and road stretch cross the same decks (common random numbers).

        Parameters
        ----------
        n_samples : int
            Number of crossings, >= 1.
        seed : int, optional
            Seed of the profiles; default the settings' ``seed``.
        """
        n_samples = int(n_samples)
        if n_samples < 1:
            raise ValueError(f"n_samples must be >= 1, got {n_samples}")
        b, v = self.bridge(), self.vehicle()
        prof = self.profiles(n_samples, seed)
        trucks = v if prof is None or n_samples == 1 else [v] * n_samples
        return simulate(trucks, b, self.speed, prof, approach_length=self.approach_length,
                        dt=self.time_step(b, v), history=False,
                        responses=self.response_spec(b), lateral_position=self.lateral())
