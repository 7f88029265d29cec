"""Shared helpers for the calibration scripts (docs/calibration.md).

Public dlfkit API only (``dlfkit.dlf_spectrum``, ``dlfkit.SpectrumOptions``,
``dlfkit.TruckAssumptions``, ``dlfkit.paper_truck``, ``dlfkit.RoadProfile``, ``dlfkit.units``).
Run every script from the repository root after ``pip install -e .``, e.g.
``python docs/scripts/candidates.py 30 10 3 C9``.

Configurations are ABSOLUTE: :data:`STUDY_TRUCK` and :data:`STUDY_SPECTRUM` give every
``TruckAssumptions`` and ``SpectrumOptions`` field of the study's base set (the dlfkit defaults at
the time of the study, before the calibration changed them), and each named set in
:data:`CONFIGS` overrides some of those fields. :func:`config` builds the options from these
values alone and refuses to run if dlfkit has gained or lost a field, so a change of the dlfkit
defaults can never silently change a configuration. ``python docs/scripts/configs.py`` prints
the tables of docs/calibration.md §8.

Statistics reported for every run
---------------------------------
* mean, sd of the DLF over all crossings;
* se_mean: standard error of the mean from the sample, clustered by weight (a and n are drawn per
  weight, so the crossings of one weight are correlated): sd(per-weight means) / sqrt(n_weights);
* se_sd: bootstrap (over weights, 400 resamples) standard error of the SD;
* lift: fraction of crossings in which at least one wheel (axle group) lost contact;
* p95.

Provenance: :func:`header` gives the lines every output file in ``docs/scripts/out/`` starts with
(command, git commit, dlfkit version, options); :class:`Output` and :func:`save_csv` write them.
"""

from __future__ import annotations

import dataclasses
import json
import os
import platform
import shlex
import subprocess
import sys
import time
from datetime import datetime, timezone
from pathlib import Path

import numpy as np
import pandas as pd

import dlfkit
from dlfkit import Bridge, RoadProfile, SpectrumOptions, TruckAssumptions, dlf_spectrum, paper_truck
from dlfkit.units import INCH, KIP, LB, LB_PER_IN, MPH

TRUCKS = ("S2", "S3", "T4", "T5")
PAPER = {"S2": (1.288, 0.184), "S3": (1.249, 0.168), "T4": (1.179, 0.096), "T5": (1.271, 0.171)}
MEAN_WEIGHT_KIPS = {"S2": 15.26, "S3": 26.35, "T4": 27.99, "T5": 44.41}

#: Where the outputs go (docs/scripts/out), whatever the working directory.
OUT = Path(__file__).resolve().parent / "out"
REPO = Path(__file__).resolve().parents[2]

# ------------------------------------------------------------------------------------------------
# Absolute configurations
# ------------------------------------------------------------------------------------------------
#: Every TruckAssumptions field of the study's base set, in the units written here (converted
#: by :func:`truck_assumptions`): rates in lb/in, lengths in in, weights in lb.
STUDY_TRUCK = {
    "suspension": "leaf",              # [P] multi-leaf springs
    "spring_rate_front": 4000.0,       # lb/in per axle [A]
    "spring_rate_drive": 6000.0,       # lb/in per axle [A]
    "spring_rate_trailer": 6000.0,     # lb/in per axle [A]
    "friction_ratio": 0.10,            # F_c / static sprung load [A]
    "decay_length": 0.1,               # in, leaf-spring beta [A]
    "initial_friction": 0.0,           # leaf start state h0/F_c [A]
    "damping_ratio": 0.10,             # linear suspension only [A]
    "shock_damping_ratio": 0.0,        # no shock absorbers (the paper mentions none)
    "tire_rate": 10000.0,              # lb/in per tire [P]
    "tire_damping_ratio": 0.0,         # pure-spring tires, as in the paper
    "tires_front_axle": 2,             # [A]
    "tires_other_axle": 4,             # [A] every physical tire at 10,000 lb/in
    "unsprung_front": 1200.0,          # lb [P]
    "unsprung_mid": 2500.0,            # lb [P]
    "unsprung_rear": 1500.0,           # lb [P]
    "single_unit_rear": "mid",         # [A]
    "t4_axles": (1, 1, 2),             # 2-S2 [A]
    "overhang_ratio": 0.25,            # Eq 3's r [A]
    "tractor_cg_fraction": 0.40,       # [A]
    "fifth_wheel_fraction": 1.0,       # over the drive group [A]
    "tandems": "lumped",               # one model "axle" per group [P]
    "tandem_spread": 51.0,             # in, front to rear axle of a tandem (unused when lumped)
    "tandem_load_sharing": 0.0,        # independent tandems only
}
#: Every SpectrumOptions field (but ``assumptions``) of the study's base set: speed in mph,
#: gamma in cycles/m, lengths in m, dt in s.
STUDY_SPECTRUM = {
    "speed": 55.0,                     # mph [A]
    "roughness_per": "weight",         # [A]
    "convention": "paper",             # Eq 15 amplitudes sqrt(4 S dgamma) [P]
    "gamma_range": (0.05, 3.0),        # c/m [A]
    "psd_frequency": "cycles",         # Table 4 read literally
    "roughness_scale": 1.0,
    "dx": 0.02,                        # m
    "approach_length": 50.0,           # m [A]
    "fade_in_length": 10.0,            # m [A]
    "dt": 0.001,                       # s [P]
    "lift_off": True,                  # [A]
}
_TRUCK_SCALE = {"spring_rate_front": LB_PER_IN, "spring_rate_drive": LB_PER_IN,
                "spring_rate_trailer": LB_PER_IN, "tire_rate": LB_PER_IN, "decay_length": INCH,
                "tandem_spread": INCH,
                "unsprung_front": LB, "unsprung_mid": LB, "unsprung_rear": LB}

