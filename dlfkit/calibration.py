"""Calibrate a vehicle-bridge model to measured DLF statistics (issue #13).

:func:`calibrate` searches the open assumptions of a spectrum (fields of
:class:`~dlfkit.montecarlo.SpectrumOptions`, of :class:`~dlfkit.paper_trucks.TruckAssumptions`,
or the bridge's ``n_modes`` / ``damping_ratio``; :func:`dlfkit.sensitivity.parameter_kind`),
each within a plausible range that carries its physical justification (:class:`Parameter`), for
the set whose DLF statistics per truck type (mean, SD, percentiles, lift-off fraction) best
match a target table.

Method
------
1. **Common random numbers.** Every candidate of the search runs every target truck with the
   same seed and sample size, hence the same weights, roughness draws and profile phases: the
   differences between candidates are their effect, not sampling noise, and the objective is
   smooth in the continuous parameters (up to the jumps of wheel lift-off).
2. **Objective.** ``sum_i w_i ((fitted_i - target_i) / s_i)^2`` over the target statistics, where
   ``s_i`` is the sampling standard error of statistic ``i`` (clustered by weight: the SE of a
   mean is sd(per-weight means)/sqrt(n_weights), that of an SD or percentile a bootstrap over
   weights, as docs/calibration.md does) of the *nominal* set at the screening size, combined in
   quadrature with the target's own SE when the target gives one (``<stat>_se`` columns). The
   scale is fixed for the whole search so that a candidate is never rewarded for being noisier.
3. **Screen.** Scrambled Sobol points (:class:`scipy.stats.qmc.Sobol`) on the continuous
   parameters for *every* combination of the categorical ones (a cell), interleaved across the
   cells, plus the nominal set.
4. **Refinement.** Bounded Nelder-Mead (:func:`scipy.optimize.minimize`) on the continuous
   parameters from the best screened point of the best cells, on the same random numbers.
5. **Sensitivity.** A regression of every statistic (and of the log objective) on the normalised
   parameters over the screen (global effect sizes), and the local Jacobian of the statistics
   (over their SE) at the best point: its singular values and the Gauss-Newton standard error
   of each parameter say which parameters the target can identify.
6. **Final.** The best few distinct candidates (each at least :data:`FINAL_SPACING` from the
   others, RMS over the normalised parameters) are re-run at a larger sample with a seed not
   used in the search; the best of them is the result, with each statistic's residual and
   its sampling SE.

A candidate's plausibility is scored three ways, giving the Pareto front of fit against
plausibility: the lift-off fraction (mean over the target trucks), the median IRI of the decks
it samples (one 300 m deck per sampled (a, n), up to :data:`IRI_DECKS` of them, golden car,
:func:`dlfkit.road.iri`; cached per roughness reading) and the distance from the nominal
values (root mean square over the parameters of the normalised distance, a categorical one
counting 0 or 1).
"""

from __future__ import annotations

import dataclasses
import itertools
import json
import math
import os
import time
import warnings
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np
import pandas as pd

from .bridges import Bridge
from .montecarlo import SpectrumOptions, dlf_spectrum
from .sensitivity import parameter_kind
from .units import INCH, LB_PER_IN, MPH
from .vehicles.paper_trucks import PAPER_TRUCKS, TruckAssumptions

__all__ = ["spectrum_statistics", "Parameter", "CalibrationResult", "calibrate",
           "table5_parameters", "read_target", "TABLE5_PARAMETERS", "PRESETS", "IRI_DECKS",
           "STATISTICS", "FINAL_SPACING"]

#: Statistics a target may give per truck (besides percentiles ``pXX``, 0 < XX < 100).
STATISTICS = ("mean", "sd", "lift_off_fraction")
#: Least RMS normalised distance between two candidates of the final run [-].
FINAL_SPACING = 0.1
#: Decks per candidate on which the plausibility IRI is computed [-].
IRI_DECKS = 40
#: Named sets found by :func:`calibrate`: name -> {parameter: value (SI)}. See
#: docs/calibration.md §9 (empty when no plausible set reached its goal).
PRESETS: dict[str, dict] = {}

_KEY_SCREEN, _KEY_BOOT = 13, 14
_FORMAT = "dlfkit-calibration-1"


# ---------------------------------------------------------------------------------------------
# Parameters
# ---------------------------------------------------------------------------------------------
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
            lo, hi = float(self.lo), float(self.hi)
            if not (np.isfinite(lo) and np.isfinite(hi) and lo < hi):
                raise ValueError(f"parameter {self.name}: need finite lo < hi, got "
                                 f"({self.lo!r}, {self.hi!r})")
            if self.log and lo <= 0:
                raise ValueError(f"parameter {self.name}: a log scale needs lo > 0, got {lo:g}")
            nominal = float(nominal)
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


# ---------------------------------------------------------------------------------------------
# Target and statistics
# ---------------------------------------------------------------------------------------------
def _is_percentile(s: str) -> bool:
    if not (len(s) >= 2 and s[0] == "p" and s[1:].replace(".", "", 1).isdigit()):
        return False
    return 0.0 < float(s[1:]) < 100.0


