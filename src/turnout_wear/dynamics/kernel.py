"""Numba kernel of the vehicle-track equations of motion and the RK4 integrator.

State ``Y = [q, v, s]``: ``q`` holds six coordinates per body (x, y, z, roll, pitch, yaw; small
displacements in the track-following frame of the body's nominal position along the route) followed by
one pitch angle per axle box; ``v = dq/dt``; ``s`` the internal states (damper elongations) of the
Maxwell elements. For a wheelset the pitch coordinate is the spin perturbation (the nominal spin
``V / r0`` is not integrated). Locked coordinates have zero inverse inertia.

Equations (small-angle multibody, diagonal inertia, point-to-point elements):

* an element joins point ``r_a`` of body ``a`` to ``r_b`` of body ``b``; point displacement
  ``u + theta x r`` (an axle-box point takes its pitch from the box coordinate), corrected for the
  route curvature by the track's lateral offset ``int_0^d (d - u) kappa(s + u) du`` (``d`` =
  longitudinal offset of the point from its body's reference, ``kappa d^2 / 2`` on a constant curve,
  continuous where the curvature steps; so that both ends of an element are compared in the track
  frame at the element);
  force ``F = -(K d + C d')`` on ``b`` (diagonal ``K, C`` in track axes), ``-F`` on ``a``; rotational
  parts ``-(K_r (theta_b - theta_a) + C_r (...)')``; bump stops act laterally beyond a clearance;
  Maxwell elements (anti-yaw dampers: series spring ``k_s`` + damper with blow-off) carry
  ``F = k_s (Delta - s)``, ``ds/dt = f_d^{-1}(F)``;
* curve: centrifugal pseudo-force ``-m V^2 kappa`` on vehicle bodies (not on the co-running track
  bodies, which stand for inertially fixed rail); wheelset gyroscopic moments
  ``+I_y Omega psi'_abs`` (roll) and ``-I_y Omega theta'`` (yaw);
* wheel-rail contact per wheel and table slot: penetration from the table's rigid solution
  ``delta = -gap - (Delta p_wheel - Delta p_rail) . n`` (per-component tables with consistent slots:
  ``-gap cos(angle)``, the smallest gap of the wheel taken off, see ``_slot_weights_consistent`` and
  ``docs/decisions/dynamics-integrator.md``), ``N = C_H delta^1.5``; creepages from the slip
  velocity of the wheel point relative to the rail point, divided by V; the spin is taken about
  ``x_local x y_local`` (the rail-ward normal on the right side, its opposite on the left), so that
  mirror-image contacts have equal creepages, as Kalker's right-handed law requires; creep forces by
  :func:`turnout_wear.dynamics.contact_law.creep_forces`.

Simplifications: the yaw of the wheelset moves the contact point only by the rigid rotation
``Xc = -psi Yc`` (no yaw-dependent contact search); contact geometry
is looked up at the lateral position of the wheelset relative to each rail, the vertical and roll
deviations from the rigid solution are applied to first order; the spin moment is not applied; the
creepages are taken against the undeformed rail (the track support's vibration velocity is not
included).
"""

from __future__ import annotations

import math

import numba as nb
import numpy as np

from turnout_wear.dynamics.contact_law import creep_forces

# table field order (last axis of ``tab``)
F_ACTIVE, F_YW, F_YR, F_ZR, F_ANG, F_RR, F_GAP, F_CH, F_KA, F_KB, F_RI, F_YC = range(12)
NTF = 12
#: Start of the contact routine's per-slot scratch in ``scr`` (the first entries serve the elements).
SCR_CONTACT = 32
# contact record field order (last axis of ``cdat``)
C_N, C_FX, C_FY, C_XI, C_ETA, C_PHI, C_YR, C_YW, C_ANG, C_A, C_B, C_RI, C_ACT = range(13)
NCF = 13
# parameter vector
(P_V, P_G, P_B0, P_R0, P_HR, P_MU, P_GMOD, P_LAW, P_TLOSS, P_KLIN, P_CREEP, P_OMEGA, P_NU, P_SLOTS) = range(14)
NPAR = 14
#: ``par[P_SLOTS]``: 0 slots numbered per table node (legacy tables), 1 slots of consistent identity
#: (per-component tables of :mod:`turnout_wear.contact.geometry.component_tables`)
SLOTS_PER_NODE, SLOTS_CONSISTENT = 0, 1
# body table columns: mass(6), inverse(6), xoff, kind
B_XOFF = 12
B_KIND = 13
# element int columns
E_A, E_B, E_BOXA, E_BOXB, E_TYPE, E_MX = range(6)
# element float columns: ra 0:3, rb 3:6, k 6:12, c 12:18, par 18:24
# wheelset int columns
W_BODY, W_FRAME, W_BOXL, W_BOXR, W_RAILL, W_RAILR = range(6)


@nb.njit(cache=True)
def curvature_at(kap_s, kap_v, s):  # pragma: no cover - compiled
    """Route curvature (1/m) and its derivative d kappa/ds at arc position ``s`` (piecewise linear)."""
    n = kap_s.shape[0]
    if n == 1 or s <= kap_s[0]:
        return kap_v[0], 0.0
    if s >= kap_s[n - 1]:
        return kap_v[n - 1], 0.0
    i = np.searchsorted(kap_s, s) - 1
    h = kap_s[i + 1] - kap_s[i]
    slope = (kap_v[i + 1] - kap_v[i]) / h
    return kap_v[i] + slope * (s - kap_s[i]), slope