#: Named sets: overrides of STUDY_TRUCK / STUDY_SPECTRUM, in the same units. docs/calibration.md
#: §8 lists the resulting absolute values (``python docs/scripts/configs.py``).
CONFIGS = {
    # the study's base: Table 4 read literally (Eq 15, cycles/m), leaf springs, no tire damping
    "literal": {},
    # the baseline of the one-at-a-time study: rad/m reading, Eq 15 amplitudes, leaf springs
    "radians-leaf": {"psd_frequency": "radians"},
    # candidates (leaf springs [P] everywhere)
    "C1": {"psd_frequency": "radians", "tire_rate": 5000.0, "tire_damping_ratio": 0.03},
    "C2": {"psd_frequency": "radians", "tire_rate": 5000.0, "tire_damping_ratio": 0.05},
    "C3": {"psd_frequency": "radians", "tires_other_axle": 2, "tire_damping_ratio": 0.03},
    "C4": {"convention": "one-sided", "tire_rate": 5000.0, "tire_damping_ratio": 0.03},
    "C5": {"psd_frequency": "radians", "tire_rate": 5000.0, "t4_axles": (1, 2, 1),
           "tractor_cg_fraction": 0.3, "tire_damping_ratio": 0.03},
    "C6": {"psd_frequency": "radians", "tire_rate": 5000.0, "spring_rate_trailer": 4000.0,
           "tire_damping_ratio": 0.03},
    "C7": {"psd_frequency": "radians", "tire_rate": 5000.0, "decay_length": 0.25,
           "tire_damping_ratio": 0.03},
    "C8": {"psd_frequency": "radians", "tire_rate": 5000.0, "friction_ratio": 0.05,
           "tire_damping_ratio": 0.03},
    "C9": {"psd_frequency": "radians", "tires_other_axle": 2, "decay_length": 0.25,
           "tire_damping_ratio": 0.03},
    # §7: C9 plus shock absorbers at 30 % of critical (the dlfkit defaults since then)
    "S7": {"psd_frequency": "radians", "tires_other_axle": 2, "decay_length": 0.25,
           "tire_damping_ratio": 0.03, "shock_damping_ratio": 0.3},
}


def _check_fields(given, cls, skip=()):
    names = {f.name for f in dataclasses.fields(cls)} - set(skip)
    missing, extra = names - set(given), set(given) - names
    if missing or extra:
        raise RuntimeError(f"docs/scripts/_common.py is out of step with dlfkit.{cls.__name__}: "
                           f"fields without a value here {sorted(missing)}, values for fields "
                           f"dlfkit does not have {sorted(extra)}; give every field an absolute "
                           "value in STUDY_TRUCK / STUDY_SPECTRUM")


