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

from . import _validate as V
from .bridges import BeamBridge, Bridge
from .data import load_table
from .vehicles.paper_trucks import PAPER_TRUCKS, TruckAssumptions
from .traffic import TwoTruckTraffic, VehicleFamily, paper_family
from .road import DEFAULT_FADE_IN_LENGTH, DEFAULT_GAMMA_RANGE, RoadProfile, coefficient_per_cycle
from .simulation import (DEFAULT_APPROACH_LENGTH, DEFAULT_DT, largest_time_step,
                         required_profile_range, simulate)
from .units import CM2_PER_CYCLE_PER_M, KIP, MPH

__all__ = [
    "dlf_spectrum", "SpectrumResult", "traffic_mix", "mixture_summary", "table5",
    "sample_gross_weights", "sample_roughness", "probability_paper", "DEFAULT_SPEED",
    "SpectrumOptions", "check_output_path", "MAX_CROSSINGS", "MAX_STEPS_PER_CROSSING",
    "MAX_BATCH_SAMPLES", "MAX_SPEED", "SUFFIXES",
]

#: Default vehicle speed [m/s]: 55 mph, highway traffic [A] (the paper gives none).
DEFAULT_SPEED = 55.0 * MPH
#: Highest speed a spectrum accepts [m/s] (224 mph, beyond any road vehicle).
MAX_SPEED = 100.0
#: Most crossings one spectrum may hold [-]. Draws and crossings stream batch by batch, so only
#: the returned frame grows with the run: about 81 bytes a crossing, 1.6 GB at this limit.
MAX_CROSSINGS = 20_000_000
#: Most time steps one crossing may take [-] (distance driven / speed / dt).
MAX_STEPS_PER_CROSSING = 2_000_000
#: Most road-profile samples one batch may hold [-] (batch_size x profile points, 8 bytes each).
MAX_BATCH_SAMPLES = 50_000_000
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
    from scipy import stats         # here, not at import: scipy.stats costs ~0.2 s to import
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


def _profile_seed(seed: int, i: int, j: int) -> int:
    """Integer seed of crossing (weight i, profile j): the same for every truck type (CRN)."""
    ss = np.random.SeedSequence(seed, spawn_key=(_KEY_PROFILE, i, j))
    return int(ss.generate_state(1, np.uint64)[0] >> np.uint64(1))


def _sample_profiles(part: pd.DataFrame, opt: SpectrumOptions, bridge: Bridge,
                     vehicle_length: float) -> RoadProfile:
    """The road profiles of some crossings, each from its own seed, faded in at the start."""
    lo, hi = required_profile_range(vehicle_length, bridge.length, opt.speed, opt.approach_length)
    # Each profile from its own seed: the draws do not depend on how crossings are batched.
    prof = RoadProfile.from_psd(part["a_m3"].to_numpy(), part["n"].to_numpy(), start=lo - 1.0,
                                end=hi + 1.0, dx=opt.dx, gamma_range=opt.gamma_range,
                                convention=opt.convention, method="fft", n_profiles=len(part),
                                seed=[int(s) for s in part["profile_seed"]],
                                fade_in_length=opt.fade_in_length)
    if prof.n_profiles == 1:
        prof = RoadProfile(prof.x, prof.as_batch())
    return prof


def _run_batch(task: dict) -> dict:
    """Run one batch of crossings; a top-level function of plain data, so it pickles."""
    import time
    opt: SpectrumOptions = task["options"]
    bridge: Bridge = task["bridge"]
    part: pd.DataFrame = task["part"]
    t0 = time.perf_counter()
    family = task["family"]
    built = {}   # one truck per distinct weight: the profiles of a weight share it
    for w in part["gross_weight_n"].unique():
        built[w] = family.build(w)
    trucks = [built[w] for w in part["gross_weight_n"]]
    t1 = time.perf_counter()
    profiles = _sample_profiles(part, opt, bridge, task["vehicle_length"])
    t2 = time.perf_counter()
    res = simulate(trucks, bridge, opt.speed, profiles, approach_length=opt.approach_length,
                   dt=opt.dt, lift_off=opt.lift_off, history=False,
                   responses=task.get("responses"))
    t3 = time.perf_counter()
    events = _two_truck_events(task, trucks, profiles) if task.get("traffic") else {}
    t4 = time.perf_counter()
    return {"max_dynamic": res.max_dynamic, "max_static": res.max_static, "events": events,
            "dlf_by_response": ({f"dlf_{r.name}": r.dlf_all for r in res.responses}
                                if task.get("responses") else {}),
            "lift_off": np.isfinite(res.lift_off_time).any(axis=1),
            "timing": {"trucks": t1 - t0, "profiles": t2 - t1, "crossings": t3 - t2,
                       **({"two_truck_events": t4 - t3} if events else {})}}


#: Two-truck events per engine call: each has its own geometry (its own lane group), so calls
#: of at most simulation._SCALAR_BATCH crossings run the scalar loop without padding lanes.
_EVENTS_PER_CALL = 4


