"""NumPy's seeding of many generators at once, bit for bit: SeedSequence hashes and PCG64 states.

A Monte Carlo batch gives every crossing its own random stream: the integer seed
``SeedSequence(seed, spawn_key=(2, i, j)).generate_state(1, uint64)[0] >> 1`` and, from it,
the phases of ``numpy.random.default_rng(int_seed)``.  Made one by one, a SeedSequence costs
about 4 us and a Generator about 8 us - together more than the FFT of the crossing's profile.
This module computes the same numbers for a whole batch at once: the SeedSequence hash
(O'Neill's ``seed_seq`` variant, numpy/random/bit_generator.pyx) as uint32 array arithmetic
over the rows, and the PCG64 seeding (``pcg64_set_seed``) on Python integers, so one reused
PCG64 draws every row's phases.

NumPy freezes both algorithms (its stream-compatibility policy), and :func:`available` checks
them against numpy once per process; if they ever differ, callers take numpy's own path.
"""

from __future__ import annotations

import functools

import numpy as np

__all__ = ["available", "spawned_seeds", "uniform_rows"]

# SeedSequence constants (numpy/random/bit_generator.pyx), all mod 2**32.
_POOL_SIZE = 4
_INIT_A, _MULT_A = 0x43B0D7E5, 0x931E8875
_INIT_B, _MULT_B = 0x8B51F9DD, 0x58F38DED
_MIX_MULT_L, _MIX_MULT_R = 0xCA01F9DD, 0x4973F715
_XSHIFT = 16
_MASK32 = 0xFFFFFFFF
#: PCG64's 128-bit LCG multiplier (PCG_DEFAULT_MULTIPLIER_128).
_PCG_MULT = 0x2360ED051FC65DA44385DF649FCCF645
_MASK128 = (1 << 128) - 1


def _words(n: int) -> list[int]:
    """An int >= 0 as SeedSequence reads it: its 32-bit words, least significant first."""
    out = [n & _MASK32]
    n >>= 32
    while n:
        out.append(n & _MASK32)
        n >>= 32
    return out


def _hash_consts(init: int, mult: int, count: int) -> list[int]:
    """The running hash constant: ``init * mult**k`` mod 2**32 after each of count steps.

    It does not depend on the data, so it is computed once on Python ints.
    """
    out, h = [], init
    for _ in range(count):
        h = (h * mult) & _MASK32
        out.append(h)
    return out


def _hashmix(value: np.ndarray, before: int, after: int) -> np.ndarray:
    """``hashmix`` of SeedSequence: ``before`` and ``after`` are the constant around its step."""
    value = (value ^ np.uint32(before)) * np.uint32(after)
    return value ^ (value >> np.uint32(_XSHIFT))


def _mix(x: np.ndarray, y: np.ndarray) -> np.ndarray:
    r = np.uint32(_MIX_MULT_L) * x - np.uint32(_MIX_MULT_R) * y
    return r ^ (r >> np.uint32(_XSHIFT))


def _pool(entropy: list[np.ndarray]) -> list[np.ndarray]:
    """``SeedSequence.mix_entropy`` over rows: entropy words (arrays) -> the 4 pool words."""
    n_steps = _POOL_SIZE + _POOL_SIZE * (_POOL_SIZE - 1) + \
        max(0, len(entropy) - _POOL_SIZE) * _POOL_SIZE
    consts = [_INIT_A] + _hash_consts(_INIT_A, _MULT_A, n_steps)
    step = iter(range(n_steps))

    def hashmix(v):
        k = next(step)
        return _hashmix(v, consts[k], consts[k + 1])

    zero = np.zeros_like(entropy[0])
    mixer = [hashmix(entropy[i] if i < len(entropy) else zero) for i in range(_POOL_SIZE)]
    for src in range(_POOL_SIZE):
        for dst in range(_POOL_SIZE):
            if src != dst:
                mixer[dst] = _mix(mixer[dst], hashmix(mixer[src]))
    for src in range(_POOL_SIZE, len(entropy)):
        for dst in range(_POOL_SIZE):
            mixer[dst] = _mix(mixer[dst], hashmix(entropy[src]))
    return mixer


def _state_words(pool: list[np.ndarray], n_uint64: int) -> list[np.ndarray]:
    """``SeedSequence.generate_state(n_uint64, uint64)`` over rows, as uint64 arrays."""
    consts = [_INIT_B] + _hash_consts(_INIT_B, _MULT_B, 2 * n_uint64)
    half = [_hashmix(pool[k % _POOL_SIZE], consts[k], consts[k + 1]).astype(np.uint64)
            for k in range(2 * n_uint64)]
    # uint32 words in little-endian order make each uint64
    return [half[2 * k] | (half[2 * k + 1] << np.uint64(32)) for k in range(n_uint64)]


