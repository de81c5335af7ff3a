"""The paper's comparison of smoothing methods (its Table 3), on raw simulated wear at equal window widths.

Input: raw (unsmoothed) wear distributions, one per rail component of each section, sampled on an
equidistant arc-length grid (the wear loop's 0.1 mm), as :class:`turnout_wear.smoothing.WearCurve`
objects. This study does not produce them: ``turnout-wear compare smoothing`` takes them from one
multibody passage of the wear engine with smoothing ``none``
(:func:`turnout_wear.simulation.raw_wear.raw_switch_panel_wear`) and passes them here.

Every filter gets the SAME physical window width ``W`` (default 1.0 mm), converted to ``n = W / dx``
samples (:func:`equal_width_params`):

=========================  ==================================================================
method                     parameter at width ``W``
=========================  ==================================================================
``moving_average``         ``window`` = the odd integer nearest to ``n`` (ties up): ``2 floor(n/2) + 1``
``median``                 ``window`` = the same odd integer
``gaussian``               ``sigma = n / 6`` samples, truncated at 3 sigma: support ``+-3 sigma = W``
``vondrak``                ``lam2`` with half-power period ``n`` samples: the response
                           ``H = 1 / (1 + lam2 (2 sin(w/2))^6)`` has ``H^2 = 1/2`` at ``w = 2 pi / n``, so
                           ``lam2 = (sqrt(2) - 1) / (2 sin(pi / n))^6`` (:func:`vondrak_lam2`)
``adaptive_turnout``       ``max_scale`` = ``round(n)``: its longest LPA window
``adaptive_turnout_paper`` ``nm0`` = the odd window, the default window and first segment length (and
                           ``nm_min`` lowered to ``nm0`` where its default is larger, so that ``nm0``
                           really is the starting length)
=========================  ==================================================================

Measures (paper Eq. 2, :func:`turnout_wear.smoothing.vondrak_measures`): fit ``F = sum (v - u)^2`` and
smoothness ``S = sum (Delta^3 v)^2`` of each smoothed curve ``v`` against its raw curve ``u`` (unit
weights, m^2); per curve, and summed over all curves as the paper aggregates its sections (it "calculated
the average ... of all sections": a mean over the same curves gives the same ratios). The ratios
``S_median / S_method`` are set beside the paper's (:data:`PAPER_TABLE3`).

What still differs from the paper: its raw wear comes from SIMPACK passages of its own switch model and
its filter parameters are not published (we set every filter to the same width so the ranking compares
methods, not windows); the adaptive filters adapt their window by design, so only their longest
(``adaptive_turnout``) or default (``adaptive_turnout_paper``, whose Gaussian branch may use a longer
window from the local curvature) window is tied to ``W``; the paper's ``adaptive`` row is its own filter,
which ``adaptive_turnout_paper`` reads from its Eqs. 3-13 and ``adaptive_turnout`` redesigns.
"""

from __future__ import annotations

import math
import time
from collections.abc import Sequence
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from turnout_wear.conventions import MM
from turnout_wear.plotting import subplots
from turnout_wear.smoothing.adaptive import AdaptiveTurnoutPaper
from turnout_wear.smoothing.base import make_smoother
from turnout_wear.smoothing.curves import WearCurve
from turnout_wear.smoothing.vondrak import vondrak_measures
from turnout_wear.tables import write_csv

METHODS = ("median", "moving_average", "gaussian", "vondrak", "adaptive_turnout", "adaptive_turnout_paper")

#: The paper's S_median / S_method (section "Comparison of smoothing methods in the turnout": the median
#: filtering's S is "103.73 times, 239.65 times, and 297.32 times higher" than the moving average's,
#: the Gaussian's and the adaptive filter's).
PAPER_TABLE3 = {"moving_average": 103.73, "gaussian": 239.65, "adaptive_turnout": 297.32,
                "adaptive_turnout_paper": 297.32}

#: Default physical window width (m).
DEFAULT_WINDOW = 1.0e-3
#: Smallest window in samples: Vondrak's half-power period must exceed the Nyquist period (2 samples),
#: and a window of fewer than 3 samples does not smooth.
MIN_WINDOW_SAMPLES = 3.0


