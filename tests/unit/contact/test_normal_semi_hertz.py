"""Semi-Hertz normal models on constant-curvature geometry, against Hertz and closed forms."""

from __future__ import annotations

import math

import numpy as np
import pytest
from scipy.special import ellipk

from turnout_wear.contact.normal import NORMAL_MODELS, split_load
from turnout_wear.contact.normal.hertz import contact_modulus, hertz
from turnout_wear.contact.normal.semi_hertz import hertz_penetration_factors
from turnout_wear.contact.patch import ContactPoint

R_WHEEL = 0.46
N = 62640.0


def quadratic_point(A: float, B: float, angle: float = 0.0, half_width: float = 0.03, n: int = 601) -> ContactPoint:
    """Contact point whose gap is the parabola h = B y^2 (a wheel of rolling curvature 2A on a straight
    rail with lateral curvature sum 2B): Hertzian geometry built by hand, not by the geometry search."""
    y = np.linspace(-half_width, half_width, n)
    return ContactPoint(
        side="right", rail_index=0, y_wheel=0.0, z_wheel=0.0, y_rail=0.01, z_rail=0.0, s_rail=0.02, angle=angle,
        rolling_radius=1 / (2 * A), gap=0.0, curv_wheel_lat=2 * B, curv_rail_lat=0.0, curv_wheel_roll=2 * A,
        gap_y=y, gap_h=B * y * y, roll_radius_y=np.full_like(y, 1 / (2 * A)),
    )


RATIOS = [0.3, 0.5, 1.0, 2.0, 5.0]


@pytest.mark.parametrize("ratio", RATIOS)
@pytest.mark.parametrize("name", ["hertz", "stripes", "kik_piotrowski"])
def test_reproduces_hertz_on_constant_curvature(name, ratio):
    """On a quadratic gap, Hertz's ellipse (Johnson 1985, Sec. 4.2; ``hertz`` is the elliptic-integral
    solution): area within 5 % (the issue's criterion). Peak pressure 2 %, semi-axes 2 % and approach
    1 %: with 40 strips the patch edge strips carry a width quantisation of ~dy/2b = 1.25 %, and the
    approach (the elastic condition at the centre) is insensitive to the edge. ``kik_piotrowski`` is
    the default Hertz-consistent variant (``epsilon="hertz"``)."""
    A = 1 / (2 * R_WHEEL)
    B = ratio * A
    h = hertz(A, B, N)
    pt = NORMAL_MODELS.get(name)().solve(quadratic_point(A, B), N)
    assert pt.area == pytest.approx(math.pi * h.a * h.b, rel=0.05)
    assert pt.pmax == pytest.approx(h.p0, rel=0.02)
    assert pt.penetration == pytest.approx(h.approach, rel=0.01)
    assert pt.load() == pytest.approx(N, rel=1e-9)
    assert (pt.a, pt.b) == pytest.approx((h.a, h.b), rel=0.02)


@pytest.mark.parametrize("ratio", RATIOS)
def test_kik_piotrowski_closed_form(ratio, capsys):
    """Original KP (``epsilon=0.55``) on a quadratic gap h = A x^2 + B y^2: the virtual-penetration region is the ellipse
    a' = sqrt(eps d0 / A), b' = sqrt(eps d0 / B) with Hertz-shaped pressure, whose centre displacement is
    p0' b1' K(e') / E* (Johnson 1985, eq. 3.37); equating it to d0 gives
    d0 = (3 N sqrt(A B) K(e') / (2 pi E* sqrt(eps B_max)))^(2/3). KP must reproduce this (2 %).

    With eps = 0.55 KP does NOT reproduce Hertz's area on such geometry (it is 7-11 % larger for these
    ratios): recorded, not asserted, since eps is the published value and is not tuned. The default
    ``epsilon="hertz"`` corrects this (test above)."""
    A = 1 / (2 * R_WHEEL)
    B = ratio * A
    eps = 0.55
    g = math.sqrt(min(A, B) / max(A, B))  # b'/a' ratio = sqrt(A/B)
    K = float(ellipk(1 - g * g))
    d0 = (3 * N * math.sqrt(A * B) * K / (2 * math.pi * contact_modulus() * math.sqrt(eps * max(A, B)))) ** (2 / 3)
    area = math.pi * eps * d0 / math.sqrt(A * B)
    pt = NORMAL_MODELS.get("kik_piotrowski")(epsilon=eps).solve(quadratic_point(A, B), N)
    assert pt.penetration == pytest.approx(d0, rel=0.02)
    assert pt.area == pytest.approx(area, rel=0.02)
    h = hertz(A, B, N)
    with capsys.disabled():
        print(f"\nKP/Hertz on B/A={ratio}: area {pt.area / (math.pi * h.a * h.b):.3f}, pmax {pt.pmax / h.p0:.3f}")


