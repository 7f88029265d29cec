"""Points on the grillage's deck: :class:`_DeckPoints`, the part of
:class:`~dlfkit.bridges.grillage.model.Grillage` that locates deck points on its mesh and
evaluates nodal fields (mode shapes, influence surfaces) there and along wheel paths.

A point ``(x, y)`` sits in one element along the girders (Hermite interpolation of ``w`` and
``wx``, linear of ``wy``) and in one bay across, between two girder lines (Hermite across, a
rigid cantilever on an overhang); docs/model.md §5.5. :class:`_Points` holds points located
once for any number of fields.
"""

from __future__ import annotations

from typing import NamedTuple

import numpy as np

from ... import _validate as V
from .elements import _hermite, _linear

__all__ = []            # the grillage's internals: Grillage is their public face


class _Points(NamedTuple):
    """Deck points located on the mesh (flat), shared by every field evaluated there."""

    shape: tuple           # the points' array shape
    x: np.ndarray          # positions along [m]
    e: np.ndarray          # element along
    xi: np.ndarray         # local coordinate in it [-]
    h: np.ndarray          # its length [m]
    on: np.ndarray         # on the deck (0 <= x <= L)
    i0: np.ndarray         # girder line on the left of the bay across
    i1: np.ndarray         # and on the right
    Hy: np.ndarray         # weights of (w, wy) of i0 and of i1, (P, 4)


