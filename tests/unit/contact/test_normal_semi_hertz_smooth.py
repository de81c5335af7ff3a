"""Semi-Hertz patches on near-conformal gaps and over the wheelset shift (issue 18, items 1 and 2).

Physical laws checked with an independent displacement quadrature (:func:`displacement`: the patch's
cells as uniformly loaded rectangles, Love's closed form, instead of the models' semi-ellipses integrated
by Gauss-Legendre): the deformed gap ``h + u - delta0`` is zero at the patch edges (the contact condition
the elastic extent imposes) and not negative outside the patch (no interpenetration). Hand-built gaps
with a known answer (a plateau within the approach, two minima closer than the approach), the Hertz
limit, and the S1002/UIC60 shift sweep of ``docs/s1002_shift_sweep.py`` (continuity on the flange, the
near-conformal tread patches CONTACT reports).
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from turnout_wear.contact.geometry import TrackSection, WheelsetGeometry, contact_points
from turnout_wear.contact.normal import NORMAL_MODELS, split_load
from turnout_wear.contact.normal.hertz import hertz
from turnout_wear.contact.normal.semi_hertz import KikPiotrowski, Stripes
from turnout_wear.contact.patch import ContactPoint
from turnout_wear.conventions import E_STEEL, NU_STEEL
from turnout_wear.profiles import builtin_profile

R_WHEEL = 0.46
A_ROLL = 1.0 / (2.0 * R_WHEEL)
N_WHEEL = 1.0e4
MODELS = ["kik_piotrowski", "stripes"]


def gap_point(h: np.ndarray, y: np.ndarray, B_point: float) -> ContactPoint:
    """Contact point with the gap ``h(y)`` (m) under a wheel of radius 0.46 m on a straight rail; the
    lateral curvature sum at the point is ``B_point`` (1/m)."""
    return ContactPoint(
        side="right", rail_index=0, y_wheel=0.0, z_wheel=0.0, y_rail=0.0, z_rail=0.0, s_rail=0.0, angle=0.0,
        rolling_radius=R_WHEEL, gap=0.0, curv_wheel_lat=2.0 * B_point, curv_rail_lat=0.0,
        curv_wheel_roll=2.0 * A_ROLL, gap_y=y, gap_h=h, roll_radius_y=np.full_like(y, R_WHEEL),
    )


Y = np.linspace(-0.02, 0.02, 401)  # 0.1 mm, as the geometry search's gap functions
B = 4.0 * A_ROLL  # the S1002/UIC60 tread at 0.5 mm: B/A about 3.7


def parabola() -> ContactPoint:
    return gap_point(B * Y * Y, Y, B)


def plateau(hp: float = 12e-6, y2: float = 8e-3) -> ContactPoint:
    """``B y^2`` up to the plateau height ``hp``, flat up to ``y2``, then rising as ``B (y - y2)^2``."""
    y1 = math.sqrt(hp / B)
    h = np.where(Y <= y1, B * Y * Y, np.where(Y <= y2, hp, hp + B * (Y - y2) ** 2))
    return gap_point(h, Y, B)


def two_minima(hm: float, s: float) -> ContactPoint:
    """Two parabolas ``B y^2`` and ``hm + B (y - s)^2``: minima 0 and ``hm`` a distance ``s`` apart."""
    return gap_point(np.minimum(B * Y * Y, hm + B * (Y - s) ** 2), Y, B)


def ridge(hm: float, s: float) -> tuple[float, float]:
    """Position and height of the ridge between the two parabolas of :func:`two_minima`."""
    yr = s / 2 + hm / (2 * B * s)
    return yr, B * yr * yr


def _F(x, y):
    """``int_0^x int_0^y dx dy / sqrt(x^2 + y^2) = x asinh(y/|x|) + y asinh(x/|y|)`` (odd in x and y)."""
    ax, ay = np.abs(x), np.abs(y)
    fx = np.where(ax == 0.0, 0.0, x * np.arcsinh(y / np.where(ax == 0.0, 1.0, ax)))
    fy = np.where(ay == 0.0, 0.0, y * np.arcsinh(x / np.where(ay == 0.0, 1.0, ay)))
    return fx + fy


def displacement(pt, yq, E: float = E_STEEL, nu: float = NU_STEEL) -> np.ndarray:
    """Normal displacement of both half-spaces (m) at ``(x, y) = (0, yq)`` under the patch's pressure,
    every cell a uniformly loaded rectangle (Love 1929; Johnson 1985, Sec. 3.3):
    ``2 (1 - nu^2) / (pi E) sum p_c int int_c dA / r``, the double integral in closed form. Independent of
    the models' quadrature (analytic in y, Gauss-Legendre in x over the semi-ellipses)."""
    yq = np.atleast_1d(np.asarray(yq, float))
    nx = pt.p.shape[1]
    dx = (pt.x_lead - pt.x_trail) / nx
    x0 = pt.x_trail[:, None] + dx[:, None] * np.arange(nx)[None, :]
    x1 = x0 + dx[:, None]
    y0 = (pt.y - 0.5 * pt.dy)[:, None] * np.ones((1, nx))
    y1 = y0 + pt.dy
    out = np.empty(yq.size)
    for k, q in enumerate(yq):
        a, b = y0 - q, y1 - q
        I = _F(x1, b) - _F(x0, b) - _F(x1, a) + _F(x0, a)
        out[k] = float(np.sum(pt.p * I))
    return 2.0 * (1.0 - nu * nu) / (math.pi * E) * out