def spawned_seeds(seed: int, keys: np.ndarray) -> np.ndarray:
    """``SeedSequence(seed, spawn_key=key).generate_state(1, np.uint64)[0]`` for many keys.

    Parameters
    ----------
    seed : int
        The root entropy, >= 0.
    keys : numpy.ndarray, shape (n, k)
        One spawn key per row; every element in ``[0, 2**32)`` (one word each).

    Returns
    -------
    numpy.ndarray of uint64, shape (n,)
    """
    keys = np.asarray(keys, dtype=np.uint64)
    if keys.size and int(keys.max()) > _MASK32:
        raise ValueError("spawned_seeds takes spawn keys of 32-bit elements only")
    n = keys.shape[0]
    run = _words(int(seed))
    if keys.shape[1] and len(run) < _POOL_SIZE:      # a spawned sequence pads its entropy
        run += [0] * (_POOL_SIZE - len(run))
    entropy = [np.full(n, w, dtype=np.uint32) for w in run] + \
        [keys[:, c].astype(np.uint32) for c in range(keys.shape[1])]
    return _state_words(_pool(entropy), 1)[0]


def _pcg64_state(initstate: int, initseq: int) -> tuple[int, int]:
    """``pcg_setseq_128_srandom_r``: the (state, inc) PCG64 starts from."""
    inc = ((initseq << 1) | 1) & _MASK128
    state = (inc + initstate) & _MASK128          # one step from 0 is inc
    return (state * _PCG_MULT + inc) & _MASK128, inc


def _pcg64_states(seeds: np.ndarray) -> list[tuple[int, int]]:
    """The PCG64 (state, inc) of ``numpy.random.PCG64(int(s))`` for each uint64 seed s."""
    seeds = np.asarray(seeds, dtype=np.uint64)
    lo = (seeds & np.uint64(_MASK32)).astype(np.uint32)
    hi = (seeds >> np.uint64(32)).astype(np.uint32)
    # an int seed below 2**32 is one word, [lo]; as the pool pads with zero words the same way,
    # [lo, 0] gives the same pool
    s = _state_words(_pool([lo, hi]), 4)
    return [_pcg64_state((int(a) << 64) | int(b), (int(c) << 64) | int(d))
            for a, b, c, d in zip(*(w.tolist() for w in s))]


def uniform_rows(seeds, low: float, high: float, size: int) -> np.ndarray:
    """Row i: ``numpy.random.default_rng(seeds[i]).uniform(low, high, size)``.

    Parameters
    ----------
    seeds : sequence of int
        Seeds in ``[0, 2**64)``.
    low, high : float
        Bounds of the uniform draws.
    size : int
        Draws per row.

    Returns
    -------
    numpy.ndarray, shape (len(seeds), size)
    """
    bits = np.random.PCG64()
    gen = np.random.Generator(bits)
    out = np.empty((len(seeds), size))
    for i, (state, inc) in enumerate(_pcg64_states(np.array(seeds, dtype=np.uint64))):
        bits.state = {"bit_generator": "PCG64", "state": {"state": state, "inc": inc},
                      "has_uint32": 0, "uinteger": 0}
        out[i] = gen.uniform(low, high, size)
    return out


@functools.cache
def available() -> bool:
    """True if this module reproduces numpy's own seeding here (checked once per process)."""
    seeds = [0, 1, 2**32 - 1, 2**32, 2**63 + 12345, 2**64 - 1]
    try:
        rows = uniform_rows(seeds, 0.0, 1.0, 3)
        keys = np.array([[2, 0, 0], [2, 7, 19], [2, _MASK32, 1]])
        spawned = spawned_seeds(2**70 + 5, keys)
    except Exception:      # noqa: BLE001 - any failure means: use numpy's path
        return False
    same_rows = all(np.array_equal(r, np.random.default_rng(s).uniform(0.0, 1.0, 3))
                    for r, s in zip(rows, seeds))
    same_keys = all(int(v) == int(np.random.SeedSequence(2**70 + 5, spawn_key=tuple(k))
                                  .generate_state(1, np.uint64)[0])
                    for v, k in zip(spawned, keys.tolist()))
    return bool(same_rows and same_keys)
