"""The compiled time loop of :func:`dlfkit.simulate` (numba), one crossing per parallel task.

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

No bridge geometry lives here. The bridge reaches the loop as tables prepared by
:mod:`dlfkit.simulation` at every axle position the time grid visits (the vehicle moves at
constant speed, so stage ``s`` of step ``i`` sits at half-step ``j = 2 i + (0, 1, 1, 2)[s]``):

* ``phi[g, j, k, m]`` - mode ``m`` at axle ``k`` (zero off the deck); ``vphi`` the same for
  ``speed * dphi/dx`` (the convective part of the deck velocity under a damped tire);
* ``infl[g, i, k, r]`` - the exact static response ``r`` per newton at axle ``k`` at step ``i``;
* ``coef[r, m]`` and ``corr[r, m] = coef / w_m^2``: the mode-acceleration method
  ``R = sum_k P_k infl + sum_m coef z_m - sum_m corr F_m / M_m`` (docs/model.md §8.2).

``g`` indexes the distinct axle geometries of a batch (one for a Monte Carlo batch of one truck
type). The loop runs steps ``[step0, step1)`` of every crossing and keeps its state in arrays,
so :func:`dlfkit.simulate` advances a batch in chunks and can stop between them (Ctrl-C).
Nothing here allocates per step.
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit, prange

__all__ = ["run_chunk"]


@njit(cache=True)
def _leaf_map(h0, dd, fc, beta):
    """Fancher's exponential map: friction force after a monotone stroke dd from h0.

    Exact for linear parallel envelopes and unconditionally stable, however fast the stroke:
    an explicit step of the equivalent ODE would not be once |d delta| > ~2.8 beta per step.
    """
    if dd > 0.0:
        return fc + (h0 - fc) * math.exp(-dd / beta)
    if dd < 0.0:
        return -fc + (h0 + fc) * math.exp(dd / beta)
    return h0


@njit(cache=True)
def _crossing(b, idx, veh, road, brg, state, out, x_front0, speed, dt, step0, step1, n_steps,
              lift_off, need_dphi, record):
    # One function, no calls with array arguments inside the time loop: numba reference-counts
    # arrays passed to a function, and those atomic updates dominated the run time before.
    vidx, pidx, gidx = idx
    AK, AC, Gc, Gl, Cc, kt, ct, W, offs, Lm, fc, beta = veh
    elev, px0, pdx = road
    phi_t, vphi_t, infl_t, coef, corr, inv_mass, E, Eh = brg
    Sq, Sqd, Sz, Szd, Sh = state
    r_out, p_out, q_out, h_out, rmax_out, rmin_out, lift_out, minp_out = out
    iv, ip, ig = vidx[b], pidx[b], gidx[b]
    n = Sq.shape[1]
    nm = E.shape[0]
    nc = W.shape[1]
    nl = Sh.shape[1]
    nr = coef.shape[0]
    q = Sq[b].copy()
    qd = Sqd[b].copy()
    z = Sz[b].copy()
    zd = Szd[b].copy()
    h = Sh[b].copy()
    d0 = np.empty(nl)
    qs = np.empty(n); qds = np.empty(n); zs = np.empty(nm); zds = np.empty(nm)
    kq = np.empty((4, n)); kv = np.empty((4, n)); kz = np.empty((4, nm))
    p = np.empty(nc); ex = np.empty(nc)
    AKv, ACv, Gcv, Glv, Ccv, Lmv = AK[iv], AC[iv], Gc[iv], Gl[iv], Cc[iv], Lm[iv]
    ktv, ctv, Wv, offv, fcv, bev = kt[iv], ct[iv], W[iv], offs[iv], fc[iv], beta[iv]
    phg, vphg, infg = phi_t[ig], vphi_t[ig], infl_t[ig]
    n_el = elev.shape[1]
    hh = 0.5 * dt
    c_stage = (0.0, hh, hh, dt)
    j_stage = (0, 1, 1, 2)
    for step in range(step0, step1):
        t = step * dt
        for l in range(nl):
            acc = 0.0
            for i in range(n):
                acc += Lmv[l, i] * q[i]
            d0[l] = acc
        for s in range(4):
            # ---- the stage state: vehicle by RK4, bridge through the modal propagators
            cs = c_stage[s]
            jj = 2 * step + j_stage[s]
            if s == 0:
                for i in range(n):
                    qs[i] = q[i]
                    qds[i] = qd[i]
                for m in range(nm):
                    zs[m] = z[m]
                    zds[m] = zd[m]
            else:
                for i in range(n):
                    qs[i] = q[i] + cs * kv[s - 1, i]
                    qds[i] = qd[i] + cs * kq[s - 1, i]
                for m in range(nm):
                    if s == 1:
                        zz, vv = z[m], zd[m] + hh * kz[0, m]
                        zs[m] = Eh[m, 0, 0] * zz + Eh[m, 0, 1] * vv
                        zds[m] = Eh[m, 1, 0] * zz + Eh[m, 1, 1] * vv
                    elif s == 2:
                        zs[m] = Eh[m, 0, 0] * z[m] + Eh[m, 0, 1] * zd[m]
                        zds[m] = Eh[m, 1, 0] * z[m] + Eh[m, 1, 1] * zd[m] + hh * kz[1, m]
                    else:
                        zs[m] = E[m, 0, 0] * z[m] + E[m, 0, 1] * zd[m] + dt * Eh[m, 0, 1] * kz[2, m]
                        zds[m] = (E[m, 1, 0] * z[m] + E[m, 1, 1] * zd[m]
                                  + dt * Eh[m, 1, 1] * kz[2, m])
            tau = t + cs
            # ---- the derivatives at the stage
            for i in range(n):
                acc = 0.0
                kv[s, i] = qds[i]
                for j in range(n):
                    acc -= AKv[i, j] * qs[j] + ACv[i, j] * qds[j]
                kq[s, i] = acc
            for m in range(nm):
                kz[s, m] = 0.0
            xf = x_front0 + speed * tau
            for k in range(nc):
                xk = xf - offv[k]
                v = 0.0
                vdot = 0.0
                for m in range(nm):
                    v += phg[jj, k, m] * zs[m]
                if need_dphi:
                    for m in range(nm):
                        vdot += phg[jj, k, m] * zds[m] + vphg[jj, k, m] * zs[m]
                # road elevation and slope: linear interpolation on the uniform grid of the
                # profile under this contact (its lane)
                ipk = ip[k]
                dxp = pdx[ipk]
                f = (xk - px0[ipk]) / dxp
                j0 = int(math.floor(f))
                if j0 < 0:
                    j0 = 0
                elif j0 > n_el - 2:
                    j0 = n_el - 2
                w = f - j0
                e0, e1 = elev[ipk, j0], elev[ipk, j0 + 1]
                u = e0 * (1.0 - w) + e1 * w - v
                ud = speed * (e1 - e0) / dxp - vdot
                y = 0.0
                yd = 0.0
                for i in range(n):
                    y += Ccv[k, i] * qs[i]
                    yd += Ccv[k, i] * qds[i]
                tf = ktv[k] * (y - u) + ctv[k] * (yd - ud)
                e = 0.0
                if lift_off and tf > Wv[k]:
                    e = tf - Wv[k]          # the tire would pull on the deck: it lifts off
                pk = Wv[k] - tf + e
                if s == 0:
                    p[k] = pk
                    ex[k] = e
                fk = ktv[k] * u + ctv[k] * ud + e
                for i in range(n):
                    kq[s, i] += Gcv[i, k] * fk
                for m in range(nm):
                    kz[s, m] += pk * phg[jj, k, m] * inv_mass[m]
            for l in range(nl):
                stroke = -d0[l]
                for i in range(n):
                    stroke += Lmv[l, i] * qs[i]
                hl = _leaf_map(h[l], stroke, fcv[l], bev[l])
                for i in range(n):
                    kq[s, i] += Glv[i, l] * hl
            if s == 0:
                # ---- bookkeeping at the full step: responses by mode acceleration
                for r in range(nr):
                    val = 0.0
                    for k in range(nc):
                        val += p[k] * infg[step, k, r]
                    for m in range(nm):
                        val += coef[r, m] * z[m] - corr[r, m] * kz[0, m]
                    if val > rmax_out[b, r]:
                        rmax_out[b, r] = val
                    if val < rmin_out[b, r]:
                        rmin_out[b, r] = val
                    if record:
                        r_out[b, step, r] = val
                for k in range(nc):
                    if ex[k] > 0.0 and lift_out[b, k] < 0:
                        lift_out[b, k] = step
                    if p[k] < minp_out[b, k]:
                        minp_out[b, k] = p[k]
                if record:
                    for k in range(nc):
                        p_out[b, step, k] = p[k]
                    for i in range(n):
                        q_out[b, step, i] = q[i]
                    for l in range(nl):
                        h_out[b, step, l] = h[l]
                if step == n_steps:
                    break
        if step == n_steps:
            break
        # ---- combine: RK4 for the vehicle, Lawson-RK4 for the bridge modes
        for i in range(n):
            q[i] += dt / 6.0 * (kv[0, i] + 2.0 * kv[1, i] + 2.0 * kv[2, i] + kv[3, i])
            qd[i] += dt / 6.0 * (kq[0, i] + 2.0 * kq[1, i] + 2.0 * kq[2, i] + kq[3, i])
        for m in range(nm):
            zz, vv = z[m], zd[m]
            g23 = kz[1, m] + kz[2, m]
            z[m] = (E[m, 0, 0] * zz + E[m, 0, 1] * vv
                    + dt / 6.0 * (E[m, 0, 1] * kz[0, m] + 2.0 * Eh[m, 0, 1] * g23))
            zd[m] = (E[m, 1, 0] * zz + E[m, 1, 1] * vv
                     + dt / 6.0 * (E[m, 1, 1] * kz[0, m] + 2.0 * Eh[m, 1, 1] * g23 + kz[3, m]))
        # leaf friction: exact map over the step's stroke (monotone within one short step)
        for l in range(nl):
            stroke = -d0[l]
            for i in range(n):
                stroke += Lmv[l, i] * q[i]
            h[l] = _leaf_map(h[l], stroke, fcv[l], bev[l])
    for i in range(n):
        Sq[b, i] = q[i]
        Sqd[b, i] = qd[i]
    for m in range(nm):
        Sz[b, m] = z[m]
        Szd[b, m] = zd[m]
    for l in range(nl):
        Sh[b, l] = h[l]


@njit(cache=True, parallel=True)
def run_chunk(idx, veh, road, brg, state, out, x_front0, speed, dt, step0, step1, n_steps,
              lift_off, need_dphi, record):
    """Advance every crossing of a batch over steps ``[step0, step1)``.

    Each crossing reads its vehicle, profiles (one per contact: its lane) and geometry through
    ``idx = (vidx, pidx, gidx)``, ``pidx`` of shape ``(B, n_contacts)``
    and writes only its own rows of ``state`` and ``out``.
    """
    for b in prange(idx[0].shape[0]):
        _crossing(b, idx, veh, road, brg, state, out, x_front0, speed, dt, step0, step1,
                  n_steps, lift_off, need_dphi, record)
