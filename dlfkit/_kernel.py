"""The compiled time loop of :func:`dlfkit.simulate` (numba): crossings in lock-step lanes.

Scheme: Lawson's integrating-factor fourth-order Runge-Kutta on the monolithic coupled system.
The free bridge modes are propagated exactly by their 2x2 transition matrices (so stiff higher
modes, and overdamped ones, cost no stability), while the vehicle and all coupling terms (tire
forces from the current bridge deflection under each axle, modal forces from the current contact
forces) are evaluated at every Runge-Kutta stage from the current state. Vehicle and bridge are
advanced as one system: there is no staggered interaction error to iterate away, and the step
error is the integrator's O(dt^4).

Leaf springs: at every stage the friction force follows from its value at the start of the step
by Fancher's exact exponential map over the stage's stroke, and the step ends with the same map
over the whole step's stroke. The law is thus integrated exactly for strokes that are monotone
within a step, whatever their speed.

Lanes. The crossings of a batch are cut into *groups* of ``L`` lanes that share one axle
geometry; a group advances all its lanes in lock-step, with every array in structure-of-arrays
form (lane index last) and the lane loop innermost, so that LLVM vectorises it. Every lane runs
the very same floating-point operations in the same order as a lone crossing would - lift-off,
the leaf-spring map and the profile look-up are written branch-free (selects, min/max), there is
no fastmath and no reduction across lanes - so a crossing's results are bit-identical whatever
the lane count, the batch size or split and the executor. Short groups are padded with copies
of one of their crossings, whose outputs go to a scratch row.

Work done once: the bridge tables below are shared by the lanes of a group (one geometry) and
by the stages (stages 2 and 3 sit at the same half-step, stage 4 at the next step's first), the
road under each contact is interpolated once per half-step (not once per stage), and the
reciprocals (profile spacing, leaf decay length) come in precomputed.

No bridge geometry lives here. The bridge reaches the loop as tables prepared by
:mod:`dlfkit.simulation` at every axle position the time grid visits (the vehicle moves at
constant speed, so stage ``s`` of step ``i`` sits at half-step ``j = 2 i + (0, 1, 1, 2)[s]``):

* ``phi[g, j, k, b, m]`` - mode ``m`` at axle ``k`` of lateral basis column ``b`` (zero off
  the deck); ``vphi`` the same for ``speed * dphi/dx`` (the convective part of the deck
  velocity under a damped tire); ``deck[g, j]`` 1 where some mode shape under some axle is
  nonzero, else 0 (no axle on the deck: while the bridge is at rest, such steps skip the modal
  sums);
* ``infl[g, i, k, b, r]`` - the exact static response ``r`` per newton at axle ``k`` at step
  ``i``, of basis column ``b``;
* ``lw[g, k, b, lane]`` - each lane's weight of basis column ``b`` under contact ``k``, and
  ``jz[g, k]`` the columns some lane of the group weighs (``[count, columns...]``). A run at
  one lateral position (or on a beam) has one column of weight 1 (the same numbers as the
  table itself); crossings at positions of their own combine a grillage's per-girder-line
  tables with their weights (:class:`dlfkit.bridges.grillage.wheel_path.LineBasis`), once
  per half-step, so they share one set of tables;
* ``coef[r, m]`` and ``corr[r, m] = coef / w_m^2``: the mode-acceleration method
  ``R = sum_k P_k infl + sum_m coef z_m - sum_m corr F_m / M_m`` (docs/model.md §8.2).

Besides the running extremes of the dynamic responses, the loop keeps the static curve's
grid extreme (``|S|`` max, its signed value and step: ``np.argmax`` of ``|S|``) of each lane,
``S = sum_k W_k infl``, for crossings whose static curves are their own.

The loop runs steps ``[step0, step1)`` of groups ``[g0, g1)`` and keeps its state in arrays, so
:func:`dlfkit.simulate` advances a batch in chunks (Ctrl-C is seen between them) and spreads the
groups over threads (the function releases the GIL). Nothing here allocates per step. Every
integer array is int64, every float array float64 and C-ordered (the tables read-only, the
state and outputs writeable), for smooth and rough roads, with or without histories, so each
loop compiles once. There are two loops: :func:`run_groups` (lanes, for batches) and
:func:`run_single` (one lane per group: a single crossing or a few, written with scalar
accumulators, so it runs several times faster than one lane of the lanes loop and compiles in
about half the time). Both do the same operations per crossing in the same order: results are
the same bits in either. The arguments never overlap in memory (``simulation.py`` allocates
each), which the loops are compiled to assume (:class:`_NoAliasCompiler`).

Modules: this one holds the compiled-kernel cache, the compiler and the loops' shared math
(``exp``, the leaf map); :mod:`._kernel_lanes` the lanes loop, :mod:`._kernel_single` the scalar
one, :mod:`._kernel_support` the sparsity, operation count and compilation around them. Their
names stay reachable here (``dlfkit._kernel.run_groups`` ...).
"""