def test_penetration_factors_circle():
    """Hertz, circular contact: a^2 = R delta, the interpenetration circle has radius^2 = 2 R delta, so
    eps_x = eps_y = 1/2 (Johnson 1985, eq. 4.22)."""
    ex, ey = hertz_penetration_factors(np.array([1.0]), np.array([1.0]))
    assert ex[0] == pytest.approx(0.5, rel=1e-4) and ey[0] == pytest.approx(0.5, rel=1e-4)


@pytest.mark.parametrize("name", ["hertz", "kik_piotrowski", "stripes"])
def test_patch_carries_rail_coordinates(name):
    pt = NORMAL_MODELS.get(name)().solve(quadratic_point(1.0, 2.0, angle=0.2), N)
    assert pt.model == name and pt.angle == 0.2
    assert np.allclose(pt.s_rail, 0.02 + pt.y)
    assert np.allclose(pt.y_rail, 0.01 + pt.y * math.cos(0.2))


def test_asymmetric_gap_shifts_patch():
    """A gap that rises faster on the field side (y > 0) gives a patch extending further to the gauge
    side, for both semi-Hertz models (the Hertz model cannot see it)."""
    cp = quadratic_point(1.0, 2.0)
    y = cp.gap_y
    h = 2.0 * y * y + np.where(y > 0, 2000.0 * y**3, 0.0)
    from dataclasses import replace

    cp = replace(cp, gap_h=h)
    for name in ("kik_piotrowski", "stripes"):
        pt = NORMAL_MODELS.get(name)().solve(cp, N)
        assert -pt.y[0] > pt.y[-1]


def test_bad_input():
    cp = quadratic_point(1.0, 2.0)
    for name in NORMAL_MODELS.names():
        with pytest.raises(ValueError, match="N"):
            NORMAL_MODELS.get(name)().solve(cp, -5.0)
        with pytest.raises(ValueError, match="N"):
            NORMAL_MODELS.get(name)().solve(cp, float("nan"))
    from dataclasses import replace

    with pytest.raises(ValueError, match="gap"):
        NORMAL_MODELS.get("kik_piotrowski")().solve(replace(cp, gap_y=np.zeros(0), gap_h=np.zeros(0)), N)


def test_split_load_spheres():
    """Two spheres on a plane at equal gap: N1/N2 = sqrt(R1/R2) (Hertz: N = 4/3 E* sqrt(R) delta^1.5);
    a point whose gap exceeds the common approach carries nothing; the loads sum to N."""
    p1 = quadratic_point(1 / (2 * 0.4), 1 / (2 * 0.4))
    p2 = quadratic_point(1 / (2 * 0.1), 1 / (2 * 0.1))
    loads = split_load([p1, p2], 1e5)
    assert loads.sum() == pytest.approx(1e5, rel=1e-10)
    assert loads[0] / loads[1] == pytest.approx(math.sqrt(0.4 / 0.1), rel=1e-8)
    from dataclasses import replace

    far = replace(p2, gap=1e-3)
    loads = split_load([p1, far], 1e5)
    assert loads[1] == 0.0 and loads[0] == pytest.approx(1e5)
    with pytest.raises(ValueError, match="N"):
        split_load([p1], -1.0)