def absolute(name_or_overrides) -> tuple[dict, dict]:
    """Absolute (truck, spectrum) values of a named set or of an override dict, study units."""
    over = CONFIGS[name_or_overrides] if isinstance(name_or_overrides, str) else name_or_overrides
    truck, spec = dict(STUDY_TRUCK), dict(STUDY_SPECTRUM)
    for k, v in over.items():
        if k in truck:
            truck[k] = v
        elif k in spec:
            spec[k] = v
        else:
            raise KeyError(f"{k!r} is neither a TruckAssumptions nor a SpectrumOptions field")
    return truck, spec


def truck_assumptions(values: dict) -> TruckAssumptions:
    """TruckAssumptions from a complete dict of absolute values in study units."""
    _check_fields(values, TruckAssumptions)
    return TruckAssumptions(**{k: v * _TRUCK_SCALE[k] if k in _TRUCK_SCALE else v
                               for k, v in values.items()})


def spectrum_options(truck: dict, spec: dict) -> SpectrumOptions:
    """SpectrumOptions from complete dicts of absolute values in study units."""
    _check_fields(spec, SpectrumOptions, skip=("assumptions",))
    s = dict(spec, speed=spec["speed"] * MPH)
    return SpectrumOptions(assumptions=truck_assumptions(truck), **s)


def config(name) -> SpectrumOptions:
    """The SpectrumOptions of a named set of :data:`CONFIGS`, built from absolute values."""
    return spectrum_options(*absolute(name))


def options(base="literal", **over) -> SpectrumOptions:
    """A named set with further overrides (study units), e.g. ``options(suspension="linear")``."""
    return spectrum_options(*absolute({**CONFIGS[base], **over}))


# ------------------------------------------------------------------------------------------------
# Provenance headers
# ------------------------------------------------------------------------------------------------
def _git(*args):
    try:
        return subprocess.run(["git", "-C", str(REPO), *args], capture_output=True, text=True,
                              check=True).stdout.strip()
    except (OSError, subprocess.CalledProcessError):
        return ""


def command_line(argv=None) -> str:
    """The command that ran, as typed from the repository root."""
    argv = sys.argv if argv is None else argv
    script = Path(argv[0]).resolve()
    try:
        script = script.relative_to(REPO)
    except ValueError:
        script = Path(script.name)
    return "python " + " ".join(shlex.quote(a) for a in [script.as_posix(), *argv[1:]])


def header(command=None, options=None, note=None, commit=None, version=None) -> list[str]:
    """Provenance lines (without comment marks) for an output file.

    ``options``: a SpectrumOptions, a dict of them, or any JSON-serialisable value. ``commit``
    and ``version`` default to the current checkout (``+ modified`` if the working tree differs).
    """
    if commit is None:
        commit = _git("rev-parse", "HEAD") or "unknown"
        if _git("status", "--porcelain", "--untracked-files=no", "--", "dlfkit", "docs/scripts"):
            commit += " + uncommitted changes"
    lines = [f"command: {command or command_line()}",
             "run from: the repository root, after `pip install -e .`",
             f"git commit: {commit}",
             f"dlfkit version: {version or dlfkit.__version__}"]
    if version is None:
        lines.append(f"python {platform.python_version()}, numpy {np.__version__}, "
                     f"pandas {pd.__version__}; {datetime.now(timezone.utc):%Y-%m-%d %H:%M} UTC")
    if note:
        lines += [f"note: {x}" for x in note.splitlines()]
    if options is not None:
        lines.append("options: " + json.dumps(_plain(options), sort_keys=True))
    return lines


def _plain(o):
    if isinstance(o, SpectrumOptions):
        return o.to_dict()
    if isinstance(o, dict):
        return {str(k): _plain(v) for k, v in o.items()}
    if isinstance(o, (list, tuple)):
        return [_plain(v) for v in o]
    if isinstance(o, (np.floating, np.integer)):
        return o.item()
    return o


class Output:
    """Print to stdout and to ``docs/scripts/out/<name>`` (header first, as ``# `` lines)."""

    def __init__(self, name, options=None, note=None):
        OUT.mkdir(exist_ok=True)
        self.path = OUT / name
        self.f = open(self.path, "w", encoding="utf-8")
        self.f.write("".join(f"# {x}\n" for x in header(options=options, note=note)))

    def print(self, *args, **kw):
        print(*args, **kw, flush=True)
        print(*args, **{k: v for k, v in kw.items() if k != "flush"}, file=self.f)
        self.f.flush()

    def close(self):
        self.f.close()
        print(f"wrote {os.path.relpath(self.path)}")

    def __enter__(self):
        return self

    def __exit__(self, *a):
        self.close()


