"""Files of spectrum runs: the result file formats, the check of ``out`` before a run, and the
unfinished run's folder ``<out>.partial`` with its kept batches (:class:`_Partial`).
"""

from __future__ import annotations

import json
import os
from pathlib import Path

import numpy as np
import pandas as pd

from ..runstore import DamagedRunError, RunLock, RunMismatchError, checksum

__all__ = ['check_output_path', 'SUFFIXES']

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


def _same_run(stored: dict, params: dict, where: str) -> None:
    """Refuse a kept run whose parameters differ from the call's, naming what differs."""
    if stored == params:
        return
    diff = sorted(k for k in set(params) | set(stored)
                  if params.get(k) != stored.get(k) and k != "fingerprint")
    a, b = stored.get("fingerprints") or {}, params.get("fingerprints") or {}
    if "fingerprints" in diff:   # name the parts whose full definitions differ
        diff.remove("fingerprints")
        diff += [f"{k} (full definition)" for k in sorted(set(a) | set(b))
                 if a.get(k) != b.get(k)]
    raise RunMismatchError(f"{where} is a different run (differs in {diff or ['fingerprint']}); "
                           f"resume with the same arguments, or delete it")


def _lock(out: Path) -> RunLock:
    """The lock of the run of ``out``: file ``<out>.lock`` next to it, taken at once."""
    return RunLock(out.with_name(out.name + ".lock"), f"out: {out}").acquire()


class _Partial:
    """The unfinished output of a run: folder ``<out>.partial`` next to ``out``.

    It holds ``run.json`` (the run's parameters, format ``dlfkit-partial-2``) and one Parquet
    file per finished batch, ``rows-<first>-<end>.parquet`` (rows ``first .. end-1`` with every
    output column), each written under a temporary name and renamed, so a file present is
    whole. Each batch carries in its metadata its row range, the run's fingerprint and a
    checksum of its columns; on resume a batch that is damaged, renamed (range other than its
    name's), foreign (another fingerprint), edited (checksum) or holds a non-finite value is
    refused, naming the file. When the run ends the result is written to ``out`` and the
    folder removed.
    """

    FORMAT = "dlfkit-partial-2"

    def __init__(self, out: Path):
        self.out = out
        self.dir = out.with_name(out.name + ".partial")
        self.fingerprint = None

    def start(self, params: dict, resume: bool) -> list[tuple[int, int, Path]]:
        """Create the folder, or on resume check it is this run's; return the batches done."""
        run = self.dir / "run.json"
        self.fingerprint = params.get("fingerprint")
        if self.dir.exists():
            if not resume:
                raise ValueError(f"out: {self.dir} holds an unfinished run; resume it with "
                                 f"resume=True (dlfkit spectrum --resume) or delete that folder")
            try:
                stored = json.loads(run.read_text())
            except (OSError, ValueError) as exc:
                raise DamagedRunError(f"out: {run} is missing or damaged ({exc}); delete "
                                      f"{self.dir}") from None
            if not isinstance(stored, dict) or stored.get("format") != self.FORMAT \
                    or not isinstance(stored.get("params"), dict):
                raise RunMismatchError(f"out: {self.dir} was written by another dlfkit version "
                                       f"(not {self.FORMAT!r}); delete that folder")
            _same_run(stored["params"], params, f"out: {self.dir}")
        else:
            self.dir.mkdir()
            self._write_text(run, json.dumps({"format": self.FORMAT, "params": params}))
        done = []
        for f in sorted(self.dir.glob("rows-*")):
            if f.name.endswith(".tmp"):
                continue              # a write cut short: its rows are run again
            parts = f.name.removesuffix(".parquet").split("-")
            if not f.name.endswith(".parquet") or len(parts) != 3 \
                    or not all(x.isdigit() for x in parts[1:]) or int(parts[1]) >= int(parts[2]):
                raise DamagedRunError(f"out: {f} is not a batch this run wrote (a batch is "
                                      f"rows-<first>-<end>.parquet); remove it and resume")
            done.append((int(parts[1]), int(parts[2]), f))
        return done

    def _write_text(self, path, text):
        tmp = path.with_name(path.name + ".tmp")
        tmp.write_text(text)
        os.replace(tmp, path)

    def add(self, r0: int, r1: int, rows: pd.DataFrame) -> None:
        """Keep the finished rows ``r0 .. r1-1`` with their range, fingerprint and checksum."""
        import pyarrow as pa
        import pyarrow.parquet as pq
        path = self.dir / f"rows-{r0:012d}-{r1:012d}.parquet"
        tmp = path.with_name(path.name + ".tmp")
        meta = {"rows": [r0, r1], "fingerprint": self.fingerprint,
                "checksum": checksum({c: rows[c].to_numpy() for c in rows.columns})}
        table = pa.Table.from_pandas(rows, preserve_index=False)
        table = table.replace_schema_metadata({**(table.schema.metadata or {}),
                                               b"dlfkit-batch": json.dumps(meta).encode()})
        try:
            pq.write_table(table, tmp)
            os.replace(tmp, path)
        except OSError as exc:
            if tmp.exists():
                tmp.unlink()
            raise OSError(f"out: cannot keep the batch {path}: {exc.strerror or exc}") from None

    def finish(self, result: "SpectrumResult") -> None:
        """Write the whole result to ``out`` and remove the folder."""
        import shutil
        result.save(self.out)
        shutil.rmtree(self.dir)


def _read_batch(path, r0, r1, fingerprint=None, columns=()) -> pd.DataFrame:
    """A kept batch, checked: whole, its own range, this run's, unedited, finite."""
    import pyarrow.parquet as pq
    again = "; delete it and resume (its rows will be run again)"
    try:
        table = pq.read_table(path)
        rows = table.to_pandas()
    except Exception as exc:   # noqa: BLE001 - any damage: say which file
        raise DamagedRunError(f"out: the kept batch {path} is damaged ({exc}){again}") from None
    try:
        meta = json.loads((table.schema.metadata or {})[b"dlfkit-batch"])
        got_rows, got_fp, got_sum = meta["rows"], meta["fingerprint"], meta["checksum"]
    except (KeyError, TypeError, ValueError):
        raise DamagedRunError(f"out: the kept batch {path} carries no row range, fingerprint "
                              f"and checksum (not written by this run){again}") from None
    if got_rows != [r0, r1]:
        raise DamagedRunError(f"out: the kept batch {path} holds rows {got_rows[0]}..{got_rows[1]}"
                              f" - 1, not those of its name (renamed?){again}")
    if got_fp != fingerprint:
        raise DamagedRunError(f"out: the kept batch {path} belongs to another run (its "
                              f"fingerprint differs){again}")
    if len(rows) != r1 - r0 or any(c not in rows for c in (*_COLUMNS, *columns)):
        raise DamagedRunError(f"out: the kept batch {path} is incomplete{again}")
    if checksum({c: rows[c].to_numpy() for c in rows.columns}) != got_sum:
        raise DamagedRunError(f"out: the kept batch {path} was changed after it was written "
                              f"(checksum){again}")
    for c in rows.columns:
        v = rows[c].to_numpy()
        if v.dtype.kind == "f" and not np.isfinite(v).all():
            raise DamagedRunError(f"out: the kept batch {path} has non-finite values in column "
                                  f"{c!r}{again}")
    return rows
