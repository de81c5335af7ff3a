"""Smoothers against independent references: invariance of straight lines, noise reduction on a
known curve, Vondrak's closed-form frequency response, and edge preservation of the adaptive filter."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from turnout_wear.errors import ScenarioError
from turnout_wear.smoothing import SMOOTHERS, AdaptiveTurnoutPaper, smooth
from turnout_wear.smoothing.synthetic import edge_position, edge_width, turnout_wear_curve

METHODS = SMOOTHERS.names()
REQUIRED = {"none", "moving_average", "median", "gaussian", "vondrak", "adaptive_turnout", "adaptive_turnout_paper"}
ADAPTIVE = ("adaptive_turnout", "adaptive_turnout_paper")


def test_all_required_methods_are_registered():
    assert REQUIRED <= set(METHODS)
    for name in METHODS:
        assert hasattr(SMOOTHERS.get(name), "references")


@pytest.mark.parametrize("method", METHODS)
@settings(max_examples=25, deadline=None)
@given(
    slope=st.floats(-1e-2, 1e-2),
    offset=st.floats(-1e-3, 1e-3),
    n=st.integers(20, 1200),
    dx=st.floats(1e-5, 1e-3),
)
def test_straight_line_is_unchanged(method, slope, offset, n, dx):
    """Every smoother reproduces a straight line (and a constant) exactly, ends included."""
    x = np.arange(n) * dx
    line = offset + slope * x
    out = smooth(line, dx, method=method)
    scale = max(np.max(np.abs(line)), 1e-300)
    np.testing.assert_allclose(out, line, rtol=0, atol=1e-9 * scale)
    const = np.full(n, offset)
    np.testing.assert_allclose(smooth(const, dx, method=method), const, rtol=0, atol=1e-9 * abs(offset) + 1e-300)


@pytest.mark.parametrize("method", sorted(set(METHODS) - {"none"}))
def test_noise_of_a_known_curve_is_reduced(method):
    """RMSE to the truth falls well below the noise RMSE (truth: two smooth wear bumps)."""
    rng = np.random.default_rng(11)
    x = np.linspace(0.0, 0.07, 900)
    truth = 1e-4 * np.exp(-0.5 * ((x - 0.03) / 0.006) ** 2) + 6e-5 * np.exp(-0.5 * ((x - 0.045) / 0.004) ** 2)
    noisy = truth + 3e-6 * rng.standard_normal(x.size)
    out = smooth(noisy, x[1] - x[0], method=method)
    rmse_in = np.sqrt(np.mean((noisy - truth) ** 2))
    rmse_out = np.sqrt(np.mean((out - truth) ** 2))
    assert rmse_out < 0.7 * rmse_in


def test_vondrak_frequency_response_matches_closed_form():
    """Vondrak (1977): for an infinite record, a sinusoid of omega rad/sample is scaled by
    1 / (1 + lam2 (2 sin(omega/2))^6)  (Fourier transform of the normal equations)."""
    n, lam2 = 4000, 500.0
    k = np.arange(n)
    for omega in (0.15, 0.3, 0.6):
        u = np.sin(omega * k)
        v = smooth(u, 1.0, method="vondrak", lam2=lam2)
        mid = slice(1000, 3000)
        gain = np.sum(v[mid] * u[mid]) / np.sum(u[mid] ** 2)
        assert gain == pytest.approx(1.0 / (1.0 + lam2 * (2 * np.sin(omega / 2)) ** 6), rel=2e-3)


def test_vondrak_smoother_reproduces_quadratics():
    """Third differences of a quadratic vanish, so Q is minimised by the data itself."""
    x = np.linspace(-1, 1, 300)
    q = 2.0 + 0.5 * x - 3.0 * x**2
    np.testing.assert_allclose(smooth(q, x[1] - x[0], method="vondrak", lam2=1e6), q, atol=1e-8)


def test_median_removes_an_isolated_spike():
    """A running median of width >= 3 removes a single outlier on a constant exactly (Tukey 1977)."""
    u = np.ones(50)
    u[20] = 100.0
    np.testing.assert_array_equal(smooth(u, 1e-4, method="median", window=5), np.ones(50))


def test_moving_average_of_alternating_sequence():
    """Closed form: the mean of the 2r+1 alternating values u_{i-r..i+r}, u_k = (-1)^k, is
    (-1)^r u_i / (2r+1) (r + 1 terms of one sign against r of the other)."""
    u = (-1.0) ** np.arange(101)
    for window in (5, 7):
        r = (window - 1) // 2
        out = smooth(u, 1.0, method="moving_average", window=window)
        np.testing.assert_allclose(out[10:90], (-1.0) ** r * u[10:90] / window, rtol=1e-12)


def _flat_step(rng, n=800, edge=430, sigma_rel=0.03):
    x = np.linspace(0.0, 0.07, n)
    truth = np.where(np.arange(n) < edge, 1e-4 * (1.0 + 0.2 * x / 0.07), 0.0)
    noisy = truth + np.where(truth > 0, sigma_rel * 1e-4 * rng.standard_normal(n), 0.0)
    return x, truth, noisy


@pytest.mark.parametrize("method", ADAPTIVE)
def test_adaptive_keeps_a_step_edge_where_an_equally_smoothing_gaussian_smears_it(method):
    """Machined-cut step + noise: the adaptive filter's edge stays within one grid step and sharp;
    a Gaussian chosen to give the same noise reduction on the plateau smears the edge."""
    rng = np.random.default_rng(5)
    edge = 430
    x, truth, noisy = _flat_step(rng, edge=edge)
    dx = x[1] - x[0]
    out = smooth(noisy, dx, method=method)
    plateau = slice(60, edge - 40)
    red_a = np.std(out[plateau] - truth[plateau]) / np.std(noisy[plateau] - truth[plateau])
    assert red_a < 0.6  # it does smooth the plateau
    err = edge_position(out, edge) - edge_position(truth, edge)
    assert abs(err) < 1.0
    sigmas = np.linspace(0.3, 8.0, 78)
    reds = [np.std(smooth(noisy, dx, method="gaussian", sigma=s)[plateau] - truth[plateau])
            / np.std(noisy[plateau] - truth[plateau]) for s in sigmas]
    s_eq = sigmas[int(np.argmin(np.abs(np.asarray(reds) - red_a)))]
    gauss = smooth(noisy, dx, method="gaussian", sigma=s_eq)
    w_a = edge_width(out, edge)
    w_g = edge_width(gauss, edge)
    assert w_a <= 2.0
    assert w_g >= w_a + 2.0


@pytest.mark.parametrize("method", ADAPTIVE)
def test_adaptive_on_synthetic_turnout_curves_keeps_edges(method):
    """Over many synthetic turnout curves the edge error stays below one grid step."""
    rng = np.random.default_rng(99)
    for _ in range(12):
        c = turnout_wear_curve(rng, noise=0.03)
        out = smooth(c.noisy, c.dx, method=method)
        assert abs(edge_position(out, c.edge_index) - edge_position(c.truth, c.edge_index)) < 1.0


@pytest.mark.parametrize("method", ADAPTIVE)
def test_adaptive_is_invariant_to_units(method):
    """Both adaptive filters scale with the data (normalised by the peak) and ignore dx."""
    rng = np.random.default_rng(3)
    c = turnout_wear_curve(rng)
    a = smooth(c.noisy, c.dx, method=method)
    b = smooth(c.noisy * 1e3, c.dx * 1e3, method=method)
    np.testing.assert_allclose(b, a * 1e3, rtol=1e-9, atol=1e-15)


def test_adaptive_segment_table_covers_the_record():
    rng = np.random.default_rng(4)
    c = turnout_wear_curve(rng)
    out, segs = AdaptiveTurnoutPaper().run(c.noisy, c.dx)
    assert segs[0, 0] == 0 and segs[-1, 1] == c.noisy.size
    np.testing.assert_array_equal(segs[1:, 0], segs[:-1, 1])


def test_smooth_returns_a_new_array_and_leaves_input_alone():
    u = np.linspace(0, 1, 50) ** 2
    keep = u.copy()
    for m in METHODS:
        out = smooth(u, 0.01, method=m)
        assert out is not u
        np.testing.assert_array_equal(u, keep)


def test_bad_input_is_rejected_with_named_errors():
    with pytest.raises(ValueError, match="values"):
        smooth([1.0, np.nan, 2.0], 0.1, method="gaussian")
    with pytest.raises(ValueError, match="dx"):
        smooth([1.0, 2.0, 3.0], 0.0, method="gaussian")
    with pytest.raises(ScenarioError, match="did you mean"):
        smooth([1.0, 2.0], 0.1, method="gausian")
    with pytest.raises(ValueError, match="window"):
        smooth([1.0, 2.0, 3.0], 0.1, method="median", window=4)
    with pytest.raises(ValueError, match="widow"):
        smooth([1.0, 2.0, 3.0], 0.1, method="median", widow=5)
    with pytest.raises(ValueError, match="ka"):
        smooth([1.0, 2.0, 3.0], 0.1, method="adaptive_turnout_paper", ka=1.0)
    with pytest.raises(ValueError, match="gamma"):
        smooth([1.0, 2.0, 3.0], 0.1, method="adaptive_turnout", gamma=-1.0)
    with pytest.raises(ValueError, match="max_scale"):
        smooth([1.0, 2.0, 3.0], 0.1, method="adaptive_turnout", max_scale=1.5)


@pytest.mark.parametrize("method", METHODS)
def test_short_records_keep_shape_and_stay_finite(method):
    """Records of 1-29 samples (shorter than most windows) are handled without error or NaN."""
    rng = np.random.default_rng(8)
    for n in range(1, 30):
        v = rng.random(n)
        out = smooth(v, 0.1, method=method)
        assert out.shape == v.shape
        assert np.all(np.isfinite(out))