@nb.njit(cache=True)
def track_offset(kap_s, kap_v, s, d):  # pragma: no cover - compiled
    """Lateral offset of the track at ``s + d`` from the tangent at ``s``, and its rate per unit ``s``.

    ``I = int_0^d (d - u) kappa(s + u) du`` (small angles) and ``dI/ds = int_0^d kappa(s + u) du -
    d kappa(s)``, exact for the piecewise-linear curvature (clamped beyond the knots). For a constant
    curvature ``I = kappa d^2 / 2``. Integrating the curvature along the body, instead of taking the
    body's own curvature, keeps the attachment points of a long body continuous where the curvature
    steps (a car body's bogie pivots 8.75 m away would jump 35 mm at the end of a R 1100 m curve).
    """
    if d == 0.0:
        return 0.0, 0.0
    n = kap_s.shape[0]
    k_s, _ = curvature_at(kap_s, kap_v, s)
    if n == 1:
        return 0.5 * kap_v[0] * d * d, 0.0
    lo = min(0.0, d)
    hi = max(0.0, d)
    sgn = 1.0 if d > 0.0 else -1.0
    I = 0.0
    J = 0.0
    a = lo
    while a < hi:
        xa = s + a
        # end of the linear piece containing xa (next knot strictly beyond it)
        if xa < kap_s[0]:
            b = min(hi, kap_s[0] - s)
        elif xa >= kap_s[n - 1]:
            b = hi
        else:
            i = np.searchsorted(kap_s, xa, side="right")
            b = min(hi, kap_s[i] - s)
        if b <= a:
            b = hi
        ka, _ = curvature_at(kap_s, kap_v, s + a)
        kb, _ = curvature_at(kap_s, kap_v, s + b)
        m = (kb - ka) / (b - a)
        c = ka - m * a
        I += c * d * (b - a) + (m * d - c) * (b * b - a * a) / 2.0 - m * (b * b * b - a * a * a) / 3.0
        J += c * (b - a) + m * (b * b - a * a) / 2.0
        a = b
    return sgn * I, sgn * J - d * k_s


@nb.njit(cache=True)
def _bracket(grid, v):  # pragma: no cover - compiled
    """Index ``i`` and weight ``w`` with ``v = (1-w) grid[i] + w grid[i+1]`` (clamped), and a flag
    that is 1 when ``v`` lies outside the grid."""
    n = grid.shape[0]
    if n == 1:
        return 0, 0.0, 0
    if v <= grid[0]:
        return 0, 0.0, 1 if v < grid[0] else 0
    if v >= grid[n - 1]:
        return n - 2, 1.0, 1 if v > grid[n - 1] else 0
    i = np.searchsorted(grid, v) - 1
    return i, (v - grid[i]) / (grid[i + 1] - grid[i]), 0


@nb.njit(cache=True, inline="always")
def _point(q, qd, nb6, b, box, rx, ry, rz, off, doff, V):  # pragma: no cover - compiled
    """Displacement and velocity of an attachment point (track axes, curvature corrected by the
    track offset ``off`` at the point and its rate ``doff`` per unit route length)."""
    if b < 0:
        return 0.0, 0.0, 0.0, 0.0, 0.0, 0.0
    o = 6 * b
    tx = q[o + 3]
    tz = q[o + 5]
    wx = qd[o + 3]
    wz = qd[o + 5]
    if box >= 0:
        ty = q[nb6 + box]
        wy = qd[nb6 + box]
    else:
        ty = q[o + 4]
        wy = qd[o + 4]
    ux = q[o] + ty * rz - tz * ry
    uy = q[o + 1] + tz * rx - tx * rz - off
    uz = q[o + 2] + tx * ry - ty * rx
    vx = qd[o] + wy * rz - wz * ry
    vy = qd[o + 1] + wz * rx - wx * rz - doff * V
    vz = qd[o + 2] + wx * ry - wy * rx
    return ux, uy, uz, vx, vy, vz


@nb.njit(cache=True, inline="always")
def _apply(f, fbox, b, box, rx, ry, rz, Fx, Fy, Fz):  # pragma: no cover - compiled
    """Add force ``F`` at point ``r`` of body ``b`` (and the pitch moment to the box if any)."""
    if b < 0:
        return
    f[b, 0] += Fx
    f[b, 1] += Fy
    f[b, 2] += Fz
    f[b, 3] += ry * Fz - rz * Fy
    my = rz * Fx - rx * Fz
    if box >= 0:
        fbox[box] += my
    else:
        f[b, 4] += my
    f[b, 5] += rx * Fy - ry * Fx


@nb.njit(cache=True)
def element_points(ele_i, ele_f):  # pragma: no cover - compiled
    """The distinct attachment points of the elements: body ``pt_b[p]`` at longitudinal offset
    ``pt_d[p]`` (m), and per element the points of its ends ``e_pt[e] = (p_a, p_b)`` (-1: ground).

    Several elements share a point (the springs and dampers of one suspension node, both sides of a
    body at one offset): 150 distinct points for the 406 element ends of the 4-car unit, so that the
    track offsets (:func:`track_offset`, the larger part of the elements' cost on a curved route) are
    evaluated once per point, with the same arguments and therefore the same values as per end.
    """
    n = ele_i.shape[0]
    pt_b = np.empty(2 * n, dtype=np.int64)
    pt_d = np.empty(2 * n)
    e_pt = np.full((n, 2), -1, dtype=np.int64)
    n_pt = 0
    for e in range(n):
        for end in range(2):
            b = ele_i[e, E_A + end]
            if b < 0:
                continue
            d = ele_f[e, 3 * end]
            p = -1
            for j in range(n_pt):
                if pt_b[j] == b and pt_d[j] == d:
                    p = j
                    break
            if p < 0:
                p = n_pt
                pt_b[p] = b
                pt_d[p] = d
                n_pt += 1
            e_pt[e, end] = p
    return pt_b[:n_pt].copy(), pt_d[:n_pt].copy(), e_pt


