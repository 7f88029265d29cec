"""Random draws of a Monte Carlo run: gross weights (Table 2), roughness (Table 4), seeds.

Every random number comes from ``numpy.random.SeedSequence(seed, spawn_key=...)`` with a key
naming what it is for (weights, roughness, the profile of crossing ``(i, j)``), so a result
depends only on the seed and the options - never on the batch size or the executor that ran
it. :class:`_Draws` streams the draws of any rows of a run with the memory of one window.
"""

from __future__ import annotations

import numpy as np
import pandas as pd

from ..data import load_table
from ..road import coefficient_per_cycle
from ..units import CM2_PER_CYCLE_PER_M, KIP
from ..traffic import _normal_mass
from ..vehicles.paper_trucks import PAPER_TRUCKS

__all__ = ['sample_gross_weights', 'sample_roughness', 'REJECTION_MIN_MASS']

#: Seed-sequence keys of the independent random streams.
_KEY_WEIGHTS, _KEY_ROUGHNESS, _KEY_PROFILE = 0, 1, 2
_TRUCK_KEY = {name: k for k, name in enumerate(PAPER_TRUCKS)}


#: Below this share of a normal's mass inside its truncation range, values are drawn by the
#: inverse CDF (one uniform a value, exact) instead of by rejection, which would need about
#: 1/mass draws a value and never ends at zero mass [-]. Above it (Tables 2 and 4 keep
#: 80-99 %) rejection is kept, so the draws of every such run stay what they were.
REJECTION_MIN_MASS = 0.01


def _normal_draw(mean: float, sd: float, lo: float, hi: float, what: str = "distribution"):
    """``draw(rng, k)`` of a normal truncated to [lo, hi] that always terminates.

    Rejection (``rng.normal`` filtered by the caller) when the mass inside is at least
    :data:`REJECTION_MIN_MASS`, else inverse-CDF values, all inside; zero mass is refused.
    """
    from scipy.special import ndtr, ndtri
    mass = _normal_mass(mean, sd, lo, hi)
    if not mass > 0.0:
        raise ValueError(f"{what}: a normal of mean {mean:g} and sd {sd:g} has no mass inside "
                         f"[{lo:g}, {hi:g}]: nothing can be drawn")
    if sd == 0.0 or mass >= REJECTION_MIN_MASS:
        return lambda g, k: g.normal(mean, sd, k)
    a, b = (lo - mean) / sd, (hi - mean) / sd
    if a > 0:              # above the mean: invert the survival function (keeps the digits)
        sa, sb = ndtr(-a), ndtr(-b)
        z = lambda u: -ndtri(sa - u * (sa - sb))
    else:
        fa, fb = ndtr(a), ndtr(b)
        z = lambda u: ndtri(fa + u * (fb - fa))
    return lambda g, k: np.clip(mean + sd * z(g.random(k)), lo, hi)


def _truncated(draw, lo, hi, n, rng):
    """Rejection sampling: keep draws inside [lo, hi] until n are kept (order preserved)."""
    out = np.empty(0)
    while out.size < n:
        x = draw(rng, max(16, 2 * (n - out.size)))
        out = np.concatenate([out, x[(x >= lo) & (x <= hi)]])
    return out[:n]


def sample_gross_weights(truck: str, n: int, rng) -> np.ndarray:
    """Gross weights from Table 2: normal truncated at the table's min and max [N].

    Parameters
    ----------
    truck : {"S2", "S3", "T4", "T5"}
        Truck type.
    n : int
        Number of weights.
    rng : numpy.random.Generator or seed
        Randomness.
    """
    if truck not in PAPER_TRUCKS:
        raise ValueError(f"truck must be one of {PAPER_TRUCKS}, got {truck!r}")
    row = load_table("gross_weight").loc[truck]
    rng = np.random.default_rng(rng)
    kips = _truncated(_normal_draw(row.mean_kips, row.sd_kips, row.min_kips, row.max_kips),
                      row.min_kips, row.max_kips, n, rng)
    return kips * KIP


def sample_roughness(n: int, rng) -> tuple[np.ndarray, np.ndarray]:
    """Roughness coefficient and index from Table 4 (truncated exponential and normal).

    Parameters
    ----------
    n : int
        Number of (a, n) pairs.
    rng : numpy.random.Generator or seed
        Randomness.

    Returns
    -------
    a : numpy.ndarray
        PSD coefficient [m^3] (= Table 4's cm^2/(c/m) times 1e-4).
    index : numpy.ndarray
        PSD exponent [-].
    """
    t4 = load_table("roughness")
    rng = np.random.default_rng(rng)
    ra, rn = t4.loc["a"], t4.loc["n"]
    # a and n from their own child streams, so that changing one distribution leaves the other.
    ga, gn = (np.random.default_rng(s) for s in np.random.SeedSequence(
        rng.integers(2**63)).spawn(2))
    a = _truncated(lambda g, k: g.exponential(ra["mean"], k), ra["min"], ra["max"], n, ga)
    idx = _truncated(lambda g, k: g.normal(rn["mean"], rn["sd"], k), rn["min"], rn["max"], n, gn)
    return a * CM2_PER_CYCLE_PER_M, idx


