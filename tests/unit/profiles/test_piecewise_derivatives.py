"""Piecewise derivatives of a profile: the short pieces between kinks, done all at once, agree with
finite differences piece by piece (numpy.gradient), and the later piece holds a shared point."""

from __future__ import annotations

import numpy as np
from hypothesis import given, settings
from hypothesis import strategies as st

from turnout_wear.profiles.model import _piecewise_spline_derivatives, _rows_gradient


def _reference(s, y, z, kinks):
    """Piece by piece with numpy.gradient, later pieces overwriting the shared boundary point."""
    n = s.size
    out = [np.zeros(n) for _ in range(4)]
    bounds = np.concatenate([[0], np.asarray(kinks, int), [n - 1]])
    for a, b in zip(bounds[:-1], bounds[1:], strict=True):
        idx = np.arange(a, b + 1)
        for comp, vals in ((0, y[idx]), (1, z[idx])):
            d1 = np.gradient(vals, s[idx]) if idx.size > 1 else np.zeros(1)
            d2 = np.gradient(d1, s[idx]) if idx.size > 2 else np.zeros(idx.size)
            out[comp][idx] = d1
            out[comp + 2][idx] = d2
    return out


@settings(max_examples=60, deadline=None)
@given(n=st.integers(8, 60), seed=st.integers(0, 10_000), uniform=st.booleans())
def test_short_pieces_match_gradient_piece_by_piece(n, seed, uniform):
    rng = np.random.default_rng(seed)
    ds = np.full(n - 1, 1e-4) if uniform else rng.uniform(0.5e-4, 1.5e-4, n - 1)
    s = np.concatenate([[0.0], np.cumsum(ds)])
    y, z = rng.normal(0, 1e-3, n), rng.normal(0, 1e-3, n)
    # kinks every 1-5 points: every piece is short (fewer than 6 points), including one-point pieces
    kinks, k = [], 0
    while True:
        k += int(rng.integers(0, 5))
        if k >= n - 1:
            break
        kinks.append(k)
    got = _piecewise_spline_derivatives(s, y, z, kinks, sigma=0.0)
    ref = _reference(s, y, z, kinks)
    for g, r in zip(got, ref, strict=True):
        np.testing.assert_allclose(g, r, rtol=1e-12, atol=1e-12 * np.abs(r).max())


def test_rows_gradient_is_exact_on_quadratics():
    """The three-point formula differentiates a quadratic exactly at interior points, on uneven grids."""
    x = np.array([[0.0, 0.3, 1.0, 1.2, 2.0], [0.0, 1.0, 2.0, 3.0, 4.0]])
    f = 3.0 * x**2 - 2.0 * x + 1.0
    d = _rows_gradient(f, x)
    np.testing.assert_allclose(d[:, 1:-1], (6.0 * x - 2.0)[:, 1:-1], rtol=1e-12)
