""":func:`calibrate`: nominal run, QMC screen over every category cell, Nelder-Mead refinement,
Jacobian and the final re-run at a larger, independent sample (the method in
:mod:`dlfkit.calibration`).
"""

from __future__ import annotations

import itertools
import json
import math
import os
import warnings
from pathlib import Path

import numpy as np
import pandas as pd

from ..bridges import Bridge
from ..montecarlo import SpectrumOptions
from ..vehicles.paper_trucks import PAPER_TRUCKS
from ..runstore import describe, fingerprint
from .evaluation import _Evaluator, _Exhausted, _open_out
from .parameters import Parameter, _check_values, _plain, _same, table5_parameters
from .result import CalibrationResult, _json_default
from .sensitivity import _jacobian, _screen_sensitivity
from .targets import _target_items, read_target

__all__ = ['calibrate', 'FINAL_SPACING', 'MIN_RUNS_BEFORE_STOP']

#: Least RMS normalised distance between two candidates of the final run [-].
FINAL_SPACING = 0.1


#: Search runs after which a calibration stops if more than half of them failed [-].
MIN_RUNS_BEFORE_STOP = 6
#: Seed-sequence key of the screen's Sobol scrambling.
_KEY_SCREEN = 13


def _pareto(df: pd.DataFrame, cols) -> np.ndarray:
    """Mask of the non-dominated rows (every column minimised)."""
    x = df[cols].to_numpy(float)
    keep = np.ones(len(x), bool)
    for i in range(len(x)):
        if not keep[i]:
            continue
        dom = np.all(x <= x[i], axis=1) & np.any(x < x[i], axis=1)
        if dom.any():
            keep[i] = False
    return keep


def _sobol(d: int, n: int, seed) -> np.ndarray:
    from scipy.stats import qmc
    if d == 0:
        return np.zeros((min(n, 1), 0))
    m = max(0, math.ceil(math.log2(max(n, 1))))
    return qmc.Sobol(d, scramble=True, seed=np.random.default_rng(seed)).random_base2(m)[:n]


