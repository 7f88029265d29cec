"""DLF spectra by Monte Carlo (Hwang & Nowak 1989, Fig 6, Figs 8-9, Table 5).

For one truck type, ``n_weights`` gross weights are drawn from Table 2 (normal, truncated at the
table's minimum and maximum, by rejection) and for each weight ``n_profiles`` road profiles are
generated from Table 4's spectrum: ``a`` exponential with mean 0.0098 cm^2/(c/m) truncated to
[0, 0.06], ``n`` normal (1.92, 0.283) truncated to [1.3, 2.5]. Whether ``a`` and ``n`` are drawn
once per weight (default: Fig 6 draws "total weight, roughness coefficient and index" in one
step, and the text says infinitely many profiles share one spectrum) or once per profile is the
option ``roughness_per`` [A].

Reproducibility: every random number comes from ``numpy.random.SeedSequence(seed, spawn_key=...)``
with a key naming what it is for (weights, roughness, the profile of crossing ``(i, j)``), so a
result depends only on the seed and the options - never on the batch size or the executor that
ran it. Crossings are run in batches through :func:`dlfkit.simulate` (compiled and threaded);
``executor=`` takes any :class:`concurrent.futures.Executor` (a process pool, or a Dask cluster
through ``client.get_executor()``) to spread the batches.
"""

from __future__ import annotations

import dataclasses
import json
import os
from concurrent.futures import Executor
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np
import pandas as pd
from scipy import stats

from . import _validate as V
from .bridges import Bridge
from .data import load_table
from .vehicles.paper_trucks import PAPER_TRUCKS, TruckAssumptions, paper_truck
from .road import RoadProfile, coefficient_per_cycle
from .simulation import DEFAULT_APPROACH_LENGTH, DEFAULT_DT, required_profile_range, simulate
from .units import CM2_PER_CYCLE_PER_M, KIP, MPH

__all__ = [
    "dlf_spectrum", "SpectrumResult", "traffic_mix", "mixture_summary", "table5",
    "sample_gross_weights", "sample_roughness", "probability_paper", "DEFAULT_SPEED",
    "SpectrumOptions",
]

#: Default vehicle speed [m/s]: 55 mph, highway traffic [A] (the paper gives none).
DEFAULT_SPEED = 55.0 * MPH
#: Seed-sequence keys of the independent random streams.
_KEY_WEIGHTS, _KEY_ROUGHNESS, _KEY_PROFILE = 0, 1, 2
_TRUCK_KEY = {name: k for k, name in enumerate(PAPER_TRUCKS)}


# ---------------------------------------------------------------------------------------------
# Sampling
# ---------------------------------------------------------------------------------------------
def _truncated(draw, lo, hi, n, rng):
    """Rejection sampling: keep draws inside [lo, hi] until n are kept (order preserved)."""
    out = np.empty(0)
    while out.size < n:
        x = draw(rng, max(16, 2 * (n - out.size)))
        out = np.concatenate([out, x[(x >= lo) & (x <= hi)]])
    return out[:n]


def sample_gross_weights(truck: str, n: int, rng) -> np.ndarray:
    """Gross weights from Table 2: normal truncated at the table's min and max [N].

    Parameters
    ----------
    truck : {"S2", "S3", "T4", "T5"}
        Truck type.
    n : int
        Number of weights.
    rng : numpy.random.Generator or seed
        Randomness.
    """
    if truck not in PAPER_TRUCKS:
        raise ValueError(f"truck must be one of {PAPER_TRUCKS}, got {truck!r}")
    row = load_table("gross_weight").loc[truck]
    rng = np.random.default_rng(rng)
    kips = _truncated(lambda g, k: g.normal(row.mean_kips, row.sd_kips, k), row.min_kips,
                      row.max_kips, n, rng)
    return kips * KIP


def sample_roughness(n: int, rng) -> tuple[np.ndarray, np.ndarray]:
    """Roughness coefficient and index from Table 4 (truncated exponential and normal).

    Parameters
    ----------
    n : int
        Number of (a, n) pairs.
    rng : numpy.random.Generator or seed
        Randomness.

    Returns
    -------
    a : numpy.ndarray
        PSD coefficient [m^3] (= Table 4's cm^2/(c/m) times 1e-4).
    index : numpy.ndarray
        PSD exponent [-].
    """
    t4 = load_table("roughness")
    rng = np.random.default_rng(rng)
    ra, rn = t4.loc["a"], t4.loc["n"]
    # a and n from their own child streams, so that changing one distribution leaves the other.
    ga, gn = (np.random.default_rng(s) for s in np.random.SeedSequence(
        rng.integers(2**63)).spawn(2))
    a = _truncated(lambda g, k: g.exponential(ra["mean"], k), ra["min"], ra["max"], n, ga)
    idx = _truncated(lambda g, k: g.normal(rn["mean"], rn["sd"], k), rn["min"], rn["max"], n, gn)
    return a * CM2_PER_CYCLE_PER_M, idx


