"""Semi-Hertz normal contact on real profiles: Kik-Piotrowski and a STRIPES-type model.

Both discretise the patch in strips across (lateral ``y`` in the contact tangent plane) with a
semi-elliptic pressure along the rolling direction in each strip::

    p(x, y_j) = C sqrt(a_j^2 - x^2),      |x| <= a_j

and close the problem by the elastic condition at the reference point (Piotrowski & Kik 2008, eq. 13):
the normal displacement of the two half-spaces at the point of largest interpenetration ``y0`` equals the
actual penetration ``delta0``::

    delta0 = u(y0),   u(y) = 2 (1 - nu^2) / (pi E) * int int p / r dA,   r = sqrt(x^2 + (y' - y)^2)
    =>  N = pi E delta0 / (2 (1 - nu^2)) * int int sqrt(a^2 - x^2) dA / int int sqrt(a^2 - x^2) / r dA

(``u``: Boussinesq, both bodies; Johnson 1985, eq. 3.20). For a Hertzian geometry this condition is
exact (it is satisfied by Hertz's pressure).

Virtual-penetration extent (``extent="virtual"``)
-------------------------------------------------
The contact region is the interpenetration region at a virtual penetration ``eps delta0`` of the
undeformed gap ``h(y)`` (relative to its minimum), with the rolling-direction curvature
``A(y) = k_roll(y) / 2``, and ``delta0`` follows from the load by a fixed-point iteration on
``N ~ delta0^(3/2)``:

* ``kik_piotrowski`` (Piotrowski & Kik 2008, *Veh. Syst. Dyn.* 46, 27-48): one virtual penetration
  ``delta = eps delta0`` for the whole patch, which is the interpenetration region at ``delta``.

  - ``epsilon=0.55`` (any number): the published method, ``a_j = sqrt((eps delta0 - h(y_j)) / A_j)``.
    On a quadratic gap ``A x^2 + B y^2`` its patch is the ellipse ``sqrt(eps delta0 / A)`` by
    ``sqrt(eps delta0 / B)``: the axis ratio is ``sqrt(B/A)`` instead of Hertz's, and the area is 7-11 %
    above Hertz's for ``B/A`` in [0.3, 5].
  - ``epsilon="hertz"`` (our Hertz-consistent variant, not a published formula): the factor is
    Hertz's lateral penetration factor ``eps_y`` (:func:`hertz_penetration_factors`) for the curvature
    sums at the reference point, ``A0 = A(y0)`` and an effective lateral curvature ``B0``, and the strip
    half-lengths are stretched by Hertz's ``eps_x / eps_y`` at that point::

        a_j^2 = q_j (eps_y delta0 - h(y_j)),     q_j = eps_x / (eps_y A_j)

    On a quadratic gap this is exactly Hertz's ellipse. ``B0`` is the geometry's lateral curvature sum
    at the contact point (``cp.B``, from the profile curvatures; the gap's ``h''(y0)/2`` where it is
    not finite), floored at ``1e-3 A0`` for a flat or conformal lateral gap. The sampled ``h''(y0)``
    itself is not used: at a corner of the gap it is meaningless at the scale of the patch (LMA wheel
    on the 30 mm switch-rail section, yw = 0 and 3 mm: the contact point sits on a slope discontinuity
    of the gap, whose sampled ``h''/2`` is 80 /m, 50 times ``cp.B``, in a patch 4-5 mm wide). One
    factor pair serves the whole patch (that is what distinguishes it from ``stripes``).
* ``stripes`` (after Ayasse & Chollet 2005, *Veh. Syst. Dyn.* 43, 161-172, simplified): the virtual
  penetration factor is taken strip by strip from Hertz's solution for the *local* curvatures
  ``A_j`` and ``B_j = h''(y_j) / 2``: with ``eps_x = A a^2 / delta`` and ``eps_y = B b^2 / delta`` of that
  local Hertz ellipse, the strip is in contact where ``eps_y delta0 > h(y_j)`` and
  ``a_j^2 = q_j (eps_y delta0 - h(y_j))``, ``q_j = eps_x / (eps_y A_j)``. On constant curvatures this is
  exactly Hertz's ellipse. Simplification: Ayasse & Chollet's own STRIPES corrects the penetration and
  computes the pressure per strip differently; this is a STRIPES-type model, not a reimplementation.

The virtual rule assumes that the surfaces are displaced by ``(1 - eps) delta0`` at the lateral edges of
the patch, which is exact for Hertz's ellipse. On a near-conformal gap (a plateau of ``h`` or a second
minimum within the approach) the displacement at an edge far from the pressure peak is smaller and the
region stops short: S1002 wheel on UIC60 (1:40), 10 kN, wheelset shift 0.5 mm, where ``h`` has a
10-11 um plateau 4-12 mm from its minimum: the region ends at 3.8 mm with ``eps_y delta0 = 9.3 um``,
where CONTACT (Kalker's exact theory) loads a 14 mm wide patch with an approach of 19.5 um.

Elastic extent (``extent="elastic"``, the default of both models; our rule)
---------------------------------------------------------------------------
The contact condition itself (Kalker 1990, the normal problem: the deformed gap ``h + u - delta0`` is
zero in the contact area and positive outside) decides how far the two lateral edges
``y_L < y0 < y_R`` of the patch reach, together with the virtual penetration: an edge stops where
neither of them still puts it in contact,

    R_e = min(F_e, h(y_e) - eps_y delta0) = 0,     F_e = h(y_e) + u(y_e) - delta0,     e = L, R,

with ``eps_y`` Hertz's lateral factor at the reference point (as ``epsilon="hertz"``, for both models).
Where the deformed gap still closes beyond the virtual-penetration region (a plateau of ``h``, a second
minimum: far from the pressure peak the displacement is smaller than ``(1 - eps_y) delta0``) the edge
moves out to ``F_e = 0``. Where the virtual region reaches farther than ``F_e = 0`` the edge stays at
the virtual penetration: at a corner of the gap (the LMA wheel on the 2 mm rounding of the switch rail's
top edge) the exact pressure peaks at the edge, the strips' semi-elliptic lateral distribution does not,
and ``F_e = 0`` alone would end the patch too early (paper's case yw = 0, 62.64 kN: 21.1 mm^2 against
30.7 with the virtual edge and 32.5 by Kalker's exact theory, ``kalker_exact``).

The shape between the edges is the virtual interpenetration under the "taut string" over the gap,

    a_j^2 = q_j (L(y_j) - h(y_j)),     L = min(least concave majorant of h on [y_L, y_R], delta0),

with the model's ``q_j`` (above). ``L`` passes through ``h(y_L)`` and ``h(y_R)`` (so ``a = 0`` at the
edges); it is the chord between them wherever ``h`` lies below the chord (a convex gap: Hertz's), and it
bridges with straight segments over every part of ``h`` that rises above the chord (a plateau higher
than the other edge's gap), which the chord would leave out of the patch; it is capped at the approach,
since no point whose rigid gap exceeds the approach can touch (``u >= 0``; the cap is the approach of the
previous evaluation). The load fixes ``C = N / int int sqrt(a_j^2 - x^2) dA`` and the elastic condition
at ``y0`` the approach ``delta0 = u(y0)``, so that the two edges are the only
unknowns (:func:`_elastic_edges`; Broyden's method on ``R_L, R_R``). The virtual penetration of each
edge, ``h(y_e) = delta0 - u(y_e)``, thus follows from the displacement the patch's own pressure produces
there instead of Hertz's factor, wherever that reaches farther. On a quadratic gap ``A x^2 + B y^2`` the
chord is ``B b'^2``, the patch for edges at ``+-b'`` is the ellipse of Hertz's axis ratio, and both
conditions hold at Hertz's ``b`` (Hertz's pressure satisfies the contact condition everywhere): the
Hertz limit is kept (area within 0.12 %, semi-axes 0.07 % with 40 strips). Beyond an edge every point is
farther from every part of the patch than the edge, so ``u`` is smaller there than ``u(y_e) = delta0 -
h(y_e)``: a point lower than ``h(y_e)`` (a further dip of the gap) is certainly left interpenetrating,
and one lower than ``delta0`` (a plateau) may be. Those points are checked with the converged pressure
(:func:`_beyond_edge`); where some interpenetrate by more than :data:`MERGE_TOL` of the approach, the
edge is moved to the outer end of the first such run and the edges are solved again (at most
:data:`MAX_MERGES` times per edge; a merge whose iteration does not converge, or comes back to its
starting edge, is dropped). A plateau within the approach and two minima of the gap closer than the
approach thus give one patch. An edge that reaches the end of the gap function (the basin of the contact
point, at most +-20 mm) still interpenetrating stays there. Simplifications: the contact condition is
imposed at the two edges on the line ``x = 0`` only (inside the patch ``h + u = delta0`` holds at
``y0``; the strip lengths follow the rule above); one interval in ``y`` per patch (where ``h`` exceeds
the approach inside it, as over a ridge between two dips, the strips have zero length); a dip beyond a
ridge higher than the approach that the model cannot take into a converged patch stays out of it (a
separate contact island; the geometry search makes a separate contact point of it where the ridge rises
more than its prominence, 5 um). Related published refinements of the KP method for conformal contact
(Piotrowski, Bruni, Liu & Di Gialleonardo 2019; Sichani, Enblom & Berg 2014, ANALYN; the KPEC variant of
CONTACT's documentation) could not be read here: nothing in this rule is taken from or attributed to
them. ``docs/decisions/semi-hertz-smooth-gap.md`` has the measurements.

Simplifications of both models: one patch per :class:`~turnout_wear.contact.patch.ContactPoint` (other
basins of the gap are separate contact points of the geometry search); equal materials; the equivalent
ellipse for the creep coefficients keeps the area and the length/width ratio (Piotrowski & Kik 2008).
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from functools import lru_cache
from typing import ClassVar, NamedTuple

import numba
import numpy as np

from turnout_wear.contact.normal._numpy_sum import numpy_sum
from turnout_wear.contact.normal.base import NORMAL_MODELS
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
# the same with 6 nodes, for displacements at points outside the patch (no singularity; 1e-4 relative
# against the 16 nodes just beyond a Hertzian edge), where only their sign against the gap matters
_GL6_T, _GL6_W = np.polynomial.legendre.leggauss(6)
_GL6_T = 0.5 * (_GL6_T + 1.0)
_GL6_W = 0.5 * _GL6_W
_SIN6 = np.sin(0.5 * math.pi * _GL6_T**2)
_COS26 = np.cos(0.5 * math.pi * _GL6_T**2) ** 2
_DTHETA6 = math.pi * _GL6_T * _GL6_W


@numba.njit(cache=True)
def _strips_capped(ys, gv, qa, h, A, dcap, ylo, yhi, ns):  # pragma: no cover - compiled
    """``ns`` uniform strips on ``[ylo, yhi]`` with ``a_j^2 = min(qa gv, (dcap - h) / A)`` at every strip
    centre (all four interpolated linearly in the samples ``ys``; zero where ``gv <= 0``): no strip
    reaches beyond the rigid overlap region at the approach ``dcap`` (``dcap = inf``: no cap, the
    virtual-penetration strips ``a_j^2 = qa gv``).

    Returns ``(y, dy, a, num)``: strip centres, width, half-lengths and ``num = int int sqrt(a^2 - x^2)
    dA = sum pi a_j^2 / 2 dy``.
    """
    n = ys.shape[0]
    y = np.zeros(ns)
    a = np.zeros(ns)
    dy = (yhi - ylo) / ns
    num = 0.0
    k = 0
    for j in range(ns):
        yj = ylo + (j + 0.5) * dy
        y[j] = yj
        while k < n - 2 and ys[k + 1] < yj:
            k += 1
        f = (yj - ys[k]) / (ys[k + 1] - ys[k])
        gj = gv[k] + f * (gv[k + 1] - gv[k])
        qj = qa[k] + f * (qa[k + 1] - qa[k])
        hj = h[k] + f * (h[k + 1] - h[k])
        aj_ = A[k] + f * (A[k + 1] - A[k])
        a2 = min(max(gj, 0.0) * qj, max(dcap - hj, 0.0) / aj_)
        aj = np.sqrt(a2)
        a[j] = aj
        num += 0.5 * np.pi * aj * aj * dy
    return y, dy, a, num


@numba.njit(cache=True, inline="always")
def _log_ratio_ends(lo_y, hi_y):  # pragma: no cover - compiled
    """``(p, q, across)`` of a strip from ``lo_y`` to ``hi_y`` (m) relative to the evaluation point:
    ``asinh(hi / ax) - asinh(lo / ax)`` is taken as the logarithm of one ratio (one log instead of two
    asinh), ``log((p + sqrt(p^2 + ax^2)) / (q + sqrt(q^2 + ax^2)))`` beside the strip and
    ``log((p + ...) (q + ...) / ax^2)`` across it, arranged so that no two nearly equal numbers are
    subtracted."""
    if lo_y >= 0.0:
        return hi_y, lo_y, False
    if hi_y <= 0.0:
        return -lo_y, -hi_y, False
    return hi_y, -lo_y, True


@numba.njit(cache=True, error_model="numpy")
def _den_at(y, dy, a, yev, sin_t, cos2_t, dtheta):  # pragma: no cover - compiled
    """``int int sqrt(a^2 - x^2) / r dA`` over the strips, ``r`` the distance to ``(x, y) = (0, yev[e])``.

    Analytic in ``y`` over each strip (``int dy / sqrt(x^2 + y^2) = asinh(y / |x|)``, the difference of
    the two ``asinh`` taken as one logarithm), Gauss-Legendre in
    ``x = a sin(theta)``, ``theta = pi/2 t^2`` (weakens the logarithmic singularity where ``yev`` lies in
    the patch). Times ``C 2 (1 - nu^2) / (pi E)`` it is the normal displacement of both half-spaces
    under ``p = C sqrt(a_j^2 - x^2)`` at that point (Boussinesq; Johnson 1985, eq. 3.20).

    Parameters
    ----------
    y : ndarray, shape (ns,)
        Strip centres (m).
    dy : float
        Strip width (m).
    a : ndarray, shape (ns,)
        Strip half-lengths (m); strips with ``a <= 0`` carry nothing.
    yev : ndarray, shape (ne,)
        Lateral positions of the evaluation points on ``x = 0`` (m).
    sin_t, cos2_t, dtheta : ndarray, shape (nm,)
        ``sin(theta)``, ``cos(theta)^2`` and the weights ``d theta`` of the quadrature nodes.

    Returns
    -------
    ndarray, shape (ne,)
        The integral at every evaluation point (m^2).

    Notes
    -----
    The floats are those of the plain triple loop (``tests/unit/contact/test_semi_hertz_den_at.py``
    checks it bit for bit): every value is the same IEEE operation on the same operands and the sums
    run in the same order. Only the loops are arranged for speed: ``(a_j sin theta_m)^2`` is taken once
    per strip and node (it does not depend on the evaluation point), and the arguments of the logarithms
    of one strip are formed in a loop of their own, which LLVM vectorises (``sqrt``, ``/`` are correctly
    rounded in SIMD as in scalar code). ``error_model="numpy"`` drops the zero-division check that would
    keep that loop scalar: no divisor here can be zero (``ax^2 >= 1e-300`` and ``q + sqrt(q^2 + ax^2) >
    0`` for ``q >= 0``), so no input that the checked code accepted behaves differently.
    """
    ne = yev.shape[0]
    ns = y.shape[0]
    nm = sin_t.shape[0]
    den = np.zeros(ne)
    # ax^2 = max(a_j sin(theta_m), 1e-150)^2 for strip j at [j * nm, (j + 1) * nm)
    ax2 = np.empty(ns * nm)
    for j in range(ns):
        aj = a[j]
        for m in range(nm):
            ax = max(aj * sin_t[m], 1e-150)
            ax2[j * nm + m] = ax * ax
    w = np.empty(nm)  # arguments of the logarithms of one strip
    for e in range(ne):
        s = 0.0
        for j in range(ns):
            aj = a[j]
            if aj <= 0.0:
                continue
            lo_y = y[j] - 0.5 * dy - yev[e]
            hi_y = y[j] + 0.5 * dy - yev[e]
            p, q, across = _log_ratio_ends(lo_y, hi_y)
            p2 = p * p
            q2 = q * q
            r = ax2[j * nm:(j + 1) * nm]
            if across:
                for m in range(nm):
                    w[m] = (p + math.sqrt(p2 + r[m])) * (q + math.sqrt(q2 + r[m])) / r[m]
            else:
                for m in range(nm):
                    w[m] = (p + math.sqrt(p2 + r[m])) / (q + math.sqrt(q2 + r[m]))
            acc = 0.0
            for m in range(nm):
                acc += cos2_t[m] * math.log(w[m]) * dtheta[m]
            s += 2.0 * aj * aj * acc
        den[e] = s
    return den


@numba.njit(cache=True, error_model="numpy")
def _den_at_many(y, dy, a, yev, sin_t, cos2_t, dtheta):  # pragma: no cover - compiled
    """:func:`_den_at` with the loops arranged for many evaluation points and few quadrature nodes (the
    displacements beyond an edge, :func:`_beyond_edge`: a dozen points, 6 nodes).

    The same floats bit for bit (the same operations on the same operands, every sum in the same
    order: per point over the nodes of a strip, then over the strips); the innermost loops run over
    the evaluation points, so that the arguments of the logarithms are formed in vectorised loops of
    ``ne`` instead of ``nm`` (6) iterations. Parameters and returns as :func:`_den_at`.
    """
    ne = yev.shape[0]
    ns = y.shape[0]
    nm = sin_t.shape[0]
    den = np.zeros(ne)
    # per evaluation point, for the current strip: the two distances of the log ratio, their squares,
    # whether the point lies across the strip, the sum over the nodes
    P = np.empty(ne)
    Q = np.empty(ne)
    P2 = np.empty(ne)
    Q2 = np.empty(ne)
    across = np.empty(ne, dtype=np.bool_)
    acc = np.empty(ne)
    w = np.empty(ne)
    for j in range(ns):
        aj = a[j]
        if aj <= 0.0:
            continue
        for e in range(ne):
            lo_y = y[j] - 0.5 * dy - yev[e]
            hi_y = y[j] + 0.5 * dy - yev[e]
            p, q, x = _log_ratio_ends(lo_y, hi_y)
            P[e] = p
            Q[e] = q
            P2[e] = p * p
            Q2[e] = q * q
            across[e] = x
            acc[e] = 0.0
        for m in range(nm):
            ax = max(aj * sin_t[m], 1e-150)
            ax2 = ax * ax
            for e in range(ne):
                n1 = P[e] + math.sqrt(P2[e] + ax2)
                n2 = Q[e] + math.sqrt(Q2[e] + ax2)
                w[e] = n1 * n2 / ax2 if across[e] else n1 / n2
            c2 = cos2_t[m]
            dt = dtheta[m]
            for e in range(ne):
                acc[e] += c2 * math.log(w[e]) * dt
        for e in range(ne):
            den[e] += 2.0 * aj * aj * acc[e]
    return den


@numba.njit(cache=True)
def _strip_region(ys, gv, qa, i0, ns):  # pragma: no cover - compiled
    """Strips of the connected region ``gv > 0`` around sample ``i0``: ``a_j^2 = qa(y_j) gv(y_j)``.

    Returns ``(y, dy, a, num)`` as :func:`_strips_capped` (``dy = 0``: no region, ``gv[i0] <= 0``).
    """
    n = ys.shape[0]
    if gv[i0] <= 0.0:
        return np.zeros(ns), 0.0, np.zeros(ns), 0.0
    lo = i0
    while lo > 0 and gv[lo - 1] > 0.0:
        lo -= 1
    hi = i0
    while hi < n - 1 and gv[hi + 1] > 0.0:
        hi += 1
    ylo = ys[lo] if lo == 0 else ys[lo - 1] + (ys[lo] - ys[lo - 1]) * gv[lo - 1] / (gv[lo - 1] - gv[lo])
    yhi = ys[hi] if hi == n - 1 else ys[hi] + (ys[hi + 1] - ys[hi]) * gv[hi] / (gv[hi] - gv[hi + 1])
    # uncapped: (inf - h) / 1 leaves qa gv as the minimum
    return _strips_capped(ys, gv, qa, gv, np.ones(n), np.inf, ylo, yhi, ns)


@numba.njit(cache=True)
def _strip_kernel(ys, gv, qa, i0, y0, ns, sin_t, cos2_t, dtheta):  # pragma: no cover - compiled
    """:func:`_strip_region` and ``den``, ``int int sqrt(a^2 - x^2) / r dA`` with
    ``r = sqrt(x^2 + (y - y0)^2)`` (:func:`_den_at`; 0 without a region).

    Returns ``(y, dy, a, num, den)``.
    """
    y, dy, a, num = _strip_region(ys, gv, qa, i0, ns)
    if gv[i0] <= 0.0:
        return y, dy, a, num, 0.0
    yev = np.empty(1)
    yev[0] = y0
    den = _den_at(y, dy, a, yev, sin_t, cos2_t, dtheta)
    return y, dy, a, num, den[0]


@numba.njit(cache=True)
def _lin_at(xs, v, x):  # pragma: no cover - compiled
    """Linear interpolation of ``v(xs)`` (``xs`` increasing) at the scalar ``x``, clamped at the ends."""
    n = xs.shape[0]
    if x <= xs[0]:
        return v[0]
    if x >= xs[n - 1]:
        return v[n - 1]
    lo, hi = 0, n - 1
    while hi - lo > 1:
        mid = (lo + hi) // 2
        if xs[mid] <= x:
            lo = mid
        else:
            hi = mid
    return v[lo] + (v[hi] - v[lo]) * (x - xs[lo]) / (xs[hi] - xs[lo])


@numba.njit(cache=True)
def _upper_hull(ys, h, yl, yr, hl, hr):  # pragma: no cover - compiled
    """Least concave majorant ``L(y)`` of ``h`` on ``[yl, yr]`` (through ``(yl, hl)`` and ``(yr, hr)``) at
    every sample ``ys`` (its end segments extended beyond the interval).

    The "taut string" over ``h``: the chord between the edges wherever ``h`` lies below it (a convex gap,
    e.g. a parabola), bridging over every part of ``h`` that rises above the chord with straight
    segments. Andrew's monotone chain on the samples strictly inside the interval.
    """
    n = ys.shape[0]
    hx = np.empty(n + 2)
    hz = np.empty(n + 2)
    m = 0
    for k in range(-1, n + 1):
        if k == -1:
            px, pz = yl, hl
        elif k == n:
            px, pz = yr, hr
        else:
            px, pz = ys[k], h[k]
            if px <= yl or px >= yr:
                continue
        while m >= 2:
            cross = (hx[m - 1] - hx[m - 2]) * (pz - hz[m - 2]) - (hz[m - 1] - hz[m - 2]) * (px - hx[m - 2])
            if cross < 0.0:
                break
            m -= 1
        hx[m] = px
        hz[m] = pz
        m += 1
    out = np.empty(n)
    s = 0
    for i in range(n):
        x = ys[i]
        while s < m - 2 and x > hx[s + 1]:
            s += 1
        out[i] = hz[s] + (hz[s + 1] - hz[s]) * (x - hx[s]) / (hx[s + 1] - hx[s])
    return out


@numba.njit(cache=True)
def _edge_residuals(ys, h, q, A, eps, y0, yl, yr, dcap, N, kel, ns, sin_t, cos2_t,
                    dtheta):  # pragma: no cover - compiled
    """Patch for the edges ``yl < y0 < yr`` (m) and its edge residuals (elastic extent).

    Virtual interpenetration ``g(y) = min(L(y), dcap) - h(y)``, ``L`` the least concave majorant of ``h``
    between the edges (:func:`_upper_hull`; zero at both edges), capped at the approach ``dcap`` (no
    contact where the rigid gap exceeds the approach, ``u >= 0``), ``a_j^2 = q_j g_j`` but at most
    ``(dcap - h_j) / A_j`` (a strip lies in the rigid overlap region at the approach: the elastic
    displacements are compressive); pressure scale
    ``C = N / num`` (load), approach ``delta0 = kel C den(y0)`` (elastic condition at the reference
    point), edge residuals ``R_e = min(F_e, h(y_e) - eps(y_e) delta0)`` with the deformed gap
    ``F_e = h(y_e) + kel C den(y_e) - delta0``: an edge stops where neither the contact condition nor
    the model's virtual penetration ``eps delta0`` (per sample) still puts it in contact. Returns
    ``(y, dy, a, num, delta0, R_l, R_r)``.
    """
    hl = _lin_at(ys, h, yl)
    hr = _lin_at(ys, h, yr)
    gv = np.minimum(_upper_hull(ys, h, yl, yr, hl, hr), dcap) - h
    y, dy, a, num = _strips_capped(ys, gv, q, h, A, dcap, yl, yr, ns)
    if not num > 0.0:
        return y, dy, a, num, 0.0, np.nan, np.nan
    yev = np.empty(3)
    yev[0] = y0
    yev[1] = yl
    yev[2] = yr
    den = _den_at(y, dy, a, yev, sin_t, cos2_t, dtheta)
    c = kel * N / num
    d0 = c * den[0]
    rl = min(hl + c * den[1] - d0, hl - _lin_at(ys, eps, yl) * d0)
    rr = min(hr + c * den[2] - d0, hr - _lin_at(ys, eps, yr) * d0)
    return y, dy, a, num, d0, rl, rr


#: Largest number of samples beyond an edge at which :func:`_beyond_edge` evaluates the displacement.
BEYOND_SAMPLES = 12


@numba.njit(cache=True)
def _beyond_edge(ys, h, y0, side, w, wmax, y, dy, a, c, d0, tol, sin_t, cos2_t, dtheta):  # pragma: no cover
    """Outward distance (m) from ``y0`` of the outer end of the first run of samples beyond edge ``side``
    (0 left, 1 right) that the patch's deformation leaves interpenetrating (``h + u < delta0``), or -1.

    Only samples with ``h < delta0`` can interpenetrate (``u >= 0``); those less than three samples from
    the edge are not checked. Beyond the edge every point is
    farther from every part of the patch than the edge is, so ``u < u(y_e) = delta0 - h(y_e)`` there: a
    sample lower than the edge's gap certainly interpenetrates, one between ``h(y_e)`` and ``delta0``
    may. The displacement ``u = c den`` is evaluated at those samples (at most :data:`BEYOND_SAMPLES`,
    evenly spread over them, and at every local minimum of ``h`` among them).
    """
    if w >= wmax:
        return -1.0
    n = ys.shape[0]
    sgn = -1.0 if side == 0 else 1.0
    ye = y0 + sgn * w
    # from three samples beyond the edge: next to a converged edge the deformed gap is within the
    # discretisation error of the displacement of zero, whatever lies beyond
    gap0 = 3.0 * (ys[1] - ys[0])
    idx = np.empty(n, dtype=np.int64)
    nb = 0
    for k in range(n):
        i = n - 1 - k if side == 0 else k
        if sgn * (ys[i] - ye) > gap0 and h[i] < d0 * (1.0 - tol):
            idx[nb] = i
            nb += 1
    if nb == 0:
        return -1.0
    keep = np.zeros(nb, dtype=np.bool_)
    stride = max(1, (nb + BEYOND_SAMPLES - 1) // BEYOND_SAMPLES)
    for k in range(nb):
        i = idx[k]
        local_min = (i == 0 or h[i] <= h[i - 1]) and (i == n - 1 or h[i] <= h[i + 1])
        keep[k] = local_min or k % stride == 0 or k == nb - 1
    yc = np.empty(nb)
    hc = np.empty(nb)
    nc = 0
    for k in range(nb):
        if keep[k]:
            yc[nc] = ys[idx[k]]
            hc[nc] = h[idx[k]]
            nc += 1
    u = _den_at_many(y, dy, a, yc[:nc].copy(), sin_t, cos2_t, dtheta)
    # the outermost candidate of the first run of interpenetrating ones: a plateau or a dip in contact
    # is taken whole (an edge inside it, on a flat gap, could not see the contact beyond)
    found = -1
    for k in range(nc):
        if hc[k] + c * u[k] - d0 < -tol * d0:
            found = k
        elif found >= 0:
            break
    if found < 0:
        return -1.0
    return min(sgn * (yc[found] - y0), wmax)


@numba.njit(cache=True)
def _elastic_edges(ys, h, q, A, eps, y0, wl, wr, d_start, N, kel, ns, sin_t, cos2_t, dtheta, max_iter, tol,
                   loose, max_merges, merge_tol, sin_f, cos2_f, dtheta_f):  # pragma: no cover - compiled
    """Edges of the elastic patch extent: zero the residuals ``R_e`` of :func:`_edge_residuals`.

    Unknowns: the outward distances ``w_l, w_r`` (m) of the edges from ``y0``, started at the given
    values; ``A`` the rolling curvature sum and ``eps`` the virtual penetration factor per sample; the cap
    of :func:`_edge_residuals` is ``1 - tol`` times the approach of the previous evaluation (``d_start``
    at the first).
    Broyden's method, its Jacobian started from the Hertzian slopes ``dR_e/dw_e = h'(y_e) + h(y_e) / w_e``
    (exact at the root for a parabola, ``3 B w``); every step kept in the direction the sign of its
    residual demands (outward for ``R_e < 0``), at most doubling or halving ``w_e``. An edge that reaches
    the end of the gap function with ``R_e < 0`` stays there. Once both residuals are within ``tol
    delta0``, :func:`_beyond_edge` (threshold ``merge_tol``, quadrature ``sin_f, cos2_f, dtheta_f``) may
    move an edge over a ridge (at most ``max_merges`` times per edge) and the iteration continues, with
    ``max_iter`` evaluations for each such stage; if a stage after a merge does not converge, the last
    converged patch is returned (a dip beyond a ridge higher than the approach, a separate contact island,
    then stays out of the patch).

    Returns ``(status, y, dy, a, delta0, err)``: status 0 converged, 1 the best iterate within
    ``loose delta0``, 2 not converged, 3 no strip of positive length; ``err`` the largest residual (m).
    """
    n = ys.shape[0]
    wmin = 0.5 * (ys[1] - ys[0])
    # a minimum on the last sample of a gap function cut at a rail component's end: the edge may lie
    # half a sample beyond it (the gap is held constant there), never on the minimum itself
    wmax_l = max(y0 - ys[0], wmin)
    wmax_r = max(ys[n - 1] - y0, wmin)
    # slope of the gap (one-sided at the ends, central inside)
    dh = np.empty(n)
    dh[0] = (h[1] - h[0]) / (ys[1] - ys[0])
    dh[n - 1] = (h[n - 1] - h[n - 2]) / (ys[n - 1] - ys[n - 2])
    for i in range(1, n - 1):
        dh[i] = (h[i + 1] - h[i - 1]) / (ys[i + 1] - ys[i - 1])
    wl = min(max(wl, wmin), wmax_l)
    wr = min(max(wr, wmin), wmax_r)
    ml = 0
    mr = 0
    have_j = False
    have_prev = False
    j00 = j01 = j10 = j11 = 0.0
    pw0 = pw1 = pr0 = pr1 = 0.0
    best_err = np.inf
    best_y = np.zeros(ns)
    best_a = np.zeros(ns)
    best_dy = 0.0
    best_d0 = 0.0
    dcap = d_start
    have_conv = False
    conv_y = np.zeros(ns)
    conv_a = np.zeros(ns)
    conv_dy = 0.0
    conv_d0 = 0.0
    conv_err = 0.0
    conv_wl = 0.0
    conv_wr = 0.0
    stage = 0
    for _ in range(max_iter * (1 + 2 * max_merges)):
        stage += 1
        if stage > max_iter:
            if have_conv:
                return 0, conv_y, conv_dy, conv_a, conv_d0, conv_err
            break
        # the cap a little below the previous approach: within the convergence test on the approach it
        # is then below the returned one, so that every strip lies in the overlap region at the latter
        y, dy, a, num, d0, fl, fr = _edge_residuals(ys, h, q, A, eps, y0, y0 - wl, y0 + wr, dcap * (1.0 - tol),
                                                    N, kel, ns, sin_t, cos2_t, dtheta)
        if not num > 0.0:
            return 3, y, dy, a, 0.0, np.inf
        d_change = abs(d0 - dcap)
        dcap = d0
        fix_l = fl < 0.0 and wl >= wmax_l
        fix_r = fr < 0.0 and wr >= wmax_r
        rl = 0.0 if fix_l else fl
        rr = 0.0 if fix_r else fr
        err = max(abs(rl), abs(rr))
        if err < best_err:
            best_err = err
            best_y[:] = y
            best_a[:] = a
            best_dy = dy
            best_d0 = d0
        if err <= tol * d0 and d_change <= tol * d0:
            # a merge whose stage came back to the edge it started from is not tried again there
            if have_conv and abs(wl - conv_wl) < 2.0 * wmin:
                ml = max_merges
            if have_conv and abs(wr - conv_wr) < 2.0 * wmin:
                mr = max_merges
            moved = False
            c = kel * N / num
            wl_now = wl
            wr_now = wr
            if ml < max_merges:
                wm = _beyond_edge(ys, h, y0, 0, wl, wmax_l, y, dy, a, c, d0, merge_tol, sin_f, cos2_f,
                                  dtheta_f)
                if wm > 0.0:
                    wl = wm
                    ml += 1
                    moved = True
            if mr < max_merges:
                wm = _beyond_edge(ys, h, y0, 1, wr, wmax_r, y, dy, a, c, d0, merge_tol, sin_f, cos2_f,
                                  dtheta_f)
                if wm > 0.0:
                    wr = wm
                    mr += 1
                    moved = True
            if not moved:
                return 0, y, dy, a, d0, err
            conv_wl = wl_now
            conv_wr = wr_now
            have_conv = True
            conv_y[:] = y
            conv_a[:] = a
            conv_dy = dy
            conv_d0 = d0
            conv_err = err
            have_j = False
            have_prev = False
            best_err = np.inf
            stage = 0
            continue
        # Hertzian slope estimates (outward derivative of h plus h / w)
        est_l = max(-_lin_at(ys, dh, y0 - wl) + _lin_at(ys, h, y0 - wl) / wl, 1e-3 * d0 / wl)
        est_r = max(_lin_at(ys, dh, y0 + wr) + _lin_at(ys, h, y0 + wr) / wr, 1e-3 * d0 / wr)
        if not have_j:
            j00, j01, j10, j11 = est_l, 0.0, 0.0, est_r
            have_j = True
        elif have_prev:
            d0w = wl - pw0
            d1w = wr - pw1
            nn = d0w * d0w + d1w * d1w
            if nn > 0.0:
                e0 = (rl - pr0) - (j00 * d0w + j01 * d1w)
                e1 = (rr - pr1) - (j10 * d0w + j11 * d1w)
                j00 += e0 * d0w / nn
                j01 += e0 * d1w / nn
                j10 += e1 * d0w / nn
                j11 += e1 * d1w / nn
        pw0, pw1, pr0, pr1 = wl, wr, rl, rr
        have_prev = True
        sl = 0.0
        sr = 0.0
        if not fix_l and not fix_r:
            det = j00 * j11 - j01 * j10
            if det != 0.0:
                sl = -(j11 * rl - j01 * rr) / det
                sr = -(j00 * rr - j10 * rl) / det
            else:
                sl = np.nan
                sr = np.nan
        elif not fix_l:
            sl = -rl / j00 if j00 != 0.0 else np.nan
        elif not fix_r:
            sr = -rr / j11 if j11 != 0.0 else np.nan
        if not fix_l:
            # the sign of the residual fixes the direction (outward while still interpenetrating)
            if not (np.isfinite(sl) and sl * rl < 0.0):
                sl = -rl / est_l
            sl = min(max(sl, -0.5 * wl), wl)
            wl = min(max(wl + sl, wmin), wmax_l)
        if not fix_r:
            if not (np.isfinite(sr) and sr * rr < 0.0):
                sr = -rr / est_r
            sr = min(max(sr, -0.5 * wr), wr)
            wr = min(max(wr + sr, wmin), wmax_r)
    # the residuals are piecewise smooth in the edge positions (strips resampled on the gap grid):
    # the best iterate is accepted within the loose tolerance
    status = 1 if best_err <= loose * best_d0 else 2
    return status, best_y, best_dy, best_a, best_d0, best_err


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


class _Gap(NamedTuple):
    """Gap function of one contact point, relative to its minimum, with the rolling curvature sum
    (``y, h`` in m, ``A`` in 1/m, ``i0`` the index of the minimum at ``y0``). A named tuple, not a
    frozen dataclass: it is built once per solve, and a frozen dataclass's ``__init__`` costs a few
    microseconds (``bench_fsh.py``)."""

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
#: Tolerance of the edge condition of the elastic patch extent, relative to the approach: the
#: deformed gap at each lateral edge is zero within ``EDGE_TOL delta0`` (0.02 um at 20 um; the edge
#: then lies within about ``EDGE_TOL b / 1.5`` of its root on a Hertzian gap).
EDGE_TOL = 1e-3
#: Edge residual accepted (relative to the approach) when the edge iteration ends without meeting
#: :data:`EDGE_TOL` (the residuals are piecewise smooth in the edge positions).
LOOSE_EDGE_TOL = 1e-2
#: Largest number of merges per edge (a patch reaching over a ridge of the gap to a further dip).
MAX_MERGES = 3
#: Interpenetration beyond an edge (relative to the approach) that makes the patch reach over it: well
#: above the discretisation error of the displacement just beyond a converged edge (a few 1e-3), well
#: below that of a plateau or dip in contact (0.3-0.6 on the cases of the tests).
MERGE_TOL = 2e-2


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
            Relative tolerance on the load equilibrium of the virtual-penetration extent (the elastic
            extent carries ``N`` exactly by construction; its edges are solved to
            :data:`EDGE_TOL` of the approach).
        max_iter : int
            Largest number of patch evaluations (load iterations, or edge iterations).

        Returns
        -------
        ContactPatch
            ``ns`` strips of ``nx`` cells, pressure in Pa, ``penetration`` the approach ``delta0`` (m).

        Raises
        ------
        ValueError
            Bad load, material or gap data.
        ConvergenceError
            If the load equilibrium (virtual extent) or the edge condition (elastic extent) does not
            converge.
        """
        N = _check_positive("N", N)
        _check_material(E, nu)
        if ns < 1 or nx < 1:
            raise ValueError(f"ns and nx must be >= 1, got ns={ns}, nx={nx}")
        gap = _gap_of(cp)
        aux = self._aux(gap, cp)
        if self._extent() == "elastic":
            return self._solve_elastic(cp, gap, aux, N, E, nu, ns, nx, tol, max_iter)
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

    def _extent(self) -> str:
        """Patch-extent rule of the model: ``"elastic"`` or ``"virtual"`` (see the module docstring)."""
        return "virtual"

    def _start(self, gap: _Gap, cp: ContactPoint, N: float, E: float, nu: float) -> float:
        """Hertz's approach for the curvature sums at the point (closed-form approximation): only a
        start, so a missing or non-positive lateral curvature sum is replaced."""
        B0 = float(cp.B) if math.isfinite(cp.B) else float(gap.A[gap.i0])
        B0 = max(B0, 1e-6 * gap.A[gap.i0])
        return hertz_approx(gap.A[gap.i0], B0, N, E, nu).approach

    def _edge_factor(self, gap: _Gap, cp: ContactPoint, aux) -> float:
        """Hertz's lateral factor ``eps_y`` at the reference point (:func:`_point_factors`), the
        virtual penetration of the elastic extent's edge condition; ``aux`` from :meth:`_aux`."""
        return _point_factors(gap, cp)[1]

    def _solve_elastic(self, cp, gap, aux, N, E, nu, ns, nx, tol, max_iter) -> ContactPatch:
        """Patch of the elastic extent: edges where ``min(h + u - delta0, h - eps_y delta0) = 0``.

        See the module docstring ("elastic patch extent") and :func:`_elastic_edges`. The edges start
        at those of the virtual-penetration region at Hertz's approximate approach. ``tol`` (the load
        tolerance of the virtual rule) has no role: the load is carried exactly by construction.
        """
        ys, h, y0 = gap.y, gap.h, gap.y0
        kel = 2.0 * (1.0 - nu * nu) / (math.pi * E)
        delta0 = self._start(gap, cp, N, E, nu)
        gv, q = self._fields(gap, delta0, aux)
        if not (isinstance(q, np.ndarray) and q.shape == ys.shape and q.dtype == np.float64
                and q.flags.c_contiguous):  # a scalar q (numeric epsilon)
            q = np.ascontiguousarray(np.broadcast_to(q, ys.shape), dtype=float)
        eps = np.full(ys.shape, self._edge_factor(gap, cp, aux))
        # only the region's extent is needed here (the start of the edges), not its displacement
        y, dy, a, num = _strip_region(ys, gv, q, gap.i0, ns)
        if dy <= 0.0:
            raise ValueError(f"{self.name}: no interpenetration region around the contact point")
        status, y, dy, a, delta0, err = _elastic_edges(
            ys, h, q, np.ascontiguousarray(gap.A, dtype=float), eps, y0, y0 - (y[0] - 0.5 * dy),
            y[-1] + 0.5 * dy - y0, delta0, float(N), kel, ns, _SIN, _COS2, _DTHETA, max_iter, EDGE_TOL,
            LOOSE_EDGE_TOL, MAX_MERGES, MERGE_TOL, _SIN6, _COS26, _DTHETA6)
        if status == 3:
            raise ValueError(f"{self.name}: no interpenetration region between the patch edges")
        if status == 2:
            raise ConvergenceError(f"{self.name}: patch edges did not converge (N={N}, residual {err:.3g} m)")
        return self._patch(cp, gap, y, dy, a, N, nx, delta0)

    def _patch(self, cp, gap, y, dy, a, N, nx, delta0) -> ContactPatch:
        # one compiled call: the numpy operations element by element, numpy's sums (_patch_cells)
        p, area, amax, nwide, x_trail, s_rail, y_rail = _patch_cells(
            a, y, nx, float(cp.s_rail), float(cp.y_rail), math.cos(cp.angle), float(N), float(dy))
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