def _profile_seed(seed: int, i: int, j: int) -> int:
    """Integer seed of crossing (weight i, profile j): the same for every truck type (CRN)."""
    ss = np.random.SeedSequence(seed, spawn_key=(_KEY_PROFILE, i, j))
    return int(ss.generate_state(1, np.uint64)[0] >> np.uint64(1))


class _TruncatedStream:
    """The values :func:`_truncated` keeps, as an endless sequence read in ascending windows.

    A generator's normal and exponential draws do not depend on how they are chunked, so the
    first ``n`` values kept here equal ``_truncated(draw, lo, hi, n, rng)`` for every ``n``;
    only the values of the current window are held.
    """

    _CHUNK = 1 << 16

    def __init__(self, draw, lo, hi, rng):
        self._draw, self._lo, self._hi, self._rng = draw, lo, hi, rng
        self._start = 0               # index of _buf[0] in the sequence
        self._buf = np.empty(0)

    def take(self, i0: int, i1: int) -> np.ndarray:
        """Values ``i0 .. i1-1``; ``i0`` must not be below the ``i0`` of an earlier call."""
        if i0 < self._start:
            raise RuntimeError("_TruncatedStream is read in ascending order only")
        while True:
            drop = min(i0 - self._start, self._buf.size)
            self._buf, self._start = self._buf[drop:], self._start + drop
            have = self._start + self._buf.size
            if have >= i1:
                return self._buf[i0 - self._start:i1 - self._start]
            x = self._draw(self._rng, min(self._CHUNK, max(16, 2 * (i1 - have))))
            self._buf = np.concatenate([self._buf, x[(x >= self._lo) & (x <= self._hi)]])


class _Draws:
    """Weights, roughness and profile seeds of any rows of a run, streamed in row order.

    Row ``r`` is crossing ``(i, j) = divmod(r, n_profiles)``; the values are those of the
    whole-run sampling (:func:`sample_gross_weights`, :func:`sample_roughness` on the
    ``SeedSequence(seed, spawn_key=...)`` streams), whatever rows are asked for and in what
    windows, with memory of one window.
    """

    def __init__(self, truck, n_weights, n_profiles, seed, opt, family=None):
        self.truck, self.n_profiles, self.seed, self.opt = truck, n_profiles, seed, opt
        ss = lambda *key: np.random.SeedSequence(seed, spawn_key=key)
        if family is None or family.seed_key < len(PAPER_TRUCKS):
            # the paper's types: Table 2 in kips, as whole-run sampling always drew them
            row = load_table("gross_weight").loc[truck]
            self._w = _TruncatedStream(_normal_draw(row.mean_kips, row.sd_kips, row.min_kips,
                                                    row.max_kips), row.min_kips, row.max_kips,
                                       np.random.default_rng(ss(_KEY_WEIGHTS, _TRUCK_KEY[truck])))
            self._unit = KIP
        else:
            f = family
            self._w = _TruncatedStream(_normal_draw(f.weight_mean, f.weight_sd, f.weight_min,
                                                    f.weight_max, f"truck {f.name!r}: weight"),
                                       f.weight_min, f.weight_max,
                                       np.random.default_rng(ss(_KEY_WEIGHTS, f.seed_key)))
            self._unit = 1.0
        t4 = load_table("roughness")
        ra, rn = t4.loc["a"], t4.loc["n"]
        rng = np.random.default_rng(ss(_KEY_ROUGHNESS))      # as in sample_roughness
        ga, gn = (np.random.default_rng(s) for s in np.random.SeedSequence(
            rng.integers(2**63)).spawn(2))
        self._a = _TruncatedStream(lambda g, k: g.exponential(ra["mean"], k), ra["min"],
                                   ra["max"], ga)
        self._n = _TruncatedStream(lambda g, k: g.normal(rn["mean"], rn["sd"], k), rn["min"],
                                   rn["max"], gn)

    def rows(self, r0: int, r1: int) -> pd.DataFrame:
        """The input columns of rows ``r0 .. r1-1`` (index from 0)."""
        wi, pj = np.divmod(np.arange(r0, r1), self.n_profiles)
        w0, w1 = int(wi[0]), int(wi[-1]) + 1
        weights = self._w.take(w0, w1) * self._unit
        if self.opt.roughness_per == "weight":
            k, at = (w0, w1), wi - w0
        else:
            k, at = (r0, r1), np.arange(r1 - r0)
        a = (self._a.take(*k) * CM2_PER_CYCLE_PER_M)[at]
        idx = self._n.take(*k)[at]
        a_used = coefficient_per_cycle(a * self.opt.roughness_scale, idx,
                                       self.opt.psd_frequency)
        return pd.DataFrame({
            "truck": self.truck, "weight_index": wi, "profile_index": pj,
            "gross_weight_n": weights[wi - w0], "a_m3": a_used, "n": idx,
            "profile_seed": [_profile_seed(self.seed, i, j) for i, j in zip(wi, pj)]})


def _draws(truck, n_weights, n_profiles, seed, opt):
    """All the input rows of a run at once (for small runs and tests)."""
    return _Draws(truck, n_weights, n_profiles, seed, opt).rows(0, n_weights * n_profiles)
