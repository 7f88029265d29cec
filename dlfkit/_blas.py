"""One BLAS thread while dlfkit's engine sets a crossing up.

A crossing's set-up is hundreds of operations on tiny matrices (a 2 x 2 matrix exponential per
bridge mode, a vehicle's assembly, small solves). OpenBLAS runs them on all its threads, and on a
machine whose cores are busy (a class on one server, a test suite, helper processes) its threads
wait for one another: measured on 2 busy cores, a lifetime run's event cost 53-100 ms of CPU
with OpenBLAS's default 2 threads and 26 ms with one (``docs/speed.md``). The matrices are far
too small to gain from threads, so the engine holds BLAS to one thread while it runs
(threadpoolctl, the library scikit-learn uses for this), and gives the caller's setting back
after. The results do not change: each product's sums run in the same order either way (the
tests hold runs bit for bit against Dask workers, which start with ``OPENBLAS_NUM_THREADS=1``).

Calls may nest and overlap from several threads: the first to enter limits, the last to leave
restores.
"""

from __future__ import annotations

import functools
import threading

__all__ = ["one_blas_thread", "single_blas_thread"]

_LOCK = threading.Lock()
_STATE = {"depth": 0, "limit": None, "controller": None}


def _controller():
    """The process's ThreadpoolController, made after scipy's BLAS is loaded (it sees only the
    libraries loaded when it is made)."""
    if _STATE["controller"] is None:
        import scipy.linalg  # noqa: F401 - loads scipy's own OpenBLAS
        from threadpoolctl import ThreadpoolController
        _STATE["controller"] = ThreadpoolController()
    return _STATE["controller"]


def _enter():
    with _LOCK:
        if _STATE["depth"] == 0:
            _STATE["limit"] = _controller().limit(limits=1, user_api="blas")
        _STATE["depth"] += 1


def _exit():
    with _LOCK:
        _STATE["depth"] -= 1
        if _STATE["depth"] == 0:
            limit, _STATE["limit"] = _STATE["limit"], None
            limit.restore_original_limits()


class single_blas_thread:
    """Context manager: BLAS on one thread inside, the caller's setting restored after."""

    def __enter__(self):
        _enter()
        return self

    def __exit__(self, *exc):
        _exit()
        return False


def one_blas_thread(fn):
    """Decorator: ``fn`` runs inside :class:`single_blas_thread`."""
    @functools.wraps(fn)
    def wrapper(*args, **kwargs):
        with single_blas_thread():
            return fn(*args, **kwargs)
    return wrapper
