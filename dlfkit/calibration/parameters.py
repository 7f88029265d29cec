"""The open assumptions a calibration searches (:class:`Parameter`) and Table 5's set of them.
"""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass

import numpy as np

from .. import _validate as V
from ..bridges import Bridge
from ..montecarlo import SpectrumOptions
from ..sensitivity import parameter_kind
from ..units import INCH, LB_PER_IN, MPH
from ..vehicles.paper_trucks import TruckAssumptions

__all__ = ['Parameter', 'TABLE5_PARAMETERS', 'table5_parameters', 'PRESETS']

#: Named sets found by :func:`calibrate`: name -> {parameter: value (SI)}. See
#: docs/calibration.md §9 (empty when no plausible set reached its goal).
PRESETS: dict[str, dict] = {}


def _default_value(name: str):
    kind = parameter_kind(name)
    if kind == "options":
        return getattr(SpectrumOptions(), name)
    if kind == "assumptions":
        return getattr(TruckAssumptions(), name)
    return getattr(Bridge.paper_example(), name)


def _plain(v):
    if isinstance(v, (np.floating, np.integer, np.bool_)):
        return v.item()
    if isinstance(v, tuple):
        return list(v)
    return v


@dataclass(frozen=True)
class Parameter:
    """An open assumption with its plausible range, its nominal value and why.

    Parameters
    ----------
    name : str
        A field of :class:`~dlfkit.montecarlo.SpectrumOptions` or
        :class:`~dlfkit.paper_trucks.TruckAssumptions`, or ``n_modes`` / ``damping_ratio`` of
        the bridge (:func:`dlfkit.sensitivity.parameter_kind`).
    lo, hi : float, optional
        Plausible range of a continuous parameter, in its SI unit [unit].
    choices : sequence, optional
        The values of a categorical parameter (instead of ``lo``, ``hi``).
    nominal : optional
        Nominal value [unit]; default the dlfkit default of the field (which must lie in the
        range / among the choices).
    log : bool
        Search a continuous parameter on a log scale (``lo > 0``). Default False.
    justification : str
        Physical justification of the range (where it comes from).
    source : {"[P]", "[A]", "[R]"}
        Tag: paper, assumption, recalled (docs/model.md §1.1). Default "[A]".
    unit : str
        SI unit of the values, for display [-]. Default "-".
    """

    name: str
    lo: float | None = None
    hi: float | None = None
    choices: tuple | None = None
    nominal: object = None
    log: bool = False
    justification: str = ""
    source: str = "[A]"
    unit: str = "-"

    def __post_init__(self):
        if not isinstance(self.name, str):
            raise TypeError(f"parameter name must be a string, got {self.name!r}")
        try:
            parameter_kind(self.name)
        except ValueError as exc:
            raise ValueError(f"parameter {self.name!r}: {exc}") from None
        if self.source not in ("[P]", "[A]", "[R]"):
            raise ValueError(f"parameter {self.name}: source must be '[P]', '[A]' or '[R]', got "
                             f"{self.source!r}")
        nominal = _default_value(self.name) if self.nominal is None else self.nominal
        if self.choices is not None:
            if self.lo is not None or self.hi is not None:
                raise ValueError(f"parameter {self.name}: give either lo, hi or choices")
            ch = tuple(tuple(c) if isinstance(c, list) else c for c in self.choices)
            if len(ch) < 1 or len(set(map(repr, ch))) != len(ch):
                raise ValueError(f"parameter {self.name}: choices must be distinct and not "
                                 f"empty, got {self.choices!r}")
            object.__setattr__(self, "choices", ch)
            if isinstance(nominal, list):
                nominal = tuple(nominal)
            if nominal not in ch:
                raise ValueError(f"parameter {self.name}: nominal {nominal!r} is not among the "
                                 f"choices {ch!r}")
        else:
            if self.lo is None or self.hi is None:
                raise ValueError(f"parameter {self.name}: give lo and hi (a range) or choices")
            default = _default_value(self.name)
            if isinstance(default, (bool, str, tuple, int, np.integer)) \
                    and not isinstance(default, float):
                # a range would be searched as floats: 2.7 tires, 'radians' + 0.3
                raise ValueError(f"parameter {self.name}: a field of whole numbers, text or "
                                 f"flags (default {default!r}) takes choices=(...), not a "
                                 f"range lo, hi")
            lo = V.as_float(f"parameter {self.name}: lo", self.lo)
            hi = V.as_float(f"parameter {self.name}: hi", self.hi)
            if not (np.isfinite(lo) and np.isfinite(hi) and lo < hi):
                raise ValueError(f"parameter {self.name}: need finite lo < hi, got "
                                 f"({self.lo!r}, {self.hi!r})")
            if self.log and lo <= 0:
                raise ValueError(f"parameter {self.name}: a log scale needs lo > 0, got {lo:g}")
            nominal = V.as_float(f"parameter {self.name}: nominal", nominal)
            if not lo <= nominal <= hi:
                raise ValueError(f"parameter {self.name}: nominal {nominal:g} {self.unit} is "
                                 f"outside the range [{lo:g}, {hi:g}]")
            object.__setattr__(self, "lo", lo)
            object.__setattr__(self, "hi", hi)
        object.__setattr__(self, "nominal", nominal)
        object.__setattr__(self, "log", bool(self.log))

    @property
    def kind(self) -> str:
        """``"continuous"`` or ``"categorical"``."""
        return "categorical" if self.choices is not None else "continuous"

    def value(self, u: float) -> float:
        """The value at normalised coordinate ``u`` in [0, 1] (continuous parameters).

        Parameters
        ----------
        u : float
            Normalised coordinate [-].
        """
        u = min(max(float(u), 0.0), 1.0)
        if self.log:
            return float(math.exp(math.log(self.lo) + u * (math.log(self.hi) - math.log(self.lo))))
        return float(self.lo + u * (self.hi - self.lo))

    def unit_coordinate(self, value) -> float:
        """Normalised coordinate in [0, 1] of a value (continuous parameters).

        Parameters
        ----------
        value : float
            Value [unit].
        """
        if self.log:
            return (math.log(value) - math.log(self.lo)) / (math.log(self.hi) - math.log(self.lo))
        return (float(value) - self.lo) / (self.hi - self.lo)

    def distance(self, value) -> float:
        """Normalised distance of ``value`` from the nominal: |du| or 0/1 for a category.

        Parameters
        ----------
        value : object
            Value [unit].
        """
        if self.kind == "categorical":
            return 0.0 if _same(value, self.nominal) else 1.0
        return abs(self.unit_coordinate(value) - self.unit_coordinate(self.nominal))

    def to_dict(self) -> dict:
        """Plain, JSON-serialisable form."""
        d = dataclasses.asdict(self)
        d["nominal"] = _plain(self.nominal)
        if self.choices is not None:
            d["choices"] = [_plain(c) for c in self.choices]
        return d

    @classmethod
    def from_dict(cls, d: dict) -> "Parameter":
        """Inverse of :meth:`to_dict`.

        Parameters
        ----------
        d : dict
            As returned by :meth:`to_dict`.
        """
        return cls(**d)


