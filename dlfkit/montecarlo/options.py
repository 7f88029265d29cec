"""The options of a Monte Carlo run (:class:`SpectrumOptions`) and the speed defaults.
"""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass, field

import numpy as np

from .. import _validate as V
from ..road import DEFAULT_FADE_IN_LENGTH, DEFAULT_GAMMA_RANGE
from ..simulation import DEFAULT_APPROACH_LENGTH, DEFAULT_DT
from ..units import MPH
from ..vehicles.paper_trucks import TruckAssumptions

__all__ = ['SpectrumOptions', 'DEFAULT_SPEED', 'MAX_SPEED']

#: Default vehicle speed [m/s]: 55 mph, highway traffic [A] (the paper gives none).
DEFAULT_SPEED = 55.0 * MPH
#: Highest speed a spectrum accepts [m/s] (224 mph, beyond any road vehicle).
MAX_SPEED = 100.0


@dataclass(frozen=True)
class SpectrumOptions:
    """Everything a Monte Carlo run depends on besides the seed; stored with its result.

    Parameters
    ----------
    speed : float
        Vehicle speed [m/s]. Default 55 mph [A].
    roughness_per : {"weight", "profile"}
        Draw ``a``, ``n`` once per weight (default [A]) or once per profile.
    convention : {"paper", "one-sided"}
        Profile amplitudes ``sqrt(4 S dg)`` (Eq 15, default) or ``sqrt(2 S dg)``.
    gamma_range : (float, float)
        PSD band [cycles/m]. Default (0.05, 3.0) [A].
    psd_frequency : {"cycles", "radians"}
        Unit of the spatial frequency in Table 4's spectrum. "cycles" reads
        ``S(gamma) = a gamma^-n`` with gamma in cycles/m as printed (decks of median IRI 6.2 m/km,
        nearly every crossing lifts a wheel); "radians" (default) reads Eqs 15-17 in rad/m with
        the same ``a``, which in cycles/m is ``a (2 pi)^(1 - n) gamma^-n`` [A] (a hypothesis,
        docs/model.md §3.3 and §12.2; median IRI 2.9 m/km; chosen in docs/calibration.md).
    roughness_scale : float
        Factor on every sampled ``a`` [-] (1 = Table 4 as printed); for sensitivity studies.
    dx : float
        Profile sample spacing [m]. Default 0.02.
    approach_length : float
        Front axle start before the bridge [m]. Default 50 [A].
    fade_in_length : float
        The generated profile rises from flat over its first ``fade_in_length`` metres (a
        raised-cosine ramp, :meth:`RoadProfile.faded_in`) so the vehicle, started in static
        equilibrium, is not kicked by the slope under it [m], >= 0. Default 10 [A].
    dt : float
        Time step [s]. Default 0.001 [P].
    lift_off : bool
        Contact forces never tensile (default).
    assumptions : TruckAssumptions
        The truck-building choices (:class:`dlfkit.paper_trucks.TruckAssumptions`).
    """

    speed: float = DEFAULT_SPEED
    roughness_per: str = "weight"
    convention: str = "paper"
    gamma_range: tuple = DEFAULT_GAMMA_RANGE
    psd_frequency: str = "radians"
    roughness_scale: float = 1.0
    dx: float = 0.02
    approach_length: float = DEFAULT_APPROACH_LENGTH
    fade_in_length: float = DEFAULT_FADE_IN_LENGTH
    dt: float = DEFAULT_DT
    lift_off: bool = True
    assumptions: TruckAssumptions = field(default_factory=TruckAssumptions)

    def __post_init__(self):
        V.in_range("speed", self.speed, 0.0, MAX_SPEED, lo_open=True, unit="m/s")
        for name, allowed in (("roughness_per", ("weight", "profile")),
                              ("convention", ("paper", "one-sided")),
                              ("psd_frequency", ("cycles", "radians"))):
            val = getattr(self, name)
            if not isinstance(val, str) or val not in allowed:
                raise ValueError(f"{name} must be {' or '.join(map(repr, allowed))}, got {val!r}")
        V.in_range("roughness_scale", self.roughness_scale, 0.0, 1e6)
        V.in_range("dx", self.dx, 0.0, 1.0, lo_open=True, unit="m")
        V.positive("dt", self.dt, "s")
        V.nonnegative("approach_length", self.approach_length, "m")
        V.nonnegative("fade_in_length", self.fade_in_length, "m")
        V.flag("lift_off", self.lift_off)
        g = self.gamma_range
        if isinstance(g, (str, bytes)) or np.ndim(g) != 1 or len(g) != 2:
            raise TypeError(f"gamma_range must be two numbers (low, high) [cycles/m], got {g!r}")
        lo = V.positive("gamma_range[0]", g[0], "cycles/m")
        hi = V.positive("gamma_range[1]", g[1], "cycles/m")
        if not lo < hi:
            raise ValueError(f"gamma_range must be (low, high) with low < high [cycles/m], "
                             f"got ({lo:g}, {hi:g})")
        object.__setattr__(self, "gamma_range", (lo, hi))
        if not self.dx < 0.5 / hi:
            raise ValueError(f"dx must be < 1/(2 gamma_range[1]) = {0.5 / hi:.6g} m (the "
                             f"Nyquist limit of the profile), got dx={float(self.dx):g}")
        for name in ("speed", "roughness_scale", "dx", "dt", "approach_length", "fade_in_length"):
            object.__setattr__(self, name, float(getattr(self, name)))
        object.__setattr__(self, "lift_off", bool(self.lift_off))
        if not isinstance(self.assumptions, TruckAssumptions):
            raise TypeError("assumptions must be a TruckAssumptions")

    def to_dict(self) -> dict:
        """Plain, JSON-serializable form."""
        d = dataclasses.asdict(self)
        d["gamma_range"] = list(self.gamma_range)
        d["assumptions"]["t4_axles"] = list(self.assumptions.t4_axles)
        return d

    @classmethod
    def from_dict(cls, d: dict) -> "SpectrumOptions":
        """Inverse of :meth:`to_dict`.

        Parameters
        ----------
        d : dict
            As returned by :meth:`to_dict`.
        """
        d = dict(d)
        a = dict(d.pop("assumptions"))
        a["t4_axles"] = tuple(a["t4_axles"])
        return cls(assumptions=TruckAssumptions(**a), gamma_range=tuple(d.pop("gamma_range")), **d)