def test_split_load_vertical_balance_and_points_that_cannot_carry():
    """With a vertical load the normal loads balance it: sum N_i cos(angle_i) = N, one point alone
    included (N / cos(angle)); a point whose normal points below the horizontal (angle beyond 90 deg,
    under a rounded edge) stays open and the others carry the load; if none can, a typed error (a
    worn profile's contact search once returned such a pair and the solver stopped on a NaN)."""
    from dataclasses import replace

    from turnout_wear.errors import ConvergenceError

    p1 = replace(quadratic_point(1 / (2 * 0.4), 1 / (2 * 0.4)), angle=0.3)
    p2 = replace(quadratic_point(1 / (2 * 0.1), 1 / (2 * 0.1)), angle=0.1)
    loads = split_load([p1, p2], 1e5, vertical=True)
    assert loads[0] * math.cos(0.3) + loads[1] * math.cos(0.1) == pytest.approx(1e5, rel=1e-10)
    assert split_load([p1], 1e5, vertical=True)[0] == pytest.approx(1e5 / math.cos(0.3), rel=1e-12)
    under = replace(p2, angle=math.radians(100.0), gap=-1e-5)  # the smallest gap, but facing down
    loads = split_load([p1, under], 1e5, vertical=True)
    assert loads[1] == 0.0 and loads[0] == pytest.approx(1e5 / math.cos(0.3), rel=1e-10)
    with pytest.raises(ConvergenceError, match="vertical wheel load"):
        split_load([under], 1e5, vertical=True)


@pytest.mark.parametrize("name", ["kik_piotrowski", "stripes"])
def test_mirrored_gap_mirrors_patch_and_forces(name):
    """Reflection y -> -y of an asymmetric gap mirrors the patch; with (xi, -eta, -phi) FASTSIM's Fx is
    unchanged and Fy, Mz flip (symmetry law of the whole normal + tangential chain)."""
    from dataclasses import replace

    from turnout_wear.contact.tangential.fastsim import Fastsim

    cp = quadratic_point(1.0, 2.0)
    y = cp.gap_y
    cp = replace(cp, gap_h=2.0 * y * y + np.where(y > 0, 3000.0 * y**3, 0.0))
    cpm = replace(cp, gap_y=-y[::-1].copy(), gap_h=cp.gap_h[::-1].copy())
    m = NORMAL_MODELS.get(name)()
    p1, p2 = m.solve(cp, N), m.solve(cpm, N)
    assert np.allclose(p2.y, -p1.y[::-1], rtol=0, atol=1e-12)
    assert np.allclose(p2.p, p1.p[::-1], rtol=1e-9, atol=1e-3)
    r1 = Fastsim().solve(p1, 1e-3, 1e-3, 0.4, 0.3)
    r2 = Fastsim().solve(p2, 1e-3, -1e-3, -0.4, 0.3)
    assert r2.Fx == pytest.approx(r1.Fx, rel=1e-9)
    assert r2.Fy == pytest.approx(-r1.Fy, rel=1e-9)
    assert r2.Mz == pytest.approx(-r1.Mz, rel=1e-9)


def test_kik_piotrowski_epsilon_argument():
    """``epsilon`` is a number in (0, 1] or "hertz"; anything else is a ValueError naming it."""
    from turnout_wear.contact.normal.semi_hertz import KikPiotrowski

    assert KikPiotrowski().epsilon == "hertz"
    for ok in (0.55, 1, np.float64(0.3), "hertz"):
        KikPiotrowski(epsilon=ok)
    for bad in ("Hertz", "0.55", 0.0, -0.5, 1.5, float("nan"), float("inf"), True, None, [0.5]):
        with pytest.raises(ValueError, match="epsilon"):
            KikPiotrowski(epsilon=bad)
    with pytest.raises(ValueError, match="epsilon"):
        NORMAL_MODELS.get("kik_piotrowski")(epsilon="stripes")


