"""Speed of the rigid contact search.

1. Contact tables (issue 4: a 301-shift table in under 0.2 s after compilation): for two wheel/rail
   pairs, the time of ``contact_table`` (301 shifts, -15..15 mm, roll solved at every shift) after a
   warm-up call, and the time of a baseline measured in the same run: the same search (same prepared
   arrays, vertical gap at the wheel points, roll from scipy's brentq) written in plain numpy.
2. One ``contact_points`` call with the gap functions of all points (what the wear loop and the
   semi-Hertz models use), on plain track and on the CN18 straight switch-rail section, against a
   baseline in the same run: the same compiled search followed by the gap functions written in plain
   numpy (masks, ``numpy.interp``, Python loops), with the largest difference of the two gap functions.

Run: ``python benchmarks/bench_contact_geometry.py``.
"""

from __future__ import annotations

import math
import os
import time

import numpy as np
from scipy.optimize import brentq

from _timing import best
from turnout_wear.contact.geometry import TrackSection, WheelsetGeometry, contact_points, contact_table
from turnout_wear.contact.geometry import kernels as kn
from turnout_wear.contact.geometry.search import MAX_GAP, PROMINENCE, patch_grid, prepared
from turnout_wear.contact.geometry.tables import turnout_section
from turnout_wear.profiles import builtin_profile
from turnout_wear.turnout import builtin_turnout


def _numpy_side_min(w, r, y, zc, theta, sgn):
    c, s = math.cos(theta), math.sin(theta)
    yt = y + w.Y * c + w.r * s
    zt = zc + w.Y * s - w.r * c
    u = sgn * yt - r.offset
    grid = r.u0 + r.h * np.arange(r.z.size)
    zr = np.interp(u, grid, r.z, left=np.nan, right=np.nan)
    return np.nanmin(zt - zr)


def numpy_table(ws, sec, ys):
    """Baseline: per shift, brentq on the roll with a vectorised numpy gap (no parabolic refinement)."""
    prep = prepared(ws, sec)
    (wl, wr), (rl, rr) = prep.wheels, prep.rails
    r0 = prep.r0_mean
    out = np.empty(ys.size)
    for k, y in enumerate(ys):
        def f(th, y=y):
            return _numpy_side_min(wl, rl, y, r0, th, 1.0) - _numpy_side_min(wr, rr, y, r0, th, -1.0)

        try:
            out[k] = brentq(f, -0.03, 0.03, xtol=1e-10)
        except ValueError:
            out[k] = np.nan
    return out


def _numpy_run_interp(tq, t, v):
    """``v(t)`` on the run of the polyline monotone in ``t`` around its point nearest 0 (NaN elsewhere)."""
    i0 = int(np.argmin(np.abs(t)))
    d = np.sign(np.diff(t))
    main = d[min(i0, d.size - 1)]
    if main == 0:
        return np.full(tq.size, np.nan)
    lo = hi = i0
    while lo - 1 >= 0 and d[lo - 1] == main:
        lo -= 1
    while hi < d.size and d[hi] == main:
        hi += 1
    tt, vv = (t[lo:hi + 1], v[lo:hi + 1]) if main > 0 else (t[lo:hi + 1][::-1], v[lo:hi + 1][::-1])
    return np.interp(tq, tt, vv, left=np.nan, right=np.nan)


def _numpy_basin(h, hw, hr, ok, c, dt):
    """The kernel's basin rule in Python: outward from the point up to the ridge before a descent of
    more than PROMINENCE, and no further than where a surface is steeper than FACE_SLOPE."""
    edges = []
    for step in (-1, 1):
        top = j = c
        edge = None
        while 0 <= j + step < h.size and ok[j + step]:
            j += step
            if h[j] >= h[top]:
                top = j
            elif h[j] < h[top] - PROMINENCE:
                edge = top
                break
        if edge is None:
            edge = j if h[j] >= h[top] - PROMINENCE else top
        k = c
        while k != edge:
            if abs(hr[k + step] - hr[k]) > kn.FACE_SLOPE * dt or abs(hw[k + step] - hw[k]) > kn.FACE_SLOPE * dt:
                break
            k += step
        edges.append(k)
    return edges[0], edges[1]