from __future__ import annotations

import os
import tempfile
from pathlib import Path

import numpy as np

__all__ = ["run_groups", "run_single", "prepare", "LANES", "nonzeros", "flops_per_step",
           "engine_is_compiled", "cache_dir"]

#: Names that moved to the modules above this one (the loops in :mod:`._kernel_lanes` and
#: :mod:`._kernel_single`, what is around them in :mod:`._kernel_support`), still reachable as
#: ``dlfkit._kernel.<name>``: loaded on first access, so this module imports none of them.
_MOVED = {"run_groups": "_kernel_lanes", "run_single": "_kernel_single",
          "nonzeros": "_kernel_support", "flops_per_step": "_kernel_support",
          "prepare": "_kernel_support", "engine_is_compiled": "_kernel_support",
          "_READY": "_kernel_support"}


def __getattr__(name):
    if name in _MOVED:
        import importlib
        return getattr(importlib.import_module(f".{_MOVED[name]}", __package__), name)
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")

#: Most crossings per lock-step group [-]: the set-up of each lane loop is paid once per this
#: many crossings (64 ran 10-20 % faster than 32 here; the arrays of a group, ~120 kB for a
#: T5, stay in the core's L2 cache). A batch of fewer crossings per thread runs them in
#: narrower groups.
LANES = 64


# ---------------------------------------------------------------------------------------------
# where numba caches the compiled loop
# ---------------------------------------------------------------------------------------------
def _writable_dir(path: Path) -> bool:
    try:
        path.mkdir(parents=True, exist_ok=True)
        probe = path / f".dlfkit-probe-{os.getpid()}"
        probe.write_bytes(b"")
        probe.unlink()
        return True
    except OSError:
        return False


def _choose_cache_dir():
    """Where the compiled kernel is cached, set before numba compiles anything.

    numba's own choice first (``NUMBA_CACHE_DIR``, else ``__pycache__`` beside this file); when
    that is not writable (a read-only install), the user cache (``$XDG_CACHE_HOME`` or
    ``~/.cache``)``/dlfkit/numba``, then a per-user temporary directory. None: no cache at all.
    """
    if os.environ.get("NUMBA_CACHE_DIR"):
        return None, True
    if _writable_dir(Path(__file__).resolve().parent / "__pycache__"):
        return None, True
    candidates = []
    try:
        import platformdirs
        candidates.append(Path(platformdirs.user_cache_dir("dlfkit")) / "numba")
    except Exception:  # noqa: BLE001 - optional; any failure falls through to the others
        pass
    xdg = os.environ.get("XDG_CACHE_HOME")
    if xdg:
        candidates.append(Path(xdg) / "dlfkit" / "numba")
    try:
        candidates.append(Path.home() / ".cache" / "dlfkit" / "numba")
    except (RuntimeError, KeyError):
        pass
    uid = os.getuid() if hasattr(os, "getuid") else "user"
    candidates.append(Path(tempfile.gettempdir()) / f"dlfkit-{uid}" / "numba")
    for c in candidates:
        if _writable_dir(c):
            return str(c), True
    return None, False