def read_target(target) -> pd.DataFrame:
    """Check a target table and return it indexed by truck.

    Parameters
    ----------
    target : pandas.DataFrame or str or pathlib.Path
        One row per truck type (a ``truck`` column or index, values in S2, S3, T4, T5) and
        columns of statistics [-]: ``mean``, ``sd``, percentiles ``pXX`` (e.g. ``p95``),
        ``lift_off_fraction``; optional ``<stat>_se`` columns give the target's own standard
        errors [-]. A path is read as CSV (``#`` lines are comments).

    Returns
    -------
    pandas.DataFrame
        Indexed by truck, the statistics and SE columns as floats.
    """
    if isinstance(target, (str, os.PathLike)):
        path = Path(target)
        if not path.exists():
            raise FileNotFoundError(f"target: {path}: no such file")
        try:
            target = pd.read_csv(path, comment="#")
        except (pd.errors.ParserError, pd.errors.EmptyDataError, UnicodeDecodeError) as exc:
            raise ValueError(f"target: cannot read {path} as CSV ({exc})") from None
    if not isinstance(target, pd.DataFrame):
        raise TypeError(f"target must be a DataFrame or a CSV file, got {type(target).__name__}")
    t = target.copy()
    if "truck" in t.columns:
        t = t.set_index("truck")
    t.index = t.index.astype(str)
    bad = [k for k in t.index if k not in PAPER_TRUCKS]
    if bad or t.index.has_duplicates or len(t) == 0:
        raise ValueError(f"target: need one row per truck type among {PAPER_TRUCKS}, got "
                         f"{list(t.index)}")
    stats = [c for c in t.columns if not c.endswith("_se")]
    for c in stats:
        if c not in STATISTICS and not _is_percentile(c):
            raise ValueError(f"target: column {c!r} is not a statistic (allowed: "
                             f"{', '.join(STATISTICS)}, pXX percentiles, <stat>_se)")
    for c in t.columns:
        if c.endswith("_se") and c[:-3] not in stats:
            raise ValueError(f"target: column {c!r} has no statistic {c[:-3]!r}")
    if not stats:
        raise ValueError("target: no statistic columns (mean, sd, pXX, lift_off_fraction)")
    try:
        t = t.astype(float)
    except (TypeError, ValueError) as exc:
        raise ValueError(f"target: every statistic must be a number ({exc})") from None
    for c in stats:
        if t[c].isna().all():
            raise ValueError(f"target: column {c!r} has no values")
        v = t[c].dropna().to_numpy()
        if not np.isfinite(v).all():
            raise ValueError(f"target: column {c!r} has non-finite values")
    for c in t.columns:
        if c.endswith("_se") and (t[c].dropna() < 0).any():
            raise ValueError(f"target: column {c!r} must be >= 0")
    return t


def _target_items(t: pd.DataFrame):
    """(truck, stat, target value, target SE) of every given statistic."""
    items = []
    for truck in t.index:
        for c in t.columns:
            if c.endswith("_se") or pd.isna(t.loc[truck, c]):
                continue
            se = t.loc[truck, f"{c}_se"] if f"{c}_se" in t.columns else 0.0
            items.append((truck, c, float(t.loc[truck, c]), 0.0 if pd.isna(se) else float(se)))
    return items


def spectrum_statistics(frame: pd.DataFrame, stats, n_boot: int = 200) -> dict:
    """Value and clustered-by-weight SE of each statistic of one spectrum frame.

    Parameters
    ----------
    frame : pandas.DataFrame
        A :meth:`SpectrumResult.to_frame` (rows in weight order, the same profiles per weight).
    stats : sequence of str
        Statistics: "mean", "sd", "lift_off_fraction", or percentiles "p05" ... "p95".
    n_boot : int
        Bootstrap resamples over weights for the SE of an SD or a percentile [-].

    Returns
    -------
    dict
        statistic -> (value, SE).
    """
    n_w = int(frame["weight_index"].max()) + 1
    d = frame["dlf"].to_numpy().reshape(n_w, -1)
    lift = frame["lift_off"].to_numpy().reshape(n_w, -1).astype(float)
    out = {}
    boot = None
    for s in stats:
        if s == "mean" or s == "lift_off_fraction":
            x = d if s == "mean" else lift
            se = x.mean(1).std(ddof=1) / math.sqrt(n_w) if n_w > 1 else float("nan")
            out[s] = (float(x.mean()), float(se))
            continue
        if boot is None:
            rng = np.random.default_rng(np.random.SeedSequence(0, spawn_key=(_KEY_BOOT,)))
            boot = d[rng.integers(0, n_w, (n_boot, n_w))].reshape(n_boot, -1)
        if s == "sd":
            value, reps = d.std(ddof=1), boot.std(1, ddof=1)
        else:
            q = float(s[1:])
            value, reps = np.percentile(d, q), np.percentile(boot, q, axis=1)
        out[s] = (float(value), float(reps.std(ddof=1)) if n_w > 1 else float("nan"))
    return out


# ---------------------------------------------------------------------------------------------
# Evaluating one candidate
# ---------------------------------------------------------------------------------------------
def _apply(values: dict, parameters, options: SpectrumOptions, bridge):
    kinds = {p.name: parameter_kind(p.name) for p in parameters}
    opt = {k: v for k, v in values.items() if kinds[k] == "options"}
    ass = {k: v for k, v in values.items() if kinds[k] == "assumptions"}
    br = {k: v for k, v in values.items() if kinds[k] == "bridge"}
    o = dataclasses.replace(options, **opt,
                            assumptions=dataclasses.replace(options.assumptions, **ass))
    return o, (dataclasses.replace(bridge, **br) if br else bridge)


def _key(values: dict, n_weights, n_profiles, seed) -> str:
    v = {k: (float(f"{x:.12g}") if isinstance(x, float) else _plain(x))
         for k, x in sorted(values.items())}
    return json.dumps([v, n_weights, n_profiles, seed], sort_keys=True)


def _deck_iri(frame: pd.DataFrame, opt: SpectrumOptions) -> float:
    """Median IRI [m/km] of one 300 m deck per sampled (a, n) (the first IRI_DECKS weights)."""
    from .road import RoadProfile
    per = frame.drop_duplicates("weight_index").iloc[:IRI_DECKS]
    prof = RoadProfile.from_psd(per["a_m3"].to_numpy(), per["n"].to_numpy(), start=0.0,
                                end=300.0, dx=0.025, gamma_range=opt.gamma_range,
                                convention=opt.convention, method="fft", n_profiles=len(per),
                                seed=0)
    return float(np.median(np.atleast_1d(prof.iri())))