def probability_paper(values) -> pd.DataFrame:
    """Normal-probability-paper coordinates of a sample (Figs 8-9).

    Plotting positions ``p_i = (i - 0.5) / N`` (Hazen) for the sorted values and
    ``z_i = Phi^-1(p_i)``, the standard normal quantile: a normal sample plots on a straight line.

    Parameters
    ----------
    values : array_like
        The sample (e.g. DLFs) [-].
    """
    v = np.sort(V.finite_array("values", values, ndim=(1,)))
    if v.size == 0:
        raise ValueError("values must not be empty")
    p = (np.arange(1, v.size + 1) - 0.5) / v.size
    return pd.DataFrame({"dlf": v, "probability": p, "z": stats.norm.ppf(p)})


# ---------------------------------------------------------------------------------------------
# Options and the per-batch task
# ---------------------------------------------------------------------------------------------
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
    gamma_range: tuple = (0.05, 3.0)
    psd_frequency: str = "radians"
    roughness_scale: float = 1.0
    dx: float = 0.02
    approach_length: float = DEFAULT_APPROACH_LENGTH
    fade_in_length: float = 10.0
    dt: float = DEFAULT_DT
    lift_off: bool = True
    assumptions: TruckAssumptions = field(default_factory=TruckAssumptions)

    def __post_init__(self):
        V.positive("speed", self.speed, "m/s")
        if self.roughness_per not in ("weight", "profile"):
            raise ValueError(f"roughness_per must be 'weight' or 'profile', got "
                             f"{self.roughness_per!r}")
        if self.convention not in ("paper", "one-sided"):
            raise ValueError(f"convention must be 'paper' or 'one-sided', got {self.convention!r}")
        if self.psd_frequency not in ("cycles", "radians"):
            raise ValueError(f"psd_frequency must be 'cycles' or 'radians', got "
                             f"{self.psd_frequency!r}")
        V.nonnegative("roughness_scale", self.roughness_scale)
        V.nonnegative("approach_length", self.approach_length, "m")
        V.nonnegative("fade_in_length", self.fade_in_length, "m")
        object.__setattr__(self, "gamma_range", tuple(float(g) for g in self.gamma_range))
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


def _profile_seed(seed: int, i: int, j: int) -> int:
    """Integer seed of crossing (weight i, profile j): the same for every truck type (CRN)."""
    ss = np.random.SeedSequence(seed, spawn_key=(_KEY_PROFILE, i, j))
    return int(ss.generate_state(1, np.uint64)[0] >> np.uint64(1))


def _sample_profiles(part: pd.DataFrame, opt: SpectrumOptions, bridge: Bridge,
                     vehicle_length: float) -> RoadProfile:
    """The road profiles of some crossings, each from its own seed, faded in at the start."""
    lo, hi = required_profile_range(vehicle_length, bridge.span, opt.speed, opt.approach_length)
    # Each profile from its own seed: the draws do not depend on how crossings are batched.
    prof = RoadProfile.from_psd(part["a_m3"].to_numpy(), part["n"].to_numpy(), start=lo - 1.0,
                                end=hi + 1.0, dx=opt.dx, gamma_range=opt.gamma_range,
                                convention=opt.convention, method="fft", n_profiles=len(part),
                                seed=[int(s) for s in part["profile_seed"]])
    if prof.n_profiles == 1:
        prof = RoadProfile(prof.x, prof.as_batch())
    return prof.faded_in(opt.fade_in_length)


def _run_batch(task: dict) -> dict:
    """Run one batch of crossings; a top-level function of plain data, so it pickles."""
    import time
    opt: SpectrumOptions = task["options"]
    bridge: Bridge = task["bridge"]
    part: pd.DataFrame = task["part"]
    t0 = time.perf_counter()
    built = {}   # one truck per distinct weight: the profiles of a weight share it
    for w in part["gross_weight_n"].unique():
        built[w] = paper_truck(task["truck"], w, opt.assumptions)
    trucks = [built[w] for w in part["gross_weight_n"]]
    t1 = time.perf_counter()
    profiles = _sample_profiles(part, opt, bridge, task["vehicle_length"])
    t2 = time.perf_counter()
    res = simulate(trucks, bridge, opt.speed, profiles, approach_length=opt.approach_length,
                   dt=opt.dt, lift_off=opt.lift_off, history=False)
    t3 = time.perf_counter()
    return {"max_dynamic": res.max_dynamic, "max_static": res.max_static,
            "lift_off": np.isfinite(res.lift_off_time).any(axis=1),
            "timing": {"trucks": t1 - t0, "profiles": t2 - t1, "crossings": t3 - t2}}