def _two_truck_events(task, trucks, profiles) -> dict:
    """Each crossing again with its following truck (same deck); convoys of one follower type
    run as one batch."""
    opt, bridge, part = task["options"], task["bridge"], task["part"]
    tr = task["traffic"]
    ev = tr.draw(task["seed"], part["weight_index"], part["profile_index"])
    n = len(part)
    dlf = np.empty(n)
    batch = profiles.as_batch()
    for kind in sorted(set(ev["follower_truck"])):
        same = [r for r in range(n) if ev["follower_truck"][r] == kind]
        # every pair has its own gap, hence its own axle geometry and bridge tables: a few
        # pairs per call keep the tables' memory small (results do not depend on it)
        for k in range(0, len(same), _EVENTS_PER_CALL):
            rows = same[k:k + _EVENTS_PER_CALL]
            convoys = [tr.convoy(trucks[r], kind, ev["follower_weight_n"][r], ev["gap_m"][r],
                                 opt.assumptions) for r in rows]
            prof = RoadProfile(profiles.x, batch[rows] if len(rows) > 1 else batch[rows[0]])
            res = simulate(convoys if len(rows) > 1 else convoys[0], bridge, opt.speed, prof,
                           approach_length=opt.approach_length, dt=opt.dt,
                           lift_off=opt.lift_off, history=False,
                           responses=task.get("responses"))
            dlf[rows] = res.dlf_all
    return {"follower_truck": np.array(ev["follower_truck"], dtype=object),
            "follower_weight_n": np.array(ev["follower_weight_n"]),
            "gap_m": np.array(ev["gap_m"]), "dlf_two_truck": dlf}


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
            "lift_off_fraction": float(self.frame["lift_off"].mean()),
            **self._two_truck_summary()}, name=self.params["truck"])

    def _two_truck_summary(self) -> dict:
        if "dlf_two_truck" not in self.frame:
            return {}
        d = self.frame["dlf_two_truck"].to_numpy()
        return {"two_truck_mean": d.mean(), "two_truck_sd": d.std(ddof=1) if d.size > 1 else 0.0,
                "two_truck_p95": np.percentile(d, 95), "two_truck_max": d.max()}

    def probability_paper(self) -> pd.DataFrame:
        """Sorted DLFs with plotting positions and standard normal quantiles (Figs 8-9)."""
        return probability_paper(self.dlf)

    def save(self, path) -> Path:
        """Write to Parquet (``.parquet``) or CSV (``.csv``), parameters and row count included.

        The suffix is read case-insensitively (``.PARQUET`` is Parquet); any other is refused.
        The file is written under a temporary name and renamed, so a failed write never leaves
        a half-written file under ``path``.

        Parameters
        ----------
        path : str or pathlib.Path
            Destination file, ``.parquet`` or ``.csv``.

        Returns
        -------
        pathlib.Path
            ``path``.
        """
        path = check_output_path(path, "path")
        params = {**self.params, "rows": int(len(self.frame))}
        meta = json.dumps(params)
        tmp = path.with_name(f".{path.name}.{os.getpid()}.tmp")
        try:
            if path.suffix.lower() == ".parquet":
                import pyarrow as pa
                import pyarrow.parquet as pq
                table = pa.Table.from_pandas(self.frame, preserve_index=False)
                table = table.replace_schema_metadata({**(table.schema.metadata or {}),
                                                       b"dlfkit": meta.encode()})
                pq.write_table(table, tmp)
            else:
                with open(tmp, "w", newline="") as fh:
                    fh.write(f"{_CSV_MARK}{meta}\n")
                    self.frame.to_csv(fh, index=False, lineterminator="\n")
            os.replace(tmp, path)
        except OSError as exc:
            raise OSError(f"cannot write {path}: {exc.strerror or exc}") from None
        finally:
            if tmp.exists():
                tmp.unlink()
        return path

    @classmethod
    def load(cls, path) -> "SpectrumResult":
        """Read a result written by :meth:`save`, checking it is whole.

        A file dlfkit did not write, a truncated file, a missing column, a non-numeric or
        missing value or a row count other than the one stored with the parameters raise a
        ``ValueError`` naming the file and what is wrong.

        Parameters
        ----------
        path : str or pathlib.Path
            A ``.parquet`` or ``.csv`` file written by :meth:`save` (suffix in any case).

        Returns
        -------
        SpectrumResult
        """
        path = _suffix_checked(path, "path")
        if not path.exists():
            raise FileNotFoundError(f"{path}: no such file")
        if path.is_dir():
            raise ValueError(f"{path} is a folder, not a spectrum file")
        if path.suffix.lower() == ".parquet":
            frame, params = _read_parquet(path)
        else:
            frame, params = _read_csv(path)
        return cls(_checked_frame(frame, params, path), params)

    @property
    def options(self) -> SpectrumOptions:
        """The options the run used."""
        return SpectrumOptions.from_dict(self.params["options"])