@pytest.mark.parametrize("B_point", [0.0, -0.5, float("nan")])
def test_kik_piotrowski_flat_or_concave_reference_point(B_point):
    """Gap h = c y^4 (flat at the reference point: h'' = 0) with the geometry's lateral curvature sum
    zero, negative (conformal) or missing: the default KP floors B and still returns a patch carrying
    N (integral of p = N), finite everywhere, lying inside the rigid overlap region at the approach
    (A a_j^2 + h(y_j) <= delta0: contact needs overlap, since the elastic displacements are
    compressive), and no wider than that region's width at delta0."""
    from dataclasses import replace

    A = 1 / (2 * R_WHEEL)
    cp = quadratic_point(A, 1.0)
    y = cp.gap_y
    h = 2.0e4 * y**4
    cp = replace(cp, gap_h=h, curv_wheel_lat=2 * B_point)
    pt = NORMAL_MODELS.get("kik_piotrowski")().solve(cp, N)
    assert np.all(np.isfinite(pt.p)) and pt.load() == pytest.approx(N, rel=1e-9)
    d0 = pt.penetration
    hj = np.interp(pt.y, y, h)
    assert np.all(A * pt.x_lead**2 + hj <= d0 * (1 + 1e-9))
    assert pt.y[-1] - pt.y[0] <= 2 * (d0 / 2.0e4) ** 0.25


@pytest.fixture(scope="module")
def switch_rail_points():
    """The paper's non-Hertzian case: LMA wheel on the CN18 straight switch-rail section with a 30 mm
    top width (switch rail carrying), wheelset shifts 0, 3, 6, 9 mm: the point that carries the load
    (the search also reports the stock rail's near-contact, unloaded)."""
    from turnout_wear.contact.normal import split_load
    from turnout_wear.studies.contact_models import CompareSetup, _geometry, _points

    setup = CompareSetup()
    geo = _geometry(setup)
    out = {}
    for yw in setup.yws:
        pts, _ = _points(*geo, yw)
        loads = split_load(pts, setup.N, setup.E, setup.nu)
        out[round(yw * 1e3)] = pts[int(np.argmax(loads))]
    return out


def _boussinesq_centre_displacement(pt, y0: float, E: float, nu: float) -> float:
    """Approach of distant points implied by the patch's pressure at the reference point (y0, x = 0):
    2 (1 - nu^2) / (pi E) * int int p / r dA (Boussinesq, both bodies; Johnson 1985, eq. 3.20), in
    polar coordinates about the point (no singularity), midpoint rule in r and theta. Independent
    of the model's own quadrature (analytic in y, Gauss-Legendre in x)."""
    a = pt.x_lead
    j = int(np.argmax(a))
    nx = pt.p.shape[1]
    x = -a[j] + 2 * a[j] * (np.arange(nx) + 0.5) / nx
    C = float(np.max(pt.p[j] / np.sqrt(a[j] ** 2 - x**2)))
    ylo = pt.y[0] - 0.5 * pt.dy
    yhi = pt.y[-1] + 0.5 * pt.dy
    rmax = math.hypot(a.max(), max(yhi - y0, y0 - ylo))
    nr, nt = 4000, 720
    r = (np.arange(nr) + 0.5) * rmax / nr
    t = (np.arange(nt) + 0.5) * 2 * math.pi / nt
    X = r[None, :] * np.cos(t[:, None])
    Y = y0 + r[None, :] * np.sin(t[:, None])
    k = np.floor((Y - ylo) / pt.dy).astype(int)
    inside = (k >= 0) & (k < a.size)
    aj = np.where(inside, a[np.clip(k, 0, a.size - 1)], 0.0)
    p = C * np.sqrt(np.maximum(aj**2 - X**2, 0.0))
    integral = float(p.sum()) * (rmax / nr) * (2 * math.pi / nt)
    return 2 * (1 - nu * nu) / (math.pi * E) * integral


@pytest.mark.parametrize("yw", [0, 3, 6, 9])
@pytest.mark.parametrize("name,kw", [("kik_piotrowski", {}), ("kik_piotrowski", {"epsilon": 0.55}),
                                     ("stripes", {})])