# ---------------------------------------------------------------------------------------------
# The result
# ---------------------------------------------------------------------------------------------
@dataclass(frozen=True, eq=False)
class SpectrumResult:
    """A DLF spectrum: one row per crossing plus everything needed to reproduce it.

    Attributes
    ----------
    frame : pandas.DataFrame
        Columns ``truck, weight_index, profile_index, gross_weight_n, a_m3, n, profile_seed,
        max_dynamic_m, max_static_m, dlf, lift_off``.
    params : dict
        Truck, counts, seed, options, bridge and the dlfkit version (JSON-serializable).
    """

    frame: pd.DataFrame
    params: dict
    timing: dict = field(default_factory=dict, repr=False)

    def to_frame(self) -> pd.DataFrame:
        """One row per crossing, inputs and outputs (a copy)."""
        return self.frame.copy()

    @property
    def dlf(self) -> np.ndarray:
        """The DLF of every crossing [-]."""
        return self.frame["dlf"].to_numpy()

    def summary(self) -> pd.Series:
        """Count, mean, sd, min, 5/50/95 % percentiles, max of the DLF, and the lift-off fraction."""
        d = self.dlf
        return pd.Series({
            "count": d.size, "mean": d.mean(), "sd": d.std(ddof=1) if d.size > 1 else 0.0,
            "min": d.min(), "p05": np.percentile(d, 5), "p50": np.percentile(d, 50),
            "p95": np.percentile(d, 95), "max": d.max(),
            "lift_off_fraction": float(self.frame["lift_off"].mean())}, name=self.params["truck"])

    def probability_paper(self) -> pd.DataFrame:
        """Sorted DLFs with plotting positions and standard normal quantiles (Figs 8-9)."""
        return probability_paper(self.dlf)

    def save(self, path) -> Path:
        """Write to Parquet (``.parquet``) or CSV (any other suffix), parameters included.

        Parameters
        ----------
        path : str or pathlib.Path
            Destination file.
        """
        path = Path(path)
        meta = json.dumps(self.params)
        if path.suffix == ".parquet":
            import pyarrow as pa
            import pyarrow.parquet as pq
            table = pa.Table.from_pandas(self.frame, preserve_index=False)
            table = table.replace_schema_metadata({**(table.schema.metadata or {}),
                                                   b"dlfkit": meta.encode()})
            pq.write_table(table, path)
        else:
            with open(path, "w", newline="") as fh:
                fh.write(f"# dlfkit: {meta}\n")
                self.frame.to_csv(fh, index=False)
        return path

    @classmethod
    def load(cls, path) -> "SpectrumResult":
        """Read a result written by :meth:`save`.

        Parameters
        ----------
        path : str or pathlib.Path
            A ``.parquet`` or CSV file written by :meth:`save`.
        """
        path = Path(path)
        if path.suffix == ".parquet":
            import pyarrow.parquet as pq
            table = pq.read_table(path)
            params = json.loads(table.schema.metadata[b"dlfkit"].decode())
            frame = table.to_pandas()
        else:
            with open(path) as fh:
                first = fh.readline()
                if not first.startswith("# dlfkit: "):
                    raise ValueError(f"{path} is not a dlfkit spectrum file (no parameter line)")
                params = json.loads(first[len("# dlfkit: "):])
                frame = pd.read_csv(fh)
        frame["truck"] = frame["truck"].astype(str)
        return cls(frame, params)

    @property
    def options(self) -> SpectrumOptions:
        """The options the run used."""
        return SpectrumOptions.from_dict(self.params["options"])


# ---------------------------------------------------------------------------------------------
# The Monte Carlo run
# ---------------------------------------------------------------------------------------------
def _draws(truck, n_weights, n_profiles, seed, opt):
    ss = lambda *key: np.random.SeedSequence(seed, spawn_key=key)
    weights = sample_gross_weights(truck, n_weights,
                                   np.random.default_rng(ss(_KEY_WEIGHTS, _TRUCK_KEY[truck])))
    n_rough = n_weights if opt.roughness_per == "weight" else n_weights * n_profiles
    a, idx = sample_roughness(n_rough, np.random.default_rng(ss(_KEY_ROUGHNESS)))
    if opt.roughness_per == "weight":
        a, idx = np.repeat(a, n_profiles), np.repeat(idx, n_profiles)
    wi, pj = np.divmod(np.arange(n_weights * n_profiles), n_profiles)
    a_used = coefficient_per_cycle(a * opt.roughness_scale, idx, opt.psd_frequency)
    return pd.DataFrame({
        "truck": truck, "weight_index": wi, "profile_index": pj,
        "gross_weight_n": weights[wi], "a_m3": a_used, "n": idx,
        "profile_seed": [_profile_seed(seed, i, j) for i, j in zip(wi, pj)]})


