"""The compiled time loop of :func:`dlfkit.simulate` (numba), one crossing per parallel task.

Scheme: Lawson's integrating-factor fourth-order Runge-Kutta on the monolithic coupled system.
The free bridge modes are propagated exactly by their 2x2 transition matrices (so the stiff
higher modes cost no stability), while the vehicle and all coupling terms (tire forces from the current bridge deflection under each axle, modal forces
from the current contact forces) are evaluated at every Runge-Kutta stage from the current
state. Vehicle and bridge are thus advanced as one system: there is no staggered interaction
error to iterate away, and the step error is the integrator's O(dt^4).

Leaf springs: at every stage the friction force follows from its value at the start of the step
by Fancher's exact exponential map over the stage's stroke, and the step ends with the same map
over the whole step's stroke. The law is thus integrated exactly for strokes that are monotone
within a step, whatever their speed (an explicit step of the equivalent ODE loses stability when
a step's stroke exceeds a few decay lengths, as after a lift-off).

Inputs are plain arrays prepared by :mod:`dlfkit.simulation`; nothing here allocates per step.
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit, prange

__all__ = ["run_batch"]


@njit(cache=True, inline="always")
def _profile_at(elev, x0, dx, x):
    """Linear interpolation of a uniform profile: elevation and slope at x."""
    f = (x - x0) / dx
    n = elev.shape[0]
    j = int(math.floor(f))
    if j < 0:
        j = 0
    elif j > n - 2:
        j = n - 2
    w = f - j
    return elev[j] * (1.0 - w) + elev[j + 1] * w, (elev[j + 1] - elev[j]) / dx


@njit(cache=True, inline="always")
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
def _derivs(tau, q, qd, z, zd, h, d0, out_qdd, out_zdd, out_h, out_p, out_ex, phi, dphi,
            AK, AC, Gc, Gl, cdof, kt, ct, W, offs, lb, la, fc, beta,
            elev, px0, pdx, x_front0, speed, span, modal_mass, lift_off, need_dphi):
    """Right-hand side at time tau: accelerations, modal forcing, contact loads.

    ``h`` and ``d0`` are the leaf friction forces and compressions at the start of the step;
    the friction force at this stage follows from them by Fancher's exact map (``out_h``).
    """
    n = q.shape[0]
    nm = z.shape[0]
    nc = W.shape[0]
    nl = h.shape[0]
    for i in range(n):
        acc = 0.0
        for j in range(n):
            acc -= AK[i, j] * q[j] + AC[i, j] * qd[j]
        out_qdd[i] = acc
    for m in range(nm):
        out_zdd[m] = 0.0
    xf = x_front0 + speed * tau
    for k in range(nc):
        xk = xf - offs[k]
        on = 0.0 <= xk <= span
        v = 0.0
        vdot = 0.0
        if on:
            th = math.pi * xk / span
            c = math.cos(th)
            s_prev, s_cur = 0.0, math.sin(th)
            c_prev, c_cur = 1.0, c
            for m in range(nm):
                phi[m] = s_cur
                v += s_cur * z[m]
                if need_dphi:
                    dphi[m] = (m + 1) * math.pi / span * c_cur
                    vdot += s_cur * zd[m] + speed * dphi[m] * z[m]
                    c_prev, c_cur = c_cur, 2.0 * c * c_cur - c_prev
                s_prev, s_cur = s_cur, 2.0 * c * s_cur - s_prev
        r, slope = _profile_at(elev, px0, pdx, xk)
        u = r - v
        ud = speed * slope - vdot
        d = cdof[k]
        y = q[d] if d >= 0 else 0.0
        yd = qd[d] if d >= 0 else 0.0
        tf = kt[k] * (y - u) + ct[k] * (yd - ud)
        ex = 0.0
        if lift_off and tf > W[k]:
            ex = tf - W[k]          # the tire would pull on the deck: it lifts off
        p = W[k] - tf + ex
        out_p[k] = p
        out_ex[k] = ex
        fk = kt[k] * u + ct[k] * ud + ex
        if d >= 0:
            for i in range(n):
                out_qdd[i] += Gc[i, k] * fk
        if on:
            for m in range(nm):
                out_zdd[m] += p * phi[m] / modal_mass
    for l in range(nl):
        hl = _leaf_map(h[l], q[la[l]] - q[lb[l]] - d0[l], fc[l], beta[l])
        out_h[l] = hl
        for i in range(n):
            out_qdd[i] += Gl[i, l] * hl


@njit(cache=True)
def _crossing(b, iv, ip, q0, h0, AK, AC, Gc, Gl, cdof, kt, ct, W, offs, lb, la, fc, beta,
              elev, px0, pdx, x_front0, speed, span, modal_mass, phi_mid, E, Eh, dt, n_steps,
              lift_off, need_dphi, record, mid_out, p_out, q_out, h_out, max_out, lift_out,
              minp_out):
    n = q0.shape[1]
    nm = E.shape[0]
    nc = W.shape[1]
    nl = h0.shape[1]
    q = q0[b].copy()
    qd = np.zeros(n)
    z = np.zeros(nm)
    zd = np.zeros(nm)
    h = h0[iv].copy()
    d0 = np.empty(nl)
    # stage work arrays
    q2 = np.empty(n); qd2 = np.empty(n); z2 = np.empty(nm); zd2 = np.empty(nm)
    a1 = np.empty(n); a2 = np.empty(n); a3 = np.empty(n); a4 = np.empty(n)
    v1 = np.empty(n); v2 = np.empty(n); v3 = np.empty(n)
    g1 = np.empty(nm); g2 = np.empty(nm); g3 = np.empty(nm); g4 = np.empty(nm)
    hs = np.empty(nl)
    p = np.empty(nc); ex = np.empty(nc); pt = np.empty(nc); ext = np.empty(nc)
    phi = np.zeros(nm); dphi = np.zeros(nm)
    AKv, ACv, Gcv, Glv = AK[iv], AC[iv], Gc[iv], Gl[iv]
    ktv, ctv, Wv, offv, fcv, bev = kt[iv], ct[iv], W[iv], offs[iv], fc[iv], beta[iv]
    el = elev[ip]
    x0p, dxp = px0[ip], pdx[ip]
    hh = 0.5 * dt
    best = -np.inf
    for k in range(nc):
        lift_out[b, k] = -1
        minp_out[b, k] = np.inf
    for step in range(n_steps + 1):
        t = step * dt
        for l in range(nl):
            d0[l] = q[la[l]] - q[lb[l]]
        _derivs(t, q, qd, z, zd, h, d0, a1, g1, hs, p, ex, phi, dphi, AKv, ACv, Gcv, Glv, cdof,
                ktv, ctv, Wv, offv, lb, la, fcv, bev, el, x0p, dxp, x_front0, speed,
                span, modal_mass, lift_off, need_dphi)
        mid = 0.0
        for m in range(nm):
            mid += phi_mid[m] * z[m]
        if mid > best:
            best = mid
        for k in range(nc):
            if ex[k] > 0.0 and lift_out[b, k] < 0:
                lift_out[b, k] = step
            if p[k] < minp_out[b, k]:
                minp_out[b, k] = p[k]
        if record:
            mid_out[b, step] = mid
            for k in range(nc):
                p_out[b, step, k] = p[k]
            for i in range(n):
                q_out[b, step, i] = q[i]
            for l in range(nl):
                h_out[b, step, l] = h[l]
        if step == n_steps:
            break
        # stage 2: vehicle by an Euler half step, bridge through the half-step propagator
        for i in range(n):
            v1[i] = qd[i]
            q2[i] = q[i] + hh * qd[i]
            qd2[i] = qd[i] + hh * a1[i]
        for m in range(nm):
            zz, vv = z[m], zd[m] + hh * g1[m]
            z2[m] = Eh[m, 0, 0] * zz + Eh[m, 0, 1] * vv
            zd2[m] = Eh[m, 1, 0] * zz + Eh[m, 1, 1] * vv
        _derivs(t + hh, q2, qd2, z2, zd2, h, d0, a2, g2, hs, pt, ext, phi, dphi, AKv, ACv, Gcv,
                Glv, cdof, ktv, ctv, Wv, offv, lb, la, fcv, bev, el, x0p, dxp,
                x_front0, speed, span, modal_mass, lift_off, need_dphi)
        # stage 3
        for i in range(n):
            v2[i] = qd2[i]
            q2[i] = q[i] + hh * v2[i]
            qd2[i] = qd[i] + hh * a2[i]
        for m in range(nm):
            zz, vv = z[m], zd[m]
            z2[m] = Eh[m, 0, 0] * zz + Eh[m, 0, 1] * vv
            zd2[m] = Eh[m, 1, 0] * zz + Eh[m, 1, 1] * vv + hh * g2[m]
        _derivs(t + hh, q2, qd2, z2, zd2, h, d0, a3, g3, hs, pt, ext, phi, dphi, AKv, ACv, Gcv,
                Glv, cdof, ktv, ctv, Wv, offv, lb, la, fcv, bev, el, x0p, dxp,
                x_front0, speed, span, modal_mass, lift_off, need_dphi)
        # stage 4
        for i in range(n):
            v3[i] = qd2[i]
            q2[i] = q[i] + dt * v3[i]
            qd2[i] = qd[i] + dt * a3[i]
        for m in range(nm):
            zz, vv = z[m], zd[m]
            z2[m] = E[m, 0, 0] * zz + E[m, 0, 1] * vv + dt * Eh[m, 0, 1] * g3[m]
            zd2[m] = E[m, 1, 0] * zz + E[m, 1, 1] * vv + dt * Eh[m, 1, 1] * g3[m]
        _derivs(t + dt, q2, qd2, z2, zd2, h, d0, a4, g4, hs, pt, ext, phi, dphi, AKv, ACv, Gcv,
                Glv, cdof, ktv, ctv, Wv, offv, lb, la, fcv, bev, el, x0p, dxp,
                x_front0, speed, span, modal_mass, lift_off, need_dphi)
        # combine: RK4 for the vehicle, Lawson-RK4 for the bridge modes
        for i in range(n):
            q[i] += dt / 6.0 * (v1[i] + 2.0 * v2[i] + 2.0 * v3[i] + qd2[i])
            qd[i] += dt / 6.0 * (a1[i] + 2.0 * a2[i] + 2.0 * a3[i] + a4[i])
        for m in range(nm):
            zz, vv = z[m], zd[m]
            g23 = g2[m] + g3[m]
            z[m] = (E[m, 0, 0] * zz + E[m, 0, 1] * vv
                    + dt / 6.0 * (E[m, 0, 1] * g1[m] + 2.0 * Eh[m, 0, 1] * g23))
            zd[m] = (E[m, 1, 0] * zz + E[m, 1, 1] * vv
                     + dt / 6.0 * (E[m, 1, 1] * g1[m] + 2.0 * Eh[m, 1, 1] * g23 + g4[m]))
        # leaf friction: exact map over the step's stroke (monotone within one short step)
        for l in range(nl):
            h[l] = _leaf_map(h[l], q[la[l]] - q[lb[l]] - d0[l], fcv[l], bev[l])
    max_out[b] = best


@njit(cache=True, parallel=True)
def run_batch(vidx, pidx, q0, h0, AK, AC, Gc, Gl, cdof, kt, ct, W, offs, lb, la, fc, beta,
              elev, px0, pdx, x_front0, speed, span, modal_mass, phi_mid, E, Eh, dt, n_steps,
              lift_off, need_dphi, record, mid_out, p_out, q_out, h_out, max_out, lift_out,
              minp_out):
    """Run every crossing of a batch; each writes its own rows of the output arrays."""
    for b in prange(vidx.shape[0]):
        _crossing(b, vidx[b], pidx[b], q0, h0, AK, AC, Gc, Gl, cdof, kt, ct, W, offs, lb, la,
                  fc, beta, elev, px0, pdx, x_front0, speed, span, modal_mass, phi_mid, E, Eh,
                  dt, n_steps, lift_off, need_dphi, record, mid_out, p_out, q_out, h_out,
                  max_out, lift_out, minp_out)
