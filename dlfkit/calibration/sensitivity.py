"""What a calibration can identify: regression effect sizes over the screen, and the local
Jacobian with the Gauss-Newton standard errors of the parameters at the best point.
"""

from __future__ import annotations

import math

import numpy as np
import pandas as pd

from .evaluation import _Exhausted
from .parameters import _same

__all__ = []

def _features(rows, params):
    """Normalised design matrix of some candidates: u per continuous, one-hot per category."""
    cols, X = [], []
    for p in params:
        vals = [v[p.name] for v, _ in rows]
        if p.kind == "continuous":
            cols.append((p.name, None))
            X.append([p.unit_coordinate(x) for x in vals])
        else:
            for c in p.choices[1:]:
                cols.append((p.name, c))
                X.append([1.0 if _same(x, c) else 0.0 for x in vals])
    return cols, np.array(X, float).T if X else np.zeros((len(rows), 0))


def _screen_sensitivity(rows, params, ev, items):
    """Regression effect sizes over the screen; the parameter order by objective effect."""
    rows = [r for r in rows if not r[1].get("error")]
    stats = [f"{tr}_{s}" for tr, s, _, _ in items]
    index = [p.name for p in params]
    sens = pd.DataFrame(index=pd.Index(index, name="parameter"))
    sens["kind"] = [p.kind for p in params]
    cols, X = _features(rows, params)
    ys = {f"effect_{s}": np.array([r[s] for _, r in rows], float) for s in stats}
    obj = np.array([ev.objective(r) for _, r in rows])
    ys["effect_log_objective"] = np.log(np.maximum(obj, 1e-6))
    if len(rows) < X.shape[1] + 2:
        for k in ys:
            sens[k] = np.nan
        return sens, list(range(len(params)))
    A = np.column_stack([np.ones(len(rows)), X])
    for k, y in ys.items():
        coef = np.linalg.lstsq(A, y, rcond=None)[0][1:]
        eff = {}
        for (name, c), b in zip(cols, coef):
            eff.setdefault(name, [0.0] if c is not None else [])
            eff[name].append(b)
        sens[k] = [(eff[n][0] if p.kind == "continuous" else
                    max(eff[n]) - min(eff[n])) if n in eff else 0.0
                   for n, p in zip(index, params)]
    order = list(np.argsort(-np.abs(sens["effect_log_objective"].to_numpy())))
    return sens, [int(j) for j in order]


def _jacobian(best_values, best_row, cont, params, ev, items, run, do):
    """Finite-difference Jacobian of statistics/scale at the best point; SE of the parameters."""
    stats = [f"{tr}_{s}" for tr, s, _, _ in items]
    empty = (pd.DataFrame(index=pd.Index(stats, name="statistic")), np.array([]),
             pd.DataFrame())
    if not do or not cont or best_row.get("error"):
        return empty
    y0 = np.array([best_row[s] for s in stats], float)
    J = np.zeros((len(stats), len(cont)))
    for j, p in enumerate(cont):
        u = p.unit_coordinate(best_values[p.name])
        h = 0.1 if u + 0.1 <= 1.0 else -0.1
        v = dict(best_values)
        v[p.name] = p.value(u + h)
        try:
            row = run(v, "jacobian")
        except _Exhausted:
            return empty
        if row.get("error"):
            J[:, j] = np.nan
            continue
        J[:, j] = (np.array([row[s] for s in stats], float) - y0) / h
    Js = J / ev.scale[:, None] * np.sqrt(ev.weights)[:, None]
    jac = pd.DataFrame(Js, index=pd.Index(stats, name="statistic"),
                       columns=[p.name for p in cont])
    Jf = np.nan_to_num(Js)
    sv = np.linalg.svd(Jf, compute_uv=False)
    # Gauss-Newton covariance V S^-2 V^T; a direction the statistics do not see (a tiny
    # singular value) gives the parameters along it a huge SE, not the zero of a pseudo-inverse.
    _, s, vt = np.linalg.svd(Jf, full_matrices=False)
    s = np.maximum(s, 1e-6 * max(float(s.max()), 1e-12))
    se_u = np.sqrt(((vt.T / s) ** 2).sum(axis=1))
    if Jf.shape[0] < Jf.shape[1]:
        se_u[:] = np.inf           # fewer statistics than parameters: not all identifiable
    local = pd.DataFrame(index=pd.Index([p.name for p in cont], name="parameter"))
    local["local_se_normalised"] = se_u
    se_val = []
    for p, s in zip(cont, se_u):
        if p.log:
            se_val.append(float(best_values[p.name]) * math.log(p.hi / p.lo) * s)
        else:
            se_val.append((p.hi - p.lo) * s)
    local["local_se"] = se_val
    local["identifiable"] = local["local_se_normalised"] < 0.25
    # With the others held: leverage ||J_j|| and the SE 1/||J_j|| of this parameter alone.
    lev = np.linalg.norm(Jf, axis=0)
    local["leverage"] = lev
    cond = np.where(lev > 0, 1.0 / np.maximum(lev, 1e-12), np.inf)
    local["conditional_se"] = [
        float(best_values[p.name]) * math.log(p.hi / p.lo) * c if p.log else (p.hi - p.lo) * c
        for p, c in zip(cont, cond)]
    return jac, sv, local