@nb.njit(cache=True)
def _point_offsets(pt_b, pt_d, kap_s, kap_v, s_b, poff):  # pragma: no cover - compiled
    """Track offset and its rate (:func:`track_offset`) at every distinct attachment point."""
    for p in range(pt_b.shape[0]):
        poff[p, 0], poff[p, 1] = track_offset(kap_s, kap_v, s_b[pt_b[p]], pt_d[p])


@nb.njit(cache=True)
def _elements(q, qd, s_mx, ds_mx, bod, ele_i, ele_f, f, fbox, e_pt, poff, V, scr):  # pragma: no cover
    nb6 = 6 * bod.shape[0]
    for e in range(ele_i.shape[0]):
        a = ele_i[e, E_A]
        b = ele_i[e, E_B]
        boxa = ele_i[e, E_BOXA]
        boxb = ele_i[e, E_BOXB]
        typ = ele_i[e, E_TYPE]
        rax = ele_f[e, 0]
        ray = ele_f[e, 1]
        raz = ele_f[e, 2]
        rbx = ele_f[e, 3]
        rby = ele_f[e, 4]
        rbz = ele_f[e, 5]
        pa = e_pt[e, 0]
        pb = e_pt[e, 1]
        oa, doa = (poff[pa, 0], poff[pa, 1]) if a >= 0 else (0.0, 0.0)
        ob, dob = (poff[pb, 0], poff[pb, 1]) if b >= 0 else (0.0, 0.0)
        uax, uay, uaz, vax, vay, vaz = _point(q, qd, nb6, a, boxa, rax, ray, raz, oa, doa, V)
        ubx, uby, ubz, vbx, vby, vbz = _point(q, qd, nb6, b, boxb, rbx, rby, rbz, ob, dob, V)
        Fx = 0.0
        Fy = 0.0
        Fz = 0.0
        if typ == 0:
            Fx = -(ele_f[e, 6] * (ubx - uax) + ele_f[e, 12] * (vbx - vax))
            Fy = -(ele_f[e, 7] * (uby - uay) + ele_f[e, 13] * (vby - vay))
            Fz = -(ele_f[e, 8] * (ubz - uaz) + ele_f[e, 14] * (vbz - vaz))
        elif typ == 1:
            # bump stop: lateral only, beyond the clearance
            d = uby - uay
            clr = ele_f[e, 18]
            if d > clr:
                Fy = -ele_f[e, 7] * (d - clr)
            elif d < -clr:
                Fy = -ele_f[e, 7] * (d + clr)
        elif typ == 2:
            # Maxwell element along an axis: F = k_s (Delta - s), ds/dt = f_d^-1(F)
            ax = int(ele_f[e, 19])
            m = ele_i[e, E_MX]
            if ax == 0:
                dlt = ubx - uax
            elif ax == 1:
                dlt = uby - uay
            else:
                dlt = ubz - uaz
            F = ele_f[e, 20] * (dlt - s_mx[m])
            c1 = ele_f[e, 21]
            fb = ele_f[e, 22]
            c2 = ele_f[e, 23]
            if abs(F) <= fb:
                ds_mx[m] = F / c1
            elif F > 0.0:
                ds_mx[m] = fb / c1 + (F - fb) / c2
            else:
                ds_mx[m] = -fb / c1 + (F + fb) / c2
            if ax == 0:
                Fx = -F
            elif ax == 1:
                Fy = -F
            else:
                Fz = -F
        _apply(f, fbox, b, boxb, rbx, rby, rbz, Fx, Fy, Fz)
        _apply(f, fbox, a, boxa, rax, ray, raz, -Fx, -Fy, -Fz)
        # rotational parts (relative rotation of the bodies; not of boxes)
        if typ == 0 and (ele_f[e, 9] != 0.0 or ele_f[e, 10] != 0.0 or ele_f[e, 11] != 0.0
                         or ele_f[e, 15] != 0.0 or ele_f[e, 16] != 0.0 or ele_f[e, 17] != 0.0):
            for k in range(3):
                tb = q[6 * b + 3 + k] if b >= 0 else 0.0
                wb = qd[6 * b + 3 + k] if b >= 0 else 0.0
                ta = q[6 * a + 3 + k] if a >= 0 else 0.0
                wa = qd[6 * a + 3 + k] if a >= 0 else 0.0
                M = -(ele_f[e, 9 + k] * (tb - ta) + ele_f[e, 15 + k] * (wb - wa))
                if b >= 0:
                    f[b, 3 + k] += M
                if a >= 0:
                    f[a, 3 + k] -= M


#: corners whose contact point lies further than this (m, plus 1.5 table rows) on the wheel from the
#: nearest corner's point, or on another rail component, hold another point and are not interpolated
SLOT_MATCH = 0.003
#: the same for slots of consistent identity (m)
SLOT_MATCH_CONSISTENT = 0.008