def odd_samples(n: float) -> int:
    """The odd integer nearest to ``n`` samples, ties rounded up: ``2 floor(n / 2) + 1``."""
    return 2 * int(math.floor(n / 2.0)) + 1


def vondrak_lam2(period: float) -> float:
    """``lam2`` of Vondrak's smoother whose power response is one half at ``period`` samples.

    The smoother's response to a sinusoid of ``w`` rad/sample is ``H = 1 / (1 + lam2 (2 sin(w/2))^6)``;
    ``H^2 = 1/2`` at ``w = 2 pi / period`` gives ``lam2 = (sqrt(2) - 1) / (2 sin(pi / period))^6``.

    Raises
    ------
    ValueError
        ``period <= 2`` (at or beyond the Nyquist period).
    """
    if not (math.isfinite(period) and period > 2.0):
        raise ValueError(f"the half-power period must exceed 2 samples, got {period!r}")
    return (math.sqrt(2.0) - 1.0) / (2.0 * math.sin(math.pi / period)) ** 6


def equal_width_params(window: float, dx: float) -> dict[str, dict]:
    """Parameters of every method of :data:`METHODS` at the physical window width ``window`` (m) on a
    grid of spacing ``dx`` (m); see the module docstring.

    Raises
    ------
    ValueError
        ``window`` or ``dx`` not positive, or ``window`` shorter than 3 samples.
    """
    if not (math.isfinite(window) and window > 0 and math.isfinite(dx) and dx > 0):
        raise ValueError(f"window and dx must be positive, got window={window!r}, dx={dx!r}")
    n = window / dx
    if n < MIN_WINDOW_SAMPLES:
        raise ValueError(f"window {window / MM:g} mm is {n:.2f} samples of {dx / MM:g} mm; need at least "
                         f"{MIN_WINDOW_SAMPLES:g}")
    odd = odd_samples(n)
    return {
        "median": {"window": odd},
        "moving_average": {"window": odd},
        "gaussian": {"sigma": n / 6.0, "truncate": 3.0},
        "vondrak": {"lam2": vondrak_lam2(n)},
        "adaptive_turnout": {"max_scale": max(2, int(round(n)))},
        "adaptive_turnout_paper": {"nm0": odd, "nm_min": min(int(AdaptiveTurnoutPaper().nm_min), odd)},
    }


@dataclass
class SmoothingComparison:
    """What :func:`compare_smoothing` computed.

    Attributes
    ----------
    rows : list of dict
        Summary per method (sums over the curves, ratios, the paper's value).
    per_curve : list of dict
        F, S and time of every method on every curve.
    params : dict
        Method -> parameters at the window width (for the first grid spacing met).
    window : float
        Physical window width (m).
    S_raw : float
        Smoothness of the raw curves, summed (m^2).
    notes : list of str
    """

    rows: list
    per_curve: list
    params: dict
    window: float
    S_raw: float
    notes: list = field(default_factory=list)


def _best_time(fn, repeats: int) -> float:
    best = math.inf
    for _ in range(repeats):
        t0 = time.perf_counter()
        fn()
        best = min(best, time.perf_counter() - t0)
    return best