_CSV_MARK = "# dlfkit: "
#: File suffixes :meth:`SpectrumResult.save` writes (any letter case).
SUFFIXES = (".parquet", ".csv")
#: The columns of a spectrum frame and their kinds (f float, i integer, b boolean, O text).
_COLUMNS = {"truck": "O", "weight_index": "i", "profile_index": "i", "gross_weight_n": "f",
            "a_m3": "f", "n": "f", "profile_seed": "i", "max_dynamic_m": "f",
            "max_static_m": "f", "dlf": "f", "lift_off": "b"}


def _suffix_checked(path, name) -> Path:
    if isinstance(path, bool) or not isinstance(path, (str, os.PathLike)):
        raise TypeError(f"{name} must be a file name (str or pathlib.Path), got {path!r}")
    if isinstance(path, str) and not path.strip():
        raise ValueError(f"{name} must be a file name ending in .parquet or .csv, got {path!r}")
    path = Path(path)
    if path.suffix.lower() not in SUFFIXES:
        raise ValueError(f"{name}: {str(path)!r} has suffix {path.suffix!r}; allowed: "
                         f"{', '.join(SUFFIXES)} (any letter case)")
    return path


def check_output_path(path, name: str = "out") -> Path:
    """Check that a spectrum can be written to ``path`` before any work is done.

    Parameters
    ----------
    path : str or pathlib.Path
        Destination file, ``.parquet`` or ``.csv`` (any letter case).
    name : str
        How the caller calls it in messages (``"out"``, ``"--out"``).

    Returns
    -------
    pathlib.Path
        ``path`` as a Path.

    Raises
    ------
    ValueError
        Naming ``name`` when the suffix is neither, the path is a folder, its folder is
        missing or not a folder, or nothing can be written there.
    """
    import tempfile
    path = _suffix_checked(path, name)
    if path.is_dir():
        raise ValueError(f"{name}: {path} is a folder; give a file name ending in .parquet or "
                         f".csv")
    parent = path.parent
    if not parent.exists():
        raise ValueError(f"{name}: folder {parent} does not exist (create it first)")
    if not parent.is_dir():
        raise ValueError(f"{name}: {parent} is not a folder")
    try:
        with tempfile.NamedTemporaryFile(dir=parent, prefix=".dlfkit-write-test-"):
            pass
    except OSError as exc:
        raise ValueError(f"{name}: cannot write in folder {parent} "
                         f"({exc.strerror or exc})") from None
    if path.exists() and not os.access(path, os.W_OK):
        raise ValueError(f"{name}: {path} exists and is not writable")
    return path


def _params_from_text(text, path) -> dict:
    try:
        params = json.loads(text)
    except (json.JSONDecodeError, UnicodeDecodeError) as exc:
        raise ValueError(f"{path}: the dlfkit parameters are damaged ({exc})") from None
    if not isinstance(params, dict) or not isinstance(params.get("truck"), str) \
            or not isinstance(params.get("options"), dict):
        raise ValueError(f"{path}: the dlfkit parameters lack the truck or the options")
    return params


def _read_parquet(path):
    import pyarrow as pa
    import pyarrow.parquet as pq
    try:
        table = pq.read_table(path)
    except (pa.ArrowException, OSError, ValueError) as exc:
        raise ValueError(f"{path} is not a readable Parquet file (truncated or not Parquet: "
                         f"{exc})") from None
    meta = table.schema.metadata or {}
    if b"dlfkit" not in meta:
        raise ValueError(f"{path} was not written by dlfkit (no dlfkit parameters in its "
                         f"metadata)")
    return table.to_pandas(), _params_from_text(meta[b"dlfkit"].decode("utf-8", "replace"), path)


def _read_csv(path):
    try:
        with open(path, newline="") as fh:
            first = fh.readline()
            if not first.startswith(_CSV_MARK):
                raise ValueError(f"{path} is not a dlfkit spectrum file (no '{_CSV_MARK.strip()}'"
                                 f" parameter line)")
            params = _params_from_text(first[len(_CSV_MARK):], path)
            body = fh.read()
    except UnicodeDecodeError:
        raise ValueError(f"{path} is not a dlfkit spectrum file (not text)") from None
    if not body.endswith("\n"):
        raise ValueError(f"{path} is truncated (its last row is cut short)")
    import io
    try:
        frame = pd.read_csv(io.StringIO(body))
    except (pd.errors.ParserError, pd.errors.EmptyDataError, ValueError) as exc:
        raise ValueError(f"{path}: cannot read the rows ({exc})") from None
    return frame, params


def _checked_frame(frame, params, path) -> pd.DataFrame:
    missing = [c for c in _COLUMNS if c not in frame.columns]
    if missing:
        raise ValueError(f"{path} lacks the columns {missing}")
    rows = params.get("rows")
    if rows is not None and rows != len(frame):
        raise ValueError(f"{path} holds {len(frame)} rows but was written with {rows} "
                         f"(truncated or edited)")
    if len(frame) == 0:
        raise ValueError(f"{path} holds no crossings")
    for col, kind in _COLUMNS.items():
        s = frame[col]
        if s.isna().any():
            raise ValueError(f"{path}: column {col!r} has missing values (row "
                             f"{int(np.flatnonzero(s.isna().to_numpy())[0])})")
        if kind == "f" and s.dtype.kind not in "fi":
            raise ValueError(f"{path}: column {col!r} must be numbers, got {s.dtype}")
        if kind == "i" and s.dtype.kind not in "iu":
            raise ValueError(f"{path}: column {col!r} must be whole numbers, got {s.dtype}")
        if kind == "b" and s.dtype.kind != "b":
            raise ValueError(f"{path}: column {col!r} must be True/False, got {s.dtype}")
        if kind in "fi" and not np.isfinite(s.to_numpy(dtype=float)).all():
            raise ValueError(f"{path}: column {col!r} has non-finite values")
    frame["truck"] = frame["truck"].astype(str)
    return frame


