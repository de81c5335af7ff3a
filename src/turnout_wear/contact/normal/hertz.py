"""Hertz's solution for the elastic contact of two bodies with a quadratic gap.

The undeformed gap is ``h(x, y) = A x^2 + B y^2`` (``A`` along the rolling direction ``x``, ``B`` across).
For equal materials the contact modulus is ``E* = E / (2 (1 - nu^2))`` (``1/E* = (1-nu1^2)/E1 +
(1-nu2^2)/E2``). With ``a1 >= b1`` the major and minor semi-axes, ``g = b1/a1``, ``e^2 = 1 - g^2`` and
``K(e), E(e)`` the complete elliptic integrals (Johnson 1985, *Contact Mechanics*, Sec. 4.2, eqs. 3.37,
4.30-4.39)::

    A1 = p0 b1 / (E* e^2 a1^2) * (K - E)                 (smaller curvature, along a1)
    B1 = p0 b1 / (E* e^2 a1^2) * (E / g^2 - K)           (larger curvature, along b1)
    N  = 2/3 pi a1 b1 p0,     approach  delta = p0 b1 K / E*

so the curvature ratio fixes ``e``: ``B1/A1 = (E/g^2 - K) / (K - E)``, and then
``a1^3 = 3 N (K - E) / (2 pi E* e^2 A1)``.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import llvmlite.binding as llvm
import numba
import numpy as np
from numba import types
from numba.extending import get_cython_function_address
from scipy.optimize import brentq
from scipy.special import ellipe, ellipk

from turnout_wear.contact.normal._numpy_sum import numpy_sum
from turnout_wear.contact.patch import ContactPatch
from turnout_wear.conventions import E_STEEL, NU_STEEL


def contact_modulus(E: float = E_STEEL, nu: float = NU_STEEL) -> float:
    """Plane-strain contact modulus of two equal bodies, ``E* = E / (2 (1 - nu^2))`` (Pa)."""
    _check_material(E, nu)
    return E / (2.0 * (1.0 - nu * nu))


def _check_positive(name: str, value: float) -> float:
    value = float(value)
    if not math.isfinite(value) or value <= 0.0:
        raise ValueError(f"{name} must be a positive finite number, got {value!r}")
    return value


def _check_material(E: float, nu: float) -> None:
    _check_positive("E", E)
    if not math.isfinite(float(nu)) or not (-1.0 < float(nu) < 0.5):
        raise ValueError(f"nu must lie in (-1, 0.5), got {nu!r}")


def _ratio_of_curvatures(g: float) -> float:
    """``B1/A1 = (E/g^2 - K)/(K - E)`` for the axis ratio ``g = b1/a1 <= 1`` (m = e^2 = 1 - g^2)."""
    m = 1.0 - g * g
    K = ellipk(m)
    E = ellipe(m)
    return (E / (g * g) - K) / (K - E)


@dataclass(frozen=True)
class HertzSolution:
    """Result of :func:`hertz`.

    Attributes
    ----------
    a, b : float
        Semi-axes along the rolling direction and across (m).
    p0 : float
        Peak pressure ``3 N / (2 pi a b)`` (Pa).
    approach : float
        Mutual approach of distant points (m).
    A, B : float
        Curvature sums used (1/m).
    N : float
        Normal load (N).
    """

    a: float
    b: float
    p0: float
    approach: float
    A: float
    B: float
    N: float

    @property
    def area(self) -> float:
        """Contact area ``pi a b`` (m^2)."""
        return math.pi * self.a * self.b


# scipy's complete elliptic integrals for compiled code: the C functions behind ``scipy.special.ellipk``
# and ``ellipe`` (the same floats), called by a symbol name so that the compiled callers can be cached
for _name in ("ellipk", "ellipe"):
    llvm.add_symbol(f"turnout_wear_{_name}", get_cython_function_address("scipy.special.cython_special", _name))
_c_ellipk = types.ExternalFunction("turnout_wear_ellipk", types.float64(types.float64))
_c_ellipe = types.ExternalFunction("turnout_wear_ellipe", types.float64(types.float64))


@numba.njit(cache=True, error_model="numpy")
def _log_ratio(g):  # pragma: no cover - compiled
    """``ln`` of :func:`_ratio_of_curvatures` (NaN where that is not positive: ``math.log`` raises there,
    the caller checks)."""
    m = 1.0 - g * g
    K = _c_ellipk(m)
    E = _c_ellipe(m)
    v = (E / (g * g) - K) / (K - E)
    # math.log raises ValueError for v <= 0 (NaN stays NaN): flag it
    return math.log(v) if (v > 0.0 or v != v) else -math.inf


@numba.njit(cache=True, error_model="numpy")
def _newton_axis_ratio(r, expo):  # pragma: no cover - compiled
    """The Newton iteration of :func:`_elliptic_factors` for ``r = B1/A1 > 1`` (``expo = -2 / pi``, passed
    at run time so that LLVM cannot rewrite the power), the same operations in the same order as the
    Python loop it replaces (numpy's float64 division by zero gives inf or NaN, as ``error_model="numpy"``).

    Returns ``(code, g, K, E)``: code 0 converged (``K, E`` at ``m = 1 - g^2``), 1 the bracketing root
    search is needed, 2 a ratio was not positive (``math.log`` raised ``ValueError`` there).
    """
    g = r ** expo
    lr = math.log(r)
    for _ in range(30):
        lv = _log_ratio(g)
        if lv == -math.inf:
            return 2, g, 0.0, 0.0
        f = lv - lr
        if abs(f) < 1e-13:
            m = 1.0 - g * g
            return 0, g, _c_ellipk(m), _c_ellipe(m)
        h = 1e-7 * g
        lp = _log_ratio(g + h)
        if lp == -math.inf:
            return 2, g, 0.0, 0.0
        lm = _log_ratio(g - h)
        if lm == -math.inf:
            return 2, g, 0.0, 0.0
        df = (lp - lm) / (2 * h)
        gn = g - f / df if df < 0 else -1.0
        if not (0.0 < gn < 1.0):
            return 1, g, 0.0, 0.0
        g = gn
    return 1, g, 0.0, 0.0


def _elliptic_factors(A: float, B: float) -> tuple[float, float, float]:
    """Axis ratio ``g = b1/a1``, ``K(e)``, ``E(e)`` for curvature sums ``A, B`` (any order).

    ``B1/A1`` decreases monotonically from +inf (g -> 0) to 1 (g -> 1): Newton on ln(ratio) vs ln(g)
    from the Hamrock-Brewe estimate ``g ~ r^(-2/pi)`` in compiled code (:func:`_newton_axis_ratio`),
    bracketing root search as the fallback. :func:`_elliptic_factors_reference` is the same in Python
    (``tests/unit/contact/test_normal_hertz_fast.py`` compares them bit for bit).
    """
    lo, hi = min(A, B), max(A, B)
    r = hi / lo
    if r - 1.0 < 1e-10:
        return 1.0, math.pi / 2.0, math.pi / 2.0
    code, g, K, E = _newton_axis_ratio(r, -2.0 / math.pi)
    if code == 0:
        return g, K, E
    if code == 2:
        raise ValueError("math domain error")  # what math.log says of a non-positive ratio
    g = brentq(lambda gg: _ratio_of_curvatures(gg) - r, 1e-8, 1.0 - 1e-12, xtol=1e-15, rtol=1e-14)
    m = 1.0 - g * g
    return g, float(ellipk(m)), float(ellipe(m))


def _elliptic_factors_reference(A: float, B: float) -> tuple[float, float, float]:
    """:func:`_elliptic_factors` in Python with ``scipy.special`` (the reference of the compiled path)."""
    lo, hi = min(A, B), max(A, B)
    r = hi / lo
    if r - 1.0 < 1e-10:
        return 1.0, math.pi / 2.0, math.pi / 2.0
    g = r ** (-2.0 / math.pi)
    for _ in range(30):
        f = math.log(_ratio_of_curvatures(g)) - math.log(r)
        if abs(f) < 1e-13:
            break
        h = 1e-7 * g
        df = (math.log(_ratio_of_curvatures(g + h)) - math.log(_ratio_of_curvatures(g - h))) / (2 * h)
        gn = g - f / df if df < 0 else -1.0
        if not (0.0 < gn < 1.0):
            g = brentq(lambda gg: _ratio_of_curvatures(gg) - r, 1e-8, 1.0 - 1e-12, xtol=1e-15, rtol=1e-14)
            break
        g = gn
    else:
        g = brentq(lambda gg: _ratio_of_curvatures(gg) - r, 1e-8, 1.0 - 1e-12, xtol=1e-15, rtol=1e-14)
    m = 1.0 - g * g
    return g, float(ellipk(m)), float(ellipe(m))


def hertz(A: float, B: float, N: float, E: float = E_STEEL, nu: float = NU_STEEL) -> HertzSolution:
    """Exact Hertz solution from the curvature sums and the normal load.

    Parameters
    ----------
    A, B : float
        Curvature sums (1/m) of the gap ``h = A x^2 + B y^2``; ``x`` along rolling.
    N : float
        Normal load (N), > 0.
    E, nu : float
        Young's modulus (Pa) and Poisson's ratio of both bodies.

    Returns
    -------
    HertzSolution

    Notes
    -----
    Johnson (1985) eqs. 4.30-4.39, elliptic integrals by :func:`scipy.special.ellipk` / ``ellipe``
    (parameter ``m = e^2``). Circular limit ``A = B``: ``a^3 = 3 N R / (4 E*)``, ``R = 1/(2A)``.
    """
    A = _check_positive("A", A)
    B = _check_positive("B", B)
    N = _check_positive("N", N)
    Es = contact_modulus(E, nu)
    g, K, Ee = _elliptic_factors(A, B)
    A1 = min(A, B)
    if g == 1.0:
        a1 = (3.0 * N / (8.0 * A1 * Es)) ** (1.0 / 3.0)
    else:
        e2 = 1.0 - g * g
        a1 = (3.0 * N * (K - Ee) / (2.0 * math.pi * Es * e2 * A1)) ** (1.0 / 3.0)
    b1 = g * a1
    p0 = 3.0 * N / (2.0 * math.pi * a1 * b1)
    approach = p0 * b1 * K / Es
    a, b = (a1, b1) if A <= B else (b1, a1)
    return HertzSolution(a=a, b=b, p0=p0, approach=approach, A=A, B=B, N=N)


def hertz_from_axes(a: float, b: float, N: float, E: float = E_STEEL, nu: float = NU_STEEL) -> HertzSolution:
    """Hertz solution for prescribed semi-axes and load (the inverse problem, as CONTACT's ``IPOTCN=-3``).

    Parameters
    ----------
    a, b : float
        Semi-axes along rolling and across (m).
    N : float
        Normal load (N).
    E, nu : float
        Material (Pa, -).

    Returns
    -------
    HertzSolution
        With the curvature sums ``A, B`` that produce ``a, b`` under ``N``.
    """
    a = _check_positive("a", a)
    b = _check_positive("b", b)
    N = _check_positive("N", N)
    Es = contact_modulus(E, nu)
    a1, b1 = max(a, b), min(a, b)
    g = b1 / a1
    p0 = 3.0 * N / (2.0 * math.pi * a * b)
    if g == 1.0:
        K = Ee = math.pi / 2.0
        A1 = B1 = 3.0 * N / (8.0 * Es * a1**3)
    else:
        m = 1.0 - g * g
        K, Ee = float(ellipk(m)), float(ellipe(m))
        fac = p0 * b1 / (Es * m * a1 * a1)
        A1 = fac * (K - Ee)
        B1 = fac * (Ee / (g * g) - K)
    approach = p0 * b1 * K / Es
    A, B = (A1, B1) if a >= b else (B1, A1)
    return HertzSolution(a=a, b=b, p0=p0, approach=approach, A=A, B=B, N=N)


def hertz_approx(A: float, B: float, N: float, E: float = E_STEEL, nu: float = NU_STEEL) -> HertzSolution:
    """Fast closed-form approximation of :func:`hertz` (no root finding).

    Hamrock & Brewe (1983, *J. Lubr. Technol.* 105, 171-177): with ``alpha = B1/A1 >= 1`` the ratio of
    curvature sums, ``k = a1/b1 ~ alpha^(2/pi)``, ``E(e) ~ 1 + (pi/2 - 1)/alpha``,
    ``K(e) ~ pi/2 + (pi/2 - 1) ln(alpha)``; then with ``1/R = 2 (A + B)`` and ``E' = 2 E*``::

        a1 = (6 k^2 E W R / (pi E'))^(1/3),   b1 = (6 E W R / (pi k E'))^(1/3),
        delta = K (9 / (2 E R) (W / (pi k E'))^2)^(1/3)

    Measured error against :func:`hertz` for ``1 <= alpha <= 20``: below 3 % on ``a``, ``b``, ``p0`` and
    the approach (checked in ``tests/unit/contact/test_normal_hertz.py``).
    """
    A = _check_positive("A", A)
    B = _check_positive("B", B)
    N = _check_positive("N", N)
    Ep = 2.0 * contact_modulus(E, nu)
    A1, B1 = min(A, B), max(A, B)
    alpha = B1 / A1
    k = alpha ** (2.0 / math.pi)
    Ee = 1.0 + (math.pi / 2.0 - 1.0) / alpha
    K = math.pi / 2.0 + (math.pi / 2.0 - 1.0) * math.log(alpha)
    R = 1.0 / (2.0 * (A + B))
    a1 = (6.0 * k * k * Ee * N * R / (math.pi * Ep)) ** (1.0 / 3.0)
    b1 = (6.0 * Ee * N * R / (math.pi * k * Ep)) ** (1.0 / 3.0)
    approach = K * (9.0 / (2.0 * Ee * R) * (N / (math.pi * k * Ep)) ** 2) ** (1.0 / 3.0)
    p0 = 3.0 * N / (2.0 * math.pi * a1 * b1)
    a, b = (a1, b1) if A <= B else (b1, a1)
    return HertzSolution(a=a, b=b, p0=p0, approach=approach, A=A, B=B, N=N)


def elliptic_patch(
    a: float,
    b: float,
    N: float,
    *,
    ns: int = 44,
    nx: int = 44,
    scale: float = 1.1,
    pressure: str = "hertz",
    angle: float = 0.0,
    model: str = "hertz",
    penetration: float = 0.0,
) -> ContactPatch:
    """Discretise an elliptic contact on CONTACT's grid: ``ns x nx`` cells on ``scale`` x bounding box.

    Every strip spans the full potential contact ``[-scale a, scale a]`` with ``nx`` cells; cells whose
    centre lies outside the ellipse carry zero pressure (not in contact). This reproduces CONTACT's
    element grid ("44 x 44 elements on 1.1 x the bounding box"), so FASTSIM on this patch is
    comparable element by element with CONTACT's FASTSIM.

    Parameters
    ----------
    a, b : float
        Semi-axes (m).
    N : float
        Normal load (N).
    ns, nx : int
        Strips across and cells along.
    scale : float
        Potential-contact size relative to the bounding box (>= 1).
    pressure : {"hertz", "parabolic"}
        ``p0 sqrt(1 - x^2/a^2 - y^2/b^2)`` with ``p0 = 3N/(2 pi a b)`` (Hertz), or
        ``p0' (1 - x^2/a^2 - y^2/b^2)`` with ``p0' = 2N/(pi a b)`` (the traction bound of Kalker's
        original FASTSIM, Kalker 1982). Analytic values at cell centres, not renormalised (as CONTACT).
    angle, model, penetration
        Stored on the patch.

    Returns
    -------
    ContactPatch
    """
    a = _check_positive("a", a)
    b = _check_positive("b", b)
    N = _check_positive("N", N)
    if ns < 1 or nx < 1:
        raise ValueError(f"ns and nx must be >= 1, got ns={ns}, nx={nx}")
    if not scale >= 1.0:
        raise ValueError(f"scale must be >= 1, got {scale!r}")
    dy = 2.0 * scale * b / ns
    y = -scale * b + (np.arange(ns) + 0.5) * dy
    x_lead = np.full(ns, scale * a)
    x_trail = -x_lead
    dx = 2.0 * scale * a / nx
    x = -scale * a + (np.arange(nx) + 0.5) * dx
    rho2 = (x[None, :] / a) ** 2 + (y[:, None] / b) ** 2
    inside = np.maximum(1.0 - rho2, 0.0)
    if pressure == "hertz":
        p = 3.0 * N / (2.0 * math.pi * a * b) * np.sqrt(inside)
    elif pressure == "parabolic":
        p = 2.0 * N / (math.pi * a * b) * inside
    else:
        raise ValueError(f"pressure must be 'hertz' or 'parabolic', got {pressure!r}")
    return ContactPatch(
        N=N, y=y, dy=dy, x_lead=x_lead, x_trail=x_trail, p=p, a=a, b=b, angle=angle, model=model,
        penetration=penetration,
    )


@numba.njit(cache=True)
def _strip_fields(a, b, ns, nx, parabolic):  # pragma: no cover - compiled
    """Cell fields of an elliptic strip patch, element by element the numpy operations of
    :func:`elliptic_strip_patch` (the same floats: each value is one IEEE operation on the same
    operands, ``v ** 2`` is numpy's ``v * v``).

    Returns ``(y, dy, half, x_trail, shape, shape_dx)``: strip centres ``-b + (j + 1/2) dy`` with
    ``dy = 2 b / ns`` (m), half chords ``half = a sqrt(max(1 - (y/b)^2, 0))`` and ``-half`` (m), the
    pressure shape ``sqrt(max(1 - (x/a)^2 - (y/b)^2, 0))`` (or without the root, ``parabolic``) at the
    cell centres ``x = -half + 2 half (i + 1/2) / nx`` and ``shape * 2 half / nx``, shape (ns, nx).
    """
    dy = 2.0 * b / ns
    y = np.empty(ns)
    half = np.empty(ns)
    x_trail = np.empty(ns)
    ci = np.empty(nx)
    for i in range(nx):
        ci[i] = (i + 0.5) / nx
    shape = np.empty((ns, nx))
    shape_dx = np.empty((ns, nx))
    for j in range(ns):
        yj = -b + (j + 0.5) * dy
        y[j] = yj
        t = yj / b
        v = 1.0 - t * t
        if not (v >= 0.0 or v != v):  # np.maximum(v, 0.0)
            v = 0.0
        hj = a * np.sqrt(v)
        half[j] = hj
        x_trail[j] = -hj
        dxj = 2.0 * hj / nx
        for i in range(nx):
            x = -hj + 2.0 * hj * ci[i]
            u = x / a
            w = 1.0 - (u * u + t * t)
            if not (w >= 0.0 or w != w):
                w = 0.0
            sh = w if parabolic else np.sqrt(w)
            shape[j, i] = sh
            shape_dx[j, i] = sh * dxj
    return y, dy, half, x_trail, shape, shape_dx


@numba.njit(cache=True)
def _strip_cells(a, b, ns, nx, parabolic, N):  # pragma: no cover - compiled
    """:func:`_strip_fields` and the pressure scaled to the load as the numpy code did:
    ``p = shape (N / load)`` (Pa), ``load = sum(shape dx) dy`` with numpy's sum
    (:func:`~turnout_wear.contact.normal._numpy_sum.numpy_sum`). Returns ``(y, dy, half, x_trail, p)``."""
    y, dy, half, x_trail, shape, shape_dx = _strip_fields(a, b, ns, nx, parabolic)
    load = numpy_sum(shape_dx) * dy
    c = N / load
    p = np.empty_like(shape)
    for j in range(ns):
        for i in range(nx):
            p[j, i] = shape[j, i] * c
    return y, dy, half, x_trail, p


def _strip_patch(a: float, b: float, N: float, ns: int, nx: int, pressure: str, angle: float, model: str,
                 penetration: float, s0: float | None = None, y0: float | None = None,
                 rail_index: int = 0) -> ContactPatch:
    """:func:`elliptic_strip_patch`, and with the rail coordinates of a contact point at ``(s0, y0)``:
    ``s_rail = s0 + y``, ``y_rail = y0 + y cos(angle)`` (m), built once (no ``dataclasses.replace``)."""
    a = _check_positive("a", a)
    b = _check_positive("b", b)
    N = _check_positive("N", N)
    if ns < 1 or nx < 1:
        raise ValueError(f"ns and nx must be >= 1, got ns={ns}, nx={nx}")
    if pressure not in ("hertz", "parabolic"):
        raise ValueError(f"pressure must be 'hertz' or 'parabolic', got {pressure!r}")
    y, dy, half, x_trail, p = _strip_cells(a, b, int(ns), int(nx), pressure == "parabolic", N)
    rail = {} if s0 is None else {"s_rail": s0 + y, "y_rail": y0 + y * math.cos(angle), "rail_index": rail_index}
    return ContactPatch(N=N, y=y, dy=dy, x_lead=half, x_trail=x_trail, p=p, a=a, b=b, angle=angle, model=model,
                        penetration=penetration, **rail)


def elliptic_strip_patch(
    a: float, b: float, N: float, *, ns: int = 40, nx: int = 40, pressure: str = "hertz", angle: float = 0.0,
    model: str = "hertz", penetration: float = 0.0,
) -> ContactPatch:
    """Elliptic patch discretised strip-wise: ``ns`` strips across ``[-b, b]``, each strip spanning exactly
    its chord ``|x| <= a sqrt(1 - y^2/b^2)`` with ``nx`` cells (the semi-Hertz layout).

    The pressure (Hertz or parabolic, see :func:`elliptic_patch`) is evaluated at cell centres and scaled
    so that it integrates to ``N`` exactly. The cell fields are computed in compiled code
    (:func:`_strip_fields`), the same floats as the numpy expressions
    (``tests/unit/contact/test_normal_hertz_fast.py``).
    """
    return _strip_patch(a, b, N, ns, nx, pressure, angle, model, penetration)


def hertz_patch(
    A: float, B: float, N: float, E: float = E_STEEL, nu: float = NU_STEEL, *, ns: int = 44, nx: int = 44,
    layout: str = "grid", pressure: str = "hertz", angle: float = 0.0,
) -> ContactPatch:
    """Hertz solution discretised as a :class:`ContactPatch`.

    Parameters
    ----------
    A, B, N, E, nu
        As :func:`hertz`.
    ns, nx : int
        Strips across and cells per strip.
    layout : {"grid", "strips"}
        ``"grid"``: CONTACT's rectangular grid on 1.1 x the bounding box (:func:`elliptic_patch`);
        ``"strips"``: each strip spans its own chord (:func:`elliptic_strip_patch`).
    pressure : {"hertz", "parabolic"}
        Pressure shape (see :func:`elliptic_patch`).
    angle : float
        Contact angle stored on the patch (rad).
    """
    sol = hertz(A, B, N, E, nu)
    if layout == "grid":
        return elliptic_patch(sol.a, sol.b, N, ns=ns, nx=nx, pressure=pressure, angle=angle,
                              penetration=sol.approach)
    if layout == "strips":
        return elliptic_strip_patch(sol.a, sol.b, N, ns=ns, nx=nx, pressure=pressure, angle=angle,
                                    penetration=sol.approach)
    raise ValueError(f"layout must be 'grid' or 'strips', got {layout!r}")
