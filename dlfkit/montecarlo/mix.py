"""Combining spectra: the traffic mixture of truck types (Table 1) and the Table 5 comparison.
"""

from __future__ import annotations

import numpy as np
import pandas as pd

from ..data import load_table

__all__ = ['traffic_mix', 'mixture_summary', 'table5']

def _occurrence(spectra, frequencies):
    if frequencies is None:
        t1 = load_table("occurrence")["frequency_percent"]
        frequencies = {k: float(t1[k]) for k in spectra}
    missing = set(spectra) - set(frequencies)
    if missing:
        raise ValueError(f"frequencies lacks the truck types {sorted(missing)}")
    w = np.array([frequencies[k] for k in spectra], float)
    if np.any(w < 0) or w.sum() <= 0:
        raise ValueError("frequencies must be >= 0 with a positive sum")
    return w / w.sum()


def traffic_mix(spectra: dict, frequencies: dict | None = None) -> pd.DataFrame:
    """The traffic's DLF distribution: truck spectra mixed by frequency of occurrence.

    ``F(x) = sum_t p_t F_t(x)`` with ``F_t`` each truck's empirical distribution (Hazen
    positions) and ``p_t`` Table 1's frequencies (S2 9 %, S3 5 %, T4 19 %, T5 67 %) by default.

    Parameters
    ----------
    spectra : dict of str to SpectrumResult
        Truck type -> its spectrum.
    frequencies : dict of str to float, optional
        Truck type -> frequency of occurrence (any scale) [-].

    Returns
    -------
    pandas.DataFrame
        Columns ``dlf, probability, z`` sorted by DLF.
    """
    p = _occurrence(spectra, frequencies)
    values = np.sort(np.concatenate([s.dlf for s in spectra.values()]))
    F = np.zeros_like(values)
    for pt, s in zip(p, spectra.values()):
        d = np.sort(s.dlf)
        # Hazen positions at each value: (rank - 0.5)/N, interpolated between a truck's samples
        F += pt * np.interp(values, d, (np.arange(1, d.size + 1) - 0.5) / d.size,
                            left=0.0, right=1.0)
    F = np.clip(F, 0.5 / values.size, 1 - 0.5 / values.size)
    from scipy import stats         # here, not at import: scipy.stats costs ~0.2 s to import
    return pd.DataFrame({"dlf": values, "probability": F, "z": stats.norm.ppf(F)})


def mixture_summary(spectra: dict, frequencies: dict | None = None) -> pd.Series:
    """Mean and standard deviation of the traffic mixture's DLF [-] (exact for the mixture).

    Parameters
    ----------
    spectra : dict of str to SpectrumResult
        Truck type -> its spectrum.
    frequencies : dict of str to float, optional
        Frequencies of occurrence; Table 1 by default.
    """
    p = _occurrence(spectra, frequencies)
    m = np.array([s.dlf.mean() for s in spectra.values()])
    v = np.array([s.dlf.var() for s in spectra.values()])
    mean = float(p @ m)
    return pd.Series({"mean": mean, "sd": float(np.sqrt(p @ (v + m**2) - mean**2))},
                     name="mix")


def table5(spectra: dict) -> pd.DataFrame:
    """Mean and SD of each spectrum beside the paper's Table 5.

    Parameters
    ----------
    spectra : dict of str to SpectrumResult
        Truck type -> its spectrum.
    """
    paper = load_table("dlf")
    rows = []
    for name, s in spectra.items():
        sm = s.summary()
        rows.append({"truck": name, "mean": sm["mean"], "sd": sm["sd"],
                     "paper_mean": paper.loc[name, "mean"], "paper_sd": paper.loc[name, "sd"],
                     "lift_off_fraction": sm["lift_off_fraction"], "count": int(sm["count"])})
    df = pd.DataFrame(rows)
    df["mean_error"] = df["mean"] - df["paper_mean"]
    df["sd_error"] = df["sd"] - df["paper_sd"]
    return df
