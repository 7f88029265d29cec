"""Evaluating one candidate set: every target truck's spectrum, its statistics and plausibility,
cached by the candidate's values and sample, each appended to ``evaluations.jsonl`` as it ends.
"""

from __future__ import annotations

import json
import math
import os
import time
from pathlib import Path

import numpy as np
import pandas as pd

from ..montecarlo import SpectrumOptions, dlf_spectrum
from ..runstore import DamagedRunError, RunLock, RunMismatchError
from .parameters import _apply, _plain
from .targets import spectrum_statistics

__all__ = ['IRI_DECKS']

#: Decks per candidate on which the plausibility IRI is computed [-].
IRI_DECKS = 40


class _Exhausted(Exception):
    pass


def _key(values: dict, n_weights, n_profiles, seed) -> str:
    v = {k: (float(f"{x:.12g}") if isinstance(x, float) else _plain(x))
         for k, x in sorted(values.items())}
    return json.dumps([v, n_weights, n_profiles, seed], sort_keys=True)


def _deck_iri(frame: pd.DataFrame, opt: SpectrumOptions) -> float:
    """Median IRI [m/km] of one 300 m deck per sampled (a, n) (the first IRI_DECKS weights)."""
    from ..road import RoadProfile
    per = frame.drop_duplicates("weight_index").iloc[:IRI_DECKS]
    prof = RoadProfile.from_psd(per["a_m3"].to_numpy(), per["n"].to_numpy(), start=0.0,
                                end=300.0, dx=0.025, gamma_range=opt.gamma_range,
                                convention=opt.convention, method="fft", n_profiles=len(per),
                                seed=0)
    return float(np.median(np.atleast_1d(prof.iri())))


class _Evaluator:
    """Runs candidates (cached by their values and sample), appends rows to ``out``."""

    def __init__(self, parameters, items, trucks, options, bridge, out_file, cache):
        self.parameters, self.items, self.trucks = parameters, items, trucks
        self.options, self.bridge = options, bridge
        self.out_file, self.cache = out_file, cache
        self.stats = sorted({s for _, s, _, _ in items})
        self.iri_cache = {}
        self.scale = None          # fixed SE scale of the objective, from the nominal run
        self.weights = None
        self.bar = None
        self.runs = 0              # new or cached evaluations at the search size
        self.run = None            # the run's fingerprint, written with every evaluation

    def objective(self, row) -> float:
        if row.get("error"):
            return float("inf")
        r = np.array([row[f"{t}_{s}"] - v for t, s, v, _ in self.items])
        return float(np.sum(self.weights * (r / self.scale) ** 2))

    def __call__(self, values: dict, n_weights, n_profiles, seed, stage) -> dict:
        key = _key(values, n_weights, n_profiles, seed)
        if key in self.cache:
            row = self.cache[key]
        else:
            row = self._run(values, n_weights, n_profiles, seed, stage, key)
            self.cache[key] = row
            if self.out_file is not None:
                _append_row(self.out_file, row, self.run)
        if self.bar is not None:
            self.bar.update(1)
        return row

    def _run(self, values, n_weights, n_profiles, seed, stage, key) -> dict:
        t0 = time.perf_counter()
        row = {"key": key, "stage": stage, "n_weights": n_weights, "n_profiles": n_profiles,
               "seed": seed, "values": json.dumps({k: _plain(v) for k, v in values.items()}),
               **{f"param_{k}": _plain(v) if not isinstance(v, tuple) else str(v)
                  for k, v in values.items()}, "error": ""}
        try:
            opt, br = _apply(values, self.parameters, self.options, self.bridge)
            lifts = []
            for truck in self.trucks:
                fr = dlf_spectrum(truck, n_weights, n_profiles, bridge=br, seed=seed,
                                  options=opt, progress=False).frame
                st = spectrum_statistics(fr, self.stats)
                for s, (v, se) in st.items():
                    row[f"{truck}_{s}"], row[f"{truck}_{s}_se"] = v, se
                lifts.append(float(fr["lift_off"].mean()))
                if truck == self.trucks[0]:
                    rk = (opt.psd_frequency, opt.convention, opt.gamma_range,
                          opt.roughness_scale, opt.roughness_per, n_weights, n_profiles, seed)
                    if rk not in self.iri_cache:
                        self.iri_cache[rk] = _deck_iri(fr, opt)
                    row["iri_median"] = self.iri_cache[rk]
            row["lift_off"] = float(np.mean(lifts))
            bad = [k for k, v in row.items() if isinstance(v, float) and not math.isfinite(v)]
            if bad:           # counted as a failed candidate, never ranked
                row["error"] = f"non-finite {bad[0]} (the spectrum gave NaN or infinity)"
        except (ValueError, ArithmeticError) as exc:   # an infeasible truck or option
            row["error"] = f"{type(exc).__name__}: {exc}".replace("\n", " ")[:300]
        row["distance"] = float(np.sqrt(np.mean(
            [p.distance(values[p.name]) ** 2 for p in self.parameters])))
        row["seconds"] = time.perf_counter() - t0
        return row


