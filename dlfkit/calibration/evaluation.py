"""Evaluating one candidate set: every target truck's spectrum, its statistics and plausibility,
cached by the candidate's values and sample, each appended to ``evaluations.jsonl`` as it ends.
"""

from __future__ import annotations

import dataclasses
import json
import os
import time
from pathlib import Path

import numpy as np
import pandas as pd

from ..montecarlo import SpectrumOptions, dlf_spectrum
from ..sensitivity import parameter_kind
from .parameters import _plain
from .targets import spectrum_statistics

__all__ = ['IRI_DECKS']

#: Decks per candidate on which the plausibility IRI is computed [-].
IRI_DECKS = 40


class _Exhausted(Exception):
    pass


def _apply(values: dict, parameters, options: SpectrumOptions, bridge):
    kinds = {p.name: parameter_kind(p.name) for p in parameters}
    opt = {k: v for k, v in values.items() if kinds[k] == "options"}
    ass = {k: v for k, v in values.items() if kinds[k] == "assumptions"}
    br = {k: v for k, v in values.items() if kinds[k] == "bridge"}
    o = dataclasses.replace(options, **opt,
                            assumptions=dataclasses.replace(options.assumptions, **ass))
    return o, (dataclasses.replace(bridge, **br) if br else bridge)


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
                _append_row(self.out_file, row)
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
        except (ValueError, ArithmeticError) as exc:   # an infeasible truck or option
            row["error"] = f"{type(exc).__name__}: {exc}".replace("\n", " ")[:300]
        row["distance"] = float(np.sqrt(np.mean(
            [p.distance(values[p.name]) ** 2 for p in self.parameters])))
        row["seconds"] = time.perf_counter() - t0
        return row


def _append_row(path: Path, row: dict):
    """One JSON line per evaluation: a row present in the file is whole."""
    with open(path, "a", encoding="utf-8") as fh:
        fh.write(json.dumps(row, default=_plain) + "\n")
        fh.flush()
        os.fsync(fh.fileno())


def _read_rows(path: Path) -> dict:
    cache = {}
    if not path.exists():
        return cache
    with open(path, encoding="utf-8") as fh:
        for line in fh:
            if not line.endswith("\n"):
                break                   # a cut-off last line: run that candidate again
            try:
                row = json.loads(line)
            except json.JSONDecodeError:
                continue
            cache[row["key"]] = row
    return cache
