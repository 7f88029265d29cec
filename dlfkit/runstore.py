"""The run store shared by spectrum and calibration runs: fingerprints, checksums, locks.

A run kept on disk (a spectrum's ``out`` with its ``<out>.partial`` folder, a calibration's
``out`` folder) may be resumed only by a call with the same configuration: every number that
can change a result. :func:`fingerprint` hashes the full definition of everything a run
depends on (:func:`describe`: a frozen dataclass by all its init fields, arrays by their
bytes, floats exactly, a callable by module and qualified name), so two bridges with the same
frequencies but different EI and m, or two responses 40 µm apart, differ. What cannot be
identified (a lambda, a closure, an object with no stable description) is refused with an
:class:`UnidentifiableError` when a run is to be kept or resumed, never guessed.

:class:`RunLock` keeps a second process from resuming the same run at the same time: it is
refused with a :class:`RunLockedError` naming the lock and the process holding it.
"""

from __future__ import annotations

import dataclasses
import enum
import functools
import hashlib
import json
import math
import os
import socket
import types
from pathlib import Path

import numpy as np

__all__ = ["describe", "fingerprint", "checksum", "RunLock", "UnidentifiableError",
           "RunMismatchError", "DamagedRunError", "RunLockedError"]


class UnidentifiableError(TypeError):
    """A part of a run's configuration that cannot be identified (so a resume cannot be checked)."""


class RunMismatchError(ValueError):
    """A kept run (or a finished ``out``) holds another configuration than the call's."""


class DamagedRunError(ValueError):
    """A kept file of a run is damaged, renamed, foreign or holds non-finite values."""


class RunLockedError(RuntimeError):
    """Another process holds the run (its lock)."""


def _callable_name(obj, where: str) -> dict:
    """Module and qualified name of a module-level function or class, else refuse."""
    mod = getattr(obj, "__module__", None)
    qual = getattr(obj, "__qualname__", None)
    if not mod or not qual or "<lambda>" in qual or "<locals>" in qual:
        raise UnidentifiableError(
            f"{where}: {obj!r} cannot be identified (a lambda or a function defined inside "
            f"another); a kept or resumed run needs a module-level function or class, so "
            f"that the same name means the same factory")
    return {"callable": f"{mod}:{qual}"}


def describe(obj, where: str = "configuration"):
    """A canonical, JSON-serialisable description of ``obj`` that identifies it fully.

    Numbers are exact (floats by ``float.hex``, a whole float as its int), arrays by dtype,
    shape and the SHA-256 of their bytes, dataclasses by their type and every field given at
    construction (derived fields follow from those), other objects by their type and whole
    ``__dict__``, mappings by sorted keys, module-level functions and classes by module and
    qualified name, ``functools.partial`` by its function and arguments.

    Parameters
    ----------
    obj : object
        What to describe.
    where : str
        How to name ``obj`` in an error [-].

    Returns
    -------
    object
        Plain JSON data.

    Raises
    ------
    UnidentifiableError
        For a lambda, a closure, or an object of a kind with no stable description.
    """
    if obj is None or isinstance(obj, (bool, np.bool_, str)):
        return obj if not isinstance(obj, np.bool_) else bool(obj)
    if isinstance(obj, (int, np.integer)):
        return int(obj)
    if isinstance(obj, (float, np.floating)):
        f = float(obj)
        # a whole float as the int it equals: 2 and 2.0 are the same span count or rate
        if math.isfinite(f) and f.is_integer() and abs(f) < 2.0**53:
            return int(f)
        return {"float": f.hex()}
    if isinstance(obj, enum.Enum):
        return {"enum": f"{type(obj).__module__}:{type(obj).__qualname__}.{obj.name}"}
    if isinstance(obj, np.ndarray):
        if obj.dtype.kind == "O":
            return {"object_array": list(obj.shape),
                    "items": [describe(x, where) for x in obj.ravel()]}
        a = np.ascontiguousarray(obj)
        return {"array": a.dtype.str, "shape": list(a.shape),
                "sha256": hashlib.sha256(a.tobytes()).hexdigest()}
    if isinstance(obj, (list, tuple)):
        return [describe(x, f"{where}[{i}]") for i, x in enumerate(obj)]
    if isinstance(obj, dict):
        return {"dict": [[describe(k, where), describe(v, f"{where}[{k!r}]")]
                         for k, v in sorted(obj.items(), key=lambda kv: repr(kv[0]))]}
    if isinstance(obj, functools.partial):
        return {"partial": describe(obj.func, f"{where}.func"),
                "args": describe(list(obj.args), f"{where}.args"),
                "keywords": describe(dict(obj.keywords), f"{where}.keywords")}
    if isinstance(obj, (types.FunctionType, types.BuiltinFunctionType, type)):
        return _callable_name(obj, where)
    if isinstance(obj, types.MethodType):
        return {"method": describe(obj.__func__, where),
                "self": describe(obj.__self__, f"{where}.__self__")}
    if dataclasses.is_dataclass(obj):
        t = _callable_name(type(obj), where)
        return {"dataclass": t["callable"],
                "fields": {f.name: describe(getattr(obj, f.name), f"{where}.{f.name}")
                           for f in dataclasses.fields(obj) if f.init}}
    state = getattr(obj, "__dict__", None)
    if isinstance(state, dict) and not isinstance(obj, types.ModuleType):
        # a plain object (a user's bridge class, say) by its type and its whole state
        t = _callable_name(type(obj), where)
        return {"object": t["callable"],
                "state": {k: describe(v, f"{where}.{k}") for k, v in sorted(state.items())}}
    raise UnidentifiableError(
        f"{where}: cannot identify a {type(obj).__module__}.{type(obj).__qualname__} for a "
        f"kept or resumed run (only numbers, text, arrays, dataclasses and module-level "
        f"functions or classes are identified)")


