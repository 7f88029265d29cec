"""Shared helpers for the calibration scripts (docs/calibration.md).

Nothing here changes dlfkit: it calls the public API (dlf_spectrum, RoadProfile, paper_truck) and,
for the tire-damping study only, re-runs dlf_spectrum's own pipeline (its private ``_draws`` and
``_sample_profiles``) with a vehicle modifier, so that those runs share the exact weights, roughness
draws and profile phases of dlf_spectrum with the same seed (common random numbers; checked by
``check_custom_equals_spectrum``).

Statistics reported for every run
---------------------------------
* mean, sd of the DLF over all crossings;
* se_mean: standard error of the mean from the sample, clustered by weight (a and n are drawn per
  weight, so the crossings of one weight are correlated): sd(per-weight means) / sqrt(n_weights);
* se_sd: bootstrap (over weights, 400 resamples) standard error of the SD;
* lift: fraction of crossings in which at least one wheel (axle group) lost contact;
* p95.
"""

from __future__ import annotations

import dataclasses
import time

import numpy as np
import pandas as pd

import dlfkit
from dlfkit.bridges.simple import Bridge
from dlfkit.montecarlo import SpectrumOptions, _draws, _sample_profiles, dlf_spectrum
from dlfkit.vehicles.paper_trucks import TruckAssumptions, paper_truck
from dlfkit.simulation import simulate
from dlfkit.units import INCH, KIP, LB_PER_IN, MPH

TRUCKS = ("S2", "S3", "T4", "T5")
PAPER = {"S2": (1.288, 0.184), "S3": (1.249, 0.168), "T4": (1.179, 0.096), "T5": (1.271, 0.171)}
MEAN_WEIGHT_KIPS = {"S2": 15.26, "S3": 26.35, "T4": 27.99, "T5": 44.41}


def options(*, assumptions=None, **kw) -> SpectrumOptions:
    """SpectrumOptions with TruckAssumptions fields allowed directly in ``kw``."""
    afields = {f.name for f in dataclasses.fields(TruckAssumptions)}
    a_kw = {k: kw.pop(k) for k in list(kw) if k in afields}
    base = assumptions or TruckAssumptions()
    return SpectrumOptions(assumptions=dataclasses.replace(base, **a_kw), **kw)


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


def run(truck, opt: SpectrumOptions, n_weights, n_profiles, seed, modify=None) -> pd.DataFrame:
    """One spectrum's per-crossing frame; ``modify(vehicle) -> vehicle`` for direct builds."""
    if modify is None:
        return dlf_spectrum(truck, n_weights, n_profiles, seed=seed, options=opt,
                            progress=False).frame
    return run_custom(truck, opt, n_weights, n_profiles, seed, modify)


def run_custom(truck, opt, n_weights, n_profiles, seed, modify, batch=250) -> pd.DataFrame:
    """dlf_spectrum's pipeline with each vehicle passed through ``modify`` (same CRN)."""
    bridge = Bridge.paper_example()
    frame = _draws(truck, n_weights, n_profiles, seed, opt)
    length = paper_truck(truck, frame["gross_weight_n"].iloc[0], opt.assumptions).length
    mx, ms, lift = [], [], []
    for s in range(0, len(frame), batch):
        part = frame.iloc[s:s + batch]
        trucks = [modify(paper_truck(truck, w, opt.assumptions)) for w in part["gross_weight_n"]]
        prof = _sample_profiles(part, opt, bridge, length)
        res = simulate(trucks, bridge, opt.speed, prof, approach_length=opt.approach_length,
                       dt=opt.dt, lift_off=opt.lift_off, history=False)
        mx.append(res.max_dynamic); ms.append(res.max_static)
        lift.append(np.isfinite(res.lift_off_time).any(axis=1))
    frame["max_dynamic_m"] = np.concatenate(mx)
    frame["max_static_m"] = np.concatenate(ms)
    frame["dlf"] = frame["max_dynamic_m"] / frame["max_static_m"]
    frame["lift_off"] = np.concatenate(lift)
    return frame


def tire_damping_ratio(zeta):
    """A ``modify`` that adds tire dampers c = 2 zeta sqrt(k_t m_axle) to every axle group."""
    def modify(v):
        kt = np.asarray(v.tire_stiffness, float)
        m = np.asarray(v.axle_masses, float)
        return dataclasses.replace(v, tire_damping=tuple(2.0 * zeta * np.sqrt(kt * m)))
    return modify


def check_custom_equals_spectrum(truck="S2", seed=1):
    opt = SpectrumOptions()
    a = run(truck, opt, 4, 2, seed)["dlf"].to_numpy()
    b = run_custom(truck, opt, 4, 2, seed, lambda v: v)["dlf"].to_numpy()
    return float(np.max(np.abs(a - b)))


def deck_iri(frame: pd.DataFrame, opt: SpectrumOptions, length=300.0, dx=0.025, seed=0):
    """IRI [m/km] of one deck per sampled spectrum (a_m3, n as used, i.e. after the reading)."""
    per_w = frame.drop_duplicates("weight_index")
    prof = dlfkit.RoadProfile.from_psd(per_w["a_m3"].to_numpy(), per_w["n"].to_numpy(),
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


# ------------------------------------------------------------------------------------------------
# Named configurations used in docs/calibration.md: (SpectrumOptions kwargs, tire damping ratio)
# ------------------------------------------------------------------------------------------------
CONFIGS = {
    # dlfkit defaults: Table 4 read literally (Eq 15, cycles/m), leaf springs, no tire damping
    "literal": ({}, 0.0),
    # the baseline of the one-at-a-time study: rad/m reading, Eq 15 amplitudes, leaf springs
    "radians-leaf": ({"psd_frequency": "radians"}, 0.0),
    # candidates (leaf springs [P] everywhere; tire damping ratio is the second element)
    "C1": ({"psd_frequency": "radians", "tire_rate": 5000 * LB_PER_IN}, 0.03),
    "C2": ({"psd_frequency": "radians", "tire_rate": 5000 * LB_PER_IN}, 0.05),
    "C3": ({"psd_frequency": "radians", "tires_other_axle": 2}, 0.03),
    "C4": ({"convention": "one-sided", "tire_rate": 5000 * LB_PER_IN}, 0.03),
    "C5": ({"psd_frequency": "radians", "tire_rate": 5000 * LB_PER_IN, "t4_axles": (1, 2, 1),
            "tractor_cg_fraction": 0.3}, 0.03),
    "C6": ({"psd_frequency": "radians", "tire_rate": 5000 * LB_PER_IN,
            "spring_rate_trailer": 4000 * LB_PER_IN}, 0.03),
    "C7": ({"psd_frequency": "radians", "tire_rate": 5000 * LB_PER_IN,
            "decay_length": 0.25 * INCH}, 0.03),
    "C8": ({"psd_frequency": "radians", "tire_rate": 5000 * LB_PER_IN, "friction_ratio": 0.05},
           0.03),
    "C9": ({"psd_frequency": "radians", "tires_other_axle": 2, "decay_length": 0.25 * INCH},
           0.03),
}


def config(name):
    kw, zt = CONFIGS[name]
    return options(**dict(kw)), zt