# ---------------------------------------------------------------------------------------------
# The Monte Carlo run: draws streamed batch by batch
# ---------------------------------------------------------------------------------------------
class _TruncatedStream:
    """The values :func:`_truncated` keeps, as an endless sequence read in ascending windows.

    A generator's normal and exponential draws do not depend on how they are chunked, so the
    first ``n`` values kept here equal ``_truncated(draw, lo, hi, n, rng)`` for every ``n``;
    only the values of the current window are held.
    """

    _CHUNK = 1 << 16

    def __init__(self, draw, lo, hi, rng):
        self._draw, self._lo, self._hi, self._rng = draw, lo, hi, rng
        self._start = 0               # index of _buf[0] in the sequence
        self._buf = np.empty(0)

    def take(self, i0: int, i1: int) -> np.ndarray:
        """Values ``i0 .. i1-1``; ``i0`` must not be below the ``i0`` of an earlier call."""
        if i0 < self._start:
            raise RuntimeError("_TruncatedStream is read in ascending order only")
        while True:
            drop = min(i0 - self._start, self._buf.size)
            self._buf, self._start = self._buf[drop:], self._start + drop
            have = self._start + self._buf.size
            if have >= i1:
                return self._buf[i0 - self._start:i1 - self._start]
            x = self._draw(self._rng, min(self._CHUNK, max(16, 2 * (i1 - have))))
            self._buf = np.concatenate([self._buf, x[(x >= self._lo) & (x <= self._hi)]])


class _Draws:
    """Weights, roughness and profile seeds of any rows of a run, streamed in row order.

    Row ``r`` is crossing ``(i, j) = divmod(r, n_profiles)``; the values are those of the
    whole-run sampling (:func:`sample_gross_weights`, :func:`sample_roughness` on the
    ``SeedSequence(seed, spawn_key=...)`` streams), whatever rows are asked for and in what
    windows, with memory of one window.
    """

    def __init__(self, truck, n_weights, n_profiles, seed, opt, family=None):
        self.truck, self.n_profiles, self.seed, self.opt = truck, n_profiles, seed, opt
        ss = lambda *key: np.random.SeedSequence(seed, spawn_key=key)
        if family is None or family.seed_key < len(PAPER_TRUCKS):
            # the paper's types: Table 2 in kips, as whole-run sampling always drew them
            row = load_table("gross_weight").loc[truck]
            self._w = _TruncatedStream(lambda g, k: g.normal(row.mean_kips, row.sd_kips, k),
                                       row.min_kips, row.max_kips,
                                       np.random.default_rng(ss(_KEY_WEIGHTS, _TRUCK_KEY[truck])))
            self._unit = KIP
        else:
            f = family
            self._w = _TruncatedStream(lambda g, k: g.normal(f.weight_mean, f.weight_sd, k),
                                       f.weight_min, f.weight_max,
                                       np.random.default_rng(ss(_KEY_WEIGHTS, f.seed_key)))
            self._unit = 1.0
        t4 = load_table("roughness")
        ra, rn = t4.loc["a"], t4.loc["n"]
        rng = np.random.default_rng(ss(_KEY_ROUGHNESS))      # as in sample_roughness
        ga, gn = (np.random.default_rng(s) for s in np.random.SeedSequence(
            rng.integers(2**63)).spawn(2))
        self._a = _TruncatedStream(lambda g, k: g.exponential(ra["mean"], k), ra["min"],
                                   ra["max"], ga)
        self._n = _TruncatedStream(lambda g, k: g.normal(rn["mean"], rn["sd"], k), rn["min"],
                                   rn["max"], gn)

    def rows(self, r0: int, r1: int) -> pd.DataFrame:
        """The input columns of rows ``r0 .. r1-1`` (index from 0)."""
        wi, pj = np.divmod(np.arange(r0, r1), self.n_profiles)
        w0, w1 = int(wi[0]), int(wi[-1]) + 1
        weights = self._w.take(w0, w1) * self._unit
        if self.opt.roughness_per == "weight":
            k, at = (w0, w1), wi - w0
        else:
            k, at = (r0, r1), np.arange(r1 - r0)
        a = (self._a.take(*k) * CM2_PER_CYCLE_PER_M)[at]
        idx = self._n.take(*k)[at]
        a_used = coefficient_per_cycle(a * self.opt.roughness_scale, idx,
                                       self.opt.psd_frequency)
        return pd.DataFrame({
            "truck": self.truck, "weight_index": wi, "profile_index": pj,
            "gross_weight_n": weights[wi - w0], "a_m3": a_used, "n": idx,
            "profile_seed": [_profile_seed(self.seed, i, j) for i, j in zip(wi, pj)]})


