"""The lock-step lanes loop of the engine, :func:`run_groups` (batches); see :mod:`dlfkit._kernel`."""

from __future__ import annotations

import numpy as np

from ._kernel import _CACHE, _NoAliasCompiler, _index_of, _leaf_lanes, njit

__all__ = ["run_groups"]


@njit(cache=_CACHE, nogil=True, error_model="numpy", no_rewrites=True,
      pipeline_class=_NoAliasCompiler, no_cfunc_wrapper=True)
def run_groups(g0, g1, src, dst, ggeo, offs,
               AK, AC, Gc, Gl, Cc, kt, ct, W, Lm, fc, ibeta, pidx, nzi,
               elev, px0, ipdx, phi_t, vphi_t, deck_t, infl_t, lw, jz, coef, corr, inv_mass,
               E, Eh, Sq, Sqd, Sz, Szd, Sh, rmax, rmin, lift, minp, sbest, sval, sidx,
               r_out, p_out, q_out, h_out,
               x_front0, speed, dt, step0, step1, n_steps, lift_off, need_dphi, record):
    """Advance the crossing groups ``[g0, g1)`` over steps ``[step0, step1)``.

    Per group ``g`` (lane index last): vehicle arrays ``AK, AC (G, n, n, L)``, ``Gc (G, n, nc,
    L)``, ``Gl (G, n, nl, L)``, ``Cc (G, nc, n, L)``, ``kt, ct, W (G, nc, L)``, ``Lm (G, nl, n,
    L)``, ``fc, ibeta (G, nl, L)`` (``ibeta = 1 / beta``), the profile row of each contact
    ``pidx (G, nc, L)``, the sparsity of the group's vehicle matrices ``nzi (G, n + 2 nc + 2 nl,
    n + 1)`` (:func:`nonzeros`), the state ``Sq, Sqd (G, n, L)``, ``Sz, Szd (G, nm, L)``, ``Sh (G, nl,
    L)`` and running extremes ``rmax, rmin (G, nr, L)``, ``lift, minp (G, nc, L)``, the static
    curve's grid extreme ``sbest, sval (G, nr, L)`` (start ``sbest`` below 0) and its step
    ``sidx``; lateral weights ``lw (G, nc, J, L)`` and columns ``jz (G, nc, J + 1)``; ``ggeo[g]``
    its geometry (row of ``offs``, ``phi_t``...). Histories go to row ``dst[g, lane]`` of
    ``r_out, p_out, q_out, h_out`` (a scratch row for padding lanes). ``src`` is not read here
    (the crossing each lane copies, kept for the caller).
    """
    L = Sq.shape[2]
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
    qs = np.empty((n, L)); zs = np.empty((nm, L))
    zds = np.empty((nm, L))
    kq = np.empty((4, n, L)); kv = np.empty((4, n, L)); kz = np.empty((4, nm, L))
    p = np.empty((nc, L)); ex = np.empty((nc, L))
    # road elevation and speed x slope under each contact at half-steps 2i, 2i+1, 2i+2
    re = np.empty((3, nc, L)); rs = np.empty((3, nc, L))
    acc = np.empty(L); acc2 = np.empty(L); v = np.empty(L); vd = np.empty(L)
    tf = np.empty(L); fk = np.empty(L); pk = np.empty(L); ek = np.empty(L)
    hl = np.empty(L)
    # each lane's deck under each contact at half-steps 2i, 2i+1, 2i+2: its weights of the
    # tables' lateral basis (one column of weight 1 without per-crossing lateral positions)
    phl = np.zeros((3, nc, nm, L)); vphl = np.zeros((3, nc, nm, L))
    # 1 where a contact is on the deck at the slot's half-step (some table value nonzero)
    onl = np.zeros((3, nc), np.int64)
    ivl = np.empty(L); stc = np.empty(L)
    n_half = 2 * n_steps
    # each lane's profile grid under each contact (start, 1 / spacing) [m, 1/m]
    plx = np.empty((nc, L)); pli = np.empty((nc, L))
    for g in range(g0, g1):
        ig = ggeo[g]
        AKg, ACg, Gcg, Glg, Ccg = AK[g], AC[g], Gc[g], Gl[g], Cc[g]
        ktg, ctg, Wg, Lmg, fcg, ibg, pig = kt[g], ct[g], W[g], Lm[g], fc[g], ibeta[g], pidx[g]
        phg, vphg, infg, offg, dkg = phi_t[ig], vphi_t[ig], infl_t[ig], offs[ig], deck_t[ig]
        dsg = dst[g]
        # the lanes' profile grids, read once a group instead of gathered at every half-step
        for k in range(nc):
            for a in range(L):
                ip = np.uint64(pig[k, a])
                plx[k, a] = px0[ip]
                pli[k, a] = ipdx[ip]
        # the nonzero DOFs of each row of AK|AC, Cc, Gc^T, Lm and Gl^T in this group, in order:
        # the zero terms of the dense rows are skipped (the same sums, without the +0's)
        nz = nzi[g]
        # the group's state and running extremes, updated in place (views, lane index last)
        q, qd, z, zd, h = Sq[g], Sqd[g], Sz[g], Szd[g], Sh[g]
        mx, mn, lf, mp = rmax[g], rmin[g], lift[g], minp[g]
        sb, sv, si = sbest[g], sval[g], sidx[g]
        lwg, jzg = lw[g], jz[g]
        have2 = False
        # one lateral basis column of weight 1 in every lane (a beam, or one wheel path for the
        # batch): the lanes share the tables' rows, read as they are (the same numbers)
        shared = lwg.shape[1] == 1
        for k in range(nc):
            for a in range(L):
                shared = shared and lwg[k, 0, a] == 1.0
        # the bridge at rest (every mode exactly zero), kept while no axle is on the deck
        rest = True
        for m in range(nm):
            for a in range(L):
                rest = rest and z[m, a] == 0.0 and zd[m, a] == 0.0
        for step in range(step0, step1):
            # quiet: the bridge at rest and no axle on the deck at any stage of this step. Its
            # modes then stay exactly zero and see no force (every mode shape under an axle is
            # zero), so the modal sums are skipped: the same numbers, about half the work of a
            # step on the approach
            quiet = rest
            for j in range(2 * step, min(2 * step + 2, 2 * n_steps) + 1):
                quiet = quiet and dkg[j] == 0
            rest = quiet
            t = step * dt
            # ---- each lane's mode shapes under the contacts at this step's half-steps
            if quiet or shared:
                have2 = False
            else:
                for slot in range(3):
                    jh = 2 * step + slot
                    if slot == 0 and have2:
                        for k in range(nc):
                            onl[0, k] = onl[2, k]
                            if onl[2, k] == 0:
                                continue
                            for m in range(nm):
                                for a in range(L):
                                    phl[0, k, m, a] = phl[2, k, m, a]
                                    vphl[0, k, m, a] = vphl[2, k, m, a]
                        continue
                    if jh > n_half:
                        continue
                    for k in range(nc):
                        # off the deck every table value is 0: the contact's sums are skipped
                        # (they would add exact zeros)
                        on = 0
                        for tb in range(jzg[k, 0]):
                            jb = jzg[k, 1 + tb]
                            for m in range(nm):
                                if phg[jh, k, jb, m] != 0.0 or vphg[jh, k, jb, m] != 0.0:
                                    on = 1
                        onl[slot, k] = on
                        if on == 0:
                            continue
                        # the columns in order, two per lane loop (the same sums in the same
                        # order as one at a time: half the loads and stores of the lane rows)
                        cnt = jzg[k, 0]
                        for tb in range(0, cnt, 2):
                            jb = jzg[k, 1 + tb]
                            two = tb + 1 < cnt
                            jb2 = jzg[k, 2 + tb] if two else jb
                            for m in range(nm):
                                cb = phg[jh, k, jb, m]
                                cb2 = phg[jh, k, jb2, m]
                                if tb == 0 and two:
                                    for a in range(L):
                                        phl[slot, k, m, a] = (lwg[k, jb, a] * cb
                                                              + lwg[k, jb2, a] * cb2)
                                elif tb == 0:
                                    for a in range(L):
                                        phl[slot, k, m, a] = lwg[k, jb, a] * cb
                                elif two:
                                    for a in range(L):
                                        phl[slot, k, m, a] = ((phl[slot, k, m, a]
                                                               + lwg[k, jb, a] * cb)
                                                              + lwg[k, jb2, a] * cb2)
                                else:
                                    for a in range(L):
                                        phl[slot, k, m, a] += lwg[k, jb, a] * cb
                            if need_dphi:
                                for m in range(nm):
                                    cb = vphg[jh, k, jb, m]
                                    cb2 = vphg[jh, k, jb2, m]
                                    if tb == 0 and two:
                                        for a in range(L):
                                            vphl[slot, k, m, a] = (lwg[k, jb, a] * cb
                                                                   + lwg[k, jb2, a] * cb2)
                                    elif tb == 0:
                                        for a in range(L):
                                            vphl[slot, k, m, a] = lwg[k, jb, a] * cb
                                    elif two:
                                        for a in range(L):
                                            vphl[slot, k, m, a] = ((vphl[slot, k, m, a]
                                                                    + lwg[k, jb, a] * cb)
                                                                   + lwg[k, jb2, a] * cb2)
                                    else:
                                        for a in range(L):
                                            vphl[slot, k, m, a] += lwg[k, jb, a] * cb
                have2 = True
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
                        f = (xk - plx[k, a]) * pli[k, a]
                        fl = min(max(np.floor(f), 0.0), hi_j)
                        j0 = _index_of(fl)              # uint64(fl), vectorisable
                        w = f - fl
                        e0 = elev[ip, j0]
                        e1 = elev[ip, j0 + np.uint64(1)]
                        re[slot, k, a] = e0 * (1.0 - w) + e1 * w
                        rs[slot, k, a] = speed * (e1 - e0) * pli[k, a]
            for l in range(nl):
                for a in range(L):
                    acc[a] = 0.0
                for t in range(nz[olm + l, 0]):
                    ix = np.uint64(nz[olm + l, 1 + t])
                    for a in range(L):
                        acc[a] += Lmg[l, ix, a] * q[ix, a]
                for a in range(L):
                    d0[l, a] = acc[a]
            for s in range(4):
                # ---- the stage state: vehicle by RK4, bridge through the modal propagators
                # fixed stage arrays (stage 0: a copy of the step's state): rebinding an array
                # name updates a reference count, an atomic operation on a counter the threads
                # share, which costs more than the copy. The stage's vehicle velocities are
                # written straight into kv[s], the displacements' derivatives they are (no
                # copy of them a row)
                if s == 0:
                    slot = 0
                    for i in range(n):
                        for a in range(L):
                            qs[i, a] = q[i, a]
                            kv[0, i, a] = qd[i, a]
                    for m in range(nm):
                        for a in range(L):
                            zs[m, a] = z[m, a]
                            zds[m, a] = zd[m, a]
                else:
                    slot = 1 if s < 3 else 2
                    cs = hh if s < 3 else dt
                    for i in range(n):
                        for a in range(L):
                            qs[i, a] = q[i, a] + cs * kv[s - 1, i, a]
                            kv[s, i, a] = qd[i, a] + cs * kq[s - 1, i, a]
                if quiet:
                    pass
                elif s == 1:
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
                # ---- the derivatives at the stage; the terms of a row four per lane loop, then
                # two, then one (the same subtractions in the same order: a quarter of the
                # loads, stores and loop set-ups of the row)
                for i in range(n):
                    cnt = nz[i, 0]
                    for a in range(L):
                        kq[s, i, a] = 0.0
                    for t in range(0, cnt - 3, 4):
                        ix = np.uint64(nz[i, 1 + t])
                        ix2 = np.uint64(nz[i, 2 + t])
                        ix3 = np.uint64(nz[i, 3 + t])
                        ix4 = np.uint64(nz[i, 4 + t])
                        for a in range(L):
                            kq[s, i, a] = ((((kq[s, i, a] - (AKg[i, ix, a] * qs[ix, a]
                                                             + ACg[i, ix, a] * kv[s, ix, a]))
                                             - (AKg[i, ix2, a] * qs[ix2, a]
                                                + ACg[i, ix2, a] * kv[s, ix2, a]))
                                            - (AKg[i, ix3, a] * qs[ix3, a]
                                               + ACg[i, ix3, a] * kv[s, ix3, a]))
                                           - (AKg[i, ix4, a] * qs[ix4, a]
                                              + ACg[i, ix4, a] * kv[s, ix4, a]))
                    for t in range(cnt - cnt % 4, cnt - 1, 2):
                        ix = np.uint64(nz[i, 1 + t])
                        ix2 = np.uint64(nz[i, 2 + t])
                        for a in range(L):
                            kq[s, i, a] = ((kq[s, i, a] - (AKg[i, ix, a] * qs[ix, a]
                                                           + ACg[i, ix, a] * kv[s, ix, a]))
                                           - (AKg[i, ix2, a] * qs[ix2, a]
                                              + ACg[i, ix2, a] * kv[s, ix2, a]))
                    if cnt % 2:
                        ix = np.uint64(nz[i, cnt])
                        for a in range(L):
                            kq[s, i, a] -= AKg[i, ix, a] * qs[ix, a] + ACg[i, ix, a] * kv[s, ix, a]
                for m in range(nm):
                    for a in range(L):
                        kz[s, m, a] = 0.0
                for k in range(nc):
                    for a in range(L):
                        v[a] = 0.0
                        vd[a] = 0.0
                    jj = 2 * step + slot
                    if quiet:
                        pass
                    elif shared and need_dphi:
                        # two modes per lane loop (the same additions in the same order)
                        for m in range(0, nm - 1, 2):
                            ph = phg[jj, k, 0, m]
                            vph = vphg[jj, k, 0, m]
                            ph2 = phg[jj, k, 0, m + 1]
                            vph2 = vphg[jj, k, 0, m + 1]
                            for a in range(L):
                                v[a] = (v[a] + ph * zs[m, a]) + ph2 * zs[m + 1, a]
                                vd[a] = ((vd[a] + (ph * zds[m, a] + vph * zs[m, a]))
                                         + (ph2 * zds[m + 1, a] + vph2 * zs[m + 1, a]))
                        if nm % 2:
                            m = nm - 1
                            ph = phg[jj, k, 0, m]
                            vph = vphg[jj, k, 0, m]
                            for a in range(L):
                                v[a] += ph * zs[m, a]
                                vd[a] += ph * zds[m, a] + vph * zs[m, a]
                    elif shared:
                        for m in range(0, nm - 1, 2):
                            ph = phg[jj, k, 0, m]
                            ph2 = phg[jj, k, 0, m + 1]
                            for a in range(L):
                                v[a] = (v[a] + ph * zs[m, a]) + ph2 * zs[m + 1, a]
                        if nm % 2:
                            m = nm - 1
                            ph = phg[jj, k, 0, m]
                            for a in range(L):
                                v[a] += ph * zs[m, a]
                    elif onl[slot, k] == 0:
                        pass
                    elif need_dphi:
                        for m in range(nm):
                            for a in range(L):
                                ph = phl[slot, k, m, a]
                                v[a] += ph * zs[m, a]
                                vd[a] += ph * zds[m, a] + vphl[slot, k, m, a] * zs[m, a]
                    else:
                        for m in range(nm):
                            for a in range(L):
                                v[a] += phl[slot, k, m, a] * zs[m, a]
                    # the first term with the zeroing (0.0 + x, as before: the same bits)
                    ncc = nz[oc + k, 0]
                    if ncc == 0:
                        for a in range(L):
                            acc[a] = 0.0
                            acc2[a] = 0.0
                    else:
                        ix = np.uint64(nz[oc + k, 1])
                        for a in range(L):
                            acc[a] = 0.0 + Ccg[k, ix, a] * qs[ix, a]
                            acc2[a] = 0.0 + Ccg[k, ix, a] * kv[s, ix, a]
                    for t in range(1, ncc):
                        ix = np.uint64(nz[oc + k, 1 + t])
                        for a in range(L):
                            acc[a] += Ccg[k, ix, a] * qs[ix, a]
                            acc2[a] += Ccg[k, ix, a] * kv[s, ix, a]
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
                        ix = np.uint64(nz[og + k, 1 + t])
                        for a in range(L):
                            kq[s, ix, a] += Gcg[ix, k, a] * fk[a]
                    for m in range(0 if quiet or (not shared and onl[slot, k] == 0) else nm):
                        im = inv_mass[m]
                        if shared:
                            ph = phg[jj, k, 0, m]
                            for a in range(L):
                                kz[s, m, a] += pk[a] * ph * im
                        else:
                            for a in range(L):
                                kz[s, m, a] += pk[a] * phl[slot, k, m, a] * im
                for l in range(nl):
                    for a in range(L):
                        acc[a] = -d0[l, a]
                    for t in range(nz[olm + l, 0]):
                        ix = np.uint64(nz[olm + l, 1 + t])
                        for a in range(L):
                            acc[a] += Lmg[l, ix, a] * qs[ix, a]
                    _leaf_lanes(h, l, acc, fcg, ibg, hl, L)
                    for t in range(nz[ogl + l, 0]):
                        ix = np.uint64(nz[ogl + l, 1 + t])
                        for a in range(L):
                            kq[s, ix, a] += Glg[ix, l, a] * hl[a]
                if s == 0:
                    # ---- bookkeeping at the full step: responses by mode acceleration
                    for r in range(nr):
                        for a in range(L):
                            acc[a] = 0.0
                            stc[a] = 0.0
                        for k in range(nc):
                            for a in range(L):
                                ivl[a] = 0.0
                            for tb in range(jzg[k, 0]):
                                jb = jzg[k, 1 + tb]
                                iv = infg[step, k, jb, r]
                                for a in range(L):
                                    ivl[a] += lwg[k, jb, a] * iv
                            for a in range(L):
                                acc[a] += p[k, a] * ivl[a]
                                stc[a] += Wg[k, a] * ivl[a]
                        # the static response's extreme on the grid (np.argmax of |curve|)
                        for a in range(L):
                            sa = abs(stc[a])
                            better = sa > sb[r, a]
                            sb[r, a] = sa if better else sb[r, a]
                            sv[r, a] = stc[a] if better else sv[r, a]
                            si[r, a] = step if better else si[r, a]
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
            for m in range(0 if quiet else nm):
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
                    ix = np.uint64(nz[olm + l, 1 + t])
                    for a in range(L):
                        acc[a] += Lmg[l, ix, a] * q[ix, a]
                _leaf_lanes(h, l, acc, fcg, ibg, hl, L)
                for a in range(L):
                    h[l, a] = hl[a]