_CACHE_DIR, _CACHE = _choose_cache_dir()
if _CACHE_DIR is not None:
    os.environ["NUMBA_CACHE_DIR"] = _CACHE_DIR

from numba import config as _nb_config, njit  # noqa: E402 - after NUMBA_CACHE_DIR is set
from llvmlite import ir  # noqa: E402
from numba import types  # noqa: E402
from numba.core.compiler import Compiler as _Compiler  # noqa: E402
from numba.extending import intrinsic  # noqa: E402


class _NoAliasCompiler(_Compiler):
    """numba's pipeline with its ``noalias`` flag set: every array argument of the loop is its
    own memory (simulation.py allocates each one), so LLVM may keep values in registers across
    stores and vectorise the lane loops without run-time overlap checks. numba sets this flag
    itself for the kernels it generates for parallel loops; without it (an older or newer
    numba that lacks the flag) the loop is only slower, never different."""

    def __init__(self, typingctx, targetctx, library, args, return_type, flags, locals):
        if hasattr(flags, "noalias"):
            flags.noalias = True
        super().__init__(typingctx, targetctx, library, args, return_type, flags, locals)

if _CACHE_DIR is not None:
    _nb_config.CACHE_DIR = _CACHE_DIR     # numba may have been imported before dlfkit


def cache_dir() -> str | None:
    """Directory of the compiled-kernel cache, or None when numba's default (beside the package).

    Returns
    -------
    str or None
        The fallback chosen at import for a read-only install, ``NUMBA_CACHE_DIR`` if set.
    """
    return _CACHE_DIR or os.environ.get("NUMBA_CACHE_DIR") or None



#: ``1.5 * 2**52``: a float64 ``k`` with ``|k| < 2**51`` and an integer value, added to it, lands
#: in the low mantissa bits of the sum (``bits = 0x4338000000000000 + k``) exactly.
_MAGIC_INT = 6755399441055744.0
#: ``2**52``: the same for ``0 <= k < 2**52``, whose sum has the bits ``0x4330000000000000 + k``.
_MAGIC_UINT = 4503599627370496.0


@intrinsic
def _pow2(typingctx, kf):
    """``2.0 ** k`` for a float64 ``kf`` of integer value ``-1022 <= k <= 1023``, exact.

    ``k + 1023`` is put in the exponent bits of a float64. ``k`` is read from the mantissa of
    ``kf + 1.5 * 2**52`` (a float add and a bit cast) instead of by a float-to-int64
    conversion: AVX2 has no vector instruction for that conversion, so it cost four scalar ones
    per vector of lanes in the leaf map's ``exp``. The shift by 52 drops the sum's exponent
    bits. Every operation vectorises; the value is the one ``(int64(kf) + 1023) << 52`` gives.
    """
    def codegen(context, builder, signature, args):
        shifted = builder.fadd(args[0], ir.Constant(ir.DoubleType(), _MAGIC_INT))
        bits = builder.bitcast(shifted, ir.IntType(64))
        biased = builder.add(bits, ir.Constant(ir.IntType(64), 1023))
        return builder.bitcast(builder.shl(biased, ir.Constant(ir.IntType(64), 52)),
                               ir.DoubleType())
    return types.float64(types.float64), codegen


@intrinsic
def _index_of(typingctx, f):
    """``uint64(f)`` for a float64 ``f`` of integer value ``0 <= f < 2**52``, exact.

    The mantissa of ``f + 2**52`` less its exponent bits (a float add, a bit cast and an integer
    subtract), for the profile look-up of the lanes loop: a float-to-integer conversion does not
    vectorise under AVX2, this does."""
    def codegen(context, builder, signature, args):
        shifted = builder.fadd(args[0], ir.Constant(ir.DoubleType(), _MAGIC_UINT))
        bits = builder.bitcast(shifted, ir.IntType(64))
        return builder.sub(bits, ir.Constant(ir.IntType(64), 0x4330000000000000))
    return types.uint64(types.float64), codegen