@nb.njit(cache=True, inline="always")
def _nearest_active_corner(c00, c01, c10, c11, w00, w01, w10, w11, ix, ix1, iy, iy1):  # pragma: no cover
    """Table indices of the active cell corner with the largest bilinear weight."""
    bi = ix
    bj = iy
    bw = -1.0
    if c00 and w00 > bw:
        bw = w00
    if c01 and w01 > bw:
        bw = w01
        bj = iy1
    if c10 and w10 > bw:
        bw = w10
        bi = ix1
        bj = iy
    if c11 and w11 > bw:
        bi = ix1
        bj = iy1
    return bi, bj


@nb.njit(cache=True, inline="always")
def _slot_weights(tab, ix, ix1, iy, iy1, side, k, w00, w01, w10, w11, tol):  # pragma: no cover - compiled
    """Interpolation weights of slot ``k`` over the four table corners.

    The slot exists where the active corners carry at least half the bilinear weight. Only corners
    holding the *same* contact point as the nearest active corner (same rail component, wheel position
    within ``tol``) are interpolated; a slot that holds different points at different corners
    (the geometry search numbers points per position) is thus not blended into a point that exists
    nowhere. Returns four weights summing to 1, or all zeros.
    """
    c00 = tab[ix, iy, side, k, F_ACTIVE] > 0.0
    c01 = tab[ix, iy1, side, k, F_ACTIVE] > 0.0
    c10 = tab[ix1, iy, side, k, F_ACTIVE] > 0.0
    c11 = tab[ix1, iy1, side, k, F_ACTIVE] > 0.0
    raw = (w00 if c00 else 0.0) + (w01 if c01 else 0.0) + (w10 if c10 else 0.0) + (w11 if c11 else 0.0)
    if raw < 0.5:
        return 0.0, 0.0, 0.0, 0.0
    bi, bj = _nearest_active_corner(c00, c01, c10, c11, w00, w01, w10, w11, ix, ix1, iy, iy1)
    ri = tab[bi, bj, side, k, F_RI]
    yw = tab[bi, bj, side, k, F_YW]
    a00 = w00 if (c00 and tab[ix, iy, side, k, F_RI] == ri
                  and abs(tab[ix, iy, side, k, F_YW] - yw) < tol) else 0.0
    a01 = w01 if (c01 and tab[ix, iy1, side, k, F_RI] == ri
                  and abs(tab[ix, iy1, side, k, F_YW] - yw) < tol) else 0.0
    a10 = w10 if (c10 and tab[ix1, iy, side, k, F_RI] == ri
                  and abs(tab[ix1, iy, side, k, F_YW] - yw) < tol) else 0.0
    a11 = w11 if (c11 and tab[ix1, iy1, side, k, F_RI] == ri
                  and abs(tab[ix1, iy1, side, k, F_YW] - yw) < tol) else 0.0
    tot = a00 + a01 + a10 + a11
    if tot <= 0.0:
        return 0.0, 0.0, 0.0, 0.0
    return a00 / tot, a01 / tot, a10 / tot, a11 / tot


@nb.njit(cache=True, inline="always")
def _slot_weights_consistent(tab, ix, ix1, iy, iy1, side, k, w00, w01, w10, w11, tol):  # pragma: no cover
    """Weights of a slot of consistent identity (one rail and wheel zone at every node).

    The slot exists where its active corners carry at least half the bilinear weight. The gap is
    interpolated over all active corners (it is continuous where the rail exists); the point's
    geometry (position, angle, curvatures) only over the corners whose wheel position lies within
    ``tol`` of the nearest active corner's, so that a closest point jumping along the wheel (tread to
    throat) switches at mid-cell instead of being blended. Returns ``(geometry weights (4), gap
    weights (4), i, j)`` with ``(i, j)`` the nearest active corner, or all zeros.
    """
    c00 = tab[ix, iy, side, k, F_ACTIVE] > 0.0
    c01 = tab[ix, iy1, side, k, F_ACTIVE] > 0.0
    c10 = tab[ix1, iy, side, k, F_ACTIVE] > 0.0
    c11 = tab[ix1, iy1, side, k, F_ACTIVE] > 0.0
    g00 = w00 if c00 else 0.0
    g01 = w01 if c01 else 0.0
    g10 = w10 if c10 else 0.0
    g11 = w11 if c11 else 0.0
    raw = g00 + g01 + g10 + g11
    if raw < 0.5:
        return 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, ix, iy
    bi, bj = _nearest_active_corner(c00, c01, c10, c11, w00, w01, w10, w11, ix, ix1, iy, iy1)
    yw = tab[bi, bj, side, k, F_YW]
    a00 = g00 if abs(tab[ix, iy, side, k, F_YW] - yw) < tol else 0.0
    a01 = g01 if abs(tab[ix, iy1, side, k, F_YW] - yw) < tol else 0.0
    a10 = g10 if abs(tab[ix1, iy, side, k, F_YW] - yw) < tol else 0.0
    a11 = g11 if abs(tab[ix1, iy1, side, k, F_YW] - yw) < tol else 0.0
    tot = a00 + a01 + a10 + a11
    return (a00 / tot, a01 / tot, a10 / tot, a11 / tot, g00 / raw, g01 / raw, g10 / raw, g11 / raw, bi, bj)



