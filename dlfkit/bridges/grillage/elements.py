"""Shape functions and element matrices of the grillage (:mod:`dlfkit.bridges.grillage`).

Cubic Hermite functions (girders along, deck strips across), linear ones (torsion), the
Euler-Bernoulli element's stiffness and consistent mass, and the clamped-clamped beam solution
of a load inside an element (the exact static term; docs/model.md §5.5).
"""

from __future__ import annotations

import numpy as np

__all__ = []      # private helpers of the grillage modules


def _hermite(xi, h, order=0):
    """The four cubic Hermite functions of an element of length ``h`` at ``xi`` in [0, 1]
    (``order``-th derivative with respect to the physical coordinate), stacked last."""
    if order == 0:
        return np.stack([1 - 3 * xi**2 + 2 * xi**3, h * (xi - 2 * xi**2 + xi**3),
                         3 * xi**2 - 2 * xi**3, h * (-xi**2 + xi**3)], axis=-1)
    if order == 1:
        return np.stack([(-6 * xi + 6 * xi**2) / h, 1 - 4 * xi + 3 * xi**2,
                         (6 * xi - 6 * xi**2) / h, -2 * xi + 3 * xi**2], axis=-1)
    if order == 2:
        return np.stack([(-6 + 12 * xi) / h**2, (-4 + 6 * xi) / h,
                         (6 - 12 * xi) / h**2, (-2 + 6 * xi) / h], axis=-1)
    one = np.ones_like(xi)
    return np.stack([12 / h**3 * one, 6 / h**2 * one, -12 / h**3 * one, 6 / h**2 * one], axis=-1)


def _linear(xi, h, order=0):
    if order == 0:
        return np.stack([1 - xi, xi], axis=-1)
    if order == 1:
        one = np.ones_like(xi) / h
        return np.stack([-one, one], axis=-1)
    return np.zeros(np.shape(xi) + (2,))


def _beam_k(EI, h):
    return EI / h**3 * np.array([[12, 6 * h, -12, 6 * h], [6 * h, 4 * h**2, -6 * h, 2 * h**2],
                                 [-12, -6 * h, 12, -6 * h], [6 * h, 2 * h**2, -6 * h, 4 * h**2]])


def _beam_m(m, h):
    return m * h / 420 * np.array([[156, 22 * h, 54, -13 * h], [22 * h, 4 * h**2, 13 * h, -3 * h**2],
                                   [54, 13 * h, 156, -22 * h], [-13 * h, -3 * h**2, -22 * h, 4 * h**2]])


def _clamped(a, s, h, order):
    """Clamped-clamped beam of length ``h`` under a unit downward load at ``a``: deflection
    times ``EI`` (order 0), sagging moment (2) or shear (3) at ``s`` (arrays broadcast).
    Shear at ``s == a`` is the limit from the right."""
    b = h - a
    if order == 0:
        left = b**2 * s**2 * (3 * a * h - (3 * a + b) * s)
        t = h - s
        right = a**2 * t**2 * (3 * b * h - (3 * b + a) * t)
        return np.where(s <= a, left, right) / (6 * h**3)
    ma = a * b**2 / h**2
    ra = b**2 * (3 * a + b) / h**3
    if order == 2:
        return -ma + ra * s - np.maximum(s - a, 0.0)
    return ra - (s >= a)


# ---------------------------------------------------------------------------------------------
# the bridge
# ---------------------------------------------------------------------------------------------