def _append_row(path: Path, row: dict, run=None):
    """One JSON line per evaluation, with the run's fingerprint: a row present is whole."""
    try:
        with open(path, "a", encoding="utf-8") as fh:
            fh.write(json.dumps({"run": run, **row}, default=_plain) + "\n")
            fh.flush()
            os.fsync(fh.fileno())
    except OSError as exc:
        raise OSError(f"out: cannot append to {path}: {exc.strerror or exc}") from None


def _read_rows(path: Path, run=None) -> dict:
    """The kept evaluations of ``path``, each checked: whole, this run's, finite."""
    cache = {}
    if not path.exists():
        return cache
    again = f"; delete {path.parent} (or give another folder) and run again"
    with open(path, encoding="utf-8") as fh:
        for i, line in enumerate(fh, 1):
            if not line.endswith("\n"):
                break                   # a cut-off last line: run that candidate again
            try:
                row = json.loads(line)
            except json.JSONDecodeError as exc:
                raise DamagedRunError(f"out: {path}, line {i}: damaged ({exc.msg}){again}") \
                    from None
            if not isinstance(row, dict) or not isinstance(row.get("key"), str):
                raise DamagedRunError(f"out: {path}, line {i}: not an evaluation{again}")
            if row.pop("run", None) != run:
                raise DamagedRunError(f"out: {path}, line {i}: an evaluation of another run "
                                      f"(its fingerprint differs){again}")
            if not row.get("error"):
                bad = [k for k, v in row.items() if isinstance(v, float) and not math.isfinite(v)]
                if bad:
                    raise DamagedRunError(f"out: {path}, line {i}: non-finite {bad[0]!r} in an "
                                          f"evaluation that did not fail{again}")
            cache[row["key"]] = row
    return cache


def _open_out(out: Path, settings: dict, resume: bool):
    """Lock the folder ``out``; on resume check it is this run's and read its evaluations.

    Returns the held :class:`RunLock`, the evaluations file and the kept evaluations by key.
    """
    if out.exists() and not out.is_dir():
        raise ValueError(f"out: {out} is not a folder")
    out.mkdir(parents=True, exist_ok=True)
    lock = RunLock(out / "run.lock", f"out: {out}").acquire()
    try:
        run_json, out_file = out / "run.json", out / "evaluations.jsonl"
        cache = {}
        if run_json.exists() or out_file.exists():
            if not resume:
                raise ValueError(f"out: {out} holds a calibration already; resume it "
                                 f"(resume=True, --resume) or give another folder")
            if not run_json.exists():
                raise DamagedRunError(f"out: {run_json} (the run's description) is missing, "
                                      f"so the evaluations in {out_file.name} cannot be "
                                      f"checked; give another folder")
            try:
                old = json.loads(run_json.read_text(encoding="utf-8"))
            except (OSError, ValueError) as exc:
                raise DamagedRunError(f"out: {run_json} is damaged ({exc}); give another "
                                      f"folder") from None
            if old != settings:
                old = old if isinstance(old, dict) else {}
                diff = sorted(k for k in set(old) | set(settings)
                              if old.get(k) != settings.get(k) and k != "fingerprint")
                raise RunMismatchError(f"out: {out} holds a calibration with other arguments "
                                       f"(differs in {diff or ['fingerprint']}); resume with "
                                       f"the same arguments or give another folder")
            cache = _read_rows(out_file, settings["fingerprint"])
        tmp = run_json.with_name(run_json.name + ".tmp")
        tmp.write_text(json.dumps(settings, indent=1), encoding="utf-8")
        os.replace(tmp, run_json)
    except BaseException:
        lock.release()
        raise
    return lock, out_file, cache