class _Evaluator:
    """Runs candidates (cached by their values and sample), appends rows to ``out``."""

    def __init__(self, parameters, items, trucks, options, bridge, out_file, cache):
        self.parameters, self.items, self.trucks = parameters, items, trucks
        self.options, self.bridge = options, bridge
        self.out_file, self.cache = out_file, cache
        self.stats = sorted({s for _, s, _, _ in items})
        self.iri_cache = {}
        self.scale = None          # fixed SE scale of the objective, from the nominal run
        self.weights = None
        self.bar = None
        self.runs = 0              # new or cached evaluations at the search size

    def objective(self, row) -> float:
        if row.get("error"):
            return float("inf")
        r = np.array([row[f"{t}_{s}"] - v for t, s, v, _ in self.items])
        return float(np.sum(self.weights * (r / self.scale) ** 2))

    def __call__(self, values: dict, n_weights, n_profiles, seed, stage) -> dict:
        key = _key(values, n_weights, n_profiles, seed)
        if key in self.cache:
            row = self.cache[key]
        else:
            row = self._run(values, n_weights, n_profiles, seed, stage, key)
            self.cache[key] = row
            if self.out_file is not None:
                _append_row(self.out_file, row)
        if self.bar is not None:
            self.bar.update(1)
        return row

    def _run(self, values, n_weights, n_profiles, seed, stage, key) -> dict:
        t0 = time.perf_counter()
        row = {"key": key, "stage": stage, "n_weights": n_weights, "n_profiles": n_profiles,
               "seed": seed, "values": json.dumps({k: _plain(v) for k, v in values.items()}),
               **{f"param_{k}": _plain(v) if not isinstance(v, tuple) else str(v)
                  for k, v in values.items()}, "error": ""}
        try:
            opt, br = _apply(values, self.parameters, self.options, self.bridge)
            lifts = []
            for truck in self.trucks:
                fr = dlf_spectrum(truck, n_weights, n_profiles, bridge=br, seed=seed,
                                  options=opt, progress=False).frame
                st = spectrum_statistics(fr, self.stats)
                for s, (v, se) in st.items():
                    row[f"{truck}_{s}"], row[f"{truck}_{s}_se"] = v, se
                lifts.append(float(fr["lift_off"].mean()))
                if truck == self.trucks[0]:
                    rk = (opt.psd_frequency, opt.convention, opt.gamma_range,
                          opt.roughness_scale, opt.roughness_per, n_weights, n_profiles, seed)
                    if rk not in self.iri_cache:
                        self.iri_cache[rk] = _deck_iri(fr, opt)
                    row["iri_median"] = self.iri_cache[rk]
            row["lift_off"] = float(np.mean(lifts))
        except (ValueError, ArithmeticError) as exc:   # an infeasible truck or option
            row["error"] = f"{type(exc).__name__}: {exc}".replace("\n", " ")[:300]
        row["distance"] = float(np.sqrt(np.mean(
            [p.distance(values[p.name]) ** 2 for p in self.parameters])))
        row["seconds"] = time.perf_counter() - t0
        return row


def _append_row(path: Path, row: dict):
    """One JSON line per evaluation: a row present in the file is whole."""
    with open(path, "a", encoding="utf-8") as fh:
        fh.write(json.dumps(row, default=_plain) + "\n")
        fh.flush()
        os.fsync(fh.fileno())


def _read_rows(path: Path) -> dict:
    cache = {}
    if not path.exists():
        return cache
    with open(path, encoding="utf-8") as fh:
        for line in fh:
            if not line.endswith("\n"):
                break                   # a cut-off last line: run that candidate again
            try:
                row = json.loads(line)
            except json.JSONDecodeError:
                continue
            cache[row["key"]] = row
    return cache


