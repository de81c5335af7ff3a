"""Full FSH evaluation of one wheel: contact search, semi-Hertz (Kik-Piotrowski) patch, FASTSIM.

Run: python benchmarks/bench_fsh.py
LMA wheel on CHN60 rail (1:40), wheelset shift 3 mm, 62.64 kN. Prints the time of each stage and the
total per wheel; baseline in the same run: the same chain with the Hertz patch (FH). The paper's FSH
took 0.12 s per evaluation; target (issue 5): <= 0.5 ms, issue 14: <= 0.25 ms. The contact search
includes the undeformed gap functions of both wheels' points (compiled,
``contact.geometry.kernels.gap_functions``); the line also shows their share (search with and without
them).
"""

from __future__ import annotations

import os

from _timing import best
from turnout_wear.contact.geometry import TrackSection, WheelsetGeometry, contact_points
from turnout_wear.contact.mechanics import solve_points
from turnout_wear.contact.normal import NORMAL_MODELS, split_load
from turnout_wear.contact.tangential import TANGENTIAL_MODELS
from turnout_wear.profiles import builtin_profile

N, MU, Y = 62640.0, 0.35, 3e-3
XI, ETA, PHI = 1e-3, 5e-4, 0.3


def main() -> None:
    wheel, rail = builtin_profile("LMA"), builtin_profile("CHN60")
    ws = WheelsetGeometry(wheel, flange_back=wheel.meta.get("back_to_back"))
    sec = TrackSection((rail,))
    pts = contact_points(ws, sec, Y).side("right")
    kp, hz = NORMAL_MODELS.get("kik_piotrowski")(), NORMAL_MODELS.get("hertz")()
    fs = TANGENTIAL_MODELS.get("fastsim")()
    solve_points(pts, N, xi=XI, eta=ETA, phi=PHI, mu=MU)  # warm-up (numba cache)

    t_geo = best(lambda: contact_points(ws, sec, Y), 50)
    t_geo0 = best(lambda: contact_points(ws, sec, Y, gap_function=False), 50)
    t_split = best(lambda: split_load(pts, N), 200)
    patch = kp.solve(pts[0], N)
    t_kp = best(lambda: kp.solve(pts[0], N), 200)
    t_hz = best(lambda: hz.solve(pts[0], N), 200)
    t_fs = best(lambda: fs.solve(patch, XI, ETA, PHI, MU), 500)
    t_fsh = best(lambda: solve_points(contact_points(ws, sec, Y).side("right"), N, xi=XI, eta=ETA, phi=PHI, mu=MU), 50)
    t_fh = best(lambda: solve_points(contact_points(ws, sec, Y).side("right"), N, xi=XI, eta=ETA, phi=PHI, mu=MU,
                                     normal="hertz"), 50)
    print(f"FSH, one wheel (LMA / CHN60, y = 3 mm, {len(pts)} contact point(s)), times per evaluation:")
    print(f"  contact search, both wheels     {t_geo * 1e3:8.3f} ms   (of which gap functions:"
          f" {(t_geo - t_geo0) * 1e3:.3f} ms)")
    print(f"  load split                      {t_split * 1e3:8.3f} ms")
    print(f"  Kik-Piotrowski patch (40 x 40)  {t_kp * 1e3:8.3f} ms   (Hertz patch: {t_hz * 1e3:.3f} ms)")
    print(f"  FASTSIM on it                   {t_fs * 1e3:8.3f} ms")
    print(f"  full FSH chain                  {t_fsh * 1e3:8.3f} ms   (FH chain, baseline: {t_fh * 1e3:.3f} ms,"
          f" ratio FSH/FH {t_fsh / t_fh:.2f})")
    print(f"  mechanics only (split + KP + FASTSIM) {(t_split + t_kp + t_fs) * 1e3:8.3f} ms")
    print(f"  load average at the end: {os.getloadavg()[0]:.1f} (2 cores; timings scale with the load)")
    print("  target <= 0.5 ms per wheel ->", "met" if t_fsh <= 5e-4 else "NOT met",
          f"(paper: 120 ms; speed-up vs paper {0.12 / t_fsh:.0f} x)")
    print("  issue 14 target <= 0.25 ms per wheel ->", "met" if t_fsh <= 2.5e-4 else "NOT met")


if __name__ == "__main__":
    main()