@numba.njit(cache=True)
def _patch_cells(a, y, nx, s0, y0, cos_angle, N, dy):  # pragma: no cover - compiled
    """:func:`_patch_fields` and the pressure scaled to the load, as the numpy code of the patch did:
    ``load = sum(shape dx) dy``, ``p = shape (N / load)`` (Pa), ``area = sum(2 a) dy`` (m^2), the sums
    numpy's (:func:`~turnout_wear.contact.normal._numpy_sum.numpy_sum`), so the floats are the same.

    Returns ``(p, area, amax, nwide, x_trail, s_rail, y_rail)``.
    """
    shape, shape_dx, two_a, amax, nwide, x_trail, s_rail, y_rail = _patch_fields(a, y, nx, s0, y0, cos_angle)
    load = numpy_sum(shape_dx) * dy
    c = N / load
    p = np.empty_like(shape)
    for j in range(shape.shape[0]):
        for i in range(shape.shape[1]):
            p[j, i] = shape[j, i] * c
    area = numpy_sum(two_a) * dy
    return p, area, amax, nwide, x_trail, s_rail, y_rail


@NORMAL_MODELS.register("kik_piotrowski")
@dataclass(frozen=True)
class KikPiotrowski(_SemiHertzBase):
    """Kik-Piotrowski semi-Hertz model (Piotrowski & Kik 2008); see the module docstring.

    Parameters
    ----------
    epsilon : float or "hertz"
        Virtual penetration factor. A number in (0, 1] is used as is for the whole patch (0.55 in the
        original publication; that patch is 7-11 % larger than Hertz's on constant curvatures) with the
        virtual-penetration extent: the published method. ``"hertz"`` (default) takes Hertz's factors
        for the curvature sums at the reference point, so that the patch is Hertz's ellipse on constant
        curvatures (our correction; see the module docstring); they set the strip-length factor
        ``q = eps_x / (eps_y A)`` and, with ``extent="virtual"``, the virtual penetration.
    extent : {"elastic", "virtual"} or None
        Patch-extent rule (module docstring). ``None`` (default): ``"elastic"`` for
        ``epsilon="hertz"``, ``"virtual"`` for a numeric ``epsilon``. ``"virtual"`` with
        ``epsilon="hertz"`` is the model before issue 18 (the region where ``eps_y delta0 > h``).

    Raises
    ------
    ValueError
        If ``epsilon`` is neither a number in (0, 1] nor ``"hertz"``, if ``extent`` is not one of the
        rules, or for ``extent="elastic"`` with a numeric ``epsilon`` (the elastic edges leave a fixed
        factor no role).
    """

    epsilon: float | str = "hertz"
    extent: str | None = None
    name: ClassVar[str] = "kik_piotrowski"
    references: ClassVar[tuple[str, ...]] = (
        "Piotrowski J., Kik W. (2008) A simplified model of wheel/rail contact mechanics for non-Hertzian "
        "problems and its application in rail vehicle dynamic simulations. Veh. Syst. Dyn. 46(1-2), 27-48.",
        "Johnson K.L. (1985) Contact Mechanics. Cambridge University Press, eq. 3.20 (Boussinesq "
        "displacement) and Sec. 4.2 (Hertz's penetration factors).",
        "Kalker J.J. (1990) Three-Dimensional Elastic Bodies in Rolling Contact. Kluwer, ch. 2 (contact "
        "condition of the normal problem, imposed at the patch edges by the elastic extent, our rule).",
    )

    def __post_init__(self):
        e = self.epsilon
        _check_extent(self.extent)
        if isinstance(e, str):
            if e != "hertz":
                raise ValueError(f'epsilon must be a number in (0, 1] or "hertz", got {e!r}')
            return
        if isinstance(e, bool) or not isinstance(e, (int, float, np.integer, np.floating)):
            raise ValueError(f'epsilon must be a number in (0, 1] or "hertz", got {e!r}')
        if not (math.isfinite(float(e)) and 0.0 < float(e) <= 1.0):
            raise ValueError(f"epsilon must lie in (0, 1], got {e!r}")
        if self.extent == "elastic":
            raise ValueError('extent="elastic" needs epsilon="hertz": with the elastic extent the edges\' '
                             'virtual penetration follows from the contact condition, a fixed epsilon has '
                             'no role')

    def _extent(self) -> str:
        if self.extent is not None:
            return self.extent
        return "elastic" if self.epsilon == "hertz" else "virtual"

    def _aux(self, gap, cp):
        if self.epsilon == "hertz":
            ex, ey = _point_factors(gap, cp)
            return ey, (ex / ey) / gap.A
        return self.epsilon, 1.0 / gap.A

    def _edge_factor(self, gap, cp, aux) -> float:
        if self.epsilon == "hertz":
            return aux[0]  # _point_factors(gap, cp)[1], already taken by _aux
        return _point_factors(gap, cp)[1]