def compare_smoothing(curves: Sequence[WearCurve], out_dir: Path | None = None, window: float = DEFAULT_WINDOW,
                      repeats: int = 5, meta: dict | None = None) -> SmoothingComparison:
    """Smooth every curve with every method at width ``window``; F, S, time; write files to ``out_dir``.

    Parameters
    ----------
    curves : sequence of WearCurve
        Raw wear distributions (each with at least 4 samples and some wear).
    out_dir : path or None
        Where to write ``smoothing.csv`` (summary), ``smoothing_sections.csv`` (per curve),
        ``smoothing.md`` and ``smoothing.png``; None: write nothing.
    window : float
        Physical window width of every filter (m).
    repeats : int
        Timing: best of this many calls per curve and method.
    meta : dict, optional
        Description of where the curves come from (``source``: str, ``notes``: list of str), copied into
        the Markdown report.

    Raises
    ------
    ValueError
        No curve with wear, or a bad window (see :func:`equal_width_params`).
    """
    curves = [c for c in curves if np.asarray(c.depth).size >= 4 and np.any(np.asarray(c.depth) > 0)]
    if not curves:
        raise ValueError("no raw wear curve with wear: nothing to smooth")
    if int(repeats) < 1:
        raise ValueError("repeats must be >= 1")
    cache: dict[float, dict] = {}
    smoothers: dict[float, dict] = {}
    per = []
    S_raw = 0.0
    for c in curves:
        dx = c.dx
        key = round(dx, 12)
        if key not in cache:
            cache[key] = equal_width_params(window, dx)
            smoothers[key] = {m: make_smoother(m, **cache[key][m]) for m in METHODS}
        u = np.asarray(c.depth, float)
        S_raw += vondrak_measures(u, u)[1]
        for m in METHODS:
            sm = smoothers[key][m]
            v = sm.apply(u, dx)
            dt = _best_time(lambda sm=sm, u=u, dx=dx: sm.apply(u, dx), int(repeats))
            F, S, _ = vondrak_measures(u, v)
            per.append({"section": c.section, "x_m": c.x, "side": c.side, "component": c.component,
                        "n": u.size, "peak_depth_m": float(u.max()), "method": m, "F_m2": F, "S_m2": S,
                        "time_s": dt})
    sums = {m: {k: float(sum(p[k] for p in per if p["method"] == m)) for k in ("F_m2", "S_m2", "time_s")}
            for m in METHODS}
    s_med = sums["median"]["S_m2"]
    rows = []
    for m in METHODS:
        S = sums[m]["S_m2"]
        rows.append({
            "method": m,
            "F_sum_m2": sums[m]["F_m2"],
            "S_sum_m2": S,
            "time_mean_s": sums[m]["time_s"] / len(curves),
            "S_median_over_S_method": s_med / S if S > 0 else math.inf,
            "paper_S_median_over_S_method": 1.0 if m == "median" else PAPER_TABLE3.get(m, math.nan),
            "params": ";".join(f"{k}={v:.6g}" for k, v in next(iter(cache.values()))[m].items()),
        })
    params = next(iter(cache.values()))
    res = SmoothingComparison(rows, per, params, float(window), float(S_raw), list((meta or {}).get("notes", [])))
    if out_dir is not None:
        out_dir = Path(out_dir)
        out_dir.mkdir(parents=True, exist_ok=True)
        write_csv(out_dir / "smoothing.csv", rows)
        write_csv(out_dir / "smoothing_sections.csv", per)
        (out_dir / "smoothing.md").write_text(markdown(res, curves, meta or {}))
        _plot(out_dir / "smoothing.png", res, curves)
    return res


def table_lines(rows: list[dict]) -> list[str]:
    """Markdown table: sums of F and S, time, S_median / S_method beside the paper's."""
    lines = ["| method | parameters (samples) | F sum (m^2) | S sum (m^2) | time per curve (us) | "
             "S_median / S_method | paper |", "|---|---|---|---|---|---|---|"]
    for r in rows:
        paper = r["paper_S_median_over_S_method"]
        lines.append(f"| {r['method']} | {r['params']} | {r['F_sum_m2']:.3e} | {r['S_sum_m2']:.3e} | "
                     f"{r['time_mean_s'] * 1e6:.1f} | {r['S_median_over_S_method']:.2f} | "
                     f"{'-' if math.isnan(paper) else f'{paper:.2f}'} |")
    return lines