def _draws(truck, n_weights, n_profiles, seed, opt):
    """All the input rows of a run at once (for small runs and tests)."""
    return _Draws(truck, n_weights, n_profiles, seed, opt).rows(0, n_weights * n_profiles)


def _progress(total, enabled):
    if enabled is None:
        enabled = "PYTEST_CURRENT_TEST" not in os.environ and total > 1
    if not enabled:
        return None
    from tqdm.auto import tqdm     # notebook-aware; comes with papermill
    return tqdm(total=total, unit="crossing", desc="DLF spectrum")


class _Partial:
    """The unfinished output of a run: folder ``<out>.partial`` next to ``out``.

    It holds ``run.json`` (the run's parameters, format ``dlfkit-partial-1``) and one Parquet
    file per finished batch, ``rows-<first>-<end>.parquet`` (rows ``first .. end-1`` with every
    output column), each written under a temporary name and renamed, so a file present is
    whole. When the run ends the result is written to ``out`` and the folder removed.
    """

    FORMAT = "dlfkit-partial-1"

    def __init__(self, out: Path):
        self.out = out
        self.dir = out.with_name(out.name + ".partial")

    def start(self, params: dict, resume: bool) -> list[tuple[int, int, Path]]:
        """Create the folder, or on resume check it is this run's; return the batches done."""
        run = self.dir / "run.json"
        if self.dir.exists():
            if not resume:
                raise ValueError(f"out: {self.dir} holds an unfinished run; resume it with "
                                 f"resume=True (dlfkit spectrum --resume) or delete that folder")
            try:
                stored = json.loads(run.read_text())
            except (OSError, ValueError) as exc:
                raise ValueError(f"out: {run} is damaged ({exc}); delete {self.dir}") from None
            if stored.get("format") != self.FORMAT or stored.get("params") != params:
                diff = sorted(k for k in set(params) | set(stored.get("params", {}))
                              if params.get(k) != stored.get("params", {}).get(k))
                raise ValueError(f"out: {self.dir} is a different run (differs in {diff}); "
                                 f"resume with the same arguments or delete that folder")
        else:
            self.dir.mkdir()
            self._write_text(run, json.dumps({"format": self.FORMAT, "params": params}))
        done = []
        for f in sorted(self.dir.glob("rows-*-*.parquet")):
            try:
                r0, r1 = (int(x) for x in f.stem.split("-")[1:3])
            except ValueError:
                continue
            done.append((r0, r1, f))
        return done

    def _write_text(self, path, text):
        tmp = path.with_name(path.name + ".tmp")
        tmp.write_text(text)
        os.replace(tmp, path)

    def add(self, r0: int, r1: int, rows: pd.DataFrame) -> None:
        """Keep the finished rows ``r0 .. r1-1``."""
        import pyarrow as pa
        import pyarrow.parquet as pq
        path = self.dir / f"rows-{r0:012d}-{r1:012d}.parquet"
        tmp = path.with_name(path.name + ".tmp")
        pq.write_table(pa.Table.from_pandas(rows, preserve_index=False), tmp)
        os.replace(tmp, path)

    def finish(self, result: "SpectrumResult") -> None:
        """Write the whole result to ``out`` and remove the folder."""
        import shutil
        result.save(self.out)
        shutil.rmtree(self.dir)


_OUTPUT_COLUMNS = ("max_dynamic_m", "max_static_m", "dlf", "lift_off")