@nb.njit(cache=True)
def _contacts(q, qd, bod, ws_i, par, kap_b, s_b, tx, ty, troll, tdz, tab, ktab, irr_x, irr, f, cdat, wdat, flags,
              scr):  # pragma: no cover - compiled
    vals = scr[12:12 + NTF]
    K = tab.shape[3]
    # per-slot weights of the current wheel side (8 weights, then the nearest corner's indices)
    sw = scr[SCR_CONTACT:SCR_CONTACT + 8 * K].reshape((K, 8))
    swi = scr[SCR_CONTACT + 8 * K:SCR_CONTACT + 10 * K].reshape((K, 2))
    V = par[P_V]
    b0 = par[P_B0]
    hr = par[P_HR]
    mu = par[P_MU]
    Gm = par[P_GMOD]
    law = int(par[P_LAW])
    klin = par[P_KLIN]
    creep_on = par[P_CREEP] > 0.0 and V > 1e-6
    Om = par[P_OMEGA]
    consistent = par[P_SLOTS] > 0.5
    for w in range(ws_i.shape[0]):
        bw = ws_i[w, W_BODY]
        o = 6 * bw
        yw = q[o + 1]
        zw = q[o + 2]
        thw = q[o + 3]
        psw = q[o + 5]
        vxw = qd[o]
        vyw = qd[o + 1]
        vzw = qd[o + 2]
        wxw = qd[o + 3]
        wyw = qd[o + 4]
        wzw = qd[o + 5]
        kap = kap_b[bw]
        ix, wxg, _ = _bracket(tx, s_b[bw])
        ix1 = ix + 1 if tx.shape[0] > 1 else ix
        for side in range(2):
            sg = 1.0 if side == 0 else -1.0
            br = ws_i[w, W_RAILL + side]
            orr = 6 * br
            yr = q[orr + 1]
            zr = q[orr + 2]
            phr = q[orr + 3]
            if irr_x.shape[0] > 1:
                # track irregularity of this rail at the wheel (lateral, vertical)
                ii, wi, _ = _bracket(irr_x, s_b[bw])
                yr += (1.0 - wi) * irr[ii, side, 0] + wi * irr[ii + 1, side, 0]
                zr += (1.0 - wi) * irr[ii, side, 1] + wi * irr[ii + 1, side, 1]
            yrel = yw - (yr - phr * hr)
            iy, wyg, outside = _bracket(ty, yrel)
            if outside != 0 and flags[0] == 0:
                flags[0] = 2
                flags[1] = 2 * w + side
            iy1 = iy + 1
            w00 = (1.0 - wxg) * (1.0 - wyg)
            w01 = (1.0 - wxg) * wyg
            w10 = wxg * (1.0 - wyg)
            w11 = wxg * wyg
            th0 = (w00 * troll[ix, iy] + w01 * troll[ix, iy1] + w10 * troll[ix1, iy]
                   + w11 * troll[ix1, iy1])
            dz0 = w00 * tdz[ix, iy] + w01 * tdz[ix, iy1] + w10 * tdz[ix1, iy] + w11 * tdz[ix1, iy1]
            dth = thw - th0
            dzz = zw - dz0
            # a point moves on the wheel by about the wheelset shift between table rows
            tol = SLOT_MATCH + 1.5 * (ty[iy1] - ty[iy])
            if consistent:
                # a slot holds one rail and wheel zone: only a jump of its closest point along the
                # wheel (tread to throat, ~20 mm) is a different point; a contact moving with the rail
                # (e.g. across a widening wing or point rail) is followed
                tol = SLOT_MATCH_CONSISTENT
            Ysum = 0.0
            Qsum = 0.0
            # consistent slots: between table nodes each slot's gap is interpolated on its own, so
            # where the load passes from one rail to another (the switch or point rail rising while
            # the wheel leaves the stock or wing rail) the interpolated gaps of both can be positive
            # at the interpolated rigid position, a dip that exists at no node. The smallest gap of
            # the wheel is taken off all its slots, so that the rigid solution (interpolated roll
            # and height) keeps the wheel touching, as it does at every node.
            # slot weights once per wheel and side (the smallest-gap pass and the force pass share them)
            gshift = 0.0
            gmin = 1.0e9
            for k in range(K):
                if consistent:
                    a00, a01, a10, a11, g00, g01, g10, g11, bi, bj = _slot_weights_consistent(
                        tab, ix, ix1, iy, iy1, side, k, w00, w01, w10, w11, tol)
                else:
                    a00, a01, a10, a11 = _slot_weights(tab, ix, ix1, iy, iy1, side, k, w00, w01, w10, w11, tol)
                    g00, g01, g10, g11 = a00, a01, a10, a11
                    bi, bj = ix, iy
                sw[k, 0] = a00
                sw[k, 1] = a01
                sw[k, 2] = a10
                sw[k, 3] = a11
                sw[k, 4] = g00
                sw[k, 5] = g01
                sw[k, 6] = g10
                sw[k, 7] = g11
                swi[k, 0] = bi
                swi[k, 1] = bj
                if consistent and a00 + a01 + a10 + a11 != 0.0:
                    gk = (g00 * tab[ix, iy, side, k, F_GAP] + g01 * tab[ix, iy1, side, k, F_GAP]
                          + g10 * tab[ix1, iy, side, k, F_GAP] + g11 * tab[ix1, iy1, side, k, F_GAP])
                    if gk < gmin:
                        gmin = gk
            if consistent and 0.0 < gmin < 1.0e8:
                gshift = gmin
            for k in range(K):
                for c in range(NCF):
                    cdat[w, side, k, c] = 0.0
                a00 = sw[k, 0]
                a01 = sw[k, 1]
                a10 = sw[k, 2]
                a11 = sw[k, 3]
                if a00 + a01 + a10 + a11 == 0.0:
                    continue
                # the fields the approach needs first; the stiffness and patch fields only where the
                # slot is in contact (most slots of a wheel are not)
                for fld in (F_YW, F_YR, F_ZR, F_ANG, F_RR, F_YC):
                    vals[fld] = (a00 * tab[ix, iy, side, k, fld] + a01 * tab[ix, iy1, side, k, fld]
                                 + a10 * tab[ix1, iy, side, k, fld] + a11 * tab[ix1, iy1, side, k, fld])
                if consistent:
                    g00 = sw[k, 4]
                    g01 = sw[k, 5]
                    g10 = sw[k, 6]
                    g11 = sw[k, 7]
                    vals[F_GAP] = (g00 * tab[ix, iy, side, k, F_GAP] + g01 * tab[ix, iy1, side, k, F_GAP]
                                   + g10 * tab[ix1, iy, side, k, F_GAP] + g11 * tab[ix1, iy1, side, k, F_GAP]
                                   - gshift)
                else:
                    vals[F_GAP] = (a00 * tab[ix, iy, side, k, F_GAP] + a01 * tab[ix, iy1, side, k, F_GAP]
                                   + a10 * tab[ix1, iy, side, k, F_GAP] + a11 * tab[ix1, iy1, side, k, F_GAP])
                ywp = vals[F_YW]
                yrp = vals[F_YR]
                zrp = vals[F_ZR]
                ang = vals[F_ANG]
                rr = vals[F_RR]
                gap = vals[F_GAP]
                sa = math.sin(ang)
                ca = math.cos(ang)
                ny_ = -sg * sa
                nz_ = ca
                Yc = sg * (b0 + ywp)
                Zc = -rr
                # lever of the contact about the centre of its own rail (the rail body's roll)
                Yr = sg * vals[F_YC]
                Zr = hr + zrp
                # displacement of the wheel point relative to the rail point, beyond the rigid solution
                dpy = -dth * Zc
                dpz = dzz + dth * Yc - (zr + phr * Yr)
                if consistent:
                    # the table gap is vertical: the normal clearance of surfaces inclined by the
                    # contact angle is gap cos(angle), so a vertical approach by gap closes it exactly
                    delta = -gap * ca - (dpy * ny_ + dpz * nz_)
                else:
                    delta = -gap - (dpy * ny_ + dpz * nz_)
                if klin > 0.0:
                    N = klin * delta
                elif delta > 0.0:
                    vals[F_CH] = (a00 * tab[ix, iy, side, k, F_CH] + a01 * tab[ix, iy1, side, k, F_CH]
                                  + a10 * tab[ix1, iy, side, k, F_CH] + a11 * tab[ix1, iy1, side, k, F_CH])
                    N = vals[F_CH] * delta * math.sqrt(delta)
                else:
                    N = 0.0
                if N == 0.0:
                    continue
                for fld in (F_KA, F_KB):
                    vals[fld] = (a00 * tab[ix, iy, side, k, fld] + a01 * tab[ix, iy1, side, k, fld]
                                 + a10 * tab[ix1, iy, side, k, fld] + a11 * tab[ix1, iy1, side, k, fld])
                if consistent:
                    vals[F_RI] = tab[int(swi[k, 0]), int(swi[k, 1]), side, k, F_RI]
                else:
                    vals[F_RI] = (a00 * tab[ix, iy, side, k, F_RI] + a01 * tab[ix, iy1, side, k, F_RI]
                                  + a10 * tab[ix1, iy, side, k, F_RI] + a11 * tab[ix1, iy1, side, k, F_RI])
                Fx = 0.0
                Fy = 0.0
                xi = 0.0
                eta = 0.0
                phi = 0.0
                aa = 0.0
                bb = 0.0
                if N > 0.0:
                    n13 = N ** (1.0 / 3.0)
                    aa = vals[F_KA] * n13
                    bb = vals[F_KB] * n13
                if creep_on and N > 0.0:
                    wy_ = Om + wyw
                    wx_ = wxw - psw * Om
                    # the contact point of a yawed wheel lies at Xc = -psi Yc (below the wheel centre)
                    Xc = -psw * Yc
                    slx = V * (1.0 - kap * (yw + Yc)) + vxw + wy_ * Zc - wzw * Yc
                    # against the undeformed rail: the support's vibration velocity is left out of
                    # the creepage (it would put a creep damper of time constant ~1e-4 s on the light
                    # co-running rail body, see docs/decisions/dynamics-integrator.md)
                    sly = vyw + wzw * Xc - wx_ * Zc
                    slz = vzw + wx_ * Yc - wy_ * Xc
                    xi = slx / V
                    eta = (sly * sg * ca + slz * sa) / V
                    # spin about x_local cross y_local (= n on the right, -n on the left), so
                    # that mirrored contacts have equal creepages and Kalker's law applies on both
                    phi = (-wy_ * sa + sg * (wzw + V * kap) * ca) / V
                    Fx, Fy = creep_forces(law, ktab, Gm, mu, N, aa, bb, xi, eta, phi, par[P_NU], V)
                FY = Fy * sg * ca + N * ny_
                FZ = Fy * sa + N * nz_
                f[bw, 0] += Fx
                f[bw, 1] += FY
                f[bw, 2] += FZ
                Xc = -psw * Yc
                f[bw, 3] += Yc * FZ - Zc * FY
                f[bw, 4] += Zc * Fx - Xc * FZ
                f[bw, 5] += Xc * FY - Yc * Fx
                f[br, 1] -= FY
                f[br, 2] -= FZ
                f[br, 3] -= Yr * FZ - Zr * FY
                Ysum += -sg * FY
                Qsum += FZ
                cdat[w, side, k, C_N] = N
                cdat[w, side, k, C_FX] = Fx
                cdat[w, side, k, C_FY] = Fy
                cdat[w, side, k, C_XI] = xi
                cdat[w, side, k, C_ETA] = eta
                cdat[w, side, k, C_PHI] = phi
                cdat[w, side, k, C_YR] = yrp
                cdat[w, side, k, C_YW] = ywp
                cdat[w, side, k, C_ANG] = ang
                cdat[w, side, k, C_A] = aa
                cdat[w, side, k, C_B] = bb
                cdat[w, side, k, C_RI] = vals[F_RI]
                cdat[w, side, k, C_ACT] = 1.0
            wdat[w, side, 0] = Ysum
            wdat[w, side, 1] = Qsum