class _DeckPoints:
    """Deck points and nodal fields of a :class:`~dlfkit.bridges.grillage.model.Grillage`
    (a base class of it)."""

    # ------------------------------------------------------------------ interpolation
    def _locate_x(self, x):
        """Element index, local coordinate, length and on-deck mask of positions ``x``."""
        xs, h = self._fe.x, self._fe.h
        on = (x >= 0.0) & (x <= self.length)
        e = np.clip(np.searchsorted(xs, x, side="right") - 1, 0, xs.size - 2)
        xi = np.clip((x - xs[e]) / h[e], 0.0, 1.0)
        return e, xi, h[e], on

    def _across(self, y):
        """For positions across ``y``: the two girder lines either side and the weights of
        their ``w`` and ``wy`` (Hermite across a bay; a rigid cantilever on an overhang)."""
        yg, ng = self.girder_positions, self.n_girders
        y = np.asarray(y, float)
        edge = 0.5 * self.deck_width
        if not np.all(np.isfinite(y)):
            raise ValueError(f"y must be finite positions across [m], in [{-edge:.4g}, "
                             f"{edge:.4g}] m, got {y[~np.isfinite(y)].flat[0]}")
        if np.any(np.abs(y) > edge + 1e-9):
            bad = y[np.abs(y) > edge + 1e-9].flat[0]
            raise ValueError(f"y = {bad:.4g} m is off the deck [{-edge:.4g}, {edge:.4g}] m")
        if ng == 1:
            z = np.zeros(y.shape, np.int64)
            one, zero = np.ones(y.shape), np.zeros(y.shape)
            return z, z, np.stack([one, y - yg[0], zero, zero], axis=-1)
        s = self.girder_spacing
        i = np.clip(np.floor((y - yg[0]) / s).astype(np.int64), 0, ng - 2)
        eta = (y - yg[i]) / s
        H = _hermite(np.clip(eta, 0.0, 1.0), s)
        below, above = y < yg[0], y > yg[-1]
        one, zero = np.ones(y.shape), np.zeros(y.shape)
        # overhangs: the exterior girder alone, rigidly
        H = np.where(below[..., None], np.stack([one, y - yg[0], zero, zero], axis=-1), H)
        H = np.where(above[..., None], np.stack([zero, zero, one, y - yg[-1]], axis=-1), H)
        return i, i + 1, H

    def _points(self, x, y):
        """Deck points ``(x, y)`` located once for any number of fields (:class:`_Points`).
        ``y`` may be one value per position of x's last axis (a contact's wheels)."""
        x = V.finite_array("x", x)
        y = np.asarray(y, float)
        shape = np.broadcast_shapes(x.shape, y.shape)
        if y.ndim == 1 and shape[-1:] == y.shape and y.size < np.prod(shape):
            # one lateral position per contact: locate across once per contact
            i0, i1, Hy = self._across(y)
            reps = int(np.prod(shape[:-1]))
            i0, i1 = np.tile(i0, reps), np.tile(i1, reps)
            Hy = np.tile(Hy, (reps, 1))
        else:
            i0, i1, Hy = self._across(np.broadcast_to(y, shape).ravel())
        xf = np.broadcast_to(x, shape).ravel()
        e, xi, h, on = self._locate_x(xf)
        return _Points(shape, xf, e, xi, h, on, i0, i1, Hy)

    def _field_at(self, fld, p, order):
        """A nodal field ``(ns, ng, 3, C)`` at located points ``p``: ``p.shape + (C,)``
        (``order`` 0: the deflection, 1: its slope along x)."""
        Hx, Lx = _hermite(p.xi, p.h, order), _linear(p.xi, p.h, order)
        out = 0.0
        e = p.e
        for line, (cw, cy) in ((p.i0, (0, 1)), (p.i1, (2, 3))):
            a, b = fld[e, line], fld[e + 1, line]                 # (P, 3, C)
            wl = (Hx[:, 0, None] * a[:, 0] + Hx[:, 1, None] * a[:, 1]
                  + Hx[:, 2, None] * b[:, 0] + Hx[:, 3, None] * b[:, 1])
            tl = Lx[:, 0, None] * a[:, 2] + Lx[:, 1, None] * b[:, 2]
            out = out + p.Hy[:, cw, None] * wl + p.Hy[:, cy, None] * tl
        out = np.where(p.on[:, None], out, 0.0)
        return out.reshape(p.shape + (fld.shape[-1],))

    def _combine(self, fld, wheels):
        """Per contact, the girder lines' fields combined across at its wheels (equal shares):
        ``(K, ns, C)`` arrays of the ``w``, ``wx`` and ``wy`` parts (see :mod:`._fields`)."""
        K = len(wheels)
        ns, C = fld.shape[0], fld.shape[-1]
        A, B, T = (np.zeros((K, ns, C)) for _ in range(3))
        for k, ys in enumerate(wheels):
            i0, i1, Hy = self._across(np.asarray(ys, float))
            for j in range(len(ys)):
                wt = 1.0 / len(ys)
                for line, cw, cy in ((i0[j], 0, 1), (i1[j], 2, 3)):
                    A[k] += wt * Hy[j, cw] * fld[:, line, 0]
                    B[k] += wt * Hy[j, cw] * fld[:, line, 1]
                    T[k] += wt * Hy[j, cy] * fld[:, line, 2]
        return A, B, T

    def _along_contacts(self, fld, x, wheels, slope=False, combined=None):
        """A nodal field along the contacts' wheel paths: ``x`` has the contacts on its last
        axis; returns ``x.shape + (C,)`` values (and x-slopes). ``combined``: the field's
        :meth:`_combine` at these wheels, if the caller remembers it."""
        from ._fields import eval_lines
        x = np.asarray(x, float)
        shape = x.shape
        xf = np.ascontiguousarray(x.ravel())
        e, xi, h, on = self._locate_x(xf)
        contact = np.ascontiguousarray(np.broadcast_to(np.arange(shape[-1]), shape).ravel())
        A, B, T = self._combine(fld, wheels) if combined is None else combined
        C = fld.shape[-1]
        val = np.empty((xf.size, C))
        slo = np.empty((xf.size, C)) if slope else np.empty((1, C))
        eval_lines(e.astype(np.int64), xi, h, on, contact.astype(np.int64), A, B, T, slope,
                   val, slo)
        val = val.reshape(shape + (C,))
        return (val, slo.reshape(shape + (C,))) if slope else val

    def _field(self, fld, x, y, order):
        """:meth:`_field_at` at deck points ``(x, y)``."""
        return self._field_at(fld, self._points(x, y), order)