def dlf_spectrum(truck, n_weights: int = 50, n_profiles: int = 20, *,
                 bridge: Bridge | None = None, seed: int = 0, executor: Executor | None = None,
                 batch_size: int = 250, progress: bool | None = None,
                 options: SpectrumOptions | None = None, out=None, resume: bool = False,
                 responses=None, traffic: TwoTruckTraffic | None = None,
                 **option_overrides) -> SpectrumResult:
    """DLF spectrum of one truck type by Monte Carlo over weights and road profiles.

    Draws and crossings stream batch by batch: the working memory is that of one batch (per
    worker), whatever the number of crossings; only the returned frame (about 81 bytes a
    crossing) grows with the run, up to :data:`MAX_CROSSINGS`.

    Parameters
    ----------
    truck : {"S2", "S3", "T4", "T5"} or VehicleFamily
        A paper truck type (gross weights from Table 2, built with the options' assumptions)
        or any vehicle factory with its weight distribution
        (:class:`dlfkit.traffic.VehicleFamily`).
    n_weights : int
        Gross weights drawn from the weight distribution [-], >= 1. Default 50 [P].
    n_profiles : int
        Road profiles per weight [-], >= 1. Default 20 [P]. ``n_weights * n_profiles`` must
        not exceed :data:`MAX_CROSSINGS`.
    bridge : BeamBridge, optional
        Any :mod:`dlfkit.bridges` model. Default :meth:`Bridge.paper_example`.
    seed : int
        Root seed [-], >= 0. Same seed and options, same result, on any executor.
    executor : concurrent.futures.Executor, optional
        Where batches run. None runs them in this process, where each batch is already spread
        over all cores by the compiled kernel (on one machine this beats a process pool, which
        would pay the start-up of every worker). Give a ``ProcessPoolExecutor`` with a
        ``spawn`` or ``forkserver`` context, or a Dask ``client.get_executor()``, to spread
        batches over processes or machines; a ``fork`` pool is refused (README, "Which executors are safe").
    batch_size : int
        Crossings per batch [-], in [1, 1000000]. Memory grows with it, results do not change.
    progress : bool, optional
        Show a progress bar; None shows one outside pytest for more than one crossing.
    options : SpectrumOptions, optional
        Speed, roughness reading, approach, truck assumptions, ...
    out : str or pathlib.Path, optional
        Write the result to this ``.parquet`` or ``.csv`` file. It is checked before any
        crossing runs; finished batches are kept as they come in the folder
        ``<out>.partial`` (see :class:`_Partial`), so an interrupted run loses nothing, and
        ``out`` is written and the folder removed at the end.
    resume : bool
        Finish the unfinished run of ``out`` (same arguments): only the missing batches run
        and the result equals an uninterrupted run bit for bit. If ``out`` is already
        complete it is loaded and returned. Default False.
    responses : Response or sequence of Response, optional
        Bridge responses (:mod:`dlfkit.responses`); the frame gets a column ``dlf_<name>`` for
        each, and ``max_dynamic_m``, ``max_static_m``, ``dlf`` are the first one's (in its
        unit). Default the paper's midspan deflection, without extra columns.
    traffic : TwoTruckTraffic, optional
        Also run each crossing as a two-truck event, a following truck (type from Table 1's
        mix, weight from Table 2, a random gap) on the same deck; the frame gets
        ``follower_truck``, ``follower_weight_n``, ``gap_m`` and ``dlf_two_truck`` (against the
        pair's own static curve), and ``summary()`` the events' statistics. The decks then
        cover the longest pair, so the single-truck DLFs differ from a run without traffic.
    **option_overrides
        Fields of :class:`SpectrumOptions` to replace, e.g. ``speed=20.0``.

    Returns
    -------
    SpectrumResult

    Raises
    ------
    KeyboardInterrupt
        On Ctrl-C, after the finished batches are on disk (with ``out``); the message says how
        to resume.
    """
    if isinstance(truck, VehicleFamily):
        family = truck
    elif not isinstance(truck, str) or truck not in PAPER_TRUCKS:
        raise ValueError(f"truck must be one of {PAPER_TRUCKS} or a dlfkit.traffic."
                         f"VehicleFamily, got {truck!r}")
    else:
        family = None
    if traffic is not None and not isinstance(traffic, TwoTruckTraffic):
        raise TypeError(f"traffic must be a dlfkit.traffic.TwoTruckTraffic, got "
                        f"{type(traffic).__name__}")
    n_weights = V.integer("n_weights", n_weights, 1)
    n_profiles = V.integer("n_profiles", n_profiles, 1)
    batch_size = V.integer("batch_size", batch_size, 1, 1_000_000)
    seed = V.integer("seed", seed, 0)
    if n_weights * n_profiles > MAX_CROSSINGS:
        raise ValueError(f"n_weights x n_profiles = {n_weights * n_profiles:,} crossings; the "
                         f"limit is {MAX_CROSSINGS:,} (MAX_CROSSINGS: the result frame takes "
                         f"~81 bytes a crossing): split the run over seeds")
    if progress is not None:
        V.flag("progress", progress)
    resume = V.flag("resume", resume)
    _check_executor(executor)
    if options is not None and not isinstance(options, SpectrumOptions):
        raise TypeError(f"options must be a SpectrumOptions, got {type(options).__name__}")
    V.check_keywords("dlf_spectrum", option_overrides,
                     [f.name for f in dataclasses.fields(SpectrumOptions)])
    opt = dataclasses.replace(options or SpectrumOptions(), **option_overrides)
    if bridge is None:
        bridge = Bridge.paper_example()
    elif not isinstance(bridge, BeamBridge):
        raise TypeError(f"bridge must be a dlfkit bridge (dlfkit.Bridge or a dlfkit.bridges "
                        f"model), got {type(bridge).__name__}")
    resp = None if responses is None else bridge.check_responses(responses)
    extra = [] if resp is None else [f"dlf_{r.name}" for r in resp]
    if resume and out is None:
        raise ValueError("resume=True needs out= (the file of the run to finish)")
    out = None if out is None else check_output_path(out, "out")
    family = family or paper_family(truck, opt.assumptions)
    truck = family.name
    # Axle spacings do not depend on the weight: one truck gives the profile extent.
    draws = _Draws(truck, n_weights, n_profiles, seed, opt, family)
    length = family.build(draws.rows(0, 1)["gross_weight_n"].iloc[0]).length
    if traffic is not None:    # the deck under the longest pair
        length += traffic.longest_gap + max(
            paper_family(k, opt.assumptions).build(paper_family(k).weight_mean).length
            for k in traffic.mix)
    _check_sizes(opt, bridge, family, length, batch_size)
    n = n_weights * n_profiles
    from . import __version__
    params = {"truck": truck, "n_weights": n_weights, "n_profiles": n_profiles,
              "seed": seed, "options": opt.to_dict(), "dlfkit_version": __version__,
              "bridge": _bridge_params(bridge), "rows": n}
    if resp is not None:
        params["responses"] = [r.name for r in resp]
    if family.seed_key >= len(PAPER_TRUCKS):
        params["vehicle_family"] = family.to_dict()
    if traffic is not None:
        params["traffic"] = traffic.to_dict()
    params = json.loads(json.dumps(params))
    partial = None
    done = []
    if out is not None:
        if resume and out.exists() and not _Partial(out).dir.exists():
            old = SpectrumResult.load(out)
            if old.params != params:
                raise ValueError(f"out: {out} holds a different run; resume with the same "
                                 f"arguments")
            return old
        partial = _Partial(out)
        done = partial.start(params, resume)

    # Every column filled batch by batch (no copy of the whole run at the end).
    cols = {"weight_index": np.empty(n, np.int64), "profile_index": np.empty(n, np.int64),
            "gross_weight_n": np.empty(n), "a_m3": np.empty(n), "n": np.empty(n),
            "profile_seed": np.empty(n, np.int64), "max_dynamic_m": np.empty(n),
            "max_static_m": np.empty(n), "dlf": np.empty(n), "lift_off": np.empty(n, bool),
            **{c: np.empty(n) for c in extra},
            **({"follower_truck": np.empty(n, dtype=object), "follower_weight_n": np.empty(n),
                "gap_m": np.empty(n), "dlf_two_truck": np.empty(n)} if traffic else {})}
    filled = np.zeros(n, bool)
    for r0, r1, f in done:
        rows = _read_batch(f, r0, r1)
        for c in cols:
            cols[c][r0:r1] = rows[c].to_numpy()
        filled[r0:r1] = True

    def tasks():
        for r0, r1 in _missing_batches(filled, batch_size):
            yield {"truck": truck, "bridge": bridge, "options": opt, "vehicle_length": length,
                   "part": draws.rows(r0, r1), "rows": (r0, r1), "responses": resp,
                   "family": family, "traffic": traffic, "seed": seed}

    timing = {}
    bar = _progress(n, progress)
    if bar is not None and filled.any():
        bar.update(int(filled.sum()))

    def finished(task, result):
        r0, r1 = task["rows"]
        part = task["part"]
        for c in ("weight_index", "profile_index", "gross_weight_n", "a_m3", "n",
                  "profile_seed"):
            cols[c][r0:r1] = part[c].to_numpy()
        mx, ms = result["max_dynamic"], result["max_static"]
        cols["max_dynamic_m"][r0:r1], cols["max_static_m"][r0:r1] = mx, ms
        cols["dlf"][r0:r1] = mx / ms
        cols["lift_off"][r0:r1] = result["lift_off"]
        for c, v in {**result["dlf_by_response"], **result["events"]}.items():
            cols[c][r0:r1] = v
        filled[r0:r1] = True
        if partial is not None:
            partial.add(r0, r1, _frame(truck, {c: v[r0:r1] for c, v in cols.items()}))
        for k, v in result["timing"].items():
            timing[k] = timing.get(k, 0.0) + float(v)
        if bar is not None:
            bar.update(r1 - r0)

    try:
        _execute(tasks(), executor, finished)
    except KeyboardInterrupt:
        kept = int(filled.sum())
        if partial is not None:
            msg = (f"interrupted: {kept:,} of {n:,} crossings are kept in {partial.dir}; "
                   f"finish with the same call and resume=True (dlfkit spectrum ... --out "
                   f"{out} --resume)")
        else:
            msg = (f"interrupted after {kept:,} of {n:,} crossings; nothing was kept (give "
                   f"out=PATH, or --out, to keep finished batches and resume)")
        raise KeyboardInterrupt(msg) from None
    finally:
        if bar is not None:
            bar.close()
    result = SpectrumResult(_frame(truck, cols), params, timing)
    if partial is not None:
        partial.finish(result)
    return result