@nb.njit(cache=True)
def rhs(t, Y, dY, bod, ele_i, ele_f, ws_i, fext, par, kap_s, kap_v, s0,
        tx, ty, troll, tdz, tab, ktab, irr_x, irr, f, fbox, kap_b, dkap_b, s_b, cdat, wdat, flags, scr,
        pt_b, pt_d, e_pt, poff):  # pragma: no cover
    """Time derivative ``dY`` of the state ``Y`` at time ``t`` (writes contact records to ``cdat``;
    ``pt_b, pt_d, e_pt`` from :func:`element_points`, ``poff`` their work array)."""
    nbod = bod.shape[0]
    nbox = fbox.shape[0]
    nq = 6 * nbod + nbox
    q = Y[:nq]
    qd = Y[nq:2 * nq]
    s_mx = Y[2 * nq:]
    ds_mx = dY[2 * nq:]
    V = par[P_V]
    Om = par[P_OMEGA]
    sfront = s0 + V * t
    for b in range(nbod):
        s_b[b] = sfront - bod[b, B_XOFF]
        kap_b[b], dkap_b[b] = curvature_at(kap_s, kap_v, s_b[b])
        for k in range(6):
            f[b, k] = fext[b, k]
        if bod[b, B_KIND] < 2.5:
            f[b, 1] -= bod[b, 0] * V * V * kap_b[b]
    for i in range(nbox):
        fbox[i] = 0.0
    # wheelset gyroscopic moments
    for w in range(ws_i.shape[0]):
        bw = ws_i[w, W_BODY]
        Iy = bod[bw, 4]
        psi_abs = qd[6 * bw + 5] + V * kap_b[bw]
        f[bw, 3] += Iy * Om * psi_abs
        f[bw, 5] -= Iy * Om * qd[6 * bw + 3]
    _point_offsets(pt_b, pt_d, kap_s, kap_v, s_b, poff)
    _elements(q, qd, s_mx, ds_mx, bod, ele_i, ele_f, f, fbox, e_pt, poff, V, scr)
    _contacts(q, qd, bod, ws_i, par, kap_b, s_b, tx, ty, troll, tdz, tab, ktab, irr_x, irr, f, cdat, wdat, flags, scr)
    for i in range(nq):
        dY[i] = qd[i]
    for b in range(nbod):
        for k in range(6):
            dY[nq + 6 * b + k] = f[b, k] * bod[b, 6 + k]
    return nq