def _same(a, b) -> bool:
    if isinstance(a, list):
        a = tuple(a)
    if isinstance(b, list):
        b = tuple(b)
    return a == b


def _has_field(cls, name):
    return name in {f.name for f in dataclasses.fields(cls)}


def _tandems_parameter():
    """The tandem arrangement, if :class:`TruckAssumptions` has it (the trucks issue)."""
    if not _has_field(TruckAssumptions, "tandems"):
        return None
    try:
        return Parameter("tandems", choices=("lumped", "walking_beam", "independent"),
                         justification="how a tandem's two axles share their load: one lumped "
                                       "group (the paper's model), a walking beam, or "
                                       "independent axles")
    except ValueError:      # another set of values than expected: leave it out, never break
        return None


_J = "docs/calibration.md §3"
#: The open assumptions of docs/calibration.md's one-at-a-time table with their plausible
#: ranges, as searched for Table 5 (SI values; justifications give the usual units).
#: ``tandems`` is included only when :class:`TruckAssumptions` has that field.
TABLE5_PARAMETERS: tuple = tuple(p for p in (
    Parameter("speed", 45 * MPH, 65 * MPH, unit="m/s",
              justification="highway traffic 45-65 mph; the paper gives no speed [A] " + _J),
    Parameter("approach_length", 20.0, 100.0, unit="m",
              justification="approach before the bridge not stated; 20-100 m " + _J),
    Parameter("friction_ratio", 0.05, 0.15,
              justification="leaf friction F_c 5-15 % of the sprung load (Fancher; "
                            "docs/model.md §2.5)"),
    Parameter("decay_length", 0.05 * INCH, 0.5 * INCH, log=True, unit="m",
              justification="leaf-spring beta 0.05-0.5 in (Fancher; docs/model.md §2.5)"),
    Parameter("initial_friction", -1.0, 1.0,
              justification="any leaf state inside the friction band is an equilibrium"),
    Parameter("shock_damping_ratio", 0.0, 0.4,
              justification="shock absorbers beside the leaves: 0 (leaves alone, the paper) to "
                            "0.4 of critical; 0.1-0.3 typical of damped truck suspensions "
                            "(docs/calibration.md §7)"),
    Parameter("tire_damping_ratio", 0.0, 0.05, source="[R]",
              justification="real tires dissipate a little: zeta_t 0.01-0.05, about 0.3-1.7 "
                            "kN s/m per tire; 0 is the paper's pure-spring tire"),
    Parameter("spring_rate_front", 2000 * LB_PER_IN, 6000 * LB_PER_IN, unit="N/m",
              justification="front leaf 2,000-6,000 lb/in per axle (body bounce 2-3 Hz) " + _J),
    Parameter("spring_rate_drive", 4000 * LB_PER_IN, 10000 * LB_PER_IN, unit="N/m",
              justification="drive/rear leaf 4,000-10,000 lb/in per axle " + _J),
    Parameter("spring_rate_trailer", 4000 * LB_PER_IN, 10000 * LB_PER_IN, unit="N/m",
              justification="trailer leaf 4,000-10,000 lb/in per axle " + _J),
    Parameter("overhang_ratio", 0.0, 0.5,
              justification="body overhang 0-0.5 of the support spacing (Eq 3's r) " + _J),
    Parameter("tractor_cg_fraction", 0.3, 0.5,
              justification="tractor body mass centre 0.3-0.5 of s1 behind the front axle"),
    Parameter("fifth_wheel_fraction", 0.9, 1.0,
              justification="fifth wheel over or slightly ahead of the drive group"),
    Parameter("tires_other_axle", choices=(2, 4),
              justification="the paper's 10,000 lb/in 'per tire' [P] read per dual assembly (2, "
                            "about 5,000 lb/in per physical tire, the measured range) or per "
                            "physical tire (4)"),
    Parameter("psd_frequency", choices=("radians", "cycles"),
              justification="Table 4's spectrum per rad/m (decks of median IRI 2.9 m/km) or "
                            "per cycle/m as printed (6.2 m/km); docs/calibration.md §2"),
    Parameter("roughness_per", choices=("weight", "profile"),
              justification="Fig 6 draws a, n with each weight, the text allows one per "
                            "profile; docs/calibration.md §3"),
    _tandems_parameter(),
) if p is not None)


