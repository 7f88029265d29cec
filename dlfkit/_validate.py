"""Input checks shared by every module: each error names the parameter and the allowed range.

Numbers refuse booleans (``True`` is not a speed) and text (``"20"`` is not a speed either): a
``TypeError`` naming the parameter. Out-of-range values give a ``ValueError`` naming the
parameter, the allowed range and the value received.
"""

from __future__ import annotations

import difflib
import numbers

import numpy as np

__all__ = ["positive", "nonnegative", "in_range", "finite_array", "as_float", "flag", "integer",
           "check_keywords"]


def _unit(unit: str) -> str:
    return f" {unit}" if unit else ""


def _is_bool(value) -> bool:
    return isinstance(value, (bool, np.bool_))


def as_float(name: str, value, expect: str = "") -> float:
    """Return ``value`` as a finite Python float, or raise naming ``name``.

    ``expect`` (e.g. ``"> 0 m/s"``) is added to the message of a value that is not a number.
    """
    what = f"a real number{' ' + expect if expect else ''}"
    if _is_bool(value) or isinstance(value, (str, bytes)):
        raise TypeError(f"{name} must be {what}, got {value!r} ({type(value).__name__})")
    if isinstance(value, np.ndarray) and value.ndim == 0:
        value = value[()]
        if _is_bool(value):
            raise TypeError(f"{name} must be {what}, got {value!r} (bool)")
    try:
        out = float(value)
    except (TypeError, ValueError, OverflowError):
        raise TypeError(f"{name} must be {what}, got {value!r} "
                        f"({type(value).__name__})") from None
    if not np.isfinite(out):
        raise ValueError(f"{name} must be finite{' and ' + expect if expect else ''}, got {out}")
    return out


def positive(name: str, value, unit: str = "") -> float:
    """Return ``value`` if it is a finite number > 0, else raise a ValueError naming it."""
    out = as_float(name, value, f"> 0{_unit(unit)}")
    if out <= 0.0:
        raise ValueError(f"{name} must be > 0{_unit(unit)}, got {out:g}")
    return out


def nonnegative(name: str, value, unit: str = "") -> float:
    """Return ``value`` if it is a finite number >= 0, else raise a ValueError naming it."""
    out = as_float(name, value, f">= 0{_unit(unit)}")
    if out < 0.0:
        raise ValueError(f"{name} must be >= 0{_unit(unit)}, got {out:g}")
    return out


def in_range(name: str, value, lo: float, hi: float, *, lo_open: bool = False,
             hi_open: bool = False, unit: str = "") -> float:
    """Return ``value`` if it lies in the interval lo..hi (ends open or closed as asked)."""
    left, right = "(" if lo_open else "[", ")" if hi_open else "]"
    interval = f"in {left}{lo:g}, {hi:g}{right}{_unit(unit)}"
    out = as_float(name, value, interval)
    bad = (out <= lo if lo_open else out < lo) or (out >= hi if hi_open else out > hi)
    if bad:
        raise ValueError(f"{name} must be {interval}, got {out:g}")
    return out


def finite_array(name: str, value, *, ndim: tuple[int, ...] | None = None,
                 allow_bool: bool = False) -> np.ndarray:
    """Return ``value`` as a float array with no NaN or infinity, optionally of given ndim.

    Text and (unless ``allow_bool``) boolean arrays are refused with a TypeError naming ``name``.
    """
    raw = value if isinstance(value, np.ndarray) else None
    if raw is None:
        if _is_bool(value) or isinstance(value, (str, bytes)):
            raise TypeError(f"{name} must be numbers, got {value!r}")
        try:
            raw = np.asarray(value)
        except (TypeError, ValueError):
            raise TypeError(f"{name} must be an array of numbers, got {value!r}") from None
    if raw.dtype.kind in "USV" or (raw.dtype.kind == "b" and not allow_bool):
        raise TypeError(f"{name} must be numbers, got an array of {raw.dtype} values")
    if raw.dtype.kind == "O" and any(_is_bool(v) or isinstance(v, (str, bytes))
                                     for v in raw.ravel()[:10000]):
        raise TypeError(f"{name} must be numbers, got text or booleans in it")
    if raw.dtype.kind == "c":
        raise TypeError(f"{name} must be real numbers, got complex values")
    try:
        arr = np.asarray(raw, dtype=float)
    except (TypeError, ValueError, OverflowError):
        raise TypeError(f"{name} must be an array of real numbers, got {value!r}") from None
    if ndim is not None and arr.ndim not in ndim:
        raise ValueError(f"{name} must have {' or '.join(map(str, ndim))} dimension(s), "
                         f"got shape {arr.shape}")
    if arr.size and not np.all(np.isfinite(arr)):
        raise ValueError(f"{name} must contain only finite values (no NaN or inf)")
    return arr


def flag(name: str, value) -> bool:
    """Return ``value`` if it is a real boolean (``bool`` or ``numpy.bool_``), else TypeError.

    ``"no"``, ``None``, ``0`` and ``1`` are refused: a flag given as text or a number is almost
    always a mistake (``"no"`` is truthy).
    """
    if not _is_bool(value):
        raise TypeError(f"{name} must be True or False, got {value!r} ({type(value).__name__})")
    return bool(value)


def integer(name: str, value, lo: int | None = None, hi: int | None = None) -> int:
    """Return ``value`` as a Python int in ``[lo, hi]`` (either end may be None).

    Integers (Python or numpy) are accepted, and floats holding a whole number below 2**53
    (``1e6``); booleans, text and fractions (``2.5``) are refused with a TypeError.
    """
    rng = (f" in [{lo}, {hi}]" if lo is not None and hi is not None else
           f" >= {lo}" if lo is not None else f" <= {hi}" if hi is not None else "")
    what = f"a whole number{rng}"
    if _is_bool(value) or isinstance(value, (str, bytes)):
        raise TypeError(f"{name} must be {what}, got {value!r} ({type(value).__name__})")
    if isinstance(value, numbers.Integral):
        out = int(value)
    elif isinstance(value, numbers.Real):
        f = float(value)
        if not (np.isfinite(f) and f.is_integer() and abs(f) < 2.0**53):
            raise TypeError(f"{name} must be {what}, got {value!r}")
        out = int(f)
    else:
        raise TypeError(f"{name} must be {what}, got {value!r} ({type(value).__name__})")
    if (lo is not None and out < lo) or (hi is not None and out > hi):
        raise ValueError(f"{name} must be {rng.strip()}, got {out}")
    return out


def check_keywords(name: str, given: dict, valid) -> None:
    """Raise a TypeError for any key of ``given`` not in ``valid``, listing the valid ones.

    ``name`` is the callable the keywords were given to, as the user would write it.
    """
    valid = sorted(valid)
    for key in given:
        if key not in valid:
            close = difflib.get_close_matches(str(key), valid, n=1)
            hint = f" (did you mean {close[0]!r}?)" if close else ""
            raise TypeError(f"unknown keyword {key!r} for {name}{hint}; valid: "
                            f"{', '.join(valid)}")