@nb.njit(cache=True)
def rhs_full(t, Y, dY, bod, boxI, ele_i, ele_f, ws_i, fext, par, kap_s, kap_v, s0,
             tx, ty, troll, tdz, tab, ktab, irr_x, irr, f, fbox, kap_b, dkap_b, s_b, cdat, wdat, flags, scr,
             pt_b, pt_d, e_pt, poff):  # pragma: no cover
    """:func:`rhs` plus the axle-box pitch accelerations (inverse box inertias ``boxI``)."""
    nq = rhs(t, Y, dY, bod, ele_i, ele_f, ws_i, fext, par, kap_s, kap_v, s0,
             tx, ty, troll, tdz, tab, ktab, irr_x, irr, f, fbox, kap_b, dkap_b, s_b, cdat, wdat, flags, scr,
             pt_b, pt_d, e_pt, poff)
    nb6 = 6 * bod.shape[0]
    for i in range(fbox.shape[0]):
        dY[nq + nb6 + i] = fbox[i] * boxI[i]


@nb.njit(cache=True)
def run_rk4(Y, t0, dt, nsteps, rec_every, rec_t, rec_q, rec_acc, rec_c, rec_w, rec_i0,
            bod, boxI, ele_i, ele_f, ws_i, fext, par, kap_s, kap_v, s0,
            tx, ty, troll, tdz, tab, ktab, irr_x, irr, zero_time, event):  # pragma: no cover - compiled
    """Advance ``Y`` (in place) by ``nsteps`` classic Runge-Kutta steps of size ``dt`` from ``t0``.

    Every ``rec_every`` steps (from step 0) the state, accelerations and contact records are stored at
    record index ``rec_i0 + k``. Returns ``(t, n_records, steps_done)``; stops early when ``event[0]``
    becomes non-zero (1: wheel unloaded longer than ``par[P_TLOSS]``, 2: wheelset outside the contact
    table, 3: non-finite state); ``event[1]`` is the wheel index, ``event[2]`` the time.
    """
    n = Y.shape[0]
    nbod = bod.shape[0]
    nws = ws_i.shape[0]
    K = tab.shape[3]
    k1 = np.empty(n)
    k2 = np.empty(n)
    k3 = np.empty(n)
    k4 = np.empty(n)
    Yt = np.empty(n)
    f = np.empty((nbod, 6))
    fbox = np.empty(boxI.shape[0])
    kap_b = np.empty(nbod)
    dkap_b = np.empty(nbod)
    s_b = np.empty(nbod)
    cdat = np.zeros((nws, 2, K, NCF))
    cscr = np.zeros((nws, 2, K, NCF))
    wdat = np.zeros((nws, 2, 2))
    wscr = np.zeros((nws, 2, 2))
    flags = np.zeros(2, dtype=np.int64)
    scr = np.zeros(SCR_CONTACT + 10 * tab.shape[3])
    pt_b, pt_d, e_pt = element_points(ele_i, ele_f)
    poff = np.empty((pt_b.shape[0], 2))
    nq_body = 6 * nbod
    t = t0
    nrec = 0
    tloss = par[P_TLOSS]
    for step in range(nsteps):
        rhs_full(t, Y, k1, bod, boxI, ele_i, ele_f, ws_i, fext, par, kap_s, kap_v, s0,
                 tx, ty, troll, tdz, tab, ktab, irr_x, irr, f, fbox, kap_b, dkap_b, s_b, cdat, wdat, flags, scr,
                 pt_b, pt_d, e_pt, poff)
        if flags[0] != 0:
            event[0] = flags[0]
            event[1] = flags[1]
            event[2] = t
            return t, nrec, step
        # unloading watch on the state at the start of the step
        for w in range(nws):
            for side in range(2):
                if wdat[w, side, 1] <= 0.0:
                    zero_time[2 * w + side] += dt
                    if zero_time[2 * w + side] > tloss:
                        event[0] = 1
                        event[1] = 2 * w + side
                        event[2] = t
                        return t, nrec, step
                else:
                    zero_time[2 * w + side] = 0.0
        if step % rec_every == 0:
            r = rec_i0 + nrec
            if r < rec_t.shape[0]:
                rec_t[r] = t
                for i in range(rec_q.shape[1]):
                    rec_q[r, i] = Y[i]
                for i in range(rec_acc.shape[1]):
                    rec_acc[r, i] = k1[rec_q.shape[1] + i] if i < nq_body else 0.0
                rec_c[r] = cdat
                rec_w[r] = wdat
                nrec += 1
        for i in range(n):
            Yt[i] = Y[i] + 0.5 * dt * k1[i]
        rhs_full(t + 0.5 * dt, Yt, k2, bod, boxI, ele_i, ele_f, ws_i, fext, par, kap_s, kap_v, s0,
                 tx, ty, troll, tdz, tab, ktab, irr_x, irr, f, fbox, kap_b, dkap_b, s_b, cscr, wscr, flags, scr,
                 pt_b, pt_d, e_pt, poff)
        for i in range(n):
            Yt[i] = Y[i] + 0.5 * dt * k2[i]
        rhs_full(t + 0.5 * dt, Yt, k3, bod, boxI, ele_i, ele_f, ws_i, fext, par, kap_s, kap_v, s0,
                 tx, ty, troll, tdz, tab, ktab, irr_x, irr, f, fbox, kap_b, dkap_b, s_b, cscr, wscr, flags, scr,
                 pt_b, pt_d, e_pt, poff)
        for i in range(n):
            Yt[i] = Y[i] + dt * k3[i]
        rhs_full(t + dt, Yt, k4, bod, boxI, ele_i, ele_f, ws_i, fext, par, kap_s, kap_v, s0,
                 tx, ty, troll, tdz, tab, ktab, irr_x, irr, f, fbox, kap_b, dkap_b, s_b, cscr, wscr, flags, scr,
                 pt_b, pt_d, e_pt, poff)
        flags[0] = 0
        finite = True
        for i in range(n):
            Y[i] += dt / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i])
            if not math.isfinite(Y[i]):
                finite = False
        t = t0 + (step + 1) * dt
        if not finite:
            event[0] = 3
            event[1] = -1
            event[2] = t
            return t, nrec, step + 1
    return t, nrec, nsteps


