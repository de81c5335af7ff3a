"""``Profile.smooth_point_at`` / ``smooth_polyline``: the spline the slopes and curvatures come from.

Closed forms: points sampled from a circle of radius 20 mm every 0.6 mm (the S1002 file's spacing at its
flange root): the interpolating spline (``spline_sigma = 0``) lies on the circle between the points to a
small fraction of the chord sag ``L^2 / (8 R)`` = 2.25 um, the polyline (``point_at``) sags by it.
Structure: the points themselves are returned; kinks stay corners; pieces of fewer than 6 points are the
polyline; the later piece owns a shared kink point.
"""

from __future__ import annotations

import numpy as np
import pytest

from turnout_wear.profiles import builtin_profile
from turnout_wear.profiles.model import Profile

R, L = 0.020, 0.6e-3


def circle(n: int = 60, sigma: float = 0.0) -> Profile:
    phi = (np.arange(n) - (n - 1) / 2) * L / R
    return Profile(R * np.sin(phi), R - R * np.cos(phi), "wheel", name="circle", meta={"spline_sigma": sigma})


def test_smooth_points_lie_on_the_circle_between_the_samples():
    p = circle()
    s_mid = 0.5 * (p.s[1:] + p.s[:-1])
    y, z = p.smooth_point_at(s_mid)
    radial = np.hypot(y, z - R) - R
    sag = L**2 / (8 * R)
    inner = slice(3, -3)  # the end intervals of a free spline are less accurate
    assert np.max(np.abs(radial[inner])) < 0.01 * sag
    yl, zl = p.point_at(s_mid)
    assert np.max(np.abs(np.hypot(yl, zl - R) - R)) == pytest.approx(sag, rel=0.01)


def test_smooth_representation_passes_through_the_points_and_keeps_shapes():
    p = circle()
    y, z = p.smooth_point_at(p.s)
    np.testing.assert_allclose(y, p.y, atol=1e-12)
    np.testing.assert_allclose(z, p.z, atol=1e-12)
    yy, zz = p.smooth_point_at(np.array([[p.s[1], p.s[2]], [p.s[3], p.s[4]]]))
    assert yy.shape == (2, 2) and zz.shape == (2, 2)
    y0, z0 = p.smooth_point_at(float(p.s[5]))
    assert np.ndim(y0) == 0 and y0 == pytest.approx(p.y[5], abs=1e-12)


def test_kinks_stay_corners_and_short_pieces_are_the_polyline():
    """Two straight legs at a right angle (a kink, two pieces of 11 points) and a piece of 4 points
    after a second kink: the legs stay straight (a spline through collinear points is the line), the
    corner point is kept, the short piece is the polyline."""
    a = np.linspace(0.0, 0.01, 11)
    y = np.concatenate([a, np.full(10, 0.01), 0.01 + np.array([0.001, 0.002, 0.003])])
    z = np.concatenate([np.zeros(11), -a[1:], np.array([-0.0108, -0.0115, -0.0121])])
    p = Profile(y, z, "rail", name="corner", meta={"spline_sigma": 0.0})
    assert list(p.kinks) == [10, 20]
    s = np.linspace(0.0, p.length, 2001)
    ys, zs = p.smooth_point_at(s)
    leg1 = s < p.s[10]
    leg2 = (s > p.s[10]) & (s < p.s[20])
    np.testing.assert_allclose(zs[leg1], 0.0, atol=1e-12)
    np.testing.assert_allclose(ys[leg2], 0.01, atol=1e-12)
    yc, zc = p.smooth_point_at(p.s[10])
    assert (yc, zc) == pytest.approx((0.01, 0.0), abs=1e-12)
    tail = s > p.s[20]
    yl, zl = p.point_at(s[tail])
    np.testing.assert_array_equal(ys[tail], yl)
    np.testing.assert_array_equal(zs[tail], zl)


def test_smooth_polyline_keeps_the_points_and_the_step():
    p = builtin_profile("S1002")
    s, y, z = p.smooth_polyline(2.5e-5)
    assert np.all(np.diff(s) > 0) and np.max(np.diff(s)) <= 2.5e-5 * (1 + 1e-9)
    assert np.all(np.isin(p.s, s))
    k = np.searchsorted(s, p.s)
    np.testing.assert_allclose(y[k], p.y, atol=1e-12)
    np.testing.assert_allclose(z[k], p.z, atol=1e-12)
    with pytest.raises(ValueError, match="step"):
        p.smooth_polyline(0.0)


def test_measured_profile_keeps_its_points():
    """With a smoothing spline for the curvatures (``spline_sigma`` 1 um, measurement noise of 1 um),
    the smooth representation still passes through every point (it is the interpolating spline:
    a smoothing one would move the surface by about sigma, which shifts contact jumps on exact
    profiles, EN 15302), and between the points it stays within the noise of the circle."""
    rng = np.random.default_rng(7)
    p0 = circle(80)
    nrm = np.column_stack([p0.y, p0.z - R]) / R
    noise = rng.normal(0.0, 1e-6, p0.n_points)
    p = p0.with_points(p0.y + noise * nrm[:, 0], p0.z + noise * nrm[:, 1], meta={"spline_sigma": 1e-6})
    y, z = p.smooth_point_at(p.s)
    np.testing.assert_allclose(y, p.y, atol=1e-12)
    np.testing.assert_allclose(z, p.z, atol=1e-12)
    s_mid = 0.5 * (p.s[1:] + p.s[:-1])
    ym, zm = p.smooth_point_at(s_mid)
    radial = np.hypot(ym, zm - R) - R
    assert np.sqrt(np.mean(radial[5:-5] ** 2)) < 3e-6