# ---------------------------------------------------------------------------------------------
# The result
# ---------------------------------------------------------------------------------------------
@dataclass(eq=False)
class CalibrationResult:
    """The outcome of :func:`calibrate`.

    Attributes
    ----------
    best : dict
        The best set: parameter name -> value (SI).
    residuals : pandas.DataFrame
        One row per target statistic: ``truck, statistic, target, fitted, residual, se``
        (``se``: the fitted value's sampling SE, clustered by weight, at the final size, in
        quadrature with the target's own SE), ``tolerance`` and ``within``.
    reached : bool
        Every ``|residual| <= tolerance``.
    sensitivity : pandas.DataFrame
        One row per parameter: ``effect_<truck>_<stat>`` (change of the statistic over the
        full range, from a regression over the screen; for a category the largest difference
        between its choices), ``effect_log_objective``, and from the local Jacobian at the
        best point ``local_se`` (Gauss-Newton SE of the parameter [its unit]),
        ``local_se_normalised`` (the same over the range; infinite when the target has fewer
        statistics than there are continuous parameters), ``identifiable``
        (``local_se_normalised < 0.25``), ``leverage`` (the norm of the parameter's Jacobian
        column: how many SEs the statistics move over the full range) and ``conditional_se``
        (its SE were all the others known [its unit]).
    jacobian : pandas.DataFrame
        d(statistic / its scale) / d(normalised parameter) at the best point.
    singular_values : numpy.ndarray
        Of ``jacobian``; a small one means a combination of parameters the target cannot see.
    front : pandas.DataFrame
        Pareto-optimal candidates of fit (``objective``) against plausibility (``lift_off``,
        ``iri_median`` [m/km], ``distance``), all minimised.
    evaluations : pandas.DataFrame
        Every candidate evaluated (search and final).
    parameters : list of Parameter
    target : pandas.DataFrame
    settings : dict
        The arguments of the run.
    meta : dict
        Free provenance (e.g. command, commit), saved with the result.
    """

    best: dict
    residuals: pd.DataFrame
    reached: bool
    sensitivity: pd.DataFrame
    jacobian: pd.DataFrame
    singular_values: np.ndarray
    front: pd.DataFrame
    evaluations: pd.DataFrame
    parameters: list
    target: pd.DataFrame
    settings: dict
    meta: dict = field(default_factory=dict)

    def to_frame(self) -> pd.DataFrame:
        """Every evaluated candidate, one row each (a copy)."""
        return self.evaluations.copy()

    def extremes_match(self, statistic: str = "mean") -> bool:
        """Whether the fitted statistic is highest and lowest for the same trucks as the target.

        Parameters
        ----------
        statistic : str
            Which statistic, e.g. "mean".
        """
        r = self.residuals[self.residuals["statistic"] == statistic]
        if len(r) < 2:
            return True
        return (r.loc[r["target"].idxmax(), "truck"] == r.loc[r["fitted"].idxmax(), "truck"]
                and r.loc[r["target"].idxmin(), "truck"] == r.loc[r["fitted"].idxmin(), "truck"])

    def summary(self) -> str:
        """A few lines: reached or not, the best set and the residuals."""
        lines = [f"reached: {self.reached} (extremes of the mean match: "
                 f"{self.extremes_match()})", "best set:"]
        by = {p.name: p for p in self.parameters}
        for k, v in self.best.items():
            u = by[k].unit if k in by else ""
            lines.append(f"  {k} = {v:.6g} {u}" if isinstance(v, float) else f"  {k} = {v!r}")
        lines.append(self.residuals.to_string(index=False, float_format=lambda x: f"{x:.4f}"))
        return "\n".join(lines)

    def save(self, path) -> Path:
        """Write to a JSON file (everything, including every evaluation).

        Parameters
        ----------
        path : str or pathlib.Path
            Destination ``.json`` file.

        Returns
        -------
        pathlib.Path
        """
        path = Path(path)
        if path.suffix.lower() != ".json":
            raise ValueError(f"path: {str(path)!r} must end in .json")
        doc = {"format": _FORMAT, "best": {k: _plain(v) for k, v in self.best.items()},
               "reached": bool(self.reached),
               "residuals": self.residuals.to_dict("records"),
               "sensitivity": self.sensitivity.reset_index().to_dict("records"),
               "jacobian": self.jacobian.reset_index().to_dict("records"),
               "singular_values": [float(x) for x in self.singular_values],
               "front": self.front.to_dict("records"),
               "evaluations": self.evaluations.to_dict("records"),
               "parameters": [p.to_dict() for p in self.parameters],
               "target": self.target.reset_index().to_dict("records"),
               "settings": self.settings, "meta": self.meta}
        tmp = path.with_name(f".{path.name}.{os.getpid()}.tmp")
        try:
            with open(tmp, "w", encoding="utf-8") as fh:
                json.dump(doc, fh, default=_json_default, allow_nan=True)
            os.replace(tmp, path)
        except OSError as exc:
            raise OSError(f"cannot write {path}: {exc.strerror or exc}") from None
        finally:
            if tmp.exists():
                tmp.unlink()
        return path

    @classmethod
    def load(cls, path) -> "CalibrationResult":
        """Read a result written by :meth:`save`.

        Parameters
        ----------
        path : str or pathlib.Path
            A ``.json`` file written by :meth:`save`.

        Returns
        -------
        CalibrationResult
        """
        path = Path(path)
        try:
            with open(path, encoding="utf-8") as fh:
                doc = json.load(fh)
        except FileNotFoundError:
            raise FileNotFoundError(f"{path}: no such file") from None
        except (json.JSONDecodeError, UnicodeDecodeError) as exc:
            raise ValueError(f"{path} is not a calibration result ({exc})") from None
        if not isinstance(doc, dict) or doc.get("format") != _FORMAT:
            raise ValueError(f"{path} is not a dlfkit calibration result (format "
                             f"{_FORMAT!r})")
        params = [Parameter.from_dict(d) for d in doc["parameters"]]
        by = {p.name: p for p in params}
        best = {k: tuple(v) if isinstance(v, list) else v for k, v in doc["best"].items()}
        sens = pd.DataFrame(doc["sensitivity"])
        jac = pd.DataFrame(doc["jacobian"])
        return cls(best=best, residuals=pd.DataFrame(doc["residuals"]),
                   reached=bool(doc["reached"]),
                   sensitivity=sens.set_index("parameter") if len(sens) else sens,
                   jacobian=jac.set_index("statistic") if len(jac) else jac,
                   singular_values=np.array(doc["singular_values"], float),
                   front=pd.DataFrame(doc["front"]),
                   evaluations=pd.DataFrame(doc["evaluations"]), parameters=list(by.values()),
                   target=pd.DataFrame(doc["target"]).set_index("truck"),
                   settings=doc["settings"], meta=doc.get("meta", {}))

    def figure(self, width: int = 520, height: int = 360):
        """Bokeh view: the Pareto front (fit against lift-off) and the residual bars.

        Parameters
        ----------
        width, height : int
            Size of each of the two panels [px].

        Returns
        -------
        bokeh.models.Row
        """
        from bokeh.layouts import row
        from bokeh.models import ColumnDataSource, HoverTool, Legend, Whisker
        from bokeh.plotting import figure as bk_figure
        try:
            from .ui.plotting import PALETTE
        except ImportError:       # pragma: no cover - plotting helpers absent
            PALETTE = ("#1f77b4", "#ff7f0e", "#2ca02c", "#d62728")
        ev = self.evaluations
        ok = ev[np.isfinite(ev["objective"].astype(float))] if len(ev) else ev
        f1 = bk_figure(width=width + 140, height=height, title="fit against plausibility",
                       x_axis_label="lift-off fraction [-]",
                       y_axis_label="objective (sum of squared residuals / SE) [-]",
                       y_axis_type="log", tools="pan,box_zoom,wheel_zoom,reset,save")
        items = []
        for (label, data, color, size) in (
                ("all candidates", ok[ok["stage"] != "final"], "#bbbbbb", 5),
                ("Pareto front", self.front[self.front["stage"] != "final"]
                 if len(self.front) else self.front, PALETTE[0], 8),
                ("final (large sample)", ok[ok["stage"] == "final"], PALETTE[3], 11)):
            if not len(data):
                continue
            src = ColumnDataSource({"x": data["lift_off"].astype(float),
                                    "y": np.maximum(data["objective"].astype(float), 1e-3),
                                    "iri": data["iri_median"].astype(float),
                                    "distance": data["distance"].astype(float),
                                    "stage": data["stage"].astype(str)}, name=label)
            r = f1.scatter("x", "y", source=src, color=color, size=size, alpha=0.8)
            items.append((label, [r]))
        f1.add_tools(HoverTool(tooltips=[("lift-off", "@x{0.00}"), ("objective", "@y{0.0}"),
                                         ("deck IRI [m/km]", "@iri{0.0}"),
                                         ("distance", "@distance{0.00}"), ("stage", "@stage")]))
        f1.add_layout(Legend(items=items, location="top_left"), "right")
        res = self.residuals
        labels = [f"{t} {s}" for t, s in zip(res["truck"], res["statistic"])]
        src = ColumnDataSource({"label": labels, "residual": res["residual"],
                                "lower": res["residual"] - 2 * res["se"],
                                "upper": res["residual"] + 2 * res["se"],
                                "tol": res["tolerance"],
                                "color": [PALETTE[2] if w else PALETTE[3]
                                          for w in res["within"]]}, name="residuals")
        f2 = bk_figure(x_range=labels, width=width, height=height,
                       title=f"residuals of the best set ± 2 SE (reached: {self.reached})",
                       y_axis_label="fitted − target [-]", tools="save")
        f2.vbar(x="label", top="residual", width=0.6, source=src, color="color")
        f2.add_layout(Whisker(source=src, base="label", lower="lower", upper="upper"))
        tol = float(np.nanmax(res["tolerance"])) if len(res) else 0.0
        f2.line(x=labels, y=[tol] * len(labels), line_dash="dashed", color="black")
        f2.line(x=labels, y=[-tol] * len(labels), line_dash="dashed", color="black")
        f2.xaxis.major_label_orientation = 0.8
        return row(f1, f2)