def _frame(truck, cols) -> pd.DataFrame:
    """The frame of some rows: the input columns, then the outputs."""
    order = ("weight_index", "profile_index", "gross_weight_n", "a_m3", "n", "profile_seed",
             "max_dynamic_m", "max_static_m", "dlf", "lift_off")
    extra = [c for c in cols if c not in order]   # a DLF per response, two-truck events
    return pd.DataFrame({"truck": truck, **{c: cols[c] for c in (*order, *extra)}}, copy=False)


def _bridge_params(bridge) -> dict:
    """What identifies the bridge of a run (stored with the result, compared on resume)."""
    if isinstance(bridge, Bridge):
        return {"span": bridge.span, "flexural_rigidity": bridge.flexural_rigidity,
                "mass_per_length": bridge.mass_per_length,
                "damping_ratio": bridge.damping_ratio, "n_modes": bridge.n_modes}
    return {"type": type(bridge).__name__, "length": float(bridge.length),
            "supports": [float(x) for x in bridge.supports], "n_modes": int(bridge.n_modes),
            "frequencies_hz": [float(f) for f in bridge.natural_frequencies],
            "damping_ratios": [float(x) for x in bridge.damping_ratios]}


def _read_batch(path, r0, r1) -> pd.DataFrame:
    import pyarrow.parquet as pq
    try:
        rows = pq.read_table(path).to_pandas()
    except Exception as exc:   # noqa: BLE001 - any damage: say which file
        raise ValueError(f"out: the kept batch {path} is damaged ({exc}); delete it and resume "
                         f"(it will be run again)") from None
    if len(rows) != r1 - r0 or any(c not in rows for c in _COLUMNS):
        raise ValueError(f"out: the kept batch {path} is incomplete; delete it and resume")
    return rows