def _point_factors(gap: _Gap, cp: ContactPoint) -> tuple[float, float]:
    """Hertz's ``eps_x, eps_y`` for the curvature sums at the reference point: ``A0 = A(y0)`` and
    ``B0 = cp.B`` (the gap's ``h''(y0) / 2`` where not finite), floored at :data:`B_FLOOR` ``A0``."""
    A0 = float(gap.A[gap.i0])
    B0 = float(cp.B)
    if not math.isfinite(B0):
        B0 = float(_local_curvature(gap)[gap.i0])
    return _hertz_factors_scalar(A0, max(B0, B_FLOOR * A0))


#: Patch-extent rules (module docstring).
EXTENTS = ("elastic", "virtual")


def _check_extent(extent, allow_none: bool = True) -> None:
    if extent is None and allow_none:
        return
    if not isinstance(extent, str) or extent not in EXTENTS:
        raise ValueError(f"extent must be one of {EXTENTS}{' or None' if allow_none else ''}, got {extent!r}")


def _local_curvature(gap: _Gap) -> np.ndarray:
    """``B(y) = h''(y) / 2`` from the sampled gap (central differences), floored at ``B_FLOOR A``."""
    d1 = np.gradient(gap.h, gap.y)
    B = 0.5 * np.gradient(d1, gap.y)
    return np.maximum(B, B_FLOOR * gap.A)