def _json_default(o):
    if isinstance(o, (np.floating, np.integer, np.bool_)):
        return o.item()
    if isinstance(o, np.ndarray):
        return o.tolist()
    if isinstance(o, tuple):
        return list(o)
    raise TypeError(f"cannot write {type(o).__name__} to JSON")


# ---------------------------------------------------------------------------------------------
# calibrate
# ---------------------------------------------------------------------------------------------
class _Exhausted(Exception):
    pass


def _pareto(df: pd.DataFrame, cols) -> np.ndarray:
    """Mask of the non-dominated rows (every column minimised)."""
    x = df[cols].to_numpy(float)
    keep = np.ones(len(x), bool)
    for i in range(len(x)):
        if not keep[i]:
            continue
        dom = np.all(x <= x[i], axis=1) & np.any(x < x[i], axis=1)
        if dom.any():
            keep[i] = False
    return keep


def _sobol(d: int, n: int, seed) -> np.ndarray:
    from scipy.stats import qmc
    if d == 0:
        return np.zeros((min(n, 1), 0))
    m = max(0, math.ceil(math.log2(max(n, 1))))
    return qmc.Sobol(d, scramble=True, seed=np.random.default_rng(seed)).random_base2(m)[:n]


def calibrate(target, parameters, *, budget: int = 100, seed: int = 0, trucks=None,
              n_weights: int = 30, n_profiles: int = 5, final_weights: int = 150,
              final_profiles: int = 20, final_top: int = 3, final_seed: int | None = None,
              screen_fraction: float = 0.6, n_starts: int = 2, refine_dims: int = 6,
              jacobian: bool = True, weights=None, tolerance: float | None = None,
              options: SpectrumOptions | None = None, bridge=None, out=None,
              resume: bool = False, progress: bool | None = None) -> CalibrationResult:
    """Calibrate open assumptions to a target table of DLF statistics per truck type.

    Parameters
    ----------
    target : pandas.DataFrame or str or pathlib.Path
        Statistics per truck (:func:`read_target`), e.g. Table 5 (``load_table("dlf")``).
    parameters : sequence of Parameter or str
        The open assumptions with their plausible ranges; names are looked up in
        :data:`TABLE5_PARAMETERS`.
    budget : int
        Spectrum runs of the search [-] (one run = every target truck at ``n_weights`` x
        ``n_profiles``): nominal + screen + refinement + Jacobian. The final runs are extra.
    seed : int
        Seed of the search [-]: the random numbers of every search run (common to all
        candidates) and the scrambling of the Sobol points.
    trucks : sequence of str, optional
        Trucks to run; default the target's.
    n_weights, n_profiles : int
        Sample of a search run per truck [-]. Default 30 x 5.
    final_weights, final_profiles : int
        Sample of the final runs per truck [-]. Default 150 x 20.
    final_top : int
        Distinct best candidates re-run at the final size [-]; 0 skips the final.
    final_seed : int, optional
        Seed of the final runs [-], default ``seed + 1_000_003``; must differ from ``seed``.
    screen_fraction : float
        Share of the budget for the nominal run and the QMC screen [-], in (0, 1].
    n_starts : int
        Refinements, each from the best screened point of a different category cell [-].
    refine_dims : int
        Refine at most this many continuous parameters, those with the largest screened effect
        on the objective [-].
    jacobian : bool
        Compute the local Jacobian at the best point (costs one run per continuous parameter).
    weights : dict, optional
        ``"<truck>_<stat>"`` -> weight in the objective [-] (default 1 each).
    tolerance : float, optional
        A statistic is matched when ``|residual| <= tolerance`` [-]; default 2 SE of each.
    options : SpectrumOptions, optional
        Values of everything not calibrated; default ``SpectrumOptions()``.
    bridge : BeamBridge, optional
        Default :meth:`Bridge.paper_example`.
    out : str or pathlib.Path, optional
        Folder: every evaluation is appended to ``evaluations.jsonl`` as it finishes and the
        result written to ``result.json``.
    resume : bool
        Continue the run of ``out`` (same arguments, so the same points): evaluated candidates
        are read back, not run again.
    progress : bool, optional
        Progress bar (tqdm); None shows one outside pytest.

    Returns
    -------
    CalibrationResult
    """
    from . import _validate as V
    t = read_target(target)
    items = _target_items(t)
    if isinstance(parameters, (str, Parameter)):
        parameters = [parameters]
    params = []
    for p in parameters:
        if isinstance(p, str):
            p = table5_parameters([p])[0]
        if not isinstance(p, Parameter):
            raise TypeError(f"parameters must be Parameter objects or names, got {p!r}")
        params.append(p)
    if not params:
        raise ValueError("parameters: give at least one parameter")
    names = [p.name for p in params]
    if len(set(names)) != len(names):
        raise ValueError(f"parameters: each parameter once, got {names}")
    budget = V.integer("budget", budget, 1)
    seed = V.integer("seed", seed, 0)
    n_weights = V.integer("n_weights", n_weights, 2)
    n_profiles = V.integer("n_profiles", n_profiles, 1)
    final_weights = V.integer("final_weights", final_weights, 2)
    final_profiles = V.integer("final_profiles", final_profiles, 1)
    final_top = V.integer("final_top", final_top, 0)
    n_starts = V.integer("n_starts", n_starts, 0)
    refine_dims = V.integer("refine_dims", refine_dims, 1)
    final_seed = seed + 1_000_003 if final_seed is None else V.integer("final_seed",
                                                                          final_seed, 0)
    if final_top and final_seed == seed:
        raise ValueError("final_seed must differ from seed (the final check uses random "
                         "numbers not used in the search)")
    screen_fraction = V.in_range("screen_fraction", screen_fraction, 0.0, 1.0, lo_open=True)
    jacobian = V.flag("jacobian", jacobian)
    resume = V.flag("resume", resume)
    if tolerance is not None:
        tolerance = V.positive("tolerance", tolerance)
    trucks = list(t.index) if trucks is None else list(trucks)
    for tr in trucks:
        if tr not in PAPER_TRUCKS:
            raise ValueError(f"trucks must be among {PAPER_TRUCKS}, got {tr!r}")
    missing = [tr for tr in t.index if tr not in trucks]
    if missing:
        raise ValueError(f"trucks: the target has {missing}, which would not be run")
    labels = [f"{tr}_{s}" for tr, s, _, _ in items]
    w = np.ones(len(items))
    if weights is not None:
        bad = [k for k in weights if k not in labels]
        if bad:
            raise ValueError(f"weights: {bad} are not target statistics ({labels})")
        w = np.array([float(weights.get(k, 1.0)) for k in labels])
        if (w < 0).any() or not np.isfinite(w).all():
            raise ValueError("weights must be finite and >= 0")
    options = options or SpectrumOptions()
    if not isinstance(options, SpectrumOptions):
        raise TypeError("options must be a SpectrumOptions")
    bridge = bridge or Bridge.paper_example()
    nominal = {p.name: p.nominal for p in params}
    _apply(nominal, params, options, bridge)           # bad nominal values fail here
    settings = {"parameters": [p.to_dict() for p in params], "budget": budget, "seed": seed,
                "trucks": trucks, "n_weights": n_weights, "n_profiles": n_profiles,
                "final_weights": final_weights, "final_profiles": final_profiles,
                "final_top": final_top, "final_seed": final_seed,
                "screen_fraction": screen_fraction, "n_starts": n_starts,
                "refine_dims": refine_dims, "jacobian": jacobian,
                "weights": dict(zip(labels, w.tolist())), "tolerance": tolerance,
                "target": t.reset_index().to_dict("records"), "options": options.to_dict(),
                "bridge": repr(bridge)}
    settings = json.loads(json.dumps(settings, default=_json_default))

    out_file, cache = None, {}
    if out is not None:
        out = Path(out)
        if out.exists() and not out.is_dir():
            raise ValueError(f"out: {out} is not a folder")
        out.mkdir(parents=True, exist_ok=True)
        run_json, out_file = out / "run.json", out / "evaluations.jsonl"
        if run_json.exists() or out_file.exists():
            if not resume:
                raise ValueError(f"out: {out} holds a calibration already; resume it "
                                 f"(resume=True, --resume) or give another folder")
            old = json.loads(run_json.read_text()) if run_json.exists() else None
            if old is not None and old != settings:
                raise ValueError(f"out: {out} holds a calibration with other arguments; "
                                 f"resume with the same arguments or give another folder")
            cache = _read_rows(out_file)
        run_json.write_text(json.dumps(settings, indent=1))
    elif resume:
        raise ValueError("resume=True needs out= (the folder of the run to continue)")

    ev = _Evaluator(params, items, trucks, options, bridge, out_file, cache)
    ev.weights = w
    cont = [p for p in params if p.kind == "continuous"]
    cats = [p for p in params if p.kind == "categorical"]
    cells = list(itertools.product(*[p.choices for p in cats])) or [()]
    n_jac = len(cont) if jacobian else 0
    n_screen = max(1, int(round(screen_fraction * budget)))
    n_screen = min(n_screen, budget)
    per_cell = max(1, (n_screen - 1) // len(cells))
    if progress is None:
        progress = "PYTEST_CURRENT_TEST" not in os.environ
    if progress:
        from tqdm.auto import tqdm
        ev.bar = tqdm(total=budget + final_top, unit="run", desc="calibrate")
    rows = []          # search rows in order: (values, row)
    used = [0]

    def run(values, stage):
        if used[0] >= budget:
            raise _Exhausted
        used[0] += 1
        row = ev(values, n_weights, n_profiles, seed, stage)
        rows.append((values, row))
        return row

    def values_of(cell, u):
        v = {p.name: p.value(x) for p, x in zip(cont, u)}
        v.update({p.name: c for p, c in zip(cats, cell)})
        return {n: v[n] for n in names}

    try:
        try:
            base = run(nominal, "nominal")
            if base.get("error"):
                raise ValueError(f"the nominal set fails: {base['error']}")
            scale = []
            for tr, s, _, tse in items:
                se = float(base[f"{tr}_{s}_se"])
                scale.append(math.hypot(se if np.isfinite(se) else 0.0, tse))
            scale = np.array(scale)
            floor = 1e-3
            ev.scale = np.maximum(scale, floor)
            # Screen: Sobol points per cell, interleaved across the cells.
            designs = [_sobol(len(cont), per_cell,
                              np.random.SeedSequence(seed, spawn_key=(_KEY_SCREEN, k)))
                       for k in range(len(cells))]
            for i in range(max(len(d) for d in designs)):
                for k, cell in enumerate(cells):
                    if i < len(designs[k]) and used[0] < n_screen:
                        run(values_of(cell, designs[k][i]), "screen")
            screen_rows = list(rows)
            sens, order = _screen_sensitivity(screen_rows, params, ev, items)
            # Refinement: Nelder-Mead from the best point of the best cells.
            if cont and n_starts:
                from scipy.optimize import minimize
                ranked = sorted(rows, key=lambda r: ev.objective(r[1]))
                starts, seen = [], set()
                for values, row in ranked:
                    cell = tuple(_plain(values[p.name]) for p in cats)
                    if repr(cell) in seen or not np.isfinite(ev.objective(row)):
                        continue
                    seen.add(repr(cell))
                    starts.append(values)
                    if len(starts) == n_starts:
                        break
                dims = [j for j in order if params[j].kind == "continuous"][:refine_dims]
                cont_idx = [names.index(p.name) for p in cont]
                dims_c = [cont_idx.index(j) for j in dims]
                left = budget - used[0] - n_jac
                for s_i, start in enumerate(starts):
                    n_fev = (left // max(1, len(starts) - s_i))
                    if n_fev < len(dims_c) + 2:
                        continue
                    left -= n_fev
                    cell = tuple(start[p.name] for p in cats)
                    u0 = np.array([p.unit_coordinate(start[p.name]) for p in cont])

                    def f(x, u0=u0, cell=cell):
                        u = u0.copy()
                        u[dims_c] = np.clip(x, 0.0, 1.0)
                        return ev.objective(run(values_of(cell, u), "refine"))

                    x0 = u0[dims_c]
                    simplex = [x0]
                    for k in range(len(dims_c)):
                        x = x0.copy()
                        x[k] = x[k] + 0.15 if x[k] + 0.15 <= 1.0 else x[k] - 0.15
                        simplex.append(x)
                    cap = used[0] + n_fev
                    try:
                        with warnings.catch_warnings():
                            warnings.simplefilter("ignore")
                            minimize(lambda x: f(x) if used[0] < cap else _stop(),
                                     x0, method="Nelder-Mead",
                                     bounds=[(0.0, 1.0)] * len(dims_c),
                                     options={"initial_simplex": np.array(simplex),
                                              "maxfev": n_fev, "xatol": 0.01, "fatol": 0.05})
                    except _Exhausted:
                        pass
        except _Exhausted:
            screen_rows = [r for r in rows if r[1]["stage"] in ("nominal", "screen")]
            sens, order = _screen_sensitivity(screen_rows, params, ev, items)
        ranked = sorted(rows, key=lambda r: ev.objective(r[1]))
        best_values, best_row = ranked[0]
        # Local Jacobian at the best point (normalised continuous coordinates).
        jac, sv, local = _jacobian(best_values, best_row, cont, params, ev, items, run,
                                   n_jac and used[0] + n_jac <= budget)
        # Final: the best distinct candidates at a larger, independent sample.
        # Distinct: each at least FINAL_SPACING (RMS normalised distance) from those chosen,
        # so the final compares different sets, not one optimum's neighbours.
        finals, chosen = [], []
        for values, row in ranked:
            if len(finals) >= final_top or not np.isfinite(ev.objective(row)):
                break
            if any(_spacing(params, values, c) < FINAL_SPACING for c in chosen):
                continue
            chosen.append(values)
            frow = ev(values, final_weights, final_profiles, final_seed, "final")
            finals.append((values, frow))
    except KeyboardInterrupt:
        kept = f"{len(ev.cache)} evaluations are kept in {out_file}" if out_file else \
            "nothing was kept (give out=DIR, or --out, to keep evaluations and resume)"
        raise KeyboardInterrupt(f"interrupted: {kept}; finish with the same call and "
                                f"resume=True (--resume)") from None
    finally:
        if ev.bar is not None:
            ev.bar.close()

    if finals:
        best_values, best_row = min(finals, key=lambda r: ev.objective(r[1]))
    res = []
    for (tr, s, v, tse), lab in zip(items, labels):
        fitted = best_row.get(f"{tr}_{s}", np.nan)
        se = math.hypot(best_row.get(f"{tr}_{s}_se", np.nan), tse)
        tol = tolerance if tolerance is not None else 2.0 * se
        res.append({"truck": tr, "statistic": s, "target": v, "fitted": fitted,
                    "residual": fitted - v, "se": se, "tolerance": tol,
                    "within": bool(abs(fitted - v) <= tol)})
    residuals = pd.DataFrame(res)
    reached = bool(len(residuals) and residuals["within"].all() and not best_row.get("error"))

    evals = pd.DataFrame([r for _, r in rows] + [r for _, r in finals])
    evals = evals.drop_duplicates("key", keep="first").reset_index(drop=True)
    evals["objective"] = [ev.objective(r) for r in evals.to_dict("records")]
    ok = evals[np.isfinite(evals["objective"])]
    search = ok[ok["stage"] != "final"]
    crit = ["objective", "lift_off", "iri_median", "distance"]
    front = search[_pareto(search, crit)] if len(search) else search
    front = pd.concat([front, ok[ok["stage"] == "final"]]).sort_values("objective")
    sens = sens.join(local, how="left") if len(local) else sens
    result = CalibrationResult(best=dict(best_values), residuals=residuals, reached=reached,
                               sensitivity=sens, jacobian=jac, singular_values=sv,
                               front=front.reset_index(drop=True), evaluations=evals,
                               parameters=params, target=t, settings=settings)
    if out is not None:
        result.save(out / "result.json")
    return result


def _spacing(params, a: dict, b: dict) -> float:
    """RMS normalised distance between two sets (a category counts 0 or 1)."""
    d = []
    for p in params:
        if p.kind == "categorical":
            d.append(0.0 if _same(a[p.name], b[p.name]) else 1.0)
        else:
            d.append(p.unit_coordinate(a[p.name]) - p.unit_coordinate(b[p.name]))
    return float(np.sqrt(np.mean(np.square(d))))


def _stop():
    raise _Exhausted


def _features(rows, params):
    """Normalised design matrix of some candidates: u per continuous, one-hot per category."""
    cols, X = [], []
    for p in params:
        vals = [v[p.name] for v, _ in rows]
        if p.kind == "continuous":
            cols.append((p.name, None))
            X.append([p.unit_coordinate(x) for x in vals])
        else:
            for c in p.choices[1:]:
                cols.append((p.name, c))
                X.append([1.0 if _same(x, c) else 0.0 for x in vals])
    return cols, np.array(X, float).T if X else np.zeros((len(rows), 0))


def _screen_sensitivity(rows, params, ev, items):
    """Regression effect sizes over the screen; the parameter order by objective effect."""
    rows = [r for r in rows if not r[1].get("error")]
    stats = [f"{tr}_{s}" for tr, s, _, _ in items]
    index = [p.name for p in params]
    sens = pd.DataFrame(index=pd.Index(index, name="parameter"))
    sens["kind"] = [p.kind for p in params]
    cols, X = _features(rows, params)
    ys = {f"effect_{s}": np.array([r[s] for _, r in rows], float) for s in stats}
    obj = np.array([ev.objective(r) for _, r in rows])
    ys["effect_log_objective"] = np.log(np.maximum(obj, 1e-6))
    if len(rows) < X.shape[1] + 2:
        for k in ys:
            sens[k] = np.nan
        return sens, list(range(len(params)))
    A = np.column_stack([np.ones(len(rows)), X])
    for k, y in ys.items():
        coef = np.linalg.lstsq(A, y, rcond=None)[0][1:]
        eff = {}
        for (name, c), b in zip(cols, coef):
            eff.setdefault(name, [0.0] if c is not None else [])
            eff[name].append(b)
        sens[k] = [(eff[n][0] if p.kind == "continuous" else
                    max(eff[n]) - min(eff[n])) if n in eff else 0.0
                   for n, p in zip(index, params)]
    order = list(np.argsort(-np.abs(sens["effect_log_objective"].to_numpy())))
    return sens, [int(j) for j in order]


def _jacobian(best_values, best_row, cont, params, ev, items, run, do):
    """Finite-difference Jacobian of statistics/scale at the best point; SE of the parameters."""
    stats = [f"{tr}_{s}" for tr, s, _, _ in items]
    empty = (pd.DataFrame(index=pd.Index(stats, name="statistic")), np.array([]),
             pd.DataFrame())
    if not do or not cont or best_row.get("error"):
        return empty
    y0 = np.array([best_row[s] for s in stats], float)
    J = np.zeros((len(stats), len(cont)))
    for j, p in enumerate(cont):
        u = p.unit_coordinate(best_values[p.name])
        h = 0.1 if u + 0.1 <= 1.0 else -0.1
        v = dict(best_values)
        v[p.name] = p.value(u + h)
        try:
            row = run(v, "jacobian")
        except _Exhausted:
            return empty
        if row.get("error"):
            J[:, j] = np.nan
            continue
        J[:, j] = (np.array([row[s] for s in stats], float) - y0) / h
    Js = J / ev.scale[:, None] * np.sqrt(ev.weights)[:, None]
    jac = pd.DataFrame(Js, index=pd.Index(stats, name="statistic"),
                       columns=[p.name for p in cont])
    Jf = np.nan_to_num(Js)
    sv = np.linalg.svd(Jf, compute_uv=False)
    # Gauss-Newton covariance V S^-2 V^T; a direction the statistics do not see (a tiny
    # singular value) gives the parameters along it a huge SE, not the zero of a pseudo-inverse.
    _, s, vt = np.linalg.svd(Jf, full_matrices=False)
    s = np.maximum(s, 1e-6 * max(float(s.max()), 1e-12))
    se_u = np.sqrt(((vt.T / s) ** 2).sum(axis=1))
    if Jf.shape[0] < Jf.shape[1]:
        se_u[:] = np.inf           # fewer statistics than parameters: not all identifiable
    local = pd.DataFrame(index=pd.Index([p.name for p in cont], name="parameter"))
    local["local_se_normalised"] = se_u
    se_val = []
    for p, s in zip(cont, se_u):
        if p.log:
            se_val.append(float(best_values[p.name]) * math.log(p.hi / p.lo) * s)
        else:
            se_val.append((p.hi - p.lo) * s)
    local["local_se"] = se_val
    local["identifiable"] = local["local_se_normalised"] < 0.25
    # With the others held: leverage ||J_j|| and the SE 1/||J_j|| of this parameter alone.
    lev = np.linalg.norm(Jf, axis=0)
    local["leverage"] = lev
    cond = np.where(lev > 0, 1.0 / np.maximum(lev, 1e-12), np.inf)
    local["conditional_se"] = [
        float(best_values[p.name]) * math.log(p.hi / p.lo) * c if p.log else (p.hi - p.lo) * c
        for p, c in zip(cont, cond)]
    return jac, sv, local