def table5_parameters(names=None) -> list:
    """Parameters of :data:`TABLE5_PARAMETERS` by name (all by default).

    Parameters
    ----------
    names : str or sequence of str, optional
        Names, or one string of comma-separated names; ``"table5"`` or None for all.

    Returns
    -------
    list of Parameter
    """
    if names is None or names == "table5":
        return list(TABLE5_PARAMETERS)
    if isinstance(names, str):
        names = [n.strip() for n in names.split(",") if n.strip()]
    known = {p.name: p for p in TABLE5_PARAMETERS}
    out = []
    for n in names:
        if n not in known:
            raise ValueError(f"parameters: {n!r} is not one of TABLE5_PARAMETERS "
                             f"({', '.join(known)})")
        out.append(known[n])
    return out


def _apply(values: dict, parameters, options: SpectrumOptions, bridge):
    """The options and bridge with ``values`` (parameter name -> value) put in."""
    kinds = {p.name: parameter_kind(p.name) for p in parameters}
    opt = {k: v for k, v in values.items() if kinds[k] == "options"}
    ass = {k: v for k, v in values.items() if kinds[k] == "assumptions"}
    br = {k: v for k, v in values.items() if kinds[k] == "bridge"}
    o = dataclasses.replace(options, **opt,
                            assumptions=dataclasses.replace(options.assumptions, **ass))
    return o, (dataclasses.replace(bridge, **br) if br else bridge)


def _check_values(parameters, options: SpectrumOptions, bridge) -> None:
    """Refuse, before anything runs, a choice or a range end the options or bridge reject.

    Each parameter's choices (or both ends of its range) are put in one at a time, the others
    at their nominal values.
    """
    nominal = {p.name: p.nominal for p in parameters}
    try:
        _apply(nominal, parameters, options, bridge)
    except (ValueError, TypeError) as exc:
        raise ValueError(f"parameters: the nominal set is not valid ({exc})") from None
    for p in parameters:
        for v in (p.choices if p.kind == "categorical" else (p.lo, p.hi)):
            try:
                _apply({**nominal, p.name: v}, parameters, options, bridge)
            except (ValueError, TypeError) as exc:
                what = "choice" if p.kind == "categorical" else "range end"
                raise ValueError(f"parameter {p.name}: the {what} {v!r} is not a value "
                                 f"{p.name} takes ({exc})") from None