def _missing_batches(filled: np.ndarray, batch_size: int):
    """Row ranges not yet done, in order, cut in batches of at most ``batch_size``."""
    todo = np.flatnonzero(~filled)
    if todo.size == 0:
        return
    breaks = np.flatnonzero(np.diff(todo) > 1)
    starts = np.r_[todo[0], todo[breaks + 1]]
    ends = np.r_[todo[breaks] + 1, todo[-1] + 1]
    for s, e in zip(starts, ends):
        for r0 in range(int(s), int(e), batch_size):
            yield r0, min(r0 + batch_size, int(e))


def _check_sizes(opt: SpectrumOptions, bridge: Bridge, family: VehicleFamily, length: float,
                 batch_size: int):
    """Refuse runs whose crossings would take unbounded time or memory."""
    lo, hi = required_profile_range(length, bridge.length, opt.speed, opt.approach_length)
    steps = (hi - lo) / opt.speed / opt.dt
    if steps > MAX_STEPS_PER_CROSSING:
        raise ValueError(f"speed {opt.speed:g} m/s with dt {opt.dt:g} s takes {steps:,.0f} time "
                         f"steps per crossing; the limit is {MAX_STEPS_PER_CROSSING:,} (raise "
                         f"speed or dt, or shorten approach_length)")
    # The engine's time-step limit, for the lightest and heaviest truck of the distribution.
    limit = min(largest_time_step(bridge, family.build(w))
                for w in (family.weight_min, family.weight_max))
    if opt.dt > limit:
        raise ValueError(f"dt {opt.dt:g} s is too coarse for this bridge ({bridge.n_modes} "
                         f"modes) and truck: need dt <= {limit:.3g} s")
    samples = batch_size * ((hi - lo + 2.0) / opt.dx + 1)
    if samples > MAX_BATCH_SAMPLES:
        raise ValueError(f"batch_size {batch_size} x {(hi - lo + 2.0) / opt.dx:,.0f} profile "
                         f"points (dx {opt.dx:g} m) exceeds {MAX_BATCH_SAMPLES:,} samples per "
                         f"batch: lower batch_size or raise dx")


def _check_executor(executor):
    """Refuse what is not an Executor, and process pools that fork (README, "Which executors are safe")."""
    if executor is None:
        return
    if not isinstance(executor, Executor):
        raise TypeError("executor must be a concurrent.futures.Executor (for Dask: "
                        "client.get_executor())")
    from concurrent.futures import ProcessPoolExecutor
    if isinstance(executor, ProcessPoolExecutor):
        ctx = getattr(executor, "_mp_context", None)
        method = ctx.get_start_method() if ctx is not None else None
        if method == "fork":
            raise ValueError(
                "executor: a ProcessPoolExecutor that forks dies (BrokenProcessPool) once the "
                "compiled kernel's threads have started in this process; use "
                "ProcessPoolExecutor(mp_context=multiprocessing.get_context('spawn')) "
                "(or 'forkserver'), a Dask client.get_executor(), or executor=None")


def _execute(tasks, executor, finished, window: int | None = None):
    """Run tasks here or on an executor, calling ``finished(task, result)`` as each ends.

    Tasks are taken from the iterator lazily: at most ``window`` are in flight, so the draws of
    a long run are never all in memory. On any exception (Ctrl-C included) the tasks not yet
    started are cancelled and the exception propagates.
    """
    if executor is None:
        for t in tasks:
            finished(t, _run_batch(t))
        return
    from concurrent.futures import FIRST_COMPLETED, wait
    if window is None:
        window = 2 * max(1, int(getattr(executor, "_max_workers", 0) or os.cpu_count() or 1))
    pending = {}
    try:
        for t in tasks:
            pending[executor.submit(_run_batch, t)] = t
            while len(pending) >= window:
                done, _ = wait(pending, return_when=FIRST_COMPLETED)
                for f in done:
                    finished(pending.pop(f), f.result())
        while pending:
            done, _ = wait(pending, return_when=FIRST_COMPLETED)
            for f in done:
                finished(pending.pop(f), f.result())
    finally:
        for f in pending:
            f.cancel()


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
    from scipy import stats         # here, not at import: scipy.stats costs ~0.2 s to import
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
