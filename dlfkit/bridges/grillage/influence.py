"""A grillage's responses: functionals, exact influence values, modal coefficients.

:class:`_Responses` holds the methods :class:`~dlfkit.bridges.grillage.Grillage` uses for its
girders' deflections, moments, shears and reactions: the response of a nodal field, the
adjoint field ``K^-1 c`` whose interpolation is the influence surface (Maxwell), the
clamped-clamped term of a load inside the response's element, and that term for each mode's
inertia load (docs/model.md §5.5).
"""

from __future__ import annotations

import numpy as np

from ...responses import Deflection, Moment, Reaction, Shear
from .elements import _clamped, _hermite

__all__ = []


class _Responses:
    """Response machinery of a grillage (a mixin: the Grillage holds the data)."""

    def _girders_of(self, response):
        return range(self.n_girders) if response.girder is None else (response.girder,)

    def _element_at(self, x, side):
        """Element holding ``x`` (a station: the one on ``side``) and the local coordinate."""
        xs = self._fe.x
        e = int(np.clip(np.searchsorted(xs, x, side="right") - 1, 0, xs.size - 2))
        if side == "left" and e > 0 and np.isclose(x, xs[e], rtol=0, atol=1e-12 * self.length):
            e -= 1
        return e, (x - xs[e]) / self._fe.h[e]

    def _moment_elements(self, x):
        """A moment at a station is the mean of its two elements' (the grillage lumps the deck
        strips' torsion at stations, so a girder's moment steps there); elsewhere its own."""
        xs = self._fe.x
        j = int(np.argmin(np.abs(xs - x)))
        if abs(xs[j] - x) <= 1e-12 * self.length and 0 < j < xs.size - 1:
            return ((j - 1, 1.0, 0.5), (j, 0.0, 0.5))
        e, xi = self._element_at(x, "right")
        return ((e, xi, 1.0),)

    def _local_inertia(self, response):
        """``int m phi_n(a) local_r(a) da`` over the response's element(s), per mode (the
        clamped-clamped part of the mode's inertia load; Gauss-Legendre either side of the
        response point, exact for these polynomials)."""
        fe = self._fe
        out = np.zeros(self.n_modes)
        if isinstance(response, Reaction):
            return out
        EI = np.asarray(self.girder_flexural_rigidity, float) * np.ones(fe.ng)
        m = np.asarray(self.girder_mass_per_length, float) * np.ones(fe.ng)
        side = "right"
        if isinstance(response, Moment):
            parts = self._moment_elements(response.x)
            order = 2
        else:
            if isinstance(response, Shear):
                side = "left" if response.x >= self.length else response.side
            e, xi = self._element_at(response.x, side)
            parts = ((e, xi, 1.0),)
            order = 0 if isinstance(response, Deflection) else 3
        gx, gw = np.polynomial.legendre.leggauss(10)
        for g in self._girders_of(response):
            for e, xi, wgt in parts:
                he = fe.h[e]
                s = xi * he
                for lo, hi in ((0.0, s), (s, he)):
                    if hi - lo <= 0:
                        continue
                    a = lo + (hi - lo) * (gx + 1) / 2
                    w = gw * (hi - lo) / 2
                    H = _hermite(a / he, he, 0)                           # (q, 4)
                    phi = (H[:, 0, None] * fe.modes[e, g, 0] + H[:, 1, None] * fe.modes[e, g, 1]
                           + H[:, 2, None] * fe.modes[e + 1, g, 0]
                           + H[:, 3, None] * fe.modes[e + 1, g, 1])        # (q, n_modes)
                    loc = _clamped(a, s, he, order)
                    if order == 0:
                        loc = loc / EI[g]
                    out += wgt * m[g] * np.sum((w * loc)[:, None] * phi, axis=0)
        if isinstance(response, Deflection) and response.girder is None:
            out /= fe.ng
        return out

    def _functional(self, response, vec, inertia=False):
        """``response`` of nodal fields ``vec`` ``(nd, C)`` (no local load term): ``(C,)``.
        With ``inertia``, ``vec`` are modes and a reaction includes their inertia load on the
        bearing (``w^2 (M phi)`` at the support DOF)."""
        fe = self._fe
        f = vec.reshape(fe.ns, fe.ng, 3, -1)
        EI = np.asarray(self.girder_flexural_rigidity, float) * np.ones(fe.ng)
        total = 0.0
        for g in self._girders_of(response):
            if isinstance(response, Reaction):
                st = fe.sup_st[response.support]
                j = fe.fixed_index[fe.dof(st, g, 0)]
                val = vec[fe.dof(st, g, 0)] - fe.Kcf[j] @ vec[fe.free]
                if inertia:
                    val = val + fe.w ** 2 * (fe.Mcf[j] @ vec[fe.free])
            elif isinstance(response, Deflection):
                e, xi = self._element_at(response.x, "right")
                H = _hermite(np.array(xi), fe.h[e], 0)
                val = _line(H, f[e, g], f[e + 1, g])
            elif isinstance(response, Moment):
                val = 0.0
                for e, xi, wgt in self._moment_elements(response.x):
                    H = _hermite(np.array(xi), fe.h[e], 2)
                    val = val - wgt * EI[g] * _line(H, f[e, g], f[e + 1, g])
            elif isinstance(response, Shear):
                side = "left" if response.x >= self.length else response.side
                e, xi = self._element_at(response.x, side)
                H = _hermite(np.array(xi), fe.h[e], 3)
                val = -EI[g] * _line(H, f[e, g], f[e + 1, g])
            else:
                raise TypeError(f"Grillage has no {type(response).__name__} response")
            total = total + np.ravel(val)
        if isinstance(response, Deflection) and response.girder is None:
            total = total / fe.ng
        return np.asarray(total, float)

    def _adjoint(self, response):
        """The nodal field ``h`` with ``response(load at p) = N(p) . h`` (+ the local term):
        ``K^-1`` applied to the response's functional (Maxwell), remembered per response."""
        fe = self._fe
        hit = fe.cache.get(response)
        if hit is not None:
            return hit
        c = np.zeros(fe.nd)
        if isinstance(response, Reaction):
            st = fe.sup_st[response.support]
            for g in self._girders_of(response):
                d = fe.dof(st, g, 0)
                c[d] = 1.0                        # a load right on the bearing goes into it
                j = fe.fixed_index[d]
                row = fe.Kcf[j].toarray().ravel()
                c[fe.free] -= fe.lu.solve(row)
        else:
            # the functional's row over the DOFs, from unit fields on the few it reads
            row = np.zeros(fe.nd)
            for d in self._touched_dofs(response):
                probe = np.zeros((fe.nd, 1))
                probe[d, 0] = 1.0
                row[d] = self._functional(response, probe)[0]
            c[fe.free] = fe.lu.solve(row[fe.free])
        c = c.reshape(fe.ns, fe.ng, 3, 1)
        c.flags.writeable = False
        if len(fe.cache) > 256:
            fe.cache.clear()
        fe.cache[response] = c
        return c

    def _touched_dofs(self, response):
        """The DOFs a deflection, moment or shear reads (those of its element(s))."""
        fe = self._fe
        if isinstance(response, Moment):
            elems = [e for e, _, _ in self._moment_elements(response.x)]
        else:
            side = "left" if (isinstance(response, Shear) and (response.side == "left" or
                                                               response.x >= self.length)) \
                else "right"
            elems = [self._element_at(response.x, side)[0]]
        out = []
        for g in self._girders_of(response):
            for e in elems:
                out += [fe.dof(e, g, 0), fe.dof(e, g, 1), fe.dof(e + 1, g, 0), fe.dof(e + 1, g, 1)]
        return sorted(set(out))

    def _local_many(self, responses, p):
        """:meth:`_local_at` of several responses at the same located points: the work one
        section shares (the points in its element, their clamped-clamped values) is done once
        for the responses at it, every girder of a section: the same numbers."""
        memo = {}
        return [self._local_at(r, p, memo) for r in responses]

    def _local_at(self, response, p, memo=None):
        """The clamped-clamped part of a load inside the response's element(s), per newton,
        at located points ``p`` (flat); ``memo`` (a dict) shares a section's work between the
        responses of one call (:meth:`_local_many`)."""
        out = np.zeros(p.x.shape)
        if isinstance(response, Reaction):
            return out
        fe = self._fe
        EI = np.asarray(self.girder_flexural_rigidity, float) * np.ones(fe.ng)
        side = "right"
        if isinstance(response, Moment):
            parts = self._moment_elements(response.x)
        else:
            if isinstance(response, Shear):
                side = "left" if response.x >= self.length else response.side
            e, xi = self._element_at(response.x, side)
            parts = ((e, xi, 1.0),)
        for e, xi, wgt in parts:
            key = (type(response), side, e, xi)
            part = None if memo is None else memo.get(key)
            if part is None:
                part = self._local_part(response, side, e, xi, p)
                if memo is not None:
                    memo[key] = part
            if part[0].size == 0:
                continue
            sel, val, i0, i1, Hy = part
            for g in self._girders_of(response):
                # the load's share on girder line g (the w weight of its line across)
                share = None if memo is None else memo.get((key, g))
                if share is None:
                    share = Hy[:, 0] if fe.ng == 1 else (np.where(i0 == g, Hy[:, 0], 0.0)
                                                         + np.where(i1 == g, Hy[:, 2], 0.0))
                    if memo is not None:
                        memo[(key, g)] = share
                scale = 1.0 / EI[g] if isinstance(response, Deflection) else 1.0
                out[sel] += wgt * scale * share * val
        if isinstance(response, Deflection) and response.girder is None:
            out /= fe.ng
        return out

    def _local_part(self, response, side, e, xi, p):
        """The points of ``p`` inside element ``e`` and their clamped-clamped values for a
        ``response`` of its kind at local coordinate ``xi`` (with their lines and weights)."""
        fe = self._fe
        he = fe.h[e]
        a = p.x - fe.x[e]
        sel = np.flatnonzero((a >= 0) & (a <= he))
        if sel.size == 0:
            return (sel,)
        aa = np.clip(a[sel], 0.0, he)
        s = xi * he
        if isinstance(response, Deflection):
            val = _clamped(aa, s, he, 0)
        elif isinstance(response, Moment):
            val = _clamped(aa, s, he, 2)
        else:
            val = _clamped(aa, s, he, 3)                         # V(x+) under the load
            if side == "left":                                   # V(x-): it is right of x
                val = np.where(aa == s, val + 1.0, val)
        return sel, val, p.i0[sel], p.i1[sel], p.Hy[sel]

    def _influence_at(self, responses, p):
        """Influence values of several responses at located points: ``p.shape + (R,)``."""
        fields = np.concatenate([self._adjoint(r) for r in responses], axis=-1)
        val = self._field_at(fields, p, 0).reshape(-1, len(responses))
        for k, loc in enumerate(self._local_many(responses, p)):
            val[:, k] += np.where(p.on, loc, 0.0)
        return val.reshape(p.shape + (len(responses),))

    def _influence_many(self, responses, x, y):
        """Influence values of several responses at deck points: ``x.shape + (R,)``."""
        return self._influence_at(responses, self._points(x, y))


def _line(H, a, b):
    """A girder line's value from its element's end fields ``a, b`` ``(3, C)`` and Hermite
    weights ``H`` (4,)."""
    return H[0] * a[0] + H[1] * a[1] + H[2] * b[0] + H[3] * b[1]