def edges(pt) -> tuple[float, float]:
    return pt.y[0] - 0.5 * pt.dy, pt.y[-1] + 0.5 * pt.dy


def deformed_gap(cp, pt, yq) -> np.ndarray:
    """``h + u - delta0`` at ``yq`` (m): zero in contact, positive where open, negative where the bodies
    interpenetrate."""
    order = np.argsort(cp.gap_y)
    h = np.interp(yq, np.asarray(cp.gap_y)[order], np.asarray(cp.gap_h)[order] - np.min(cp.gap_h))
    return h + displacement(pt, yq) - pt.penetration


# ------------------------------------------------------------------------------------------ Hertz limit


@pytest.mark.parametrize("ratio", [0.1, 0.3, 1.0, 3.0, 10.0])
@pytest.mark.parametrize("name", MODELS)
def test_elastic_extent_reproduces_hertz(name, ratio):
    """On a quadratic gap ``A x^2 + B y^2`` Hertz's pressure satisfies the contact condition everywhere,
    so the edges of the elastic extent are Hertz's: area 1 %, peak pressure, semi-axes and approach
    0.5 % (measured 0.12 % / 0.21 % / 0.07 % / 0.03 % with 40 strips), the load carried exactly."""
    Bq = ratio * A_ROLL
    cp = gap_point(Bq * Y * Y, Y, Bq)
    h = hertz(A_ROLL, Bq, N_WHEEL)
    pt = NORMAL_MODELS.get(name)().solve(cp, N_WHEEL)
    assert pt.area == pytest.approx(math.pi * h.a * h.b, rel=0.01)
    assert pt.pmax == pytest.approx(h.p0, rel=0.005)
    assert (pt.a, pt.b) == pytest.approx((h.a, h.b), rel=0.005)
    assert pt.penetration == pytest.approx(h.approach, rel=0.005)
    assert pt.load() == pytest.approx(N_WHEEL, rel=1e-9)


@pytest.mark.parametrize("name", MODELS)
def test_virtual_extent_is_kept_and_reproduces_hertz(name):
    """``extent="virtual"`` is the rule before issue 18 (the region where the virtual interpenetration is
    positive); it keeps the Hertz limit of ``test_normal_semi_hertz``."""
    h = hertz(A_ROLL, B, N_WHEEL)
    pt = NORMAL_MODELS.get(name)(extent="virtual").solve(parabola(), N_WHEEL)
    assert pt.area == pytest.approx(math.pi * h.a * h.b, rel=0.01)
    assert pt.pmax == pytest.approx(h.p0, rel=0.01)