def test_semi_hertz_on_switch_rail_physical_laws(switch_rail_points, yw, name, kw):
    """Real, non-Hertzian geometry (no closed form): the patch carries N (integral of p = N); the
    returned approach equals the displacement its pressure produces at the reference point
    (Boussinesq, independent quadrature; 1 %: the patch's pressure is normalised by the 40-cell
    midpoint sum of the semi-ellipses, whose error is a few 0.1 %); the patch lies in the rigid overlap
    region at that approach (contact needs overlap, the elastic displacements being compressive)."""
    from turnout_wear.conventions import E_STEEL, NU_STEEL

    cp = switch_rail_points[yw]
    pt = NORMAL_MODELS.get(name)(**kw).solve(cp, N)
    assert np.all(np.isfinite(pt.p)) and np.all(pt.p >= 0)
    assert pt.load() == pytest.approx(N, rel=1e-9)
    order = np.argsort(cp.gap_y)
    gy, gh = np.asarray(cp.gap_y)[order], np.asarray(cp.gap_h)[order]
    y0 = float(gy[np.argmin(gh)])
    d = _boussinesq_centre_displacement(pt, y0, E_STEEL, NU_STEEL)
    assert d == pytest.approx(pt.penetration, rel=0.01)
    hj = np.interp(pt.y, gy, gh - gh.min())
    Aj = 0.5 * (cp.curv_wheel_roll * cp.rolling_radius / np.interp(pt.y, gy, np.asarray(cp.roll_radius_y)[order])
                + cp.curv_rail_roll)
    assert np.all(Aj * pt.x_lead**2 + hj <= pt.penetration * (1 + 1e-9))


def test_kik_piotrowski_hertz_limit_on_switch_rail(switch_rail_points, capsys):
    """Real profiles where the gap IS quadratic over the patch: yw = 9 mm at N = 10 kN (Hertz width
    5.1 mm; the nearest corner of the sampled gap is 3 mm from the point, checked here). Hertz with
    the geometry's curvature sums is then the exact reference, and the default KP must reproduce it
    like on the hand-built parabola (area 5 %, pmax 2 %, approach 1 %); the original eps = 0.55 is
    recorded (about 7 % larger area, as its closed form predicts for B/A = 1.4)."""
    cp = switch_rail_points[9]
    Nl = 1.0e4
    h = hertz(cp.A, cp.B, Nl)
    y = np.asarray(cp.gap_y)
    gh = np.asarray(cp.gap_h)
    y0 = y[np.argmin(gh)]
    near = np.abs(y - y0) <= 1.1 * h.b
    # precondition: the gap is quadratic over the patch (least-squares parabola: curvature within 2 % of
    # the point's, residual below 1 % of the gap's rise; pointwise second differences would amplify
    # the sub-micrometre chord noise of the piecewise-linear profile)
    c2, c1, c0 = np.polyfit(y[near] - y0, gh[near], 2)
    resid = gh[near] - np.polyval([c2, c1, c0], y[near] - y0)
    assert c2 == pytest.approx(cp.B, rel=0.02)
    assert np.sqrt(np.mean(resid**2)) < 0.01 * np.ptp(gh[near])
    pt = NORMAL_MODELS.get("kik_piotrowski")().solve(cp, Nl)
    assert pt.area == pytest.approx(math.pi * h.a * h.b, rel=0.05)
    assert pt.pmax == pytest.approx(h.p0, rel=0.02)
    assert pt.penetration == pytest.approx(h.approach, rel=0.01)
    old = NORMAL_MODELS.get("kik_piotrowski")(epsilon=0.55).solve(cp, Nl)
    with capsys.disabled():
        print(f"\nswitch rail yw=9 mm, 10 kN: area/Hertz default KP {pt.area / (math.pi * h.a * h.b):.3f}, "
              f"KP eps=0.55 {old.area / (math.pi * h.a * h.b):.3f}")


@pytest.mark.parametrize("name", ["stripes", "kik_piotrowski"])
def test_random_wheelset_positions_converge(name):
    """Issue 19 item 6: at ordinary wheelset states (the reported one first: y 2.09 mm, psi -14.2 mrad,
    N 46.6 kN) every point's load equilibrium converges; the patches carry the wheel load exactly
    (equilibrium) and every pressure is finite and non-negative."""
    from turnout_wear.contact.mechanics import solve_wheel
    from turnout_wear.profiles.builtin import builtin_profile

    wheel, rail = builtin_profile("LMA"), builtin_profile("CHN60")
    rng = np.random.default_rng(20261217)
    states = [(2.09e-3, -14.2e-3, 46.6e3)] + [
        (rng.uniform(-10e-3, 10e-3), rng.uniform(-20e-3, 20e-3), rng.uniform(20e3, 120e3)) for _ in range(250)
    ]
    for k, (y, psi, N) in enumerate(states):
        side = "right" if k % 2 else "left"
        sols = solve_wheel(wheel, rail, y, N, side=side, psi=psi, normal=name, xi=1e-3, eta=-1e-3, phi=0.1,
                           mu=0.35)
        assert sols, (y, psi, N)
        assert sum(s.patch.N for s in sols) == pytest.approx(N, rel=1e-9)
        for s in sols:
            assert np.all(np.isfinite(s.patch.p)) and np.all(s.patch.p >= 0.0)
            assert s.patch.model == name


