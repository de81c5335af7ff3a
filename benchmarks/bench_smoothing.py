"""Speed of the smoothers on a 1000-point wear section, against baselines measured in the same run.

Targets (issue 6): <= 0.1 ms per 1000-point section for the fixed filters, <= 1 ms for the adaptive
filter. Baselines: ``numpy.convolve`` (a 9-point moving average) and ``scipy.ndimage.gaussian_filter1d``
(sigma 2) on the same data.

Run::

    python benchmarks/bench_smoothing.py
"""

from __future__ import annotations

import time

import numpy as np
from scipy.ndimage import gaussian_filter1d

from turnout_wear.smoothing import smooth
from turnout_wear.smoothing.synthetic import turnout_wear_curve

TARGETS = {"adaptive_turnout": 1e-3}
FIXED_TARGET = 1e-4


def best_time(fn, repeat: int = 7, number: int = 200) -> float:
    """Best mean time per call over ``repeat`` rounds of ``number`` calls (s)."""
    fn()
    best = np.inf
    for _ in range(repeat):
        t0 = time.perf_counter()
        for _ in range(number):
            fn()
        best = min(best, (time.perf_counter() - t0) / number)
    return best


def main() -> None:
    rng = np.random.default_rng(1)
    c = turnout_wear_curve(rng, n=1000, noise=0.03)
    v, dx = c.noisy, c.dx
    kernel = np.full(9, 1.0 / 9.0)
    base_np = best_time(lambda: np.convolve(v, kernel, mode="same"))
    base_sp = best_time(lambda: gaussian_filter1d(v, 2.0, mode="nearest"))
    print(f"1000-point section; baselines: numpy.convolve(9) {base_np * 1e6:.1f} us, "
          f"scipy gaussian_filter1d(2) {base_sp * 1e6:.1f} us")
    print(f"{'method':18s} {'time (us)':>10s} {'/numpy':>8s} {'/scipy':>8s} {'target (us)':>12s}  ok")
    for method in ("none", "moving_average", "median", "gaussian", "vondrak", "adaptive_turnout"):
        t = best_time(lambda m=method: smooth(v, dx, method=m))
        target = TARGETS.get(method, FIXED_TARGET)
        print(f"{method:18s} {t * 1e6:10.1f} {t / base_np:8.2f} {t / base_sp:8.2f} {target * 1e6:12.0f}  "
              f"{'yes' if t <= target else 'NO'}")


if __name__ == "__main__":
    main()
