"""Semi-Hertz normal contact on real profiles: Kik-Piotrowski and a STRIPES-type model.

Both discretise the patch in strips across (lateral ``y`` in the contact tangent plane) with a
semi-elliptic pressure along the rolling direction in each strip::

    p(x, y_j) = C sqrt(a_j^2 - x^2),      |x| <= a_j

and close the problem by the elastic condition at the reference point (Piotrowski & Kik 2008, eq. 13):
the normal displacement of the two half-spaces at the point of largest interpenetration ``y0`` equals the
actual penetration ``delta0``::

    delta0 = 2 (1 - nu^2) / (pi E) * int int p / r dA,   r = sqrt(x^2 + (y - y0)^2)
    =>  N = pi E delta0 / (2 (1 - nu^2)) * int int sqrt(a^2 - x^2) dA / int int sqrt(a^2 - x^2) / r dA

Given the load ``N``, ``delta0`` is found by a fixed-point iteration on ``N ~ delta0^(3/2)`` (load
equilibrium). For a Hertzian geometry this condition is exact (it is satisfied by Hertz's pressure).

The models differ in how the contact region follows from the undeformed gap ``h(y)`` (relative to its
minimum) and the rolling-direction curvature ``A(y) = k_roll(y) / 2``:

* ``kik_piotrowski`` (Piotrowski & Kik 2008, *Veh. Syst. Dyn.* 46, 27-48): one virtual penetration
  ``delta = eps delta0`` for the whole patch, which is the interpenetration region at ``delta``.

  - ``epsilon=0.55`` (any number): the published method, ``a_j = sqrt((eps delta0 - h(y_j)) / A_j)``.
    On a quadratic gap ``A x^2 + B y^2`` its patch is the ellipse ``sqrt(eps delta0 / A)`` by
    ``sqrt(eps delta0 / B)``: the axis ratio is ``sqrt(B/A)`` instead of Hertz's, and the area is 7-11 %
    above Hertz's for ``B/A`` in [0.3, 5].
  - ``epsilon="hertz"`` (default; our Hertz-consistent variant, not a published formula): the factor is
    Hertz's lateral penetration factor ``eps_y`` (:func:`hertz_penetration_factors`) for the curvature
    sums at the reference point, ``A0 = A(y0)`` and an effective lateral curvature ``B0``, and the strip
    half-lengths are stretched by Hertz's ``eps_x / eps_y`` at that point::

        a_j^2 = eps_x / (eps_y A_j) * (eps_y delta0 - h(y_j))

    On a quadratic gap this is exactly Hertz's ellipse. ``B0`` is the geometry's lateral curvature sum
    at the contact point (``cp.B``, from the profile curvatures; the gap's ``h''(y0)/2`` where it is
    not finite), floored at ``1e-3 A0`` for a flat or conformal lateral gap. The sampled ``h''(y0)``
    itself is not used: at a corner of the gap it is meaningless at the scale of the patch (LMA wheel
    on the 30 mm switch-rail section, yw = 0 and 3 mm: the contact point sits on a slope discontinuity
    of the gap, whose sampled ``h''/2`` is 80 /m, 50 times ``cp.B``, in a patch 4-5 mm wide). One
    factor pair serves the whole patch (that is what distinguishes it from ``stripes``), so its cost is
    that of the original method.
* ``stripes`` (after Ayasse & Chollet 2005, *Veh. Syst. Dyn.* 43, 161-172, simplified): the virtual
  penetration factor is taken strip by strip from Hertz's solution for the *local* curvatures
  ``A_j`` and ``B_j = h''(y_j) / 2``: with ``eps_x = A a^2 / delta`` and ``eps_y = B b^2 / delta`` of that
  local Hertz ellipse, the strip is in contact where ``eps_y delta0 > h(y_j)`` and
  ``a_j = sqrt(eps_x / eps_y * (eps_y delta0 - h(y_j)) / A_j)``. On constant curvatures this is exactly
  Hertz's ellipse. Simplification: Ayasse & Chollet's own STRIPES corrects the penetration and computes
  the pressure per strip differently; this is a STRIPES-type model, not a reimplementation.

Simplifications of both: one patch per :class:`~turnout_wear.contact.patch.ContactPoint` (the connected
region around the point; other regions are separate contact points of the geometry search); equal
materials; the equivalent ellipse for the creep coefficients keeps the area and the length/width ratio
(Piotrowski & Kik 2008).
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from functools import lru_cache
from typing import ClassVar

import numba
import numpy as np

from turnout_wear.contact.normal.hertz import _check_material, _check_positive, hertz, hertz_approx
from turnout_wear.contact.patch import ContactPatch, ContactPoint
from turnout_wear.conventions import E_STEEL, NU_STEEL
from turnout_wear.errors import ConvergenceError

#: Virtual penetration factor of the original Kik-Piotrowski method (Piotrowski & Kik 2008).
KP_EPSILON = 0.55
#: Floor of the effective lateral curvature sum relative to ``A`` (flat or conformal gap), as in
#: :func:`_local_curvature`.
B_FLOOR = 1e-3

# Gauss-Legendre nodes for the 1/r integral, after x = a sin(theta), theta = pi/2 t^2 (weakens the log
# singularity at the reference point)
_GL_T, _GL_W = np.polynomial.legendre.leggauss(16)
_GL_T = 0.5 * (_GL_T + 1.0)
_GL_W = 0.5 * _GL_W
_THETA = 0.5 * math.pi * _GL_T**2
_DTHETA = math.pi * _GL_T * _GL_W  # d(theta) = pi t dt
_SIN = np.sin(_THETA)
_COS2 = np.cos(_THETA) ** 2


@numba.njit(cache=True)
def _strip_kernel(ys, gv, qa, i0, y0, ns, sin_t, cos2_t, dtheta):  # pragma: no cover - compiled
    """Strips of the connected region ``gv > 0`` around sample ``i0``: ``a_j^2 = qa(y_j) gv(y_j)``.

    Returns ``(y, dy, a, num, den)`` with ``num = int int sqrt(a^2 - x^2)`` and ``den`` the same over
    ``r = sqrt(x^2 + (y - y0)^2)`` (analytic in ``y`` over each strip, Gauss-Legendre in ``x = a sin(theta)``, ``theta = pi/2 t^2``).
    """
    n = ys.shape[0]
    y = np.zeros(ns)
    a = np.zeros(ns)
    if gv[i0] <= 0.0:
        return y, 0.0, a, 0.0, 0.0
    lo = i0
    while lo > 0 and gv[lo - 1] > 0.0:
        lo -= 1
    hi = i0
    while hi < n - 1 and gv[hi + 1] > 0.0:
        hi += 1
    ylo = ys[lo] if lo == 0 else ys[lo - 1] + (ys[lo] - ys[lo - 1]) * gv[lo - 1] / (gv[lo - 1] - gv[lo])
    yhi = ys[hi] if hi == n - 1 else ys[hi] + (ys[hi + 1] - ys[hi]) * gv[hi] / (gv[hi] - gv[hi + 1])
    dy = (yhi - ylo) / ns
    num = 0.0
    den = 0.0
    k = 0
    for j in range(ns):
        yj = ylo + (j + 0.5) * dy
        y[j] = yj
        while k < n - 2 and ys[k + 1] < yj:
            k += 1
        f = (yj - ys[k]) / (ys[k + 1] - ys[k])
        gj = gv[k] + f * (gv[k + 1] - gv[k])
        qj = qa[k] + f * (qa[k + 1] - qa[k])
        aj = np.sqrt(max(gj, 0.0) * qj)
        a[j] = aj
        num += 0.5 * np.pi * aj * aj * dy
        lo_y = yj - 0.5 * dy - y0
        hi_y = yj + 0.5 * dy - y0
        for m in range(sin_t.shape[0]):
            ax = max(aj * sin_t[m], 1e-300)
            den += 2.0 * aj * aj * cos2_t[m] * (np.arcsinh(hi_y / ax) - np.arcsinh(lo_y / ax)) * dtheta[m]
    return y, dy, a, num, den


@lru_cache(maxsize=1)
def _hertz_factor_table() -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """``eps_x = A a^2/delta`` and ``eps_y = B b^2/delta`` of Hertz's solution vs ``ln(B/A)``."""
    lr = np.linspace(-7.0, 7.0, 281)
    ex = np.empty_like(lr)
    ey = np.empty_like(lr)
    for i, v in enumerate(lr):
        A, B = 1.0, math.exp(v)
        h = hertz(A, B, 1.0)
        ex[i] = A * h.a**2 / h.approach
        ey[i] = B * h.b**2 / h.approach
    return lr, ex, ey


