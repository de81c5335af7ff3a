"""FASTSIM: Kalker's (1982) fast algorithm for the simplified theory of rolling contact.

Kalker, J.J. (1982), "A fast algorithm for the simplified theory of rolling contact", *Vehicle System
Dynamics* 11(1), 1-13. The surface displacement is ``u = L p`` (Winkler-type "simplified theory");
in steady rolling the traction of a cell follows from its downstream neighbour (toward the trailing
edge) by::

    p(x - dx) = p(x) - dx (xi/L1 - phi y/L3,  eta/L2 + phi x/L3)      (adhesion)
    |p| <= mu p_bound   else p is scaled onto the bound in the same direction    (slip)

starting from ``p = 0`` at the leading edge of every strip. Flexibilities from Kalker's creep
coefficients (Kalker 1982, eq. 10): ``L1 = 8a/(3 G C11)``, ``L2 = 8a/(3 G C22)``,
``L3 = pi a sqrt(a/b) / (4 G C23)``; ``flexibility="single"`` uses Kalker's weighted single
flexibility ``L = (|xi| L1 + |eta| L2 + c |phi| L3) / sqrt(xi^2 + eta^2 + c^2 phi^2)``.

The kernel works strip by strip on any :class:`~turnout_wear.contact.patch.ContactPatch`: on an
elliptic (Hertz) patch it is "FH", on a semi-Hertz patch "FSH". Cells with zero pressure are outside
contact: the traction is zero there and a strip that re-enters contact restarts from zero.
:meth:`Fastsim.solve` is one compiled call after the scalar checks: the pressure check, the
flexibilities (Kalker's table compiled; the slender-ellipse asymptotes stay in Python) and the kernel,
the same floats bit for bit as :func:`flexibilities` and the kernel called from Python
(``tests/unit/contact/test_tangential_fastsim_paths.py``).

Traction bound: ``"parabolic"`` (Kalker's original) uses ``p_bound = p^2 * (int p) / (int p^2)``,
which for a Hertz patch is exactly Kalker's paraboloid ``2N/(pi a b) (1 - x^2/a^2 - y^2/b^2)`` and for a
semi-Hertz patch a parabola along each strip with the same support and total load; ``"elliptic"`` uses
the patch pressure itself.

Integration scheme: ``"midpoint"`` integrates the rigid slip exactly between cell centres, from the true
leading edge (second-order); ``"contact"`` is the implicit-Euler step of CONTACT's FASTSIM (a full ``dx``
into the first cell, rigid slip at the cell centre except the spin term ``phi x``, taken at
``x + dx/6`` as CONTACT does with its default ``facphi = 1/6``), for comparison with CONTACT at equal
discretisation.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass
from typing import ClassVar

import numba
import numpy as np

from turnout_wear.contact.patch import ContactPatch, TangentialResult
from turnout_wear.contact.tangential.base import (
    TANGENTIAL_MODELS,
    V_DEFAULT,
    check_inputs,
    check_scalar_inputs,
    ensure_finite,
    pressure_error,
)
from turnout_wear.contact.tangential.kalker_coefficients import (
    G_TABLE_MIN,
    c3_table_array,
    kalker_coefficients,
)
from turnout_wear.conventions import E_STEEL, NU_STEEL, shear_modulus

_SCHEMES = {"midpoint": 0, "contact": 1}
_BOUNDS = ("parabolic", "elliptic")
_FLEX = ("single", "three")


@numba.njit(cache=True, nogil=True)
def _fastsim_kernel(
    soff, y, x_lead, dxs, ncell, coff, dy, p, parabolic, xi, eta, phi, mu, L1, L2, L3, scheme,
    F, px, py, sx, sy, slip,
):  # pragma: no cover - compiled
    """Strip-wise FASTSIM over many patches (see module docstring).

    Patch ``k`` owns strips ``soff[k]:soff[k+1]``; strip ``s`` owns cells ``coff[s]:coff[s]+ncell[s]``
    ordered from trailing (index 0) to leading edge. Results go to ``F[k] = (Fx, Fy, Mz)`` and the
    per-cell arrays. ``parabolic``: traction bound ``p^2 int(p) / int(p^2)`` instead of ``p``.
    """
    npatch = soff.shape[0] - 1
    for k in range(npatch):
        bscale = 1.0
        if parabolic:
            s1 = 0.0
            s2 = 0.0
            for s in range(soff[k], soff[k + 1]):
                for c in range(coff[s], coff[s] + ncell[s]):
                    s1 += p[c] * dxs[s]
                    s2 += p[c] * p[c] * dxs[s]
            bscale = s1 / s2 if s2 > 0.0 else 0.0
        fx = 0.0
        fy = 0.0
        mz = 0.0
        ax = xi[k] / L1[k]
        ay = eta[k] / L2[k]
        aphi = phi[k] / L3[k]
        for s in range(soff[k], soff[k + 1]):
            yj = y[s]
            n = ncell[s]
            dx = dxs[s]
            off = coff[s]
            dA = dx * dy[k]
            pxp = 0.0
            pyp = 0.0
            inside = False
            for i in range(n - 1, -1, -1):
                c = off + i
                xc = x_lead[s] - (n - i - 0.5) * dx
                if p[c] <= 0.0:
                    px[c] = 0.0
                    py[c] = 0.0
                    sx[c] = 0.0
                    sy[c] = 0.0
                    slip[c] = False
                    pxp = 0.0
                    pyp = 0.0
                    inside = False
                    continue
                if scheme == 1:
                    # CONTACT: rigid slip of spin at x + facphi dq, default facphi = 1/6 (m_sinput,
                    # set_tang_rhs)
                    step = dx
                    xw = xc + dx / 6.0
                elif inside:
                    step = dx
                    xw = xc + 0.5 * dx
                else:
                    step = 0.5 * dx
                    xw = xc + 0.25 * dx
                qx = pxp - step * (ax - aphi * yj)
                qy = pyp - step * (ay + aphi * xw)
                if parabolic:
                    g = mu[k] * p[c] * p[c] * bscale
                else:
                    g = mu[k] * p[c]
                mag = math.sqrt(qx * qx + qy * qy)
                if mag > g:
                    if mag > 0.0:
                        qx *= g / mag
                        qy *= g / mag
                    slip[c] = True
                    # slip of wheel w.r.t. rail / V: rigid slip plus rate of elastic displacement u = L p
                    sx[c] = (xi[k] - phi[k] * yj) + L1[k] * (qx - pxp) / step
                    sy[c] = (eta[k] + phi[k] * xw) + L2[k] * (qy - pyp) / step
                else:
                    slip[c] = False
                    sx[c] = 0.0
                    sy[c] = 0.0
                px[c] = qx
                py[c] = qy
                fx += qx * dA
                fy += qy * dA
                mz += (xc * qy - yj * qx) * dA
                pxp = qx
                pyp = qy
                inside = True
        F[k, 0] = fx
        F[k, 1] = fy
        F[k, 2] = mz


def flexibilities(
    a: float, b: float, xi: float, eta: float, phi: float, E: float = E_STEEL, nu: float = NU_STEEL,
    flexibility: str = "single",
) -> tuple[float, float, float]:
    """FASTSIM flexibilities ``(L1, L2, L3)`` (m/Pa) for an ellipse ``a, b`` (Kalker 1982).

    With ``flexibility="single"`` the three returned values are equal to Kalker's weighted flexibility.
    """
    if flexibility not in _FLEX:
        raise ValueError(f"flexibility must be one of {_FLEX}, got {flexibility!r}")
    G = shear_modulus(E, nu)
    co = kalker_coefficients(a, b, nu, c33=False)
    L1 = 8.0 * a / (3.0 * G * co.C11)
    L2 = 8.0 * a / (3.0 * G * co.C22)
    L3 = math.pi * a * math.sqrt(a / b) / (4.0 * G * co.C23)
    if flexibility == "three":
        return L1, L2, L3
    c = math.sqrt(a * b)
    den = math.sqrt(xi * xi + eta * eta + (c * phi) ** 2)
    if den == 0.0:
        return L1, L1, L1
    L = (abs(xi) * L1 + abs(eta) * L2 + c * abs(phi) * L3) / den
    return L, L, L


def traction_bound_pressure(patch: ContactPatch, bound: str) -> np.ndarray:
    """Pressure that sets the traction bound ``mu p_bound`` (Pa), shape of ``patch.p``."""
    if bound == "elliptic":
        return patch.p
    if bound == "parabolic":
        dA = patch.dx[:, None] * patch.dy
        p2 = patch.p * patch.p
        den = float(np.sum(p2 * dA))
        if den <= 0.0:
            return patch.p
        return p2 * (float(np.sum(patch.p * dA)) / den)
    raise ValueError(f"bound must be one of {_BOUNDS}, got {bound!r}")


def _f64(x) -> np.ndarray:
    return np.ascontiguousarray(x, dtype=np.float64)


@numba.njit(cache=True, nogil=True)
def _pressure_code(p, lo, hi):  # pragma: no cover - compiled
    """0 if ``p[lo:hi]`` is a valid patch pressure; else the code of
    :func:`~turnout_wear.contact.tangential.base.pressure_error`: 1 (``PRESSURE_BAD``) if a value is NaN,
    infinite or negative, 2 (``PRESSURE_NONE``) if none is positive (the tests of ``check_inputs``)."""
    nok = 0
    npos = 0
    for c in range(lo, hi):  # counts without branches: vectorised, 5 times faster than an early exit
        v = p[c]
        nok += (v >= 0.0) & (v < math.inf)
        npos += v > 0.0
    if nok != hi - lo:
        return 1
    return 0 if npos > 0 else 2


@numba.njit(cache=True, nogil=True)
def _flex_table(a, b, xi, eta, phi, E, nu, three, two, tab, nle):  # pragma: no cover - compiled
    """:func:`flexibilities` where ``g`` (smaller over larger semi-axis) is inside Kalker's table
    (``g >= G_TABLE_MIN``; the caller checks), for compiled callers: the operations of
    ``kalker_coefficients`` (``_interp_table``, ``_nu_weights``) and :func:`flexibilities` in the same
    order, so the floats are the same bit for bit. ``tab, nle`` from ``c3_table_array``. ``two`` is 2.0
    passed at run time: Python's ``x ** 2`` calls ``pow``, which differs from ``x * x`` in the last bit for
    about 1 value in 1000, and LLVM folds a constant exponent 2 into ``x * x``."""
    if a <= b:
        g = a / b
        r0 = 0
        nrow = nle
    else:
        g = b / a
        r0 = nle
        nrow = tab.shape[0] - nle
    i = 0
    while i < nrow - 2 and g > tab[r0 + i + 1, 0]:
        i += 1
    lo = r0 + i
    hi = lo + 1
    f = (g - tab[lo, 0]) / (tab[hi, 0] - tab[lo, 0])
    if 0.0 > f:  # min(max(f, 0.0), 1.0)
        f = 0.0
    if 1.0 < f:
        f = 1.0
    n0, n1, n2 = 0.0, 0.25, 0.5
    w0 = (nu - n1) * (nu - n2) / ((n0 - n1) * (n0 - n2))
    w1 = (nu - n0) * (nu - n2) / ((n1 - n0) * (n1 - n2))
    w2 = (nu - n0) * (nu - n1) / ((n2 - n0) * (n2 - n1))
    C = np.empty(3)
    for k in range(3):
        inv = 0.0
        c = tab[lo, 1 + 3 * k] + f * (tab[hi, 1 + 3 * k] - tab[lo, 1 + 3 * k])
        inv += w0 / c
        c = tab[lo, 2 + 3 * k] + f * (tab[hi, 2 + 3 * k] - tab[lo, 2 + 3 * k])
        inv += w1 / c
        c = tab[lo, 3 + 3 * k] + f * (tab[hi, 3 + 3 * k] - tab[lo, 3 + 3 * k])
        inv += w2 / c
        C[k] = 1.0 / inv
    G = E / (2.0 * (1.0 + nu))
    L1 = 8.0 * a / (3.0 * G * C[0])
    L2 = 8.0 * a / (3.0 * G * C[1])
    L3 = math.pi * a * math.sqrt(a / b) / (4.0 * G * C[2])
    if three:
        return L1, L2, L3
    cc = math.sqrt(a * b)
    den = math.sqrt(xi * xi + eta * eta + (cc * phi) ** two)
    if den == 0.0:
        return L1, L1, L1
    L = (abs(xi) * L1 + abs(eta) * L2 + cc * abs(phi) * L3) / den
    return L, L, L


def _in_table(a: float, b: float) -> bool:
    """True if ``kalker_coefficients`` reads the ellipse ``a, b`` from the table (no asymptote)."""
    a = float(a)
    b = float(b)
    return (a / b if a <= b else b / a) >= G_TABLE_MIN


@numba.njit(cache=True, nogil=True)
def _fastsim_solve(y, x_lead, x_trail, dy, p, parabolic, xi, eta, phi, mu, E, nu, a, b, three, flex, L1, L2, L3,
                   tab, nle, two, scheme):  # pragma: no cover - compiled
    """One patch of ``ns`` strips of ``nx`` cells (``p`` C-contiguous, shape (ns, nx)) in one call: the
    pressure check (:func:`_pressure_code`), the flexibilities (:func:`_flex_table` if ``flex``, else the
    given ``L1, L2, L3``), the cell lengths ``(x_lead - x_trail) / nx`` and :func:`_fastsim_kernel` as a
    batch of one. Returns ``(code, F, px, py, sx, sy, slip)``, cell fields (ns, nx); ``code != 0``: bad
    pressure, nothing computed."""
    ns, nx = p.shape
    pf = p.ravel()
    F = np.zeros((1, 3))
    px = np.empty(ns * nx)
    py = np.empty(ns * nx)
    sx = np.empty(ns * nx)
    sy = np.empty(ns * nx)
    slip = np.empty(ns * nx, dtype=np.bool_)
    code = _pressure_code(pf, 0, ns * nx)
    if code == 0:
        if flex:
            L1, L2, L3 = _flex_table(a, b, xi, eta, phi, E, nu, three, two, tab, nle)
        dxs = np.empty(ns)
        for s in range(ns):
            dxs[s] = (x_lead[s] - x_trail[s]) / nx
        soff = np.array([0, ns], dtype=np.int64)
        ncell = np.full(ns, nx, dtype=np.int64)
        coff = np.arange(0, ns * nx, nx).astype(np.int64)
        _fastsim_kernel(soff, y, x_lead, dxs, ncell, coff, np.array([dy]), pf, parabolic, np.array([xi]),
                        np.array([eta]), np.array([phi]), np.array([mu]), np.array([L1]), np.array([L2]),
                        np.array([L3]), scheme, F, px, py, sx, sy, slip)
    return (code, F[0], px.reshape((ns, nx)), py.reshape((ns, nx)), sx.reshape((ns, nx)), sy.reshape((ns, nx)),
            slip.reshape((ns, nx)))


@numba.njit(cache=True, nogil=True)
def _fastsim_batch_run(soff, y, x_lead, x_trail, ncell, coff, cell_off, dy, p, parabolic, xi, eta, phi, mu, E, nu,
                       a, b, three, given, L, tab, nle, two, scheme, F, px, py, sx, sy, slip):  # pragma: no cover
    """:func:`fastsim_batch` after its Python checks, in one call, patch after patch (its cells still in
    the cache): the pressure check, the flexibilities ``L[:, k]`` unless ``given`` (:func:`_flex_table`),
    the cell lengths and :func:`_fastsim_kernel` on that patch. Returns -1, or the first patch with a bad
    pressure (the outputs are then incomplete; the caller raises)."""
    n = soff.shape[0] - 1
    dxs = np.empty(y.shape[0])
    for k in range(n):
        if _pressure_code(p, cell_off[k], cell_off[k + 1]) != 0:
            return k
        if not given[k]:
            L[0, k], L[1, k], L[2, k] = _flex_table(a[k], b[k], xi[k], eta[k], phi[k], E, nu, three, two, tab, nle)
        for s in range(soff[k], soff[k + 1]):
            dxs[s] = (x_lead[s] - x_trail[s]) / ncell[s]
        _fastsim_kernel(soff[k:k + 2], y, x_lead, dxs, ncell, coff, dy[k:k + 1], p, parabolic, xi[k:k + 1],
                        eta[k:k + 1], phi[k:k + 1], mu[k:k + 1], L[0, k:k + 1], L[1, k:k + 1], L[2, k:k + 1], scheme,
                        F[k:k + 1], px, py, sx, sy, slip)
    return -1


@dataclass
class FastsimBatch:
    """Results of :func:`fastsim_batch`: forces ``F[k] = (Fx, Fy, Mz)`` and flat per-cell fields."""

    F: np.ndarray
    px: np.ndarray
    py: np.ndarray
    sx: np.ndarray
    sy: np.ndarray
    slip: np.ndarray
    cell_offsets: np.ndarray


def _check_batch(patches, xi_a, eta_a, phi_a, mu_a, E, nu, flexibility) -> None:
    """The input checks of :func:`fastsim_batch` contact by contact (raises at the first bad one)."""
    for k, pt in enumerate(patches):
        check_inputs(pt, xi_a[k], eta_a[k], phi_a[k], mu_a[k], E, nu, V_DEFAULT)
        flexibilities(pt.a, pt.b, xi_a[k], eta_a[k], phi_a[k], E, nu, flexibility)


def fastsim_batch(
    patches: Sequence[ContactPatch],
    xi, eta, phi, mu,
    E: float = E_STEEL,
    nu: float = NU_STEEL,
    *,
    bound: str = "parabolic",
    flexibility: str = "single",
    scheme: str = "midpoint",
) -> FastsimBatch:
    """Evaluate FASTSIM on many contact patches in one compiled call (for the wear loop).

    Parameters
    ----------
    patches : sequence of ContactPatch
        One patch per contact.
    xi, eta, phi, mu : float or array_like, shape (len(patches),)
        Creepages (-, -, rad/m) and friction coefficient per contact.
    E, nu : float
        Material (Pa, -).
    bound, flexibility, scheme : str
        See :class:`Fastsim`.

    Returns
    -------
    FastsimBatch
        ``F`` shape (n, 3); per-cell arrays flattened patch after patch (``patch.p.ravel()`` order),
        patch ``k`` at ``cell_offsets[k]:cell_offsets[k+1]``.
    """
    if scheme not in _SCHEMES:
        raise ValueError(f"scheme must be one of {tuple(_SCHEMES)}, got {scheme!r}")
    if bound not in _BOUNDS:
        raise ValueError(f"bound must be one of {_BOUNDS}, got {bound!r}")
    n = len(patches)
    # fresh writeable C arrays: numba compiles readonly arrays as a different type
    xi_a, eta_a, phi_a, mu_a = (np.array(np.broadcast_to(np.asarray(v, dtype=np.float64), (n,)))
                                for v in (xi, eta, phi, mu))
    L = np.empty((3, n))
    a = np.array([float(pt.a) for pt in patches], dtype=np.float64)
    b = np.array([float(pt.b) for pt in patches], dtype=np.float64)
    # the checks of check_inputs on all contacts at once; anything doubtful goes through check_inputs
    # contact by contact (below), which raises the error of the first bad contact
    fine = (
        n > 0 and flexibility in _FLEX
        and bool(np.all(np.isfinite(xi_a)) and np.all(np.isfinite(eta_a)) and np.all(np.isfinite(phi_a)))
        and bool(np.all((mu_a > 0.0) & (mu_a <= 1.0)))
        and math.isfinite(float(E)) and float(E) > 0.0 and 0.0 <= float(nu) < 0.5
        and bool(np.all(np.isfinite(a) & np.isfinite(b) & (a > 0.0) & (b > 0.0)))
        and all(math.isfinite(float(pt.N)) and float(pt.N) >= 0.0 and pt.p.size > 0 for pt in patches)
    )
    if not fine:
        _check_batch(patches, xi_a, eta_a, phi_a, mu_a, E, nu, flexibility)
    ns = np.array([pt.ns for pt in patches], dtype=np.int64)
    soff = np.zeros(n + 1, dtype=np.int64)
    soff[1:] = np.cumsum(ns)
    ncell = np.concatenate([np.full(pt.ns, pt.nx, dtype=np.int64) for pt in patches])
    coff = np.zeros(len(ncell), dtype=np.int64)
    coff[1:] = np.cumsum(ncell)[:-1]
    cell_off = np.zeros(n + 1, dtype=np.int64)
    cell_off[1:] = np.cumsum([pt.p.size for pt in patches])
    y = _f64(np.concatenate([pt.y for pt in patches]))
    x_lead = _f64(np.concatenate([pt.x_lead for pt in patches]))
    x_trail = _f64(np.concatenate([pt.x_trail for pt in patches]))
    dy = _f64([pt.dy for pt in patches])
    p = _f64(np.concatenate([pt.p.ravel() for pt in patches]))
    # Kalker's slender-ellipse asymptotes stay in Python (flexibilities); the table case is compiled
    given = np.minimum(a, b) / np.maximum(a, b) < G_TABLE_MIN  # not _in_table(a, b), contact by contact
    for k in np.flatnonzero(given):
        L[:, k] = flexibilities(patches[k].a, patches[k].b, xi_a[k], eta_a[k], phi_a[k], E, nu, flexibility)
    C = p.size
    F = np.zeros((n, 3))
    px, py, sx, sy = (np.zeros(C) for _ in range(4))
    slip = np.zeros(C, dtype=np.bool_)
    tab, nle = c3_table_array()
    bad = _fastsim_batch_run(soff, y, x_lead, x_trail, ncell, coff, cell_off, dy, p, bound == "parabolic", xi_a,
                             eta_a, phi_a, mu_a, float(E), float(nu), a, b, flexibility == "three", given, L, tab, nle,
                             2.0, np.int64(_SCHEMES[scheme]), F, px, py, sx, sy, slip)
    if bad >= 0:
        _check_batch(patches, xi_a, eta_a, phi_a, mu_a, E, nu, flexibility)
        raise AssertionError("unreachable: check_inputs accepted a patch pressure the compiled check refused")
    if not np.all(np.isfinite(F)):
        raise FloatingPointError("FASTSIM produced a non-finite force")
    return FastsimBatch(F=F, px=px, py=py, sx=sx, sy=sy, slip=slip, cell_offsets=cell_off)


@TANGENTIAL_MODELS.register("fastsim")
@dataclass(frozen=True)
class Fastsim:
    """Kalker's FASTSIM (1982) strip-wise on any patch: FH on a Hertz patch, FSH on a semi-Hertz patch.

    Parameters
    ----------
    bound : {"parabolic", "elliptic"}
        Traction bound (see module docstring); Kalker's original is parabolic.
    flexibility : {"single", "three"}
        Kalker's single weighted flexibility, or ``L1, L2, L3`` separately.
    scheme : {"midpoint", "contact"}
        Integration along the strip (see module docstring).

    Notes
    -----
    Simplified theory: the spin moment ``Mz`` of FASTSIM is known to deviate from Kalker's exact theory
    (by up to 25-28 % on the shared CONTACT cases, see ``tests/reference/test_contact_fastsim.py``). The
    flexibilities are those of the patch's equivalent ellipse ``(patch.a, patch.b)`` for every strip.
    """

    bound: str = "parabolic"
    flexibility: str = "single"
    scheme: str = "midpoint"
    name: ClassVar[str] = "fastsim"
    references: ClassVar[tuple[str, ...]] = (
        "Kalker J.J. (1982) A fast algorithm for the simplified theory of rolling contact. Veh. Syst. Dyn. "
        "11(1), 1-13.",
    )
    saturates: ClassVar[bool] = True
    linear_limit: ClassVar[bool] = True

    def __post_init__(self):
        if self.bound not in _BOUNDS:
            raise ValueError(f"bound must be one of {_BOUNDS}, got {self.bound!r}")
        if self.flexibility not in _FLEX:
            raise ValueError(f"flexibility must be one of {_FLEX}, got {self.flexibility!r}")
        if self.scheme not in _SCHEMES:
            raise ValueError(f"scheme must be one of {tuple(_SCHEMES)}, got {self.scheme!r}")

    def solve(self, patch: ContactPatch, xi: float, eta: float, phi: float, mu: float, E: float = E_STEEL,
              nu: float = NU_STEEL, V: float = V_DEFAULT) -> TangentialResult:
        """Creep forces and per-cell traction, slip and stick/slip map on ``patch``."""
        xi, eta, phi, mu = check_scalar_inputs(patch, xi, eta, phi, mu, E, nu, V)
        a, b = float(patch.a), float(patch.b)
        if _in_table(a, b):
            flex, L1, L2, L3 = True, 0.0, 0.0, 0.0  # computed in the compiled call
        else:  # Kalker's slender-ellipse asymptotes (Python)
            flex = False
            L1, L2, L3 = flexibilities(patch.a, patch.b, xi, eta, phi, E, nu, self.flexibility)
        tab, nle = c3_table_array()
        code, F, px, py, sx, sy, slip = _fastsim_solve(
            _f64(patch.y), _f64(patch.x_lead), _f64(patch.x_trail), float(patch.dy), _f64(patch.p),
            self.bound == "parabolic", xi, eta, phi, mu, float(E), float(nu), a, b, self.flexibility == "three", flex,
            L1, L2, L3, tab, nle, 2.0, _SCHEMES[self.scheme])
        if code:
            raise pressure_error(code)
        return ensure_finite(TangentialResult(
            Fx=float(F[0]), Fy=float(F[1]), Mz=float(F[2]), px=px, py=py, sx=sx, sy=sy, slip=slip, model=self.name,
        ))
