"""Input checks shared by every module: each error names the parameter and the allowed range."""

from __future__ import annotations

import numpy as np

__all__ = ["positive", "nonnegative", "in_range", "finite_array", "as_float"]


def as_float(name: str, value) -> float:
    """Return ``value`` as a finite Python float, or raise naming ``name``."""
    try:
        out = float(value)
    except (TypeError, ValueError):
        raise TypeError(f"{name} must be a real number, got {value!r}") from None
    if not np.isfinite(out):
        raise ValueError(f"{name} must be finite, got {out}")
    return out


def positive(name: str, value, unit: str = "") -> float:
    """Return ``value`` if it is a finite number > 0, else raise a ValueError naming it."""
    out = as_float(name, value)
    if out <= 0.0:
        raise ValueError(f"{name} must be > 0{' ' + unit if unit else ''}, got {out}")
    return out


def nonnegative(name: str, value, unit: str = "") -> float:
    """Return ``value`` if it is a finite number >= 0, else raise a ValueError naming it."""
    out = as_float(name, value)
    if out < 0.0:
        raise ValueError(f"{name} must be >= 0{' ' + unit if unit else ''}, got {out}")
    return out


def in_range(name: str, value, lo: float, hi: float, *, lo_open: bool = False,
             hi_open: bool = False) -> float:
    """Return ``value`` if it lies in the interval lo..hi (ends open or closed as asked)."""
    out = as_float(name, value)
    bad = (out <= lo if lo_open else out < lo) or (out >= hi if hi_open else out > hi)
    if bad:
        left, right = "(" if lo_open else "[", ")" if hi_open else "]"
        raise ValueError(f"{name} must be in {left}{lo}, {hi}{right}, got {out}")
    return out


def finite_array(name: str, value, *, ndim: tuple[int, ...] | None = None) -> np.ndarray:
    """Return ``value`` as a float array with no NaN or infinity, optionally of given ndim."""
    arr = np.asarray(value, dtype=float)
    if ndim is not None and arr.ndim not in ndim:
        raise ValueError(f"{name} must have {' or '.join(map(str, ndim))} dimension(s), "
                         f"got shape {arr.shape}")
    if arr.size and not np.all(np.isfinite(arr)):
        raise ValueError(f"{name} must contain only finite values (no NaN or inf)")
    return arr