def fingerprint(description) -> str:
    """SHA-256 (hex) of a :func:`describe` result (or any plain JSON data).

    Parameters
    ----------
    description : object
        Plain JSON data, e.g. ``describe(...)`` of every part of a run.

    Returns
    -------
    str
        64 hexadecimal digits.
    """
    text = json.dumps(description, sort_keys=True, separators=(",", ":"), allow_nan=False)
    return hashlib.sha256(text.encode()).hexdigest()


def checksum(columns: dict) -> str:
    """SHA-256 (hex) of some named columns: their names, dtypes, shapes and bytes.

    Parameters
    ----------
    columns : dict of str to array_like
        Column name -> values; text columns are hashed by their UTF-8 text.

    Returns
    -------
    str
        64 hexadecimal digits.
    """
    h = hashlib.sha256()
    for name in sorted(columns):
        a = np.asarray(columns[name])
        h.update(name.encode() + b"\0")
        if a.dtype.kind in "OUS":
            h.update("\x1f".join(map(str, a.tolist())).encode() + b"\0")
        else:
            a = np.ascontiguousarray(a)
            h.update(f"{a.dtype.str}{a.shape}".encode() + a.tobytes())
    return h.hexdigest()


class RunLock:
    """An exclusive lock on a kept run, so two processes never resume it at once.

    The lock is ``fcntl.flock`` on the file ``path`` (released by the system when the process
    ends, even on SIGKILL, so a crashed run never leaves a stale lock); where ``fcntl`` does not
    exist the file is created with ``O_CREAT | O_EXCL``. A second process is refused at once
    with a :class:`RunLockedError` naming the file and the process that holds it. The file is
    removed on release.

    Parameters
    ----------
    path : str or pathlib.Path
        The lock file.
    what : str
        How to name the run in the message [-].
    """

    def __init__(self, path, what: str = "this run"):
        self.path, self.what = Path(path), what
        self._fd = None

    def acquire(self) -> "RunLock":
        """Take the lock or raise :class:`RunLockedError`.

        Returns
        -------
        RunLock
            ``self``.
        """
        try:
            import fcntl
        except ImportError:          # pragma: no cover - not POSIX
            fcntl = None
        while True:
            if fcntl is None:        # pragma: no cover
                try:
                    fd = os.open(self.path, os.O_CREAT | os.O_EXCL | os.O_RDWR, 0o644)
                except FileExistsError:
                    raise self._busy() from None
            else:
                fd = os.open(self.path, os.O_CREAT | os.O_RDWR, 0o644)
                try:
                    fcntl.flock(fd, fcntl.LOCK_EX | fcntl.LOCK_NB)
                except OSError:
                    os.close(fd)
                    raise self._busy() from None
                # the holder may have removed the file between our open and our lock: then
                # we hold a lock on a file nobody else sees; take the new one instead
                try:
                    same = os.fstat(fd).st_ino == os.stat(self.path).st_ino
                except FileNotFoundError:
                    same = False
                if not same:
                    os.close(fd)
                    continue
            os.ftruncate(fd, 0)
            os.write(fd, f"{os.getpid()} {socket.gethostname()}\n".encode())
            self._fd = fd
            return self

    def _busy(self) -> RunLockedError:
        try:
            holder = self.path.read_text().strip() or "unknown"
        except OSError:
            holder = "unknown"
        return RunLockedError(
            f"{self.what} is in use by another process (pid and host: {holder}; lock "
            f"{self.path}); wait for it to finish, or stop it, then resume")

    def release(self) -> None:
        """Remove the lock file and release the lock (does nothing if not held)."""
        if self._fd is None:
            return
        try:
            self.path.unlink()
        except FileNotFoundError:
            pass
        os.close(self._fd)
        self._fd = None

    def __enter__(self):
        return self if self._fd is not None else self.acquire()

    def __exit__(self, *exc):
        self.release()
