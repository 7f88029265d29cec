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

* ``phi[g, j, k, m]`` - mode ``m`` at axle ``k`` (zero off the deck); ``vphi`` the same for
  ``speed * dphi/dx`` (the convective part of the deck velocity under a damped tire);
* ``infl[g, i, k, r]`` - the exact static response ``r`` per newton at axle ``k`` at step ``i``;
* ``coef[r, m]`` and ``corr[r, m] = coef / w_m^2``: the mode-acceleration method
  ``R = sum_k P_k infl + sum_m coef z_m - sum_m corr F_m / M_m`` (docs/model.md §8.2).

The loop runs steps ``[step0, step1)`` of groups ``[g0, g1)`` and keeps its state in arrays, so
:func:`dlfkit.simulate` advances a batch in chunks (Ctrl-C is seen between them) and spreads the
groups over threads (the function releases the GIL). Nothing here allocates per step. Every
integer array is int64, every float array float64, C-ordered and writeable, for smooth and
rough roads, with or without histories, so the loop compiles once per specialization - and there
are two, chosen by the rank of ``lanes_tag``: lanes (batches) and scalar (a 2-d tag: one lane,
known when compiling, so the lane loops compile away; a single crossing runs about twice as fast
as in one lane of the lanes version, and compiles faster). Both do the same operations per
crossing: results are the same bits in either.
"""

from __future__ import annotations

import math
import os
import tempfile
from pathlib import Path

import numpy as np

__all__ = ["run_groups", "LANES", "nonzeros", "flops_per_step", "engine_is_compiled", "cache_dir"]

#: Most crossings per lock-step group [-] (8 AVX2 vectors of float64: the loop overheads are
#: paid once per 32 crossings); a
#: batch of fewer crossings runs them all in one group.
LANES = 32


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


@njit(cache=_CACHE, nogil=True, error_model="numpy", no_rewrites=True)
def run_groups(g0, g1, src, dst, ggeo, offs,
               AK, AC, Gc, Gl, Cc, kt, ct, W, Lm, fc, ibeta, pidx, nzi,
               elev, px0, ipdx, phi_t, vphi_t, infl_t, coef, corr, inv_mass, E, Eh,
               Sq, Sqd, Sz, Szd, Sh, rmax, rmin, lift, minp,
               r_out, p_out, q_out, h_out,
               lanes_tag, x_front0, speed, dt, step0, step1, n_steps, lift_off, need_dphi,
               record):
    """Advance the crossing groups ``[g0, g1)`` over steps ``[step0, step1)``.

    Per group ``g`` (lane index last): vehicle arrays ``AK, AC (G, n, n, L)``, ``Gc (G, n, nc,
    L)``, ``Gl (G, n, nl, L)``, ``Cc (G, nc, n, L)``, ``kt, ct, W (G, nc, L)``, ``Lm (G, nl, n,
    L)``, ``fc, ibeta (G, nl, L)`` (``ibeta = 1 / beta``), the profile row of each contact
    ``pidx (G, nc, L)``, the sparsity of the group's vehicle matrices ``nzi (G, n + 2 nc + 2 nl,
    n + 1)`` (:func:`nonzeros`), the state ``Sq, Sqd (G, n, L)``, ``Sz, Szd (G, nm, L)``, ``Sh (G, nl,
    L)`` and running extremes ``rmax, rmin (G, nr, L)``, ``lift, minp (G, nc, L)``; ``ggeo[g]``
    its geometry (row of ``offs``, ``phi_t``...). Histories go to row ``dst[g, lane]`` of
    ``r_out, p_out, q_out, h_out`` (a scratch row for padding lanes). ``src`` is not read here
    (the crossing each lane copies, kept for the caller). ``lanes_tag``: a 1-d array for the
    lanes specialization, 2-d for the scalar one (one lane per group).
    """
    # a 2-d tag: one lane, known when compiling (the lane loops vanish: scalar code)
    L = 1 if lanes_tag.ndim == 2 else Sq.shape[2]
    n = Sq.shape[1]
    nm = E.shape[0]
    nc = W.shape[1]
    nl = Sh.shape[1]
    nr = coef.shape[0]
    n_el = elev.shape[1]
    hh = 0.5 * dt
    dt6 = dt / 6.0
    lo = 1.0 if lift_off else 0.0
    hi_j = n_el - 2.0
    oc, og, olm, ogl = n, n + nc, n + 2 * nc, n + 2 * nc + nl
    d0 = np.empty((nl, L))
    qsb = np.empty((n, L)); qdsb = np.empty((n, L)); zsb = np.empty((nm, L))
    zdsb = np.empty((nm, L))
    kq = np.empty((4, n, L)); kv = np.empty((4, n, L)); kz = np.empty((4, nm, L))
    p = np.empty((nc, L)); ex = np.empty((nc, L))
    # road elevation and speed x slope under each contact at half-steps 2i, 2i+1, 2i+2
    re = np.empty((3, nc, L)); rs = np.empty((3, nc, L))
    acc = np.empty(L); acc2 = np.empty(L); v = np.empty(L); vd = np.empty(L)
    tf = np.empty(L); fk = np.empty(L); pk = np.empty(L); ek = np.empty(L)
    hl = np.empty(L); arg = np.empty(L); sg = np.empty(L); bits = np.empty(L, np.int64)
    scale = bits.view(np.float64)
    for g in range(g0, g1):
        ig = ggeo[g]
        AKg, ACg, Gcg, Glg, Ccg = AK[g], AC[g], Gc[g], Gl[g], Cc[g]
        ktg, ctg, Wg, Lmg, fcg, ibg, pig = kt[g], ct[g], W[g], Lm[g], fc[g], ibeta[g], pidx[g]
        phg, vphg, infg, offg = phi_t[ig], vphi_t[ig], infl_t[ig], offs[ig]
        dsg = dst[g]
        # the nonzero DOFs of each row of AK|AC, Cc, Gc^T, Lm and Gl^T in this group, in order:
        # the zero terms of the dense rows are skipped (the same sums, without the +0's)
        nz = nzi[g]
        # the group's state and running extremes, updated in place (views, lane index last)
        q, qd, z, zd, h = Sq[g], Sqd[g], Sz[g], Szd[g], Sh[g]
        mx, mn, lf, mp = rmax[g], rmin[g], lift[g], minp[g]
        for step in range(step0, step1):
            t = step * dt
            # ---- the road at the half-steps of this step (slot 0 from the previous step)
            for slot in range(3):
                if slot == 0 and step > step0:
                    for k in range(nc):
                        for a in range(L):
                            re[0, k, a] = re[2, k, a]
                            rs[0, k, a] = rs[2, k, a]
                    continue
                if slot == 0:
                    tau = t
                elif slot == 1:
                    tau = t + hh
                else:
                    tau = (step + 1) * dt
                xf = x_front0 + speed * tau
                for k in range(nc):
                    xk = xf - offg[k]
                    for a in range(L):
                        ip = np.uint64(pig[k, a])
                        f = (xk - px0[ip]) * ipdx[ip]
                        fl = min(max(np.floor(f), 0.0), hi_j)
                        j0 = np.uint64(fl)
                        w = f - fl
                        e0 = elev[ip, j0]
                        e1 = elev[ip, j0 + np.uint64(1)]
                        re[slot, k, a] = e0 * (1.0 - w) + e1 * w
                        rs[slot, k, a] = speed * (e1 - e0) * ipdx[ip]
            for l in range(nl):
                for a in range(L):
                    acc[a] = 0.0
                for t in range(nz[olm + l, 0]):
                    i = nz[olm + l, 1 + t]
                    for a in range(L):
                        acc[a] += Lmg[l, i, a] * q[i, a]
                for a in range(L):
                    d0[l, a] = acc[a]
            for s in range(4):
                # ---- the stage state: vehicle by RK4, bridge through the modal propagators
                if s == 0:
                    jj = 2 * step
                    slot = 0
                    qs, qds, zs, zds = q, qd, z, zd          # read only: no copy
                else:
                    qs, qds, zs, zds = qsb, qdsb, zsb, zdsb
                    jj = 2 * step + (1 if s < 3 else 2)
                    slot = 1 if s < 3 else 2
                    cs = hh if s < 3 else dt
                    for i in range(n):
                        for a in range(L):
                            qs[i, a] = q[i, a] + cs * kv[s - 1, i, a]
                            qds[i, a] = qd[i, a] + cs * kq[s - 1, i, a]
                if s == 1:
                    for m in range(nm):
                        e00, e01, e10, e11 = Eh[m, 0, 0], Eh[m, 0, 1], Eh[m, 1, 0], Eh[m, 1, 1]
                        for a in range(L):
                            zz = z[m, a]
                            vv = zd[m, a] + hh * kz[0, m, a]
                            zs[m, a] = e00 * zz + e01 * vv
                            zds[m, a] = e10 * zz + e11 * vv
                elif s == 2:
                    for m in range(nm):
                        e00, e01, e10, e11 = Eh[m, 0, 0], Eh[m, 0, 1], Eh[m, 1, 0], Eh[m, 1, 1]
                        for a in range(L):
                            zs[m, a] = e00 * z[m, a] + e01 * zd[m, a]
                            zds[m, a] = e10 * z[m, a] + e11 * zd[m, a] + hh * kz[1, m, a]
                elif s == 3:
                    for m in range(nm):
                        f00, f01, f10, f11 = E[m, 0, 0], E[m, 0, 1], E[m, 1, 0], E[m, 1, 1]
                        h01 = dt * Eh[m, 0, 1]
                        h11 = dt * Eh[m, 1, 1]
                        for a in range(L):
                            zs[m, a] = f00 * z[m, a] + f01 * zd[m, a] + h01 * kz[2, m, a]
                            zds[m, a] = f10 * z[m, a] + f11 * zd[m, a] + h11 * kz[2, m, a]
                # ---- the derivatives at the stage
                for i in range(n):
                    for a in range(L):
                        kv[s, i, a] = qds[i, a]
                        acc[a] = 0.0
                    for t in range(nz[i, 0]):
                        j = nz[i, 1 + t]
                        for a in range(L):
                            acc[a] -= AKg[i, j, a] * qs[j, a] + ACg[i, j, a] * qds[j, a]
                    for a in range(L):
                        kq[s, i, a] = acc[a]
                for m in range(nm):
                    for a in range(L):
                        kz[s, m, a] = 0.0
                for k in range(nc):
                    for a in range(L):
                        v[a] = 0.0
                        vd[a] = 0.0
                    if need_dphi:
                        for m in range(nm):
                            ph = phg[jj, k, m]
                            vph = vphg[jj, k, m]
                            for a in range(L):
                                v[a] += ph * zs[m, a]
                                vd[a] += ph * zds[m, a] + vph * zs[m, a]
                    else:
                        for m in range(nm):
                            ph = phg[jj, k, m]
                            for a in range(L):
                                v[a] += ph * zs[m, a]
                    for a in range(L):
                        acc[a] = 0.0
                        acc2[a] = 0.0
                    for t in range(nz[oc + k, 0]):
                        i = nz[oc + k, 1 + t]
                        for a in range(L):
                            acc[a] += Ccg[k, i, a] * qs[i, a]
                            acc2[a] += Ccg[k, i, a] * qds[i, a]
                    for a in range(L):
                        u = re[slot, k, a] - v[a]
                        ud = rs[slot, k, a] - vd[a]
                        tfa = ktg[k, a] * (acc[a] - u) + ctg[k, a] * (acc2[a] - ud)
                        over = tfa - Wg[k, a]
                        # the tire would pull on the deck: it lifts off (branch-free select)
                        e = (over if over > 0.0 else 0.0) * lo
                        ek[a] = e
                        pk[a] = Wg[k, a] - tfa + e
                        fk[a] = ktg[k, a] * u + ctg[k, a] * ud + e
                    if s == 0:
                        for a in range(L):
                            p[k, a] = pk[a]
                            ex[k, a] = ek[a]
                    for t in range(nz[og + k, 0]):
                        i = nz[og + k, 1 + t]
                        for a in range(L):
                            kq[s, i, a] += Gcg[i, k, a] * fk[a]
                    for m in range(nm):
                        ph = phg[jj, k, m]
                        im = inv_mass[m]
                        for a in range(L):
                            kz[s, m, a] += pk[a] * ph * im
                for l in range(nl):
                    for a in range(L):
                        acc[a] = -d0[l, a]
                    for t in range(nz[olm + l, 0]):
                        i = nz[olm + l, 1 + t]
                        for a in range(L):
                            acc[a] += Lmg[l, i, a] * qs[i, a]
                    _leaf_lanes(h, l, acc, fcg, ibg, arg, sg, hl, bits, scale, L)
                    for t in range(nz[ogl + l, 0]):
                        i = nz[ogl + l, 1 + t]
                        for a in range(L):
                            kq[s, i, a] += Glg[i, l, a] * hl[a]
                if s == 0:
                    # ---- bookkeeping at the full step: responses by mode acceleration
                    for r in range(nr):
                        for a in range(L):
                            acc[a] = 0.0
                        for k in range(nc):
                            iv = infg[step, k, r]
                            for a in range(L):
                                acc[a] += p[k, a] * iv
                        for m in range(nm):
                            cf = coef[r, m]
                            cr = corr[r, m]
                            for a in range(L):
                                acc[a] += cf * z[m, a] - cr * kz[0, m, a]
                        for a in range(L):
                            mx[r, a] = max(mx[r, a], acc[a])
                            mn[r, a] = min(mn[r, a], acc[a])
                        if record:
                            for a in range(L):
                                r_out[dsg[a], step, r] = acc[a]
                    for k in range(nc):
                        for a in range(L):
                            first = (ex[k, a] > 0.0) & (lf[k, a] < 0)
                            lf[k, a] = step if first else lf[k, a]
                            mp[k, a] = min(mp[k, a], p[k, a])
                    if record:
                        for a in range(L):
                            b = dsg[a]
                            for k in range(nc):
                                p_out[b, step, k] = p[k, a]
                            for i in range(n):
                                q_out[b, step, i] = q[i, a]
                            for l in range(nl):
                                h_out[b, step, l] = h[l, a]
                    if step == n_steps:
                        break
            if step == n_steps:
                break
            # ---- combine: RK4 for the vehicle, Lawson-RK4 for the bridge modes
            for i in range(n):
                for a in range(L):
                    q[i, a] += dt6 * (kv[0, i, a] + 2.0 * kv[1, i, a] + 2.0 * kv[2, i, a]
                                      + kv[3, i, a])
                    qd[i, a] += dt6 * (kq[0, i, a] + 2.0 * kq[1, i, a] + 2.0 * kq[2, i, a]
                                       + kq[3, i, a])
            for m in range(nm):
                f00, f01, f10, f11 = E[m, 0, 0], E[m, 0, 1], E[m, 1, 0], E[m, 1, 1]
                h01 = 2.0 * Eh[m, 0, 1]
                h11 = 2.0 * Eh[m, 1, 1]
                for a in range(L):
                    zz = z[m, a]
                    vv = zd[m, a]
                    g23 = kz[1, m, a] + kz[2, m, a]
                    z[m, a] = f00 * zz + f01 * vv + dt6 * (f01 * kz[0, m, a] + h01 * g23)
                    zd[m, a] = (f10 * zz + f11 * vv
                                + dt6 * (f11 * kz[0, m, a] + h11 * g23 + kz[3, m, a]))
            # leaf friction: exact map over the step's stroke (monotone within one short step)
            for l in range(nl):
                for a in range(L):
                    acc[a] = -d0[l, a]
                for t in range(nz[olm + l, 0]):
                    i = nz[olm + l, 1 + t]
                    for a in range(L):
                        acc[a] += Lmg[l, i, a] * q[i, a]
                _leaf_lanes(h, l, acc, fcg, ibg, arg, sg, hl, bits, scale, L)
                for a in range(L):
                    h[l, a] = hl[a]


# exp(x) for x <= 0 in the lane loop: x = k ln2 + r, |r| <= ln2 / 2, exp(r) by its Taylor
# polynomial of degree 13 (truncation < 5e-18 relative) and 2^k built in the exponent bits. A
# libm call per lane does not vectorise and was most of the loop's time; this does, and gives
# the same bits in every lane (plain IEEE operations, no fastmath).
_LN2_HI = 6.93147180369123816490e-01      # fdlibm's split of ln 2: k * _LN2_HI is exact
_LN2_LO = 1.90821492927058770002e-10
_INV_LN2 = 1.44269504088896338700e+00
_EXP_MIN = -708.0                          # exp(-708) ~ 3e-308, the last normal range
_C = (1.0, 1.0, 1.0 / 2, 1.0 / 6, 1.0 / 24, 1.0 / 120, 1.0 / 720, 1.0 / 5040, 1.0 / 40320,
      1.0 / 362880, 1.0 / 3628800, 1.0 / 39916800, 1.0 / 479001600, 1.0 / 6227020800)


@njit(cache=_CACHE, nogil=True, inline="always")
def _leaf_lanes(h, l, dd, fc, ibeta, arg, sg, out, bits, scale, L):
    """Fancher's exponential map of every lane: friction force after a monotone stroke ``dd``.

    ``fc + (h0 - fc) exp(-dd / beta)`` for ``dd > 0``, ``-fc + (h0 + fc) exp(dd / beta)`` for
    ``dd < 0``, ``h0`` for ``dd = 0``, as one branch-free expression
    ``s fc + (h0 - s fc) exp(-|dd| / beta)`` with ``s = sign(dd)``. Exact for linear parallel
    envelopes and unconditionally stable, however fast the stroke: an explicit step of the
    equivalent ODE would not be once ``|d delta| > ~2.8 beta`` per step.
    """
    for a in range(L):
        d = dd[a]
        sg[a] = 1.0 if d > 0.0 else (-1.0 if d < 0.0 else 0.0)
        x = -abs(d) * ibeta[l, a]
        x = x if d != 0.0 else 0.0
        x = max(x, _EXP_MIN)
        kf = np.floor(x * _INV_LN2 + 0.5)
        r = (x - kf * _LN2_HI) - kf * _LN2_LO
        p = _C[13]
        p = _C[12] + r * p
        p = _C[11] + r * p
        p = _C[10] + r * p
        p = _C[9] + r * p
        p = _C[8] + r * p
        p = _C[7] + r * p
        p = _C[6] + r * p
        p = _C[5] + r * p
        p = _C[4] + r * p
        p = _C[3] + r * p
        p = _C[2] + r * p
        p = _C[1] + r * p
        p = _C[0] + r * p
        arg[a] = p
        bits[a] = (np.int64(kf) + 1023) << 52
    for a in range(L):
        sf = sg[a] * fc[l, a]
        out[a] = sf + (h[l, a] - sf) * (arg[a] * scale[a])


def nonzeros(AK, AC, Cc, Gc, Lm, Gl) -> np.ndarray:
    """Nonzero DOFs of every row the loop sums over, per group (lanes last).

    Rows: ``AK|AC[i, :]`` (n), ``Cc[k, :]`` (nc), ``Gc[:, k]`` (nc), ``Lm[l, :]`` (nl),
    ``Gl[:, l]`` (nl); each as ``[count, j_0 < j_1 < ..., padding]``. A DOF counts when any lane
    has a nonzero entry, so every lane sums the same terms in the same order as the dense row
    less its exact zeros.

    Parameters
    ----------
    AK, AC : numpy.ndarray
        ``(G, n, n, L)``.
    Cc, Gc, Lm, Gl : numpy.ndarray
        ``(G, nc, n, L)``, ``(G, n, nc, L)``, ``(G, nl, n, L)``, ``(G, n, nl, L)``.

    Returns
    -------
    numpy.ndarray
        int64, ``(G, n + 2 nc + 2 nl, n + 1)``.
    """
    nzr = lambda a: (a != 0).any(axis=-1)
    mask = np.concatenate([nzr(AK) | nzr(AC), nzr(Cc), np.swapaxes(nzr(Gc), 1, 2), nzr(Lm),
                           np.swapaxes(nzr(Gl), 1, 2)], axis=1)            # (G, R, n)
    out = np.zeros(mask.shape[:2] + (mask.shape[2] + 1,), np.int64)
    out[:, :, 0] = mask.sum(axis=-1)
    out[:, :, 1:] = np.argsort(~mask, axis=-1, kind="stable")             # nonzeros first
    return out


def flops_per_step(n: int, nm: int, nc: int, nl: int, nr: int, need_dphi: bool = True,
                   nnz=None) -> float:
    """Floating-point operations of one crossing over one time step of :func:`run_groups`.

    Counted from the loop body (an add, multiply, min/max or select is 1; the leaf map's
    ``exp`` 35), for the estimated GFLOP/s of ``dlfkit bench``.

    Parameters
    ----------
    n, nm, nc, nl, nr : int
        Vehicle DOFs, bridge modes, contacts, leaf springs and responses [-].
    need_dphi : bool
        Whether the deck velocity under the contacts is formed (damped tires).
    nnz : tuple of float, optional
        Terms summed in the rows of ``AK|AC``, ``Cc``, ``Gc``, ``Lm`` and ``Gl`` (totals over the
        rows, :func:`nonzeros`); default dense.

    Returns
    -------
    float
        Operations per crossing-step [-].
    """
    ak, cc, gc, lm, gl = nnz if nnz is not None else (n * n, nc * n, nc * n, nl * n, nl * n)
    road = 2 * nc * 11                                   # two half-steps interpolated
    stage_state = 3 * (4 * n + 6 * nm)
    deriv = 4 * ak
    contact = nc * (2 * nm + (4 * nm if need_dphi else 0) + 14 + 3 * nm) + 4 * cc + 2 * gc
    leaf = nl * (1 + 41) + 2 * lm + 2 * gl
    stage = deriv + contact + leaf
    book = nr * (2 * nc + 4 * nm + 2) + 3 * nc
    combine = 2 * n * 8 + nm * 18 + nl * (1 + 41) + 2 * lm
    return float(road + stage_state + 4 * stage + book + 2 * lm + combine)


#: Position of ``lanes_tag`` among run_groups' arguments.
_TAG_ARG = 43


def _has_kind(signatures, batch: bool) -> bool:
    ndim = 1 if batch else 2
    for sig in signatures:
        args = getattr(sig, "args", sig)
        if len(args) > _TAG_ARG and getattr(args[_TAG_ARG], "ndim", None) == ndim:
            return True
    return False


def engine_is_compiled(batch: bool = False) -> bool:
    """Whether the next :func:`dlfkit.simulate` will start at once (no compilation).

    The loop has two specializations: the scalar one (batches of a few crossings, one crossing
    per group) and the lock-step lanes one (larger batches); each compiles once, on its first
    use, and is cached. True when this process already holds the one asked about or numba's
    cache does (loading takes well under a second); False when the next call will compile it
    (several seconds), so that an interface can say "compiling the engine once..." first.

    Parameters
    ----------
    batch : bool
        Ask about the lanes specialization (batches, Monte Carlo) instead of the scalar one
        (a single crossing, as the workbench panels run).

    Returns
    -------
    bool
    """
    if _has_kind(run_groups.signatures, batch):
        return True
    try:
        index = run_groups._cache._cache_file._load_index()
        return _has_kind([key[0] for key in index], batch)
    except Exception:  # noqa: BLE001 - private numba API; unknown means "may compile"
        return False