def markdown(res: SmoothingComparison, curves, meta: dict) -> str:
    """The Markdown report."""
    xs = sorted({c.x for c in curves})
    comps = sorted({c.component for c in curves})
    dx = curves[0].dx
    med = next(r for r in res.rows if r["method"] == "median")
    lines = [
        "# Smoothing methods compared: the paper's Table 3 setting",
        "",
        f"{len(curves)} raw wear distributions ({', '.join(comps)}) of {len({c.section for c in curves})} sections "
        f"at {len(xs)} positions x = {xs[0]:.3f} ... {xs[-1]:.3f} m, grid {dx / MM:.3g} mm. "
        + str(meta.get("source", "")),
        "",
        f"Every filter at the same window width W = {res.window / MM:g} mm = {res.window / dx:.2f} samples: "
        "moving average and median over the odd window nearest to W, Gaussian sigma = W/6 (support +-3 sigma), "
        "Vondrak lam2 with its half-power period at W, adaptive_turnout max_scale = W, adaptive_turnout_paper "
        "nm0 = W. F = sum (v - u)^2 and S = sum (Delta^3 v)^2 (paper Eq. 2, unit weights) per curve, summed "
        "over the curves (a mean gives the same ratios). The paper's ratios are for moving average, Gaussian "
        "and its own adaptive filter (set beside both of our adaptive filters).",
        "",
        *table_lines(res.rows),
        "",
        f"S of the raw curves, summed: {res.S_raw:.3e} m^2 (S_raw / S_median = "
        f"{res.S_raw / med['S_sum_m2'] if med['S_sum_m2'] > 0 else math.inf:.2f}).",
        "",
        "What still differs from the paper, and why:",
        "",
        "- The raw wear is ours (one multibody passage of our dynamics, contact and wear models), not the "
        "paper's SIMPACK passages; how jagged it is sets every S.",
        "- The paper gives no filter parameters; all filters here share one window width, so the ranking "
        "compares methods, not windows. The adaptive filters adapt their window by design: only the longest "
        "(adaptive_turnout) or the default (adaptive_turnout_paper) window is tied to W.",
        "- Times are best-of-repeats single calls on a shared machine (see benchmarks/bench_smoothing.py).",
        *[f"- {n}" for n in res.notes],
        "",
    ]
    return "\n".join(lines)


def _plot(path: Path, res: SmoothingComparison, curves) -> None:
    c = max(curves, key=lambda c: float(np.max(c.depth)))
    u = np.asarray(c.depth, float)
    nz = np.flatnonzero(u > 0)
    pad = max(int(round(3 * res.window / c.dx)), 10)
    lo, hi = max(nz[0] - pad, 0), min(nz[-1] + pad + 1, u.size)
    fig, (ax, cx, bx) = subplots(3, 1, figsize=(8, 10), height_ratios=[1.3, 0.8, 1])
    s = c.s[lo:hi] / MM
    ax.plot(s, u[lo:hi] / MM * 1e6, color="0.6", lw=2.5, label="raw")
    cx.axhline(0.0, color="0.6", lw=1)
    for m in METHODS:
        v = make_smoother(m, **equal_width_params(res.window, c.dx)[m]).apply(u, c.dx)
        ax.plot(s, v[lo:hi] / MM * 1e6, lw=1, label=m)
        cx.plot(s, (v[lo:hi] - u[lo:hi]) / MM * 1e6, lw=0.8, label=m)
    ax.set_title(f"{c.section} ({c.component}), x = {c.x:.3f} m; every filter at W = {res.window / MM:g} mm",
                 fontsize=9)
    ax.set_xlabel("arc length s (mm)")
    ax.set_ylabel("depth per passage (nm)")
    ax.legend(fontsize=7)
    cx.set_xlabel("arc length s (mm)")
    cx.set_ylabel("smoothed - raw (nm)")
    rows = [r for r in res.rows if r["method"] != "median"]
    k = np.arange(len(rows))
    ours = [r["S_median_over_S_method"] for r in rows]
    paper = [r["paper_S_median_over_S_method"] for r in rows]
    bx.bar(k - 0.2, ours, 0.4, label="ours")
    bx.bar(k + 0.2, [p if np.isfinite(p) else 0.0 for p in paper], 0.4, label="paper")
    bx.set_xticks(k, [r["method"] for r in rows], fontsize=7)
    bx.set_yscale("log")
    bx.set_ylabel("S_median / S_method")
    bx.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
