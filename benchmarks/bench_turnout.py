"""Time of ``Turnout.section`` along the CN18 switch panel: key-point interpolation with the per-interval
pairing computed once (as ``VariableSection`` does) against recomputing the key points on every call,
and against plain pointwise interpolation. Prints times and ratios measured in the same run.

    python benchmarks/bench_turnout.py
"""

from __future__ import annotations

import time

import numpy as np

from turnout_wear.turnout import builtin_turnout
from turnout_wear.turnout.interpolation import interpolate_keypoint, interpolate_pointwise


def main() -> None:
    t = builtin_turnout("CN18")
    rail = t.switch_straight
    xs = np.linspace(0.01, 10.9, 200)
    var = rail.blade

    def pairs(x):
        k = int(np.searchsorted(var.x, x, side="right")) - 1
        return var.profiles[k], var.profiles[k + 1], (x - var.x[k]) / (var.x[k + 1] - var.x[k]), k

    t0 = time.perf_counter()
    for x in xs:
        a, b, s, k = pairs(x)
        interpolate_keypoint(a, b, s, plan=var.plan(k))
    cached = time.perf_counter() - t0

    t0 = time.perf_counter()
    for x in xs:
        a, b, s, _ = pairs(x)
        interpolate_keypoint(a, b, s)
    fresh = time.perf_counter() - t0

    t0 = time.perf_counter()
    for x in xs:
        a, b, s, _ = pairs(x)
        interpolate_pointwise(a, b, s)
    pointwise = time.perf_counter() - t0

    n = xs.size
    print(f"{n} switch-rail sections along the CN18 straight switch rail")
    print(f"  key-point, pairing cached : {cached / n * 1e3:8.2f} ms per section")
    print(
        f"  key-point, pairing per call: {fresh / n * 1e3:8.2f} ms per section  ({fresh / cached:.1f} x cached)"
    )
    print(
        f"  pointwise                  : {pointwise / n * 1e3:8.2f} ms per section  ({pointwise / cached:.2f} x cached)"
    )


if __name__ == "__main__":
    main()
