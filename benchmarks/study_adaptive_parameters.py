"""Parameter study of the adaptive turnout filter (``adaptive_turnout``: Hampel + directional LPA-ICI).

The filter's free parameters (ICI threshold ``gamma``, longest window ``max_scale``, Hampel window and
threshold, impulse spread) are chosen on synthetic turnout-like wear curves with a known truth
(:func:`turnout_wear.smoothing.synthetic.turnout_wear_curve`: 1-3 smooth bumps, a machined-cut step at
20-100 % of the peak, on half the curves also an abrupt contact-band start, Gaussian noise of 1, 3, 5
or 10 % of the peak inside the worn band), by a full grid search:

* objective: mean over the curves of RMSE(smoothed - truth) / RMSE(noisy - truth) (lower is better);
* constraint: the machined step stays in place, |edge error| < 0.1 mm on every curve whose step is at
  least four noise standard deviations high (the issue's requirement; lower steps are not features
  a filter can tell from the noise).

The fixed filters (moving average, median, Gaussian, Vondrak) are scored at *their* best setting on the
same training curves, and everything is scored again on held-out curves drawn with another seed; the
paper-equation reading (``adaptive_turnout_paper``) is scored with its defaults for context.

Run::

    python benchmarks/study_adaptive_parameters.py [--curves 48] [--out DIR]
"""

from __future__ import annotations

import argparse
import csv
import itertools
import time
from pathlib import Path

import numpy as np

from turnout_wear.smoothing import AdaptiveTurnout, smooth
from turnout_wear.smoothing.synthetic import edge_position, turnout_wear_curve

GRID = {
    "gamma": [1.5, 2.0, 2.5, 3.0, 4.0],
    "max_scale": [21, 31, 45],
    "half_window": [3, 4],
    "t": [2.5, 3.0],
    "spread": [0.0, 4.0, 8.0, 12.0],
    "order": [1],
    "chi": [0.0, 3.0, 5.0, 8.0],
}
#: Fixed filters and the settings searched for their best.
FIXED = {
    "moving_average": [{"window": w} for w in (3, 5, 7, 9, 11, 15, 21)],
    "median": [{"window": w} for w in (3, 5, 7, 9, 11, 15, 21, 31)],
    "gaussian": [{"sigma": s} for s in (0.5, 1.0, 1.5, 2.0, 3.0, 4.0, 6.0)],
    "vondrak": [{"lam2": v} for v in (0.1, 1.0, 10.0, 100.0, 1e3)],
}
NOISE_LEVELS = (0.01, 0.03, 0.05, 0.10)
CUT_LEVELS = ((0.2, 0.5), (0.5, 1.0))