# exp(x) for x <= 0 in the loops: x = k ln2 + r, |r| <= ln2 / 2, exp(r) by its Taylor
# polynomial of degree 13 (truncation < 5e-18 relative) and 2^k built in the exponent bits. A
# libm call per lane does not vectorise and was most of the lanes loop's time; this does, and
# gives the same bits in every lane and in the scalar loop (plain IEEE operations, no fastmath).
# The polynomial is evaluated by Estrin's scheme: a dependency chain of 8 operations instead of
# Horner's 26, which is what a lone crossing waits for (five leaf maps per step, in sequence).
_LN2_HI = 6.93147180369123816490e-01      # fdlibm's split of ln 2: k * _LN2_HI is exact
_LN2_LO = 1.90821492927058770002e-10
_INV_LN2 = 1.44269504088896338700e+00
_EXP_MIN = -708.0                          # exp(-708) ~ 3e-308, the last normal range
_C = (1.0, 1.0, 1.0 / 2, 1.0 / 6, 1.0 / 24, 1.0 / 120, 1.0 / 720, 1.0 / 5040, 1.0 / 40320,
      1.0 / 362880, 1.0 / 3628800, 1.0 / 39916800, 1.0 / 479001600, 1.0 / 6227020800)
# the coefficients as plain globals, which numba freezes into the code as constants
(_C0, _C1, _C2, _C3, _C4, _C5, _C6, _C7, _C8, _C9, _C10, _C11, _C12, _C13) = _C


@njit(cache=_CACHE, nogil=True, no_cfunc_wrapper=True)
def _exp_nonpositive(x):
    """``exp(max(x, -708))`` for ``x <= 0``, within 2 ulp of libm's (``tests/test_engine_lanes``),
    vectorisable (no libm call)."""
    x = max(x, _EXP_MIN)
    kf = np.floor(x * _INV_LN2 + 0.5)
    r = (x - kf * _LN2_HI) - kf * _LN2_LO
    r2 = r * r
    r4 = r2 * r2
    r8 = r4 * r4
    lo = (_C0 + _C1 * r) + (_C2 + _C3 * r) * r2 + ((_C4 + _C5 * r) + (_C6 + _C7 * r) * r2) * r4
    hi = (_C8 + _C9 * r) + (_C10 + _C11 * r) * r2 + (_C12 + _C13 * r) * r4
    return (lo + hi * r8) * _pow2(kf)


@njit(cache=_CACHE, nogil=True, inline="always")
def _leaf_lanes(h, l, dd, fc, ibeta, out, L):
    """Fancher's exponential map of every lane: friction force after a monotone stroke ``dd``.

    ``fc + (h0 - fc) exp(-dd / beta)`` for ``dd > 0``, ``-fc + (h0 + fc) exp(dd / beta)`` for
    ``dd < 0``, ``h0`` for ``dd = 0``, as one branch-free expression
    ``s fc + (h0 - s fc) exp(-|dd| / beta)`` with ``s = sign(dd)``. Exact for linear parallel
    envelopes and unconditionally stable, however fast the stroke: an explicit step of the
    equivalent ODE would not be once ``|d delta| > ~2.8 beta`` per step. One lane loop (the
    sign and the exponential stay in registers, not in scratch rows).
    """
    for a in range(L):
        d = dd[a]
        sg = 1.0 if d > 0.0 else (-1.0 if d < 0.0 else 0.0)
        x = -abs(d) * ibeta[l, a]
        e = _exp_nonpositive(x if d != 0.0 else 0.0)
        sf = sg * fc[l, a]
        out[a] = sf + (h[l, a] - sf) * e


@njit(cache=_CACHE, nogil=True, no_cfunc_wrapper=True)
def _leaf_one(h0, d, fc, ibeta):
    """:func:`_leaf_lanes` of one lane, the same operations: the friction force after ``d``."""
    sg = 1.0 if d > 0.0 else (-1.0 if d < 0.0 else 0.0)
    x = -abs(d) * ibeta
    sf = sg * fc
    return sf + (h0 - sf) * _exp_nonpositive(x if d != 0.0 else 0.0)