def numpy_contact_points(ws, sec, y):
    """Baseline: compiled search, then every gap function in plain numpy; list of (gap_y, gap_h, rr)."""
    sl, sr, r0 = prepared(ws, sec).packed
    out = np.zeros((2, kn.K_SLOTS, kn.N_FIELDS))
    th, dz, nl, nr, _ = kn.solve_shift(sl, sr, r0, y, 0.0, 0.0, False, MAX_GAP, PROMINENCE, 0.0, out)
    tq, iq = patch_grid()
    res = []
    for k, (s, n) in enumerate(((sl, nl), (sr, nr))):
        sgn = 1.0 if k == 0 else -1.0
        g, yt, zt = np.empty(s[0].size), np.empty(s[0].size), np.empty(s[0].size)
        kn.side_gap(s[0], s[1], s[2], y, r0, 1.0, 0.0, math.cos(th), math.sin(th), sgn, s[14], s[7], s[8], s[9],
                    g, yt, zt)
        ok = g < 0.5 * kn.BIG
        okr = s[9] > -0.5 * kn.BIG
        uw, zw, rw = sgn * yt[ok] - s[14], zt[ok] + dz, s[1][ok]
        ur, zr = (s[7] + s[8] * np.arange(s[9].size))[okr], s[9][okr]
        for m in range(n):
            f = out[k, m]
            ca, sa = math.cos(f[kn.F_ANGLE]), math.sin(f[kn.F_ANGLE])
            du, dv = uw - f[kn.F_UR], zw - (f[kn.F_ZT] - f[kn.F_GAP])
            tw, nw = du * ca + dv * sa, -du * sa + dv * ca
            du, dv = ur - f[kn.F_UR], zr - (f[kn.F_ZT] - f[kn.F_GAP])
            tr, nr_ = du * ca + dv * sa, -du * sa + dv * ca
            hw, hr = _numpy_run_interp(tq, tw, nw), _numpy_run_interp(tq, tr, nr_)
            h = hw - hr
            rr = _numpy_run_interp(tq, tw, rw)
            okq = np.isfinite(h) & np.isfinite(rr)
            if not okq[iq]:
                res.append((np.zeros(0),) * 3)
                continue
            lo, hi = _numpy_basin(h, hw, hr, okq, iq, tq[1] - tq[0])
            res.append((tq[lo:hi + 1], h[lo:hi + 1], rr[lo:hi + 1]))
    return res


def bench_contact_points() -> None:
    lma = WheelsetGeometry(builtin_profile("LMA"))
    cases = {"LMA on CHN60 1:40": (lma, TrackSection((builtin_profile("CHN60"),))),
             "LMA on CN18 x=5.176 m": (lma, turnout_section(builtin_turnout("CN18"), 5.176, "straight"))}
    print()
    print(f"{'contact_points, one call':28s} {'y (mm)':>7s} {'points':>7s} {'fast (ms)':>10s} {'no gap fn (ms)':>15s}"
          f" {'search+numpy gf (ms)':>20s} {'speed-up':>9s} {'max |dh| (m)':>13s}")
    for label, (ws, sec) in cases.items():
        for y in (0.0, 3e-3, -6e-3):
            pts = contact_points(ws, sec, y).points  # compile / load the numba cache
            ref = numpy_contact_points(ws, sec, y)
            dh = max((float(np.max(np.abs(p.gap_h - r[1]))) if p.gap_h.size == r[1].size else np.inf)
                     for p, r in zip(pts, ref, strict=True) if r[1].size)
            t_fast = best(lambda ws=ws, sec=sec, y=y: contact_points(ws, sec, y), 100)
            t_nogf = best(lambda ws=ws, sec=sec, y=y: contact_points(ws, sec, y, gap_function=False), 100)
            t_np = best(lambda ws=ws, sec=sec, y=y: numpy_contact_points(ws, sec, y), 20)
            print(f"{label:28s} {y * 1e3:7.1f} {len(pts):7d} {t_fast * 1e3:10.3f} {t_nogf * 1e3:15.3f}"
                  f" {t_np * 1e3:20.3f} {t_np / t_fast:9.1f} {dh:13.1e}")


def main() -> None:
    ys = np.round(np.linspace(-15, 15, 301), 10) * 1e-3
    cases = {"LMA on CHN60 1:40": ("LMA", "CHN60"), "S1002 on UIC60 (inclined)": ("S1002", "UIC60")}
    print(f"{'case':28s} {'table (s)':>10s} {'per shift (ms)':>15s} {'numpy baseline (s)':>19s} {'speed-up':>9s}"
          f" {'max |roll diff| (rad)':>22s}")
    for label, (w, r) in cases.items():
        ws = WheelsetGeometry(builtin_profile(w))
        sec = TrackSection((builtin_profile(r),))
        contact_table(ws, sec, ys)  # compile / load the numba cache
        reps = 5
        t0 = time.perf_counter()
        for _ in range(reps):
            tab = contact_table(ws, sec, ys)
        t_tab = (time.perf_counter() - t0) / reps
        t0 = time.perf_counter()
        base = numpy_table(ws, sec, ys)
        t_base = time.perf_counter() - t0
        ok = np.isfinite(base)
        diff = float(np.max(np.abs(base[ok] - tab.roll[ok]))) if ok.any() else float("nan")
        print(f"{label:28s} {t_tab:10.4f} {t_tab / ys.size * 1e3:15.3f} {t_base:19.3f} {t_base / t_tab:9.1f}"
              f" {diff:22.2e}")
    print("target: table < 0.2 s after compilation (issue 4)")
    bench_contact_points()
    print(f"load average at the end: {os.getloadavg()[0]:.1f} (2 cores; timings scale with the load)")


if __name__ == "__main__":
    main()