def make_curves(count: int, seed: int) -> list:
    """``count`` curves cycling through the noise levels, step heights and band-start steps."""
    rng = np.random.default_rng(seed)
    curves = []
    for k in range(count):
        curves.append(turnout_wear_curve(
            rng, n=int(rng.integers(500, 1001)), noise=NOISE_LEVELS[k % len(NOISE_LEVELS)],
            cut_level=CUT_LEVELS[(k // len(NOISE_LEVELS)) % len(CUT_LEVELS)],
            band_start_step=bool((k // (len(NOISE_LEVELS) * len(CUT_LEVELS))) % 2)))
    return curves


#: Largest edge error allowed (m) on a step at least ``STEP_SIGMAS`` noise standard deviations high.
EDGE_TOL = 1e-4
STEP_SIGMAS = 4.0


def score(curves, fn) -> tuple[float, float, float]:
    """Mean RMSE ratio, share of the clear steps kept within 0.1 mm, largest edge error there (mm)."""
    ratios, errs = [], []
    for c in curves:
        out = fn(c)
        ratios.append(np.sqrt(np.mean((out - c.truth) ** 2)) / np.sqrt(np.mean((c.noisy - c.truth) ** 2)))
        if c.truth[c.edge_index - 1] >= STEP_SIGMAS * c.sigma:
            e = abs(edge_position(out, c.edge_index) - edge_position(c.truth, c.edge_index)) * c.dx
            errs.append(e if np.isfinite(e) else 1.0)
    errs = np.asarray(errs)
    return float(np.mean(ratios)), float(np.mean(errs < EDGE_TOL)), float(errs.max() * 1e3)


def best_fixed(curves) -> dict:
    """Each fixed filter's best setting (lowest mean RMSE ratio) on ``curves``."""
    best = {}
    for method, settings in FIXED.items():
        scored = [(score(curves, lambda c, p=p, m=method: smooth(c.noisy, c.dx, method=m, **p)), p) for p in settings]
        (r, ok, e), p = min(scored, key=lambda t: t[0][0])
        best[method] = {"params": p, "rmse_ratio": r, "edge_ok": ok, "edge_err_max": e}
    return best


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--curves", type=int, default=48)
    ap.add_argument("--out", type=Path, default=None, help="write the grid results as CSV here")
    args = ap.parse_args()
    train = make_curves(args.curves, seed=2026)
    held = make_curves(args.curves, seed=7)
    AdaptiveTurnout().apply(train[0].noisy, train[0].dx)  # compile once

    keys = list(GRID)
    rows = []
    t0 = time.perf_counter()
    for combo in itertools.product(*GRID.values()):
        p = dict(zip(keys, combo, strict=True))
        f = AdaptiveTurnout(**p)
        r, ok, e = score(train, lambda c, f=f: f.apply(c.noisy, c.dx))
        rows.append({**p, "rmse_ratio": r, "edge_ok": ok, "edge_err_max": e})
    print(f"grid: {len(rows)} parameter sets x {len(train)} training curves in {time.perf_counter() - t0:.1f} s")
    feasible = [r for r in rows if r["edge_ok"] == 1.0]
    best = min(feasible or rows, key=lambda r: r["rmse_ratio"])
    print(f"feasible sets (every clear step within 0.1 mm): {len(feasible)}")
    print("best:", {k: best[k] for k in keys}, f"rmse_ratio={best['rmse_ratio']:.4f} edge_ok={best['edge_ok']:.2f}")

    print("\none-at-a-time sensitivity around the best set (rmse_ratio):")
    for k in keys:
        cells = []
        for v in GRID[k]:
            match = [r for r in rows if r[k] == v and all(r[q] == best[q] for q in keys if q != k)]
            if match:
                cells.append(f"{k}={v}: {match[0]['rmse_ratio']:.4f}")
        print("  " + "   ".join(cells))

    print("\nheld-out curves (seed 7), mean RMSE ratio / clear steps within 0.1 mm / largest edge error (mm):")
    r, ok, e = score(held, lambda c: AdaptiveTurnout().apply(c.noisy, c.dx))
    print(f"  adaptive_turnout (shipped defaults {AdaptiveTurnout()}): {r:.4f} / {ok:.2f} / {e:.3f}")
    r, ok, e = score(held, lambda c: smooth(c.noisy, c.dx, method="adaptive_turnout_paper"))
    print(f"  adaptive_turnout_paper (defaults): {r:.4f} / {ok:.2f} / {e:.3f}")
    for method, b in best_fixed(train).items():
        r, ok, e = score(held, lambda c, m=method, p=b["params"]: smooth(c.noisy, c.dx, method=m, **p))
        print(f"  {method} at its best training setting {b['params']}: {r:.4f} / {ok:.2f} / {e:.3f}")

    if args.out:
        args.out.mkdir(parents=True, exist_ok=True)
        with open(args.out / "adaptive_grid.csv", "w", newline="") as fh:
            w = csv.DictWriter(fh, fieldnames=list(rows[0]))
            w.writeheader()
            w.writerows(rows)
        print(f"wrote {args.out / 'adaptive_grid.csv'}")


if __name__ == "__main__":
    main()