def test_extent_argument():
    """Defaults: the elastic extent, except for KP with a numeric epsilon (the published method); an
    unknown rule, or the elastic extent with a fixed epsilon, is a ValueError naming the argument."""
    assert KikPiotrowski()._extent() == "elastic"
    assert KikPiotrowski(epsilon=0.55)._extent() == "virtual"
    assert KikPiotrowski(extent="virtual")._extent() == "virtual"
    assert Stripes()._extent() == "elastic" and Stripes(extent="virtual")._extent() == "virtual"
    for bad in ("Elastic", "chord", 1, None):
        with pytest.raises(ValueError, match="extent"):
            Stripes(extent=bad)
    for bad in ("Elastic", "chord", 1):
        with pytest.raises(ValueError, match="extent"):
            KikPiotrowski(extent=bad)
    with pytest.raises(ValueError, match="extent"):
        KikPiotrowski(epsilon=0.55, extent="elastic")


def test_displacement_quadrature_reproduces_the_approach():
    """The independent quadrature of this file gives back the approach at the reference point of a
    Hertzian patch (Hertz: ``u(0) = delta``) within 1 % (cell-wise constant pressure)."""
    pt = KikPiotrowski().solve(parabola(), N_WHEEL)
    assert displacement(pt, 0.0)[0] == pytest.approx(pt.penetration, rel=0.01)


# ------------------------------------------------------------------------------ near-conformal gaps


def test_plateau_within_the_approach_is_in_contact():
    """Gap ``B y^2`` up to a 12 um plateau reaching from 1.7 to 8 mm, the approach about 21-26 um: with
    the virtual extent the patch stops at the plateau (1.5 mm, Hertz's edge) and the rigid bodies are
    left interpenetrating over the plateau by 40 % of the approach (the law below fails); the elastic
    extent takes the plateau into the patch (its edge beyond 8 mm) and leaves no interpenetration
    outside (3 % of the approach: the grid of the independent check). (STRIPES' virtual extent covers
    the plateau, where its local factor ``eps_y`` of a flat gap is 0.8, but leaves the bodies
    interpenetrating at its edge.)"""
    cp = plateau(12e-6, 8e-3)
    outside = Y[::4]
    old = KikPiotrowski(extent="virtual").solve(cp, N_WHEEL)
    assert edges(old)[1] < 2e-3
    assert np.min(deformed_gap(cp, old, outside[outside > edges(old)[1]])) < -0.3 * old.penetration
    old = Stripes(extent="virtual").solve(cp, N_WHEEL)
    assert deformed_gap(cp, old, np.array([edges(old)[1]]))[0] < -0.1 * old.penetration
    for name in MODELS:
        pt = NORMAL_MODELS.get(name)().solve(cp, N_WHEEL)
        yl, yr = edges(pt)
        assert yr > 8e-3 and yl < -1e-3
        plateau_pts = (Y > 1.7e-3) & (Y < 8e-3)
        assert np.all(np.interp(Y[plateau_pts], pt.y, pt.x_lead) > 0.0)  # the plateau is loaded
        out = outside[(outside < yl) | (outside > yr)]
        assert np.min(deformed_gap(cp, pt, out)) > -0.03 * pt.penetration
        assert pt.load() == pytest.approx(N_WHEEL, rel=1e-9)