def save_csv(frame: pd.DataFrame, name, options=None, note=None):
    """Write ``frame`` to ``docs/scripts/out/<name>`` after ``# `` header lines."""
    OUT.mkdir(exist_ok=True)
    path = OUT / name
    with open(path, "w", encoding="utf-8", newline="") as f:
        f.write("".join(f"# {x}\n" for x in header(options=options, note=note)))
        frame.to_csv(f, index=False)
    print(f"wrote {os.path.relpath(path)}")


def read_csv(name) -> pd.DataFrame:
    """Read an output csv, skipping its header."""
    return pd.read_csv(OUT / name, comment="#")


def usage(doc, argv=None, n_max=None):
    """Print the script's docstring and exit on -h/--help (or too many arguments)."""
    argv = sys.argv[1:] if argv is None else argv
    if any(a in ("-h", "--help") for a in argv) or (n_max is not None and len(argv) > n_max):
        print(doc.strip())
        raise SystemExit(0)


# ------------------------------------------------------------------------------------------------
# Runs and statistics
# ------------------------------------------------------------------------------------------------
def stats(frame: pd.DataFrame, n_boot: int = 400, seed: int = 0) -> dict:
    """Mean, SD, clustered SE of the mean, bootstrap SE of the SD, lift-off fraction, p95."""
    d = frame["dlf"].to_numpy()
    w = frame["weight_index"].to_numpy()
    groups = [d[w == i] for i in np.unique(w)]
    gm = np.array([g.mean() for g in groups])
    se_mean = gm.std(ddof=1) / np.sqrt(len(gm)) if len(gm) > 1 else np.nan
    rng = np.random.default_rng(seed)
    sds = []
    for _ in range(n_boot):
        pick = rng.integers(0, len(groups), len(groups))
        sds.append(np.concatenate([groups[k] for k in pick]).std(ddof=1))
    return {"mean": d.mean(), "se_mean": se_mean, "sd": d.std(ddof=1),
            "se_sd": float(np.std(sds, ddof=1)), "p95": np.percentile(d, 95),
            "lift": float(frame["lift_off"].mean()), "n": d.size}


def run(truck, opt: SpectrumOptions, n_weights, n_profiles, seed) -> pd.DataFrame:
    """One spectrum's per-crossing frame (``dlf_spectrum(...).frame``)."""
    return dlf_spectrum(truck, n_weights, n_profiles, seed=seed, options=opt,
                        progress=False).frame


def deck_iri(frame: pd.DataFrame, opt: SpectrumOptions, length=300.0, dx=0.025, seed=0):
    """IRI [m/km] of one deck per sampled spectrum (a_m3, n as used, i.e. after the reading)."""
    per_w = frame.drop_duplicates("weight_index")
    prof = RoadProfile.from_psd(per_w["a_m3"].to_numpy(), per_w["n"].to_numpy(),
                                start=0.0, end=length, dx=dx,
                                gamma_range=opt.gamma_range, convention=opt.convention,
                                method="fft", n_profiles=len(per_w), seed=seed)
    iri = np.atleast_1d(prof.iri())
    return {"iri_p10": np.percentile(iri, 10), "iri_median": np.median(iri),
            "iri_mean": iri.mean(), "iri_p90": np.percentile(iri, 90)}


def frequencies(truck, assumptions: TruckAssumptions, W_kips=None):
    """Natural frequencies [Hz] at the mean weight: envelope and (leaf) lock-up."""
    W = (W_kips or MEAN_WEIGHT_KIPS[truck]) * KIP
    v = paper_truck(truck, W, assumptions)
    env = v.natural_frequencies()
    lock = v.natural_frequencies("lockup") if assumptions.suspension == "leaf" else env
    return env, lock


def fmt_freq(f):
    return "/".join(f"{x:.1f}" for x in f)


class Timer:
    def __enter__(self):
        self.t = time.perf_counter(); return self

    def __exit__(self, *a):
        self.dt = time.perf_counter() - self.t
