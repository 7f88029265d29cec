"""The target of a calibration (:func:`read_target`) and the statistics of one spectrum.
"""

from __future__ import annotations

import math
import os
from pathlib import Path

import numpy as np
import pandas as pd

from ..vehicles.paper_trucks import PAPER_TRUCKS

__all__ = ['read_target', 'spectrum_statistics', 'STATISTICS']

#: Statistics a target may give per truck (besides percentiles ``pXX``, 0 < XX < 100).
STATISTICS = ("mean", "sd", "lift_off_fraction")


#: Seed-sequence key of the bootstrap over weights.
_KEY_BOOT = 14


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

    Raises
    ------
    ValueError
        Naming truck, column and value (and the file) for a cell that is not a number or a
        statistic no spectrum can have: a mean outside [1, 3], an SD outside [0, 2], a
        lift-off fraction outside [0, 1], a percentile outside [0.5, 5], percentiles of a
        truck out of order.
    """
    where = ""                # the file, in messages about its cells
    if isinstance(target, (str, os.PathLike)):
        path = Path(target)
        where = f" {path}"
        if not path.exists():
            raise FileNotFoundError(f"target: {path}: no such file")
        try:
            target = pd.read_csv(path, comment="#")
        except (pd.errors.ParserError, pd.errors.EmptyDataError, UnicodeDecodeError) as exc:
            raise ValueError(f"target: cannot read {path} as CSV ({exc})") from None
    if not isinstance(target, pd.DataFrame):
        raise TypeError(f"target must be a DataFrame or a CSV file, got {type(target).__name__}")
    t = target.copy()
    t.columns = [str(c) for c in t.columns]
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
    for c in t.columns:       # the first cell that is not a number, by truck and column
        for truck, v in t[c].items():
            try:
                float(v)
            except (TypeError, ValueError):
                raise ValueError(f"target{where}: {truck} {c} = {v!r} is not a number") \
                    from None
    t = t.astype(float)
    for c in stats:
        if t[c].isna().all():
            raise ValueError(f"target: column {c!r} has no values")
        v = t[c].dropna().to_numpy()
        if not np.isfinite(v).all():
            raise ValueError(f"target: column {c!r} has non-finite values")
    for c in t.columns:
        if c.endswith("_se") and (t[c].dropna() < 0).any():
            raise ValueError(f"target: column {c!r} must be >= 0")
    _check_reachable(t, stats, where)
    return t


#: What a DLF statistic can be [-]: a crossing's DLF is at least about 1 (the dynamic peak
#: is the static one plus the vibration's) and no bridge reaches a mean of 3.
_STAT_RANGE = {"mean": (1.0, 3.0), "sd": (0.0, 2.0), "lift_off_fraction": (0.0, 1.0)}
_PERCENTILE_RANGE = (0.5, 5.0)


def _check_reachable(t: pd.DataFrame, stats, where: str) -> None:
    """Refuse targets no spectrum can have, before anything runs."""
    for c in stats:
        lo, hi = _STAT_RANGE.get(c, _PERCENTILE_RANGE)
        for truck, v in t[c].dropna().items():
            if not lo <= v <= hi:
                raise ValueError(f"target{where}: {truck} {c} = {v:g} is impossible for a DLF "
                                 f"statistic; {c} must be in [{lo:g}, {hi:g}]")
    pct = sorted((float(c[1:]), c) for c in stats if _is_percentile(c))
    for truck in t.index:
        got = [(c, t.loc[truck, c]) for _, c in pct if not pd.isna(t.loc[truck, c])]
        for (c1, v1), (c2, v2) in zip(got, got[1:]):
            if v2 < v1:
                raise ValueError(f"target{where}: {truck}'s percentiles are out of order "
                                 f"({c1} = {v1:g} > {c2} = {v2:g})")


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