def _patch_arrays(pt):
    from dataclasses import fields

    return [getattr(pt, f.name) for f in fields(pt)]


@pytest.mark.parametrize("name", ["stripes", "kik_piotrowski"])
def test_compiled_gap_path_equals_numpy_path_bit_for_bit(name):
    """Issue 14: the search's increasing gap samples take one compiled pass (``_gap_kernel``); samples
    in any other order take the numpy path that sorts them. Both give the same patch, float for float,
    on real contact points (LMA / CHN60 and S1002 / UIC60, both wheels, several shifts)."""
    from dataclasses import replace

    from turnout_wear.contact.geometry import TrackSection, WheelsetGeometry, contact_points
    from turnout_wear.profiles.builtin import builtin_profile

    model = NORMAL_MODELS.get(name)()
    n = 0
    for wn, rn in (("LMA", "CHN60"), ("S1002", "UIC60")):
        wheel = builtin_profile(wn)
        ws = WheelsetGeometry(wheel, flange_back=wheel.meta.get("back_to_back"))
        wc = [contact_points(ws, TrackSection((builtin_profile(rn),)), y) for y in (-6e-3, 0.0, 3e-3, 8e-3)]
        for cp in [p for c in wc for p in c.points if p.gap_y.size >= 5]:
            rev = replace(cp, gap_y=cp.gap_y[::-1].copy(), gap_h=cp.gap_h[::-1].copy(),
                          roll_radius_y=cp.roll_radius_y[::-1].copy())
            for a, b in zip(_patch_arrays(model.solve(cp, N)), _patch_arrays(model.solve(rev, N))):
                assert np.array_equal(a, b) if isinstance(a, np.ndarray) else a == b
            n += 1
    assert n >= 8


def test_compiled_gap_path_errors():
    """The compiled pass raises the numpy path's errors (NaN sample, non-positive rolling curvature)."""
    from dataclasses import replace

    cp = quadratic_point(1.0, 2.0)
    h = cp.gap_h.copy()
    h[7] = np.nan
    for bad in (replace(cp, gap_h=h), replace(cp, gap_h=h[::-1].copy(), gap_y=cp.gap_y[::-1].copy())):
        with pytest.raises(ValueError, match="NaN"):
            NORMAL_MODELS.get("kik_piotrowski")().solve(bad, N)
    with pytest.raises(ValueError, match="curvature sum must be positive"):
        NORMAL_MODELS.get("kik_piotrowski")().solve(replace(cp, curv_wheel_roll=-1.0, roll_radius_y=np.zeros(0)), N)


def test_patch_fields_equal_numpy_formulas():
    """``_patch_fields`` computes the cell fields element by element as numpy does (bit for bit)."""
    from turnout_wear.contact.normal.semi_hertz import _patch_fields

    rng = np.random.default_rng(4)
    for ns, nx in ((40, 40), (7, 13), (1, 1)):
        a = rng.uniform(0.0, 8e-3, ns) * (rng.random(ns) > 0.2)
        y = np.sort(rng.uniform(-5e-3, 5e-3, ns))
        i = (np.arange(nx) + 0.5) / nx
        x = -a[:, None] + 2.0 * a[:, None] * i[None, :]
        shape = np.sqrt(np.maximum(a[:, None] ** 2 - x * x, 0.0))
        ref = (shape, shape * (2.0 * a / nx)[:, None], 2.0 * a, float(a.max()), int(np.count_nonzero(a > 0)), -a,
               0.02 + y, 0.01 + y * math.cos(0.3))
        got = _patch_fields(a, y, nx, 0.02, 0.01, math.cos(0.3))
        for r, g in zip(ref, got):
            assert np.array_equal(r, g)
