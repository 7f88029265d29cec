"""Large temporary arrays without a page fault each, in workers that trim memory eagerly.

Dask's workers start with ``MALLOC_TRIM_THRESHOLD_=65536`` (its setting
``distributed.nanny.pre-spawn-environ``), to give freed memory back to the system. Setting it
also fixes glibc's threshold for serving an allocation by a fresh ``mmap`` at 128 KiB (it no
longer adapts), so every array of a crossing's set-up over that size is mapped, zero-filled by
the kernel page by page, and unmapped again when freed. Measured on this project's lifetime
run (50 days of the paper's grillage and traffic, one process): 25 s normally, 50 s with that
variable set, 15 s of it in the kernel (``docs/speed.md``).

:func:`large_arrays` lifts both thresholds while a block of work runs (the block's own peak is
what the run's memory bound already counts) and after it gives the freed memory back
(``malloc_trim``) and restores the trim threshold the process was started with. It does
nothing where the C library is not glibc, or where no threshold was set.
"""

from __future__ import annotations

import contextlib
import ctypes
import ctypes.util
import os
import sys
import threading

__all__ = ["large_arrays"]

# glibc's mallopt parameters (malloc.h)
_M_TRIM_THRESHOLD = -1
_M_MMAP_THRESHOLD = -3
#: While a block runs: arrays below this come from the heap [bytes] (glibc's own dynamic
#: ceiling, 32 MiB on 64-bit), and freed memory stays until this much is free at its top.
_MMAP_WHILE = 32 * 1024**2
_TRIM_WHILE = 512 * 1024**2
#: glibc's static mmap threshold, restored after [bytes].
_MMAP_DEFAULT = 128 * 1024

_LOCK = threading.Lock()
_STATE = {"depth": 0, "libc": None}


def _libc():
    if _STATE["libc"] is None:
        lib = False
        if sys.platform.startswith("linux"):
            try:
                cand = ctypes.CDLL(ctypes.util.find_library("c") or "libc.so.6")
                lib = cand if hasattr(cand, "mallopt") and hasattr(cand, "malloc_trim") \
                    else False
            except OSError:
                lib = False
        _STATE["libc"] = lib
    return _STATE["libc"]


def _trimming() -> int | None:
    """The trim threshold the process was started with [bytes], or None if unset."""
    raw = os.environ.get("MALLOC_TRIM_THRESHOLD_")
    try:
        return int(raw) if raw else None
    except ValueError:
        return None


@contextlib.contextmanager
def large_arrays():
    """Run the body with glibc's thresholds lifted, if this process set them low (a Dask
    worker); nested and concurrent uses lift once and restore when the last one ends."""
    trim = _trimming()
    lib = _libc() if trim is not None else False
    if not lib:
        yield
        return
    with _LOCK:
        if _STATE["depth"] == 0:
            lib.mallopt(_M_MMAP_THRESHOLD, _MMAP_WHILE)
            lib.mallopt(_M_TRIM_THRESHOLD, _TRIM_WHILE)
        _STATE["depth"] += 1
    try:
        yield
    finally:
        with _LOCK:
            _STATE["depth"] -= 1
            if _STATE["depth"] == 0:
                lib.mallopt(_M_MMAP_THRESHOLD, _MMAP_DEFAULT)
                lib.mallopt(_M_TRIM_THRESHOLD, trim)
                lib.malloc_trim(0)
