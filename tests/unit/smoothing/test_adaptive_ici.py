"""The redesigned adaptive turnout filter against known truths it was not tuned on.

Held-out synthetic turnout curves are drawn here with their own seeds (the parameter study,
``benchmarks/study_adaptive_parameters.py``, uses seeds 2026 and 7): several noise levels, step heights
and contact-band starts. Every fixed filter is given its best setting on a training set drawn in the
test, then all are scored on curves none of them has seen.
"""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from turnout_wear.smoothing import AdaptiveTurnout, smooth
from turnout_wear.smoothing.adaptive_ici import lpa_scales
from turnout_wear.smoothing.synthetic import edge_position, turnout_wear_curve

FIXED = {
    "moving_average": [{"window": w} for w in (3, 5, 9, 15, 21)],
    "median": [{"window": w} for w in (3, 5, 7, 9, 15, 21)],
    "gaussian": [{"sigma": s} for s in (0.5, 1.0, 2.0, 3.0, 5.0)],
    "vondrak": [{"lam2": v} for v in (0.1, 1.0, 10.0, 100.0)],
}


def _curves(seed: int, count: int = 24) -> list:
    rng = np.random.default_rng(seed)
    out = []
    for k in range(count):
        out.append(turnout_wear_curve(
            rng, n=int(rng.integers(500, 1001)), noise=(0.01, 0.03, 0.05, 0.10)[k % 4],
            cut_level=((0.2, 0.5), (0.5, 1.0))[(k // 4) % 2], band_start_step=bool((k // 8) % 2)))
    return out


def _rmse_ratio(curves, fn) -> float:
    return float(np.mean([np.sqrt(np.mean((fn(c) - c.truth) ** 2)) / np.sqrt(np.mean((c.noisy - c.truth) ** 2))
                          for c in curves]))


@pytest.mark.parametrize("seed", [101, 202, 303])
def test_beats_every_fixed_filter_at_its_best_setting_on_held_out_curves(seed):
    train, held = _curves(seed), _curves(seed + 1)
    ours = _rmse_ratio(held, lambda c: smooth(c.noisy, c.dx, method="adaptive_turnout"))
    for method, settings_ in FIXED.items():
        best = min(settings_, key=lambda p, m=method: _rmse_ratio(
            train, lambda c: smooth(c.noisy, c.dx, method=m, **p)))
        theirs = _rmse_ratio(held, lambda c, m=method, p=best: smooth(c.noisy, c.dx, method=m, **p))
        # a margin, so that the ranking does not hang on the last digits of any machine
        assert ours < 0.9 * theirs, (method, best, ours, theirs)


@pytest.mark.parametrize("seed", [11, 12])
def test_machined_step_stays_within_a_tenth_of_a_millimetre(seed):
    """Edge (mid-level crossing) of the smoothed curve within 0.1 mm of the true one, on every curve
    whose step is at least four noise standard deviations high (a 3-sigma step is where the noisy
    data itself puts the edge half a sample off, see docs/decisions/smoothing-parameters.md)."""
    for c in _curves(seed):
        before = c.truth[c.edge_index - 1]
        if before < 4.0 * c.sigma:
            continue
        out = smooth(c.noisy, c.dx, method="adaptive_turnout")
        err = abs(edge_position(out, c.edge_index) - edge_position(c.truth, c.edge_index)) * c.dx
        assert err < 1e-4, (c.edge_index, err)


@settings(max_examples=40, deadline=None)
@given(width=st.integers(1, 3), height=st.floats(1e-8, 1e-3), at=st.integers(5, 395),
       background=st.floats(0.0, 0.2))
def test_a_narrow_spike_is_spread_and_its_wear_volume_kept(width, height, at, background):
    """A deposit up to three samples wide (a narrow contact patch) is not left as a spike: its
    half-height width becomes several samples and the total depth (the worn area) is conserved, also
    next to the ends of the record."""
    n = 400
    x = np.arange(n)
    base = background * height * np.exp(-0.5 * ((x - 200.0) / 60.0) ** 2)
    v = base.copy()
    v[at:at + width] += height
    out = smooth(v, 1e-4, method="adaptive_turnout")
    np.testing.assert_allclose(out.sum(), v.sum(), rtol=2e-3)
    peak = out - smooth(base, 1e-4, method="adaptive_turnout")
    assert peak.max() < 0.6 * height
    assert np.count_nonzero(peak > 0.5 * peak.max()) >= 2 * width + 2


def test_scales_grow_to_the_longest_window():
    h = lpa_scales(21)
    assert h[0] == 1 and h[-1] == 21 and np.all(np.diff(h) >= 1)


def test_parts_add_up():
    """The output is the LPA-ICI estimate plus the spread impulses, and the impulses are what the
    Hampel stage took out."""
    rng = np.random.default_rng(4)
    c = turnout_wear_curve(rng, noise=0.05)
    p = AdaptiveTurnout().parts(c.noisy, c.dx)
    np.testing.assert_allclose(p["cleaned"] + p["impulses"], c.noisy, rtol=0, atol=1e-18)
    assert np.all(p["window"] >= 1) and np.all(p["window"] <= 21)
    assert abs(p["out"].sum() - (p["smooth"].sum() + p["impulses"].sum())) < 1e-9 * abs(p["out"].sum())
