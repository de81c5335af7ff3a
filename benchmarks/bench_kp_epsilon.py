"""Kik-Piotrowski patch: default Hertz-consistent factors vs the published constant eps = 0.55.

Run: python benchmarks/bench_kp_epsilon.py
Contact points: LMA wheel on the CN18 30 mm switch-rail section (yw = 0, 3, 6, 9 mm) and on CHN60
(y = 0, 3, 6 mm), 62.64 kN split over the points. Prints the time per patch (40 x 40) of each variant
and their ratio, measured in the same run (baseline: ``epsilon=0.55``).
"""

from __future__ import annotations

import os
import time

from turnout_wear.contact.geometry import TrackSection, WheelsetGeometry, contact_points
from turnout_wear.contact.normal import NORMAL_MODELS, split_load
from turnout_wear.profiles import builtin_profile
from turnout_wear.studies.contact_models import CompareSetup, _geometry, _points

N = 62640.0


def cases() -> list:
    setup = CompareSetup()
    geo = _geometry(setup)
    out = []
    for yw in setup.yws:
        pts, _ = _points(*geo, yw)
        out += [(cp, float(n)) for cp, n in zip(pts, split_load(pts, N)) if n > 0]
    wheel, rail = builtin_profile("LMA"), builtin_profile("CHN60")
    ws = WheelsetGeometry(wheel, flange_back=wheel.meta.get("back_to_back"))
    for y in (0.0, 3e-3, 6e-3):
        pts = contact_points(ws, TrackSection((rail,)), y).side("right")
        out += [(cp, float(n)) for cp, n in zip(pts, split_load(pts, N)) if n > 0]
    return out


def per_call(model, cs, repeat: int = 7, n: int = 100) -> float:
    for cp, load in cs:
        model.solve(cp, load)  # warm-up (numba cache)
    best = float("inf")
    for _ in range(repeat):
        t0 = time.perf_counter()
        for _ in range(n):
            for cp, load in cs:
                model.solve(cp, load)
        best = min(best, (time.perf_counter() - t0) / (n * len(cs)))
    return best


def main() -> None:
    cs = cases()
    kp = NORMAL_MODELS.get("kik_piotrowski")
    t_old = per_call(kp(epsilon=0.55), cs)
    t_new = per_call(kp(), cs)
    print(f"Kik-Piotrowski patch (40 x 40), {len(cs)} real contact points, best of 7 x 100:")
    print(f"  epsilon=0.55 (published, baseline)  {t_old * 1e6:8.1f} us")
    print(f"  epsilon='hertz' (default)           {t_new * 1e6:8.1f} us   ratio {t_new / t_old:.2f}")
    print(f"  load average: {os.getloadavg()[0]:.1f} (2 cores; timings scale with the load)")


if __name__ == "__main__":
    main()