def _progress(total, enabled):
    if enabled is None:
        enabled = "PYTEST_CURRENT_TEST" not in os.environ and total > 1
    if not enabled:
        return None
    from tqdm.auto import tqdm     # notebook-aware; comes with papermill
    return tqdm(total=total, unit="crossing", desc="DLF spectrum")


def dlf_spectrum(truck: str, n_weights: int = 50, n_profiles: int = 20, *,
                 bridge: Bridge | None = None, seed: int = 0, executor: Executor | None = None,
                 batch_size: int = 250, progress: bool | None = None,
                 options: SpectrumOptions | None = None, **option_overrides) -> SpectrumResult:
    """DLF spectrum of one truck type by Monte Carlo over weights and road profiles.

    Parameters
    ----------
    truck : {"S2", "S3", "T4", "T5"}
        Truck type.
    n_weights : int
        Gross weights drawn from Table 2 [-], >= 1. Default 50 [P].
    n_profiles : int
        Road profiles per weight [-], >= 1. Default 20 [P].
    bridge : Bridge, optional
        Default :meth:`Bridge.paper_example`.
    seed : int
        Root seed [-], >= 0. Same seed and options, same result, on any executor.
    executor : concurrent.futures.Executor, optional
        Where batches run. None runs them in this process, where each batch is already spread
        over all cores by the compiled kernel (on one machine this beats a process pool, which
        would pay the start-up of every worker). Give a ``ProcessPoolExecutor`` or a Dask
        ``client.get_executor()`` to spread batches over processes or machines.
    batch_size : int
        Crossings per batch [-], >= 1. Memory grows with it, results do not change.
    progress : bool, optional
        Show a progress bar; None shows one outside pytest for more than one crossing.
    options : SpectrumOptions, optional
        Speed, roughness reading, approach, truck assumptions, ...
    **option_overrides
        Fields of :class:`SpectrumOptions` to replace, e.g. ``speed=20.0``.

    Returns
    -------
    SpectrumResult
    """
    if truck not in PAPER_TRUCKS:
        raise ValueError(f"truck must be one of {PAPER_TRUCKS}, got {truck!r}")
    for name, val in (("n_weights", n_weights), ("n_profiles", n_profiles),
                      ("batch_size", batch_size)):
        if isinstance(val, bool) or not isinstance(val, (int, np.integer)) or val < 1:
            raise ValueError(f"{name} must be a whole number >= 1, got {val!r}")
    if isinstance(seed, bool) or not isinstance(seed, (int, np.integer)) or seed < 0:
        raise ValueError(f"seed must be a whole number >= 0, got {seed!r}")
    if executor is not None and not isinstance(executor, Executor):
        raise TypeError("executor must be a concurrent.futures.Executor (for Dask: "
                        "client.get_executor())")
    opt = dataclasses.replace(options or SpectrumOptions(), **option_overrides)
    bridge = bridge or Bridge.paper_example()
    frame = _draws(truck, int(n_weights), int(n_profiles), int(seed), opt)
    # Axle spacings do not depend on the weight: one truck gives the profile extent.
    length = paper_truck(truck, frame["gross_weight_n"].iloc[0], opt.assumptions).length
    tasks = []
    for start in range(0, len(frame), batch_size):
        part = frame.iloc[start:start + batch_size]
        tasks.append({"truck": truck, "bridge": bridge, "options": opt,
                      "vehicle_length": length, "part": part})
    outputs = _execute(tasks, executor, _progress(len(frame), progress))
    mx = np.concatenate([o["max_dynamic"] for o in outputs])
    ms = np.concatenate([o["max_static"] for o in outputs])
    frame["max_dynamic_m"], frame["max_static_m"] = mx, ms
    frame["dlf"] = mx / ms
    frame["lift_off"] = np.concatenate([o["lift_off"] for o in outputs])
    from . import __version__
    params = {"truck": truck, "n_weights": int(n_weights), "n_profiles": int(n_profiles),
              "seed": int(seed), "options": opt.to_dict(), "dlfkit_version": __version__,
              "bridge": {"span": bridge.span, "flexural_rigidity": bridge.flexural_rigidity,
                         "mass_per_length": bridge.mass_per_length,
                         "damping_ratio": bridge.damping_ratio, "n_modes": bridge.n_modes}}
    timing = {k: float(sum(o["timing"][k] for o in outputs)) for k in outputs[0]["timing"]}
    return SpectrumResult(frame, params, timing)


