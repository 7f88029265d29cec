"""Compiled evaluation of a grillage's nodal fields along wheel paths (the engine's tables).

A contact's wheels sit at fixed lateral positions, so the girder lines' fields can be combined
across once per contact (:meth:`Grillage._combine`) into three per-station arrays: ``A`` (the
``w`` part), ``B`` (``wx``) and ``T`` (``wy``). A point at local coordinate ``xi`` of element
``e`` (length ``h``) then has the value ``N1 A[e] + N2 B[e] + N3 A[e+1] + N4 B[e+1] + L1 T[e]
+ L2 T[e+1]`` (Hermite ``N``, linear ``L``) and its x-slope from the derivatives; this loop
does that for every point and column at once, reading the small combined arrays from cache
(numpy's gathers of the full fields cost ten times more on the engine's 40,000-point grids).
"""

from __future__ import annotations

from ..._kernel import _CACHE
from numba import njit

__all__ = ["eval_lines"]


@njit(cache=_CACHE, nogil=True)
def eval_lines(e, xi, h, on, contact, A, B, T, want_slope, value, slope):  # pragma: no cover
    """Fill ``value[p, c]`` (and ``slope`` if ``want_slope``) for points ``p``.

    ``e, xi, h, on`` locate each point along; ``contact[p]`` picks its combined arrays
    ``A[k], B[k], T[k]`` of shape ``(ns, C)``. Points off the deck get 0.
    """
    n, C = value.shape
    for p in range(n):
        if not on[p]:
            for c in range(C):
                value[p, c] = 0.0
                if want_slope:
                    slope[p, c] = 0.0
            continue
        k, a, x, hh = contact[p], e[p], xi[p], h[p]
        x2 = x * x
        x3 = x2 * x
        n1 = 1.0 - 3.0 * x2 + 2.0 * x3
        n2 = hh * (x - 2.0 * x2 + x3)
        n3 = 3.0 * x2 - 2.0 * x3
        n4 = hh * (x3 - x2)
        l1 = 1.0 - x
        l2 = x
        d1 = (6.0 * x2 - 6.0 * x) / hh
        d2 = 1.0 - 4.0 * x + 3.0 * x2
        d3 = -d1
        d4 = 3.0 * x2 - 2.0 * x
        dl = 1.0 / hh
        for c in range(C):
            aa, ab = A[k, a, c], A[k, a + 1, c]
            ba, bb = B[k, a, c], B[k, a + 1, c]
            ta, tb = T[k, a, c], T[k, a + 1, c]
            value[p, c] = n1 * aa + n2 * ba + n3 * ab + n4 * bb + l1 * ta + l2 * tb
            if want_slope:
                slope[p, c] = d1 * aa + d2 * ba + d3 * ab + d4 * bb + dl * (tb - ta)