def hertz_penetration_factors(A: np.ndarray, B: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Hertz's ``eps_x = A a^2 / delta``, ``eps_y = B b^2 / delta`` for curvature sums ``A, B`` (arrays).

    They depend only on ``B/A``; ``eps_x = eps_y = 1/2`` for a circle (Johnson 1985, Sec. 4.2).
    """
    lr, ex, ey = _hertz_factor_table()
    r = np.clip(np.log(np.asarray(B) / np.asarray(A)), lr[0], lr[-1])
    return np.interp(r, lr, ex), np.interp(r, lr, ey)


def _hertz_factors_scalar(A: float, B: float) -> tuple[float, float]:
    """:func:`hertz_penetration_factors` for one pair of positive curvature sums (floats)."""
    lr, ex, ey = _hertz_factor_table()
    r = min(max(math.log(B / A), lr[0]), lr[-1])
    return float(np.interp(r, lr, ex)), float(np.interp(r, lr, ey))


@dataclass(frozen=True)
class _Gap:
    """Gap function of one contact point, relative to its minimum, with the rolling curvature sum."""

    y: np.ndarray
    h: np.ndarray
    A: np.ndarray
    y0: float
    i0: int


@numba.njit(cache=True)
def _gap_kernel(y, h, rr, use_rr, kR, k0, krail):  # pragma: no cover - compiled
    """:func:`_gap_of` on samples already in increasing ``y`` order, element by element the same
    operations. Returns ``(code, h - h[i0], A, i0)``: code 0, or 1 a NaN/inf sample, 2 ``y`` not strictly
    increasing (the caller sorts in numpy), 3 a rolling curvature sum ``A <= 0``."""
    n = y.shape[0]
    hr = np.empty(n)
    A = np.empty(n)
    for i in range(n):
        if not (np.isfinite(y[i]) and np.isfinite(h[i])):
            return 1, hr, A, 0
    for i in range(n - 1):
        if not y[i] < y[i + 1]:
            return 2, hr, A, 0
    if use_rr:
        for i in range(n):
            if not rr[i] > 0:
                use_rr = False
                break
    for i in range(n):
        kw = kR / rr[i] if use_rr else k0
        A[i] = 0.5 * (kw + krail)
        if not A[i] > 0:
            return 3, hr, A, 0
    i0 = 0
    for i in range(1, n):
        if h[i] < h[i0]:
            i0 = i
    for i in range(n):
        hr[i] = h[i] - h[i0]
    return 0, hr, A, i0


_GAP_ERRORS = {1: "contact point gap_y/gap_h contain NaN",
               3: "rolling-direction curvature sum must be positive across the patch"}


def _gap_of(cp: ContactPoint) -> _Gap:
    y = np.asarray(cp.gap_y, dtype=float)
    h = np.asarray(cp.gap_h, dtype=float)
    if y.size < 5 or y.shape != h.shape:
        raise ValueError("contact point needs gap_y and gap_h (same length, >= 5 samples) for a semi-Hertz model")
    k0 = cp.curv_wheel_roll
    rr = np.asarray(cp.roll_radius_y, dtype=float) if cp.roll_radius_y is not None else np.zeros(0)
    use_rr = rr.shape == y.shape and cp.rolling_radius > 0
    if y.ndim == 1:
        # the search's samples are increasing: one compiled pass (the numpy path below is the reference)
        code, hr, A, i0 = _gap_kernel(y, h, rr if use_rr else y, bool(use_rr), k0 * cp.rolling_radius if use_rr
                                      else 0.0, float(k0), float(cp.curv_rail_roll))
        if code == 0:
            return _Gap(y=y, h=hr, A=A, y0=float(y[i0]), i0=int(i0))
        if code != 2:
            raise ValueError(_GAP_ERRORS[code])
    if not (np.all(np.isfinite(y)) and np.all(np.isfinite(h))):
        raise ValueError("contact point gap_y/gap_h contain NaN")
    order = np.argsort(y)
    y, h = y[order], h[order]
    if use_rr and np.all(rr > 0):
        k_w = k0 * cp.rolling_radius / rr[order]
    else:
        k_w = np.full_like(y, k0)
    A = 0.5 * (k_w + cp.curv_rail_roll)
    if not np.all(A > 0):
        raise ValueError("rolling-direction curvature sum must be positive across the patch")
    i0 = int(np.argmin(h))
    return _Gap(y=y, h=h - h[i0], A=A, y0=float(y[i0]), i0=i0)


#: Relative load error accepted when the secant iteration ends without meeting its tolerance.
LOOSE_TOL = 1e-3


class _SemiHertzBase:
    """Shared strip construction and load equilibrium of the semi-Hertz models."""

    name = ""

    def _aux(self, gap: _Gap, cp: ContactPoint) -> tuple:
        """Virtual penetration factor ``eps`` (scalar or per gap sample) and ``q(y)`` of the model."""
        raise NotImplementedError

    def _fields(self, gap: _Gap, delta0: float, aux) -> tuple[np.ndarray, np.ndarray]:
        """Virtual interpenetration ``g(y) = eps delta0 - h(y)`` and ``q(y)``, with ``a(y)^2 = q g``."""
        eps, q = aux
        return eps * delta0 - gap.h, q

    def solve(self, cp: ContactPoint, N: float, E: float = E_STEEL, nu: float = NU_STEEL, *, ns: int = 40,
              nx: int = 40, tol: float = 1e-6, max_iter: int = 50) -> ContactPatch:
        """Contact patch carrying the normal load ``N`` (N) at the contact point ``cp``.

        Parameters
        ----------
        cp : ContactPoint
            Needs ``gap_y, gap_h`` (m) and the rolling curvatures; ``roll_radius_y`` optional.
        N : float
            Normal load (N), > 0.
        E, nu : float
            Material of both bodies (Pa, -).
        ns, nx : int
            Strips across and cells per strip of the output patch.
        tol : float
            Relative tolerance on the load equilibrium.

        Raises
        ------
        ValueError
            Bad load, material or gap data.
        ConvergenceError
            If the load equilibrium does not converge.
        """
        N = _check_positive("N", N)
        _check_material(E, nu)
        if ns < 1 or nx < 1:
            raise ValueError(f"ns and nx must be >= 1, got ns={ns}, nx={nx}")
        gap = _gap_of(cp)
        aux = self._aux(gap, cp)
        # start from Hertz's approach for the curvatures at the point (closed-form approximation); only
        # a start, so a missing or non-positive lateral curvature sum is replaced
        B0 = float(cp.B) if math.isfinite(cp.B) else float(gap.A[gap.i0])
        B0 = max(B0, 1e-6 * gap.A[gap.i0])
        delta0 = hertz_approx(gap.A[gap.i0], B0, N, E, nu).approach
        coef = math.pi * E / (2.0 * (1.0 - nu * nu))
        expo = 1.5  # N ~ delta0^expo; refined by the secant on (ln delta0, ln N)
        prev = None
        Nk = 0.0
        for _ in range(max_iter):
            gv, qa = self._fields(gap, delta0, aux)
            y, dy, a, num, den = _strip_kernel(gap.y, gv, qa, gap.i0, gap.y0, ns, _SIN, _COS2, _DTHETA)
            if dy <= 0.0:
                raise ValueError(f"{self.name}: no interpenetration region around the contact point")
            Nk = coef * delta0 * num / den if den > 0 else 0.0
            if Nk <= 0.0:
                delta0 *= 2.0
                continue
            if abs(Nk - N) <= tol * N:
                break
            if prev is not None and abs(math.log(delta0 / prev[0])) > 1e-12:
                e = math.log(Nk / prev[1]) / math.log(delta0 / prev[0])
                if 0.5 < e < 5.0:
                    expo = e
            prev = (delta0, Nk)
            delta0 *= (N / Nk) ** (1.0 / expo)
        else:
            # The carried load is piecewise smooth in delta0 (strips enter the patch one by one), so the
            # secant can hop around the root without meeting a tight tolerance; within 0.1 % the patch is
            # accepted (its pressures are those of delta0), beyond that it is an error.
            if not abs(Nk - N) <= LOOSE_TOL * N:
                raise ConvergenceError(f"{self.name}: load equilibrium did not converge (N={N}, last {Nk})")
        return self._patch(cp, gap, y, dy, a, N, nx, delta0)

    def _patch(self, cp, gap, y, dy, a, N, nx, delta0) -> ContactPatch:
        # elementwise in compiled code (the same operations as numpy's); the sums stay numpy's
        shape, shape_dx, two_a, amax, nwide, x_trail, s_rail, y_rail = _patch_fields(
            a, y, nx, float(cp.s_rail), float(cp.y_rail), math.cos(cp.angle))
        load = float(shape_dx.sum() * dy)
        p = shape * (N / load)
        area = float(two_a.sum() * dy)
        length = 2.0 * amax
        width = float(nwide) * dy
        a_eq = math.sqrt(area / math.pi) * math.sqrt(length / width)
        b_eq = math.sqrt(area / math.pi) * math.sqrt(width / length)
        # strip centres relative to the contact point (y = 0 in the tangent plane)
        return ContactPatch(
            N=N, y=y.copy(), dy=dy, x_lead=a.copy(), x_trail=x_trail, p=p, a=a_eq, b=b_eq, angle=cp.angle,
            s_rail=s_rail, y_rail=y_rail, rail_index=cp.rail_index, model=self.name, penetration=delta0,
        )


@numba.njit(cache=True)
def _patch_fields(a, y, nx, s0, y0, cos_angle):  # pragma: no cover - compiled
    """The cell fields of a semi-elliptic strip patch, element by element as numpy computes them:
    ``shape = sqrt(max(a^2 - x^2, 0))`` at the cell centres ``x = -a + 2 a (i + 1/2) / nx``,
    ``shape * dx`` with ``dx = 2 a / nx``, ``2 a``, ``max(a)`` (NaN if any), the strips with ``a > 0``,
    ``-a`` and the rail coordinates ``s0 + y``, ``y0 + y cos(angle)``."""
    ns = a.shape[0]
    ci = np.empty(nx)
    for i in range(nx):
        ci[i] = (i + 0.5) / nx
    shape = np.empty((ns, nx))
    shape_dx = np.empty((ns, nx))
    two_a = np.empty(ns)
    x_trail = np.empty(ns)
    s_rail = np.empty(ns)
    y_rail = np.empty(ns)
    amax = a[0]
    nwide = 0
    for j in range(ns):
        aj = a[j]
        two_a[j] = 2.0 * aj
        dxj = 2.0 * aj / nx
        for i in range(nx):
            x = -aj + 2.0 * aj * ci[i]
            v = aj * aj - x * x
            if not (v >= 0.0 or v != v):  # np.maximum(v, 0.0)
                v = 0.0
            sh = np.sqrt(v)
            shape[j, i] = sh
            shape_dx[j, i] = sh * dxj
        if aj != aj or amax != amax:  # a.max() propagates NaN
            amax = np.nan
        elif aj > amax:
            amax = aj
        if aj > 0:
            nwide += 1
        x_trail[j] = -aj
        s_rail[j] = s0 + y[j]
        y_rail[j] = y0 + y[j] * cos_angle
    return shape, shape_dx, two_a, amax, nwide, x_trail, s_rail, y_rail


@dataclass(frozen=True)
class KikPiotrowski(_SemiHertzBase):
    """Kik-Piotrowski semi-Hertz model (Piotrowski & Kik 2008); see the module docstring.

    Parameters
    ----------
    epsilon : float or "hertz"
        Virtual penetration factor. A number in (0, 1] is used as is for the whole patch (0.55 in the
        original publication; that patch is 7-11 % larger than Hertz's on constant curvatures).
        ``"hertz"`` (default) takes Hertz's factors for the curvature sums at the reference point, so
        that the patch is Hertz's ellipse on constant curvatures (our correction; see the module
        docstring).

    Raises
    ------
    ValueError
        If ``epsilon`` is neither a number in (0, 1] nor ``"hertz"``.
    """

    epsilon: float | str = "hertz"
    name: str = "kik_piotrowski"
    references: ClassVar[tuple[str, ...]] = (
        "Piotrowski J., Kik W. (2008) A simplified model of wheel/rail contact mechanics for non-Hertzian "
        "problems and its application in rail vehicle dynamic simulations. Veh. Syst. Dyn. 46(1-2), 27-48.",
    )

    def __post_init__(self):
        e = self.epsilon
        if isinstance(e, str):
            if e != "hertz":
                raise ValueError(f'epsilon must be a number in (0, 1] or "hertz", got {e!r}')
            return
        if isinstance(e, bool) or not isinstance(e, (int, float, np.integer, np.floating)):
            raise ValueError(f'epsilon must be a number in (0, 1] or "hertz", got {e!r}')
        if not (math.isfinite(float(e)) and 0.0 < float(e) <= 1.0):
            raise ValueError(f"epsilon must lie in (0, 1], got {e!r}")

    def _aux(self, gap, cp):
        if self.epsilon == "hertz":
            A0 = float(gap.A[gap.i0])
            B0 = float(cp.B)
            if not math.isfinite(B0):
                B0 = float(_local_curvature(gap)[gap.i0])
            ex, ey = _hertz_factors_scalar(A0, max(B0, B_FLOOR * A0))
            return ey, (ex / ey) / gap.A
        return self.epsilon, 1.0 / gap.A


def _local_curvature(gap: _Gap) -> np.ndarray:
    """``B(y) = h''(y) / 2`` from the sampled gap (central differences), floored at ``B_FLOOR A``."""
    d1 = np.gradient(gap.h, gap.y)
    B = 0.5 * np.gradient(d1, gap.y)
    return np.maximum(B, B_FLOOR * gap.A)


@dataclass(frozen=True)
class Stripes(_SemiHertzBase):
    """STRIPES-type semi-Hertz model with local Hertz penetration factors (see the module docstring)."""

    name: str = "stripes"
    references: ClassVar[tuple[str, ...]] = (
        "Ayasse J.B., Chollet H. (2005) Determination of the wheel rail contact patch in semi-Hertzian "
        "conditions. Veh. Syst. Dyn. 43(3), 161-172 (STRIPES; simplified here, not a reimplementation).",
    )

    def _aux(self, gap, cp):
        B = _local_curvature(gap)
        ex, ey = hertz_penetration_factors(gap.A, B)
        return ey, ex / (ey * gap.A)
