"""Kalker's exact theory (``kalker_exact``) beside FASTSIM: time per case in the same run, and their ratio.

Run: python benchmarks/bench_kalker_exact.py [--no-csv]

1. The 40 x 40 Hertz creep case: the ellipse a = 6 mm, b = 4 mm of ``bench_fastsim.py`` (N = 62640 N,
   mu = 0.35, xi = 1e-3, eta = 5e-4, phi = 0.3 1/m), as a quadratic contact point: the ``kalker_exact``
   normal model (40 x 40 elements on 1.1 x the ellipse's box) and tangential model, against FASTSIM
   (parabolic bound) on the Hertz 40 x 40 strip patch and on the exact patch. Target (issue 18):
   <= 50 ms for the exact normal + tangential solve; CONTACT takes 141 ms.
2. The CONTACT cases of ``../shared/reference-data/contact-hertz/hertz_kalker_exact.csv`` (44 x 44
   grid): per case the exact tangential solve (the normal problem once per ellipse, shown apart),
   FASTSIM (CONTACT's scheme) on the same grid, the ratio, and CONTACT's own time from the file.

Timings are the best of 5 repetitions of the mean over several calls (``_timing.best``), after one
untimed call (numba kernels loaded, influence coefficients built and memoised per grid).
"""

from __future__ import annotations

import csv
import os
import sys
from pathlib import Path

import numpy as np

from _timing import best
from turnout_wear.contact.exact.solver import Grid, solve_normal, solve_tangential
from turnout_wear.contact.normal import NORMAL_MODELS
from turnout_wear.contact.normal.hertz import elliptic_patch, elliptic_strip_patch, hertz_from_axes
from turnout_wear.contact.patch import ContactPoint
from turnout_wear.contact.tangential import TANGENTIAL_MODELS
from turnout_wear.contact.tangential.fastsim import Fastsim

A_AX, B_AX, N, MU, E, NU = 6e-3, 4e-3, 62640.0, 0.35, 206e9, 0.3
XI, ETA, PHI = 1e-3, 5e-4, 0.3
CSV = Path(__file__).resolve().parents[1] / ".." / "shared" / "reference-data" / "contact-hertz" / "hertz_kalker_exact.csv"


def _point(A: float, B: float) -> ContactPoint:
    y = np.linspace(-0.03, 0.03, 601)
    return ContactPoint(side="right", rail_index=0, y_wheel=0.0, z_wheel=0.0, y_rail=0.0, z_rail=0.0, s_rail=0.0,
                        angle=0.0, rolling_radius=1 / (2 * A), gap=0.0, curv_wheel_lat=2 * B, curv_rail_lat=0.0,
                        curv_wheel_roll=2 * A, gap_y=y, gap_h=B * y * y, roll_radius_y=np.full_like(y, 1 / (2 * A)))


def hertz_case() -> None:
    hz = hertz_from_axes(A_AX, B_AX, N, E, NU)
    cp = _point(hz.A, hz.B)
    nmodel = NORMAL_MODELS.get("kalker_exact")()
    tmodel = TANGENTIAL_MODELS.get("kalker_exact")()
    fs = Fastsim()
    patch = nmodel.solve(cp, N, E, NU, ns=40, nx=40)
    strips = elliptic_strip_patch(A_AX, B_AX, N, ns=40, nx=40)
    r_ex = tmodel.solve(patch, XI, ETA, PHI, MU, E, NU)
    r_fs = fs.solve(strips, XI, ETA, PHI, MU, E, NU)
    t_norm = best(lambda: nmodel.solve(cp, N, E, NU, ns=40, nx=40), 5)
    t_tang = best(lambda: tmodel.solve(patch, XI, ETA, PHI, MU, E, NU), 5)
    t_both = best(lambda: tmodel.solve(nmodel.solve(cp, N, E, NU, ns=40, nx=40), XI, ETA, PHI, MU, E, NU), 5)
    t_fs = best(lambda: fs.solve(strips, XI, ETA, PHI, MU, E, NU), 200)
    t_fs_ex = best(lambda: fs.solve(patch, XI, ETA, PHI, MU, E, NU), 200)
    print(f"40 x 40 Hertz creep case: a = {A_AX * 1e3:.0f} mm, b = {B_AX * 1e3:.0f} mm, N = {N:.0f} N, mu = {MU}, "
          f"xi = {XI}, eta = {ETA}, phi = {PHI} 1/m")
    print(f"  kalker_exact normal (NORM, 40 x 40)        {t_norm * 1e3:8.2f} ms")
    print(f"  kalker_exact tangential (TANG)             {t_tang * 1e3:8.2f} ms")
    print(f"  kalker_exact normal + tangential           {t_both * 1e3:8.2f} ms   "
          f"(target <= 50 ms: {'met' if t_both <= 0.05 else 'NOT met'}; CONTACT 141 ms)")
    print(f"  FASTSIM on the Hertz 40 x 40 strip patch   {t_fs * 1e3:8.4f} ms")
    print(f"  FASTSIM on the exact patch                 {t_fs_ex * 1e3:8.4f} ms")
    print(f"  ratio exact (normal + tangential) / FASTSIM: {t_both / t_fs:8.0f} x;  tangential only: "
          f"{t_tang / t_fs:6.0f} x")
    print(f"  forces exact:   Fx = {r_ex.Fx:9.1f} N, Fy = {r_ex.Fy:9.1f} N, Mz = {r_ex.Mz:7.2f} N m")
    print(f"  forces FASTSIM: Fx = {r_fs.Fx:9.1f} N, Fy = {r_fs.Fy:9.1f} N, Mz = {r_fs.Mz:7.2f} N m")