@nb.njit(cache=True)
def rhs_once(t, Y, bod, boxI, ele_i, ele_f, ws_i, fext, par, kap_s, kap_v, s0,
             tx, ty, troll, tdz, tab, ktab, irr_x, irr):  # pragma: no cover - compiled
    """One evaluation of the derivative, allocating its own work arrays (for static solves and
    diagnostics, not for time stepping). Returns ``(dY, cdat, wdat)``."""
    nbod = bod.shape[0]
    nws = ws_i.shape[0]
    K = tab.shape[3]
    dY = np.zeros(Y.shape[0])
    f = np.empty((nbod, 6))
    fbox = np.empty(boxI.shape[0])
    kap_b = np.empty(nbod)
    dkap_b = np.empty(nbod)
    s_b = np.empty(nbod)
    cdat = np.zeros((nws, 2, K, NCF))
    wdat = np.zeros((nws, 2, 2))
    flags = np.zeros(2, dtype=np.int64)
    scr = np.zeros(SCR_CONTACT + 10 * tab.shape[3])
    pt_b, pt_d, e_pt = element_points(ele_i, ele_f)
    poff = np.empty((pt_b.shape[0], 2))
    rhs_full(t, Y, dY, bod, boxI, ele_i, ele_f, ws_i, fext, par, kap_s, kap_v, s0,
             tx, ty, troll, tdz, tab, ktab, irr_x, irr, f, fbox, kap_b, dkap_b, s_b, cdat, wdat, flags, scr,
             pt_b, pt_d, e_pt, poff)
    return dY, cdat, wdat