@pytest.mark.parametrize("name", MODELS)
def test_two_minima_closer_than_the_approach_merge(name):
    """Minima of 0 and 8 um 3 mm apart, the ridge between them at 14 um, below the approach (about
    22 um): one patch reaches over both minima, loaded across the ridge, with no interpenetration
    outside. A second minimum above the approach (30 um) is not taken in: the patch stays Hertz's."""
    cp = two_minima(8e-6, 3e-3)
    pt = NORMAL_MODELS.get(name)().solve(cp, N_WHEEL)
    yl, yr = edges(pt)
    y_ridge, h_ridge = ridge(8e-6, 3e-3)
    assert h_ridge < pt.penetration
    assert yl < 0.0 < 3e-3 < yr
    assert np.interp(y_ridge, pt.y, pt.x_lead) > 0.0
    out = Y[::4][(Y[::4] < yl) | (Y[::4] > yr)]
    assert np.min(deformed_gap(cp, pt, out)) > -0.03 * pt.penetration
    far = NORMAL_MODELS.get(name)().solve(two_minima(30e-6, 5e-3), N_WHEEL)
    h = hertz(A_ROLL, B, N_WHEEL)
    assert far.penetration < 30e-6
    assert edges(far)[1] == pytest.approx(h.b, rel=0.02)


@pytest.mark.parametrize("name", MODELS)
@pytest.mark.parametrize("case", ["asymmetric", "plateau", "two minima"])
def test_edges_satisfy_the_contact_condition(name, case):
    """At each edge of the elastic patch the bodies do not interpenetrate after the deformation
    (``h + u - delta0 >= -2 %`` of the approach, independent quadrature), and the edge is where either
    the deformed gap closes (``h + u = delta0``) or the virtual penetration ends (``h = eps_y delta0``),
    within 2 % of the approach (the model solves it to 0.1 % with its own quadrature); the approach is
    the displacement at the reference point (1 %). Every strip lies in the rigid overlap region at the
    approach (``A a_j^2 + h_j <= delta0``)."""
    from turnout_wear.contact.normal.semi_hertz import _gap_of, _point_factors

    cp = {"asymmetric": gap_point(B * Y * Y + np.where(Y > 0, 3000.0 * Y**3, 0.0), Y, B),
          "plateau": plateau(10e-6, 6e-3), "two minima": two_minima(8e-6, 3e-3)}[case]
    pt = NORMAL_MODELS.get(name)().solve(cp, N_WHEEL)
    d0 = pt.penetration
    ye = np.array(edges(pt))
    F = deformed_gap(cp, pt, ye)
    eps_y = _point_factors(_gap_of(cp), cp)[1]
    virtual = np.interp(ye, Y, cp.gap_h) - eps_y * d0
    assert np.all(F >= -0.02 * d0), F / d0
    assert np.all(np.abs(np.minimum(F, virtual)) <= 0.02 * d0), (F / d0, virtual / d0)
    assert displacement(pt, 0.0)[0] == pytest.approx(d0, rel=0.01)
    assert np.all(A_ROLL * pt.x_lead**2 + np.interp(pt.y, Y, cp.gap_h) <= d0 * (1 + 1e-9))


# -------------------------------------------------------------------------- S1002 on UIC60 (1:40)


@pytest.fixture(scope="module")
def s1002():
    wheel, rail = builtin_profile("S1002"), builtin_profile("UIC60")
    return WheelsetGeometry(wheel), TrackSection(right=(rail,))


def _loaded_point(geo, shift_mm: float) -> tuple[ContactPoint, float]:
    """The most loaded contact point of the right wheel at a shift toward the right rail (mm)."""
    pts = contact_points(*geo, -shift_mm * 1e-3).side("right")
    loads = split_load(pts, N_WHEEL)
    k = int(np.argmax(loads))
    return pts[k], float(loads[k])


def test_s1002_flange_patches_change_smoothly_with_the_shift(s1002):
    """Flange contact (shift 8.5-10 mm, contact angle 52-46 deg, curvature nearly constant), 0.05 mm
    steps: area and peak pressure change by less than 2 % between neighbouring shifts (measured 0.6 % /
    0.9 %; before issue 18 12 % / 15 %, from the chord sag of the profile files), and the peak pressure
    stays within 4 % of Hertz's (measured +1.0 to +2.0 %; Kalker's exact theory -0.6 to +1.6 %), the
    area within 4 % (-0.8 to -1.3 %)."""
    shifts = np.round(np.arange(8.5, 10.0 + 1e-9, 0.05), 3)
    rows = {m: [] for m in [*MODELS, "hertz"]}
    for s in shifts:
        cp, n = _loaded_point(s1002, s)
        assert math.degrees(cp.angle) > 40.0
        for m in rows:
            pt = NORMAL_MODELS.get(m)().solve(cp, n)
            rows[m].append((pt.area, pt.pmax))
    hz = np.array(rows["hertz"])
    for m in MODELS:
        v = np.array(rows[m])
        jumps = np.abs(np.diff(v, axis=0)) / v[:-1]
        assert np.max(jumps) < 0.02, (m, np.max(jumps, axis=0))
        assert np.all(np.abs(v[:, 1] / hz[:, 1] - 1.0) < 0.04), m
        assert np.all(np.abs(v[:, 0] / hz[:, 0] - 1.0) < 0.04), m