def csv_cases() -> None:
    if not CSV.is_file():
        print(f"\nCONTACT cases: {CSV} not found, skipped")
        return
    with open(CSV) as fh:
        rows = list(csv.DictReader(fh))
    print("\nCONTACT cases (44 x 44 on 1.1 x the box), time per case:")
    print(f"  {'case':28s} {'exact TANG':>11s} {'FASTSIM':>9s} {'ratio':>7s} {'CONTACT':>9s}   {'Fx, Fy, Mz exact':>28s}")
    fs = Fastsim(scheme="contact")
    grids: dict[str, tuple] = {}
    tot_ex = tot_fs = tot_ct = 0.0
    for r in rows:
        key = r["aob"]
        a, b = float(r["a_mm"]) * 1e-3, float(r["b_mm"]) * 1e-3
        if key not in grids:
            mx, my, s = int(r["mx"]), int(r["my"]), float(r["scale"])
            grid = Grid.centred(mx, my, s * a, -s * b, s * b)
            A, B = float(r["A_per_mm"]) * 1e3, float(r["B_per_mm"]) * 1e3
            h = A * grid.x[None, :] ** 2 + B * grid.y[:, None] ** 2
            sol = solve_normal(h, grid, E, NU, load=N)
            t_n = best(lambda h=h, grid=grid: solve_normal(h, grid, E, NU, load=N), 3)
            patch = elliptic_patch(a, b, N, ns=my, nx=mx, scale=s)
            grids[key] = (grid, sol, patch)
            print(f"  normal problem a/b = {key:4s}            {t_n * 1e3:8.2f} ms (once per ellipse; CONTACT's "
                  f"zero-creepage case: {float(r['time_s']) * 1e3:.1f} ms)")
        grid, sol, patch = grids[key]
        cr = (float(r["cksi"]), float(r["ceta"]), float(r["cphi_per_m"]))
        if cr == (0.0, 0.0, 0.0):
            continue
        t = solve_tangential(sol.pn, grid, *cr, MU, E, NU)
        t_ex = best(lambda cr=cr, sol=sol, grid=grid: solve_tangential(sol.pn, grid, *cr, MU, E, NU), 2, repeats=3)
        t_fs = best(lambda cr=cr, patch=patch: fs.solve(patch, *cr, MU, E, NU), 100, repeats=3)
        t_ct = float(r["time_s"])
        tot_ex, tot_fs, tot_ct = tot_ex + t_ex, tot_fs + t_fs, tot_ct + t_ct
        print(f"  {r['case_id']:28s} {t_ex * 1e3:8.2f} ms {t_fs * 1e3:6.3f} ms {t_ex / t_fs:6.0f}x {t_ct * 1e3:6.1f} ms   "
              f"{t.Fx:9.1f} {t.Fy:9.1f} {t.Mz:7.2f}")
    n = sum(1 for r in rows if (float(r["cksi"]), float(r["ceta"]), float(r["cphi_per_m"])) != (0.0, 0.0, 0.0))
    print(f"  mean over {n} cases: exact TANG {tot_ex / n * 1e3:.2f} ms, FASTSIM {tot_fs / n * 1e3:.3f} ms "
          f"(ratio {tot_ex / tot_fs:.0f} x), CONTACT {tot_ct / n * 1e3:.1f} ms")


def main() -> None:
    hertz_case()
    if "--no-csv" not in sys.argv:
        csv_cases()
    print(f"\nload average: {os.getloadavg()[0]:.1f} (2 shared cores; timings scale with the load)")


if __name__ == "__main__":
    main()