def calibrate(target, parameters, *, budget: int = 100, seed: int = 0, trucks=None,
              n_weights: int = 30, n_profiles: int = 5, final_weights: int = 150,
              final_profiles: int = 20, final_top: int = 3, final_seed: int | None = None,
              screen_fraction: float = 0.6, n_starts: int = 2, refine_dims: int = 6,
              jacobian: bool = True, weights=None, tolerance: float | None = None,
              options: SpectrumOptions | None = None, bridge=None, out=None,
              resume: bool = False, progress: bool | None = None) -> CalibrationResult:
    """Calibrate open assumptions to a target table of DLF statistics per truck type.

    Parameters
    ----------
    target : pandas.DataFrame or str or pathlib.Path
        Statistics per truck (:func:`read_target`), e.g. Table 5 (``load_table("dlf")``).
    parameters : sequence of Parameter or str
        The open assumptions with their plausible ranges; names are looked up in
        :data:`TABLE5_PARAMETERS`.
    budget : int
        Spectrum runs of the search [-] (one run = every target truck at ``n_weights`` x
        ``n_profiles``): nominal + screen + refinement + Jacobian. The final runs are extra.
    seed : int
        Seed of the search [-]: the random numbers of every search run (common to all
        candidates) and the scrambling of the Sobol points.
    trucks : sequence of str, optional
        Trucks to run; default the target's.
    n_weights, n_profiles : int
        Sample of a search run per truck [-]. Default 30 x 5.
    final_weights, final_profiles : int
        Sample of the final runs per truck [-]. Default 150 x 20.
    final_top : int
        Distinct best candidates re-run at the final size [-]; 0 skips the final.
    final_seed : int, optional
        Seed of the final runs [-], default ``seed + 1_000_003``; must differ from ``seed``.
    screen_fraction : float
        Share of the budget for the nominal run and the QMC screen [-], in (0, 1].
    n_starts : int
        Refinements, each from the best screened point of a different category cell [-].
    refine_dims : int
        Refine at most this many continuous parameters, those with the largest screened effect
        on the objective [-].
    jacobian : bool
        Compute the local Jacobian at the best point (costs one run per continuous parameter).
    weights : dict, optional
        ``"<truck>_<stat>"`` -> weight in the objective [-] (default 1 each).
    tolerance : float, optional
        A statistic is matched when ``|residual| <= tolerance`` [-]; default 2 SE of each.
    options : SpectrumOptions, optional
        Values of everything not calibrated; default ``SpectrumOptions()``.
    bridge : BeamBridge, optional
        Default :meth:`Bridge.paper_example`.
    out : str or pathlib.Path, optional
        Folder: every evaluation is appended to ``evaluations.jsonl`` as it finishes and the
        result written to ``result.json``.
    resume : bool
        Continue the run of ``out`` (same arguments, so the same points): evaluated candidates
        are read back, not run again. Refused (:mod:`dlfkit.runstore` errors) when
        ``run.json`` is missing or holds other arguments (the bridge's and options' full
        definitions included), when an evaluation is damaged, foreign or not finite, and
        while another process holds the folder.
    progress : bool, optional
        Progress bar (tqdm); None shows one outside pytest.

    Returns
    -------
    CalibrationResult

    Raises
    ------
    ValueError
        Before the first run, for a target no spectrum can have (:func:`read_target`), a
        choice or range end the options or bridge refuse, a range on a field of choices, all
        weights zero; during the search, once more than half of at least
        :data:`MIN_RUNS_BEFORE_STOP` candidates failed (the first reason named).
    """
    from .. import _validate as V
    t = read_target(target)
    items = _target_items(t)
    if isinstance(parameters, (str, Parameter)):
        parameters = [parameters]
    params = []
    for p in parameters:
        if isinstance(p, str):
            p = table5_parameters([p])[0]
        if not isinstance(p, Parameter):
            raise TypeError(f"parameters must be Parameter objects or names, got {p!r}")
        params.append(p)
    if not params:
        raise ValueError("parameters: give at least one parameter")
    names = [p.name for p in params]
    if len(set(names)) != len(names):
        raise ValueError(f"parameters: each parameter once, got {names}")
    budget = V.integer("budget", budget, 1)
    seed = V.integer("seed", seed, 0)
    n_weights = V.integer("n_weights", n_weights, 2)
    n_profiles = V.integer("n_profiles", n_profiles, 1)
    final_weights = V.integer("final_weights", final_weights, 2)
    final_profiles = V.integer("final_profiles", final_profiles, 1)
    final_top = V.integer("final_top", final_top, 0)
    n_starts = V.integer("n_starts", n_starts, 0)
    refine_dims = V.integer("refine_dims", refine_dims, 1)
    final_seed = seed + 1_000_003 if final_seed is None else V.integer("final_seed",
                                                                          final_seed, 0)
    if final_top and final_seed == seed:
        raise ValueError("final_seed must differ from seed (the final check uses random "
                         "numbers not used in the search)")
    screen_fraction = V.in_range("screen_fraction", screen_fraction, 0.0, 1.0, lo_open=True)
    jacobian = V.flag("jacobian", jacobian)
    resume = V.flag("resume", resume)
    if tolerance is not None:
        tolerance = V.positive("tolerance", tolerance)
    trucks = list(t.index) if trucks is None else list(trucks)
    for tr in trucks:
        if tr not in PAPER_TRUCKS:
            raise ValueError(f"trucks must be among {PAPER_TRUCKS}, got {tr!r}")
    missing = [tr for tr in t.index if tr not in trucks]
    if missing:
        raise ValueError(f"trucks: the target has {missing}, which would not be run")
    labels = [f"{tr}_{s}" for tr, s, _, _ in items]
    w = np.ones(len(items))
    if weights is not None:
        if not isinstance(weights, dict):
            raise TypeError(f"weights must be a dict '<truck>_<stat>' -> weight, got "
                            f"{type(weights).__name__}")
        bad = [k for k in weights if k not in labels]
        if bad:
            raise ValueError(f"weights: {bad} are not target statistics ({labels})")
        w = np.array([V.as_float(f"weights[{k!r}]", weights.get(k, 1.0)) for k in labels])
        if (w < 0).any() or not np.isfinite(w).all():
            raise ValueError("weights must be finite and >= 0")
        if not w.any():
            raise ValueError(f"weights: all {len(w)} are zero, so every candidate fits equally "
                             f"well; give at least one statistic a positive weight")
    options = options or SpectrumOptions()
    if not isinstance(options, SpectrumOptions):
        raise TypeError("options must be a SpectrumOptions")
    bridge = bridge or Bridge.paper_example()
    nominal = {p.name: p.nominal for p in params}
    _check_values(params, options, bridge)     # a bad choice or range end fails here, not later
    settings = {"parameters": [p.to_dict() for p in params], "budget": budget, "seed": seed,
                "trucks": trucks, "n_weights": n_weights, "n_profiles": n_profiles,
                "final_weights": final_weights, "final_profiles": final_profiles,
                "final_top": final_top, "final_seed": final_seed,
                "screen_fraction": screen_fraction, "n_starts": n_starts,
                "refine_dims": refine_dims, "jacobian": jacobian,
                "weights": dict(zip(labels, w.tolist())), "tolerance": tolerance,
                "target": t.reset_index().to_dict("records"), "options": options.to_dict(),
                "bridge": repr(bridge)}
    settings = json.loads(json.dumps(settings, default=_json_default))

    # The full definitions of what is not searched (the repr above is for people: it does
    # not hold all of a bridge's arrays or a ModalBridge's tables).
    settings["fingerprints"] = {"bridge": fingerprint(describe(bridge, "bridge")),
                                "options": fingerprint(describe(options, "options"))}
    settings["fingerprint"] = fingerprint(settings)

    lock, out_file, cache = None, None, {}
    if out is not None:
        out = Path(out)
        lock, out_file, cache = _open_out(out, settings, resume)
    elif resume:
        raise ValueError("resume=True needs out= (the folder of the run to continue)")
    try:
        ev = _Evaluator(params, items, trucks, options, bridge, out_file, cache)
        ev.run = settings["fingerprint"]
        ev.weights = w
        cont = [p for p in params if p.kind == "continuous"]
        cats = [p for p in params if p.kind == "categorical"]
        cells = list(itertools.product(*[p.choices for p in cats])) or [()]
        n_jac = len(cont) if jacobian else 0
        n_screen = max(1, int(round(screen_fraction * budget)))
        n_screen = min(n_screen, budget)
        per_cell = max(1, (n_screen - 1) // len(cells))
        if progress is None:
            progress = "PYTEST_CURRENT_TEST" not in os.environ
        if progress:
            from tqdm.auto import tqdm
            ev.bar = tqdm(total=budget + final_top, unit="run", desc="calibrate")
        rows = []          # search rows in order: (values, row)
        used = [0]

        def run(values, stage):
            if used[0] >= budget:
                raise _Exhausted
            used[0] += 1
            row = ev(values, n_weights, n_profiles, seed, stage)
            rows.append((values, row))
            failed = [r for _, r in rows if r.get("error")]
            # a few infeasible corners are expected; most candidates failing is a bad setup
            if len(rows) >= MIN_RUNS_BEFORE_STOP and 2 * len(failed) > len(rows):
                raise ValueError(f"stopped: {len(failed)} of {len(rows)} candidates failed "
                                 f"(the first: {failed[0]['error']}); narrow the parameter "
                                 f"ranges" + (f" (the evaluations are kept in {out_file})"
                                              if out_file else ""))
            return row

        def values_of(cell, u):
            v = {p.name: p.value(x) for p, x in zip(cont, u)}
            v.update({p.name: c for p, c in zip(cats, cell)})
            return {n: v[n] for n in names}

        try:
            try:
                base = run(nominal, "nominal")
                if base.get("error"):
                    raise ValueError(f"the nominal set fails: {base['error']}")
                scale = []
                for tr, s, _, tse in items:
                    se = float(base[f"{tr}_{s}_se"])
                    scale.append(math.hypot(se if np.isfinite(se) else 0.0, tse))
                scale = np.array(scale)
                floor = 1e-3
                ev.scale = np.maximum(scale, floor)
                # Screen: Sobol points per cell, interleaved across the cells.
                designs = [_sobol(len(cont), per_cell,
                                  np.random.SeedSequence(seed, spawn_key=(_KEY_SCREEN, k)))
                           for k in range(len(cells))]
                for i in range(max(len(d) for d in designs)):
                    for k, cell in enumerate(cells):
                        if i < len(designs[k]) and used[0] < n_screen:
                            run(values_of(cell, designs[k][i]), "screen")
                screen_rows = list(rows)
                sens, order = _screen_sensitivity(screen_rows, params, ev, items)
                # Refinement: Nelder-Mead from the best point of the best cells.
                if cont and n_starts:
                    from scipy.optimize import minimize
                    ranked = sorted(rows, key=lambda r: ev.objective(r[1]))
                    starts, seen = [], set()
                    for values, row in ranked:
                        cell = tuple(_plain(values[p.name]) for p in cats)
                        if repr(cell) in seen or not np.isfinite(ev.objective(row)):
                            continue
                        seen.add(repr(cell))
                        starts.append(values)
                        if len(starts) == n_starts:
                            break
                    dims = [j for j in order if params[j].kind == "continuous"][:refine_dims]
                    cont_idx = [names.index(p.name) for p in cont]
                    dims_c = [cont_idx.index(j) for j in dims]
                    left = budget - used[0] - n_jac
                    for s_i, start in enumerate(starts):
                        n_fev = (left // max(1, len(starts) - s_i))
                        if n_fev < len(dims_c) + 2:
                            continue
                        left -= n_fev
                        cell = tuple(start[p.name] for p in cats)
                        u0 = np.array([p.unit_coordinate(start[p.name]) for p in cont])

                        def f(x, u0=u0, cell=cell):
                            u = u0.copy()
                            u[dims_c] = np.clip(x, 0.0, 1.0)
                            return ev.objective(run(values_of(cell, u), "refine"))

                        x0 = u0[dims_c]
                        simplex = [x0]
                        for k in range(len(dims_c)):
                            x = x0.copy()
                            x[k] = x[k] + 0.15 if x[k] + 0.15 <= 1.0 else x[k] - 0.15
                            simplex.append(x)
                        cap = used[0] + n_fev
                        try:
                            with warnings.catch_warnings():
                                warnings.simplefilter("ignore")
                                minimize(lambda x: f(x) if used[0] < cap else _stop(),
                                         x0, method="Nelder-Mead",
                                         bounds=[(0.0, 1.0)] * len(dims_c),
                                         options={"initial_simplex": np.array(simplex),
                                                  "maxfev": n_fev, "xatol": 0.01, "fatol": 0.05})
                        except _Exhausted:
                            pass
            except _Exhausted:
                screen_rows = [r for r in rows if r[1]["stage"] in ("nominal", "screen")]
                sens, order = _screen_sensitivity(screen_rows, params, ev, items)
            ranked = sorted(rows, key=lambda r: ev.objective(r[1]))
            best_values, best_row = ranked[0]
            # Local Jacobian at the best point (normalised continuous coordinates).
            jac, sv, local = _jacobian(best_values, best_row, cont, params, ev, items, run,
                                       n_jac and used[0] + n_jac <= budget)
            # Final: the best distinct candidates at a larger, independent sample.
            # Distinct: each at least FINAL_SPACING (RMS normalised distance) from those chosen,
            # so the final compares different sets, not one optimum's neighbours.
            finals, chosen = [], []
            for values, row in ranked:
                if len(finals) >= final_top or not np.isfinite(ev.objective(row)):
                    break
                if any(_spacing(params, values, c) < FINAL_SPACING for c in chosen):
                    continue
                chosen.append(values)
                frow = ev(values, final_weights, final_profiles, final_seed, "final")
                finals.append((values, frow))
        except KeyboardInterrupt:
            kept = f"{len(ev.cache)} evaluations are kept in {out_file}" if out_file else \
                "nothing was kept (give out=DIR, or --out, to keep evaluations and resume)"
            raise KeyboardInterrupt(f"interrupted: {kept}; finish with the same call and "
                                    f"resume=True (--resume)") from None
        finally:
            if ev.bar is not None:
                ev.bar.close()

        if finals:
            best_values, best_row = min(finals, key=lambda r: ev.objective(r[1]))
        res = []
        for (tr, s, v, tse), lab in zip(items, labels):
            fitted = best_row.get(f"{tr}_{s}", np.nan)
            se = math.hypot(best_row.get(f"{tr}_{s}_se", np.nan), tse)
            tol = tolerance if tolerance is not None else 2.0 * se
            res.append({"truck": tr, "statistic": s, "target": v, "fitted": fitted,
                        "residual": fitted - v, "se": se, "tolerance": tol,
                        "within": bool(abs(fitted - v) <= tol)})
        residuals = pd.DataFrame(res)
        reached = bool(len(residuals) and residuals["within"].all() and not best_row.get("error"))

        evals = pd.DataFrame([r for _, r in rows] + [r for _, r in finals])
        evals = evals.drop_duplicates("key", keep="first").reset_index(drop=True)
        evals["objective"] = [ev.objective(r) for r in evals.to_dict("records")]
        ok = evals[np.isfinite(evals["objective"])]
        search = ok[ok["stage"] != "final"]
        crit = ["objective", "lift_off", "iri_median", "distance"]
        front = search[_pareto(search, crit)] if len(search) else search
        front = pd.concat([front, ok[ok["stage"] == "final"]]).sort_values("objective")
        sens = sens.join(local, how="left") if len(local) else sens
        result = CalibrationResult(best=dict(best_values), residuals=residuals, reached=reached,
                                   sensitivity=sens, jacobian=jac, singular_values=sv,
                                   front=front.reset_index(drop=True), evaluations=evals,
                                   parameters=params, target=t, settings=settings)
        if out is not None:
            result.save(out / "result.json")
        return result
    finally:
        if lock is not None:          # one process at a time on one out folder
            lock.release()


def _spacing(params, a: dict, b: dict) -> float:
    """RMS normalised distance between two sets (a category counts 0 or 1)."""
    d = []
    for p in params:
        if p.kind == "categorical":
            d.append(0.0 if _same(a[p.name], b[p.name]) else 1.0)
        else:
            d.append(p.unit_coordinate(a[p.name]) - p.unit_coordinate(b[p.name]))
    return float(np.sqrt(np.mean(np.square(d))))


def _stop():
    raise _Exhausted