def _execute(tasks, executor, bar):
    """Run tasks in order, here or on an executor, updating a progress bar as they finish."""
    out = [None] * len(tasks)
    try:
        if executor is None:
            for k, t in enumerate(tasks):
                out[k] = _run_batch(t)
                if bar is not None:
                    bar.update(len(t["part"]))
        else:
            from concurrent.futures import as_completed
            futures = {executor.submit(_run_batch, t): k for k, t in enumerate(tasks)}
            for f in as_completed(futures):
                out[futures[f]] = f.result()
                if bar is not None:
                    bar.update(len(tasks[futures[f]]["part"]))
    finally:
        if bar is not None:
            bar.close()
    return out


# ---------------------------------------------------------------------------------------------
# Combining spectra
# ---------------------------------------------------------------------------------------------
def _occurrence(spectra, frequencies):
    if frequencies is None:
        t1 = load_table("occurrence")["frequency_percent"]
        frequencies = {k: float(t1[k]) for k in spectra}
    missing = set(spectra) - set(frequencies)
    if missing:
        raise ValueError(f"frequencies lacks the truck types {sorted(missing)}")
    w = np.array([frequencies[k] for k in spectra], float)
    if np.any(w < 0) or w.sum() <= 0:
        raise ValueError("frequencies must be >= 0 with a positive sum")
    return w / w.sum()


def traffic_mix(spectra: dict, frequencies: dict | None = None) -> pd.DataFrame:
    """The traffic's DLF distribution: truck spectra mixed by frequency of occurrence.

    ``F(x) = sum_t p_t F_t(x)`` with ``F_t`` each truck's empirical distribution (Hazen
    positions) and ``p_t`` Table 1's frequencies (S2 9 %, S3 5 %, T4 19 %, T5 67 %) by default.

    Parameters
    ----------
    spectra : dict of str to SpectrumResult
        Truck type -> its spectrum.
    frequencies : dict of str to float, optional
        Truck type -> frequency of occurrence (any scale) [-].

    Returns
    -------
    pandas.DataFrame
        Columns ``dlf, probability, z`` sorted by DLF.
    """
    p = _occurrence(spectra, frequencies)
    values = np.sort(np.concatenate([s.dlf for s in spectra.values()]))
    F = np.zeros_like(values)
    for pt, s in zip(p, spectra.values()):
        d = np.sort(s.dlf)
        # Hazen positions at each value: (rank - 0.5)/N, interpolated between a truck's samples
        F += pt * np.interp(values, d, (np.arange(1, d.size + 1) - 0.5) / d.size,
                            left=0.0, right=1.0)
    F = np.clip(F, 0.5 / values.size, 1 - 0.5 / values.size)
    return pd.DataFrame({"dlf": values, "probability": F, "z": stats.norm.ppf(F)})


def mixture_summary(spectra: dict, frequencies: dict | None = None) -> pd.Series:
    """Mean and standard deviation of the traffic mixture's DLF [-] (exact for the mixture).

    Parameters
    ----------
    spectra : dict of str to SpectrumResult
        Truck type -> its spectrum.
    frequencies : dict of str to float, optional
        Frequencies of occurrence; Table 1 by default.
    """
    p = _occurrence(spectra, frequencies)
    m = np.array([s.dlf.mean() for s in spectra.values()])
    v = np.array([s.dlf.var() for s in spectra.values()])
    mean = float(p @ m)
    return pd.Series({"mean": mean, "sd": float(np.sqrt(p @ (v + m**2) - mean**2))},
                     name="mix")


def table5(spectra: dict) -> pd.DataFrame:
    """Mean and SD of each spectrum beside the paper's Table 5.

    Parameters
    ----------
    spectra : dict of str to SpectrumResult
        Truck type -> its spectrum.
    """
    paper = load_table("dlf")
    rows = []
    for name, s in spectra.items():
        sm = s.summary()
        rows.append({"truck": name, "mean": sm["mean"], "sd": sm["sd"],
                     "paper_mean": paper.loc[name, "mean"], "paper_sd": paper.loc[name, "sd"],
                     "lift_off_fraction": sm["lift_off_fraction"], "count": int(sm["count"])})
    df = pd.DataFrame(rows)
    df["mean_error"] = df["mean"] - df["paper_mean"]
    df["sd_error"] = df["sd"] - df["paper_sd"]
    return df