@NORMAL_MODELS.register("stripes")
@dataclass(frozen=True)
class Stripes(_SemiHertzBase):
    """STRIPES-type semi-Hertz model with local Hertz penetration factors (see the module docstring).

    Parameters
    ----------
    extent : {"elastic", "virtual"}
        Patch-extent rule (module docstring). ``"elastic"`` (default): edges where neither the contact
        condition nor the point's virtual penetration still puts them in contact, strip lengths
        ``q_j (L - h)`` with the local ``q_j``. ``"virtual"``: the region where the local
        ``eps_y delta0 > h`` (the model before issue 18).

    Raises
    ------
    ValueError
        If ``extent`` is not one of the rules.
    """

    extent: str = "elastic"
    name: ClassVar[str] = "stripes"
    references: ClassVar[tuple[str, ...]] = (
        "Ayasse J.B., Chollet H. (2005) Determination of the wheel rail contact patch in semi-Hertzian "
        "conditions. Veh. Syst. Dyn. 43(3), 161-172 (STRIPES; simplified here, not a reimplementation).",
        "Johnson K.L. (1985) Contact Mechanics. Cambridge University Press, eq. 3.20 (Boussinesq "
        "displacement) and Sec. 4.2 (Hertz's penetration factors).",
        "Kalker J.J. (1990) Three-Dimensional Elastic Bodies in Rolling Contact. Kluwer, ch. 2 (contact "
        "condition of the normal problem, imposed at the patch edges by the elastic extent, our rule).",
    )

    def __post_init__(self):
        _check_extent(self.extent, allow_none=False)

    def _extent(self) -> str:
        return self.extent

    def _aux(self, gap, cp):
        B = _local_curvature(gap)
        ex, ey = hertz_penetration_factors(gap.A, B)
        return ey, ex / (ey * gap.A)