def test_s1002_near_conformal_tread_patch_spans_the_plateau(s1002):
    """Shift 0.5 mm: the gap has a 10-11 um plateau 4-12 mm from its minimum. CONTACT (Kalker's exact
    theory; issue 18) loads a 14 mm wide patch with an approach of 19.5 um; the elastic KP patch is
    13.4 mm wide with 18.9 um (asserted: 10 % and 5 %), the virtual one was 5.4 mm wide with 23.5 um. No
    interpenetration is left outside the patch (3 % of the approach)."""
    cp, n = _loaded_point(s1002, 0.5)
    pt = KikPiotrowski().solve(cp, n)
    yl, yr = edges(pt)
    assert yr - yl == pytest.approx(14e-3, rel=0.10)
    assert pt.penetration == pytest.approx(19.5e-6, rel=0.05)
    y = np.asarray(cp.gap_y)[::4]
    assert np.min(deformed_gap(cp, pt, y[(y < yl) | (y > yr)])) > -0.03 * pt.penetration


def test_s1002_centred_wheelset_merges_the_two_gap_minima(s1002):
    """Centred wheelset: the gap has a second minimum 8 um above the first, 11 mm toward the gauge side,
    behind a ridge of 10 um, both below the approach (16 um). CONTACT reports one merged patch; so must
    the semi-Hertz models (before issue 18 the KP patch stopped at -8.3 mm, at the ridge), with no
    interpenetration left outside it."""
    cp, n = _loaded_point(s1002, 0.0)
    y, h = np.asarray(cp.gap_y), np.asarray(cp.gap_h)
    far = (y > -13e-3) & (y < -9.5e-3)
    y2 = y[far][np.argmin(h[far])]  # the second minimum, behind the ridge at -9 mm
    assert -12e-3 < y2 < -10e-3 and h[far].min() < 9e-6 < np.interp(-9e-3, y, h)
    for name in MODELS:
        pt = NORMAL_MODELS.get(name)().solve(cp, n)
        yl, yr = edges(pt)
        assert yl < y2
        assert np.all(pt.x_lead[(pt.y > y2) & (pt.y < 0.0)] > 0.0)  # one connected patch
        yy = y[::4]
        assert np.min(deformed_gap(cp, pt, yy[(yy < yl) | (yy > yr)])) > -0.03 * pt.penetration


@pytest.mark.parametrize("name", MODELS)
def test_a_gap_function_cut_at_its_minimum_gives_a_patch(name):
    """A minimum on the last sample (a gap function cut at a rail component's end, seen on the
    diverging stock rail): the edge beyond it may lie at most half a sample out, the rest of the patch
    extends over the gap that exists, and the load is carried (it divided by zero before)."""
    half = Y[Y <= 1e-12]
    cp = gap_point(B * half * half, half, B)
    pt = NORMAL_MODELS.get(name)().solve(cp, N_WHEEL)
    assert pt.load() == pytest.approx(N_WHEEL, rel=1e-9)
    sample = half[1] - half[0]
    loaded = pt.y[pt.x_lead > 0]
    assert loaded.max() + 0.5 * pt.dy <= half[-1] + 0.5 * sample + 1e-12
    assert loaded.min() < half[-1] - 2 * sample  # the patch lies on the gap that exists
