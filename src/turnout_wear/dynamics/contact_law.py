"""Wheel-rail contact laws used inside the dynamics kernel.

Normal contact: Hertz, ``N = C_H delta^(3/2)`` with the semi-axes ``a = k_a N^(1/3)``, ``b = k_b N^(1/3)``
from the curvature sums ``A, B`` of the contact table (Johnson 1985, Sec. 4.2, via
:func:`turnout_wear.contact.normal.hertz.hertz`). Hertz's solution is self-similar: with
``rho = B/A`` and ``S = A + B``,

    a = a1(rho) (N / S)^(1/3),   b = b1(rho) (N / S)^(1/3),   delta = d1(rho) N^(2/3) S^(1/3),

so the exact solution is computed once on a grid of ``log rho`` and interpolated (error < 1e-4 relative,
far below the table's geometric error).

Tangential contact (fast laws for time integration, numba):

* ``kalker_linear``: Kalker's linear theory ``Fx = -G a b C11 xi``, ``Fy = -G a b C22 eta -
  G (ab)^(3/2) C23 phi`` (Kalker 1967/1990; coefficients from Kalker's Table E.3 via
  :func:`turnout_wear.contact.tangential.kalker_coefficients.kalker_coefficients`);
* ``shen_hedrick_elkins``: the linear forces scaled to the saturated resultant of Shen, Hedrick and
  Elkins (1983): ``F' = mu N (beta - beta^2/3 + beta^3/27)`` for ``beta = |F|/(mu N) <= 3``, else
  ``mu N``.

* ``polach``: Polach (1999/2005) with constant friction (``kA = kS = 1, A = 1``), the contact-mechanics
  stage's numba version :func:`turnout_wear.contact.tangential.scalar_laws.polach_nb`.

The spin moment ``Mz`` is not applied to the bodies (simplification; it is small against ``b0 Fx``).
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from functools import lru_cache
from typing import ClassVar

import numba as nb
import numpy as np

from turnout_wear.contact.normal.hertz import hertz
from turnout_wear.contact.tangential.kalker_coefficients import kalker_coefficients
from turnout_wear.contact.tangential.scalar_laws import polach_nb
from turnout_wear.conventions import E_STEEL, NU_STEEL
from turnout_wear.registry import Registry

#: Fast creep laws of the dynamics, chosen by name (``dynamics.creep_law``; the contract:
#: :mod:`turnout_wear.registry`). Each is a frozen class with ``name``, ``references`` and ``code``, the
#: branch of :func:`creep_forces` the compiled kernel takes (an implementation detail: the kernel cannot
#: call Python objects). The registry is the one place a name becomes a code, and the codes are distinct.
#: All laws live in this module: a new one needs its branch in :func:`creep_forces` too.
DYNAMICS_CREEP_LAWS = Registry(
    "creep law of the dynamics",
    field="dynamics.creep_law",
    requires=("code",),
    unique=("code",),
    sources=("turnout_wear.dynamics.contact_law",),
)


@DYNAMICS_CREEP_LAWS.register("kalker_linear")
@dataclass(frozen=True)
class KalkerLinearLaw:
    """Kalker's linear theory, unsaturated (see the module docstring)."""

    name: ClassVar[str] = "kalker_linear"
    code: ClassVar[int] = 0
    references: ClassVar[tuple[str, ...]] = (
        "Kalker J.J. (1967) On the rolling contact of two elastic bodies in the presence of dry friction. "
        "PhD thesis, Delft University of Technology.",
        "Kalker J.J. (1990) Three-dimensional elastic bodies in rolling contact. Kluwer, Table E.3.",
    )


@DYNAMICS_CREEP_LAWS.register("shen_hedrick_elkins")
@dataclass(frozen=True)
class ShenHedrickElkinsLaw:
    """Kalker's linear forces saturated by Shen, Hedrick and Elkins' cubic (see the module docstring)."""

    name: ClassVar[str] = "shen_hedrick_elkins"
    code: ClassVar[int] = 1
    references: ClassVar[tuple[str, ...]] = (
        "Shen Z.Y., Hedrick J.K., Elkins J.A. (1983) A comparison of alternative creep force models for rail "
        "vehicle dynamic analysis. Veh. Syst. Dyn. 12(1-3), 79-83.",
        "Kalker J.J. (1990) Three-dimensional elastic bodies in rolling contact. Kluwer, Table E.3.",
    )


@DYNAMICS_CREEP_LAWS.register("polach")
@dataclass(frozen=True)
class PolachLaw:
    """Polach's law with constant friction (see the module docstring)."""

    name: ClassVar[str] = "polach"
    code: ClassVar[int] = 2
    references: ClassVar[tuple[str, ...]] = (
        "Polach O. (1999) A fast wheel-rail forces calculation computer code. Veh. Syst. Dyn. 33(sup1), "
        "728-739.",
        "Polach O. (2005) Creep forces in simulations of traction vehicles running on adhesion limit. Wear "
        "258, 992-1000.",
    )

# the kernel's branches, from the registered laws (numba freezes these globals as constants)
_CODE_SHE = ShenHedrickElkinsLaw.code
_CODE_POLACH = PolachLaw.code

_LOG_RHO = np.linspace(math.log(1e-3), math.log(1e3), 241)
_LOG_G = np.linspace(math.log(0.05), math.log(20.0), 121)


@lru_cache(maxsize=4)
def _hertz_shape(E: float, nu: float) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """``a1, b1, d1`` on the ``log rho`` grid (see module docstring)."""

    a1 = np.empty_like(_LOG_RHO)
    b1 = np.empty_like(_LOG_RHO)
    d1 = np.empty_like(_LOG_RHO)
    for i, lr in enumerate(_LOG_RHO):
        rho = math.exp(lr)
        A = 1.0 / (1.0 + rho)
        h = hertz(A, 1.0 - A, 1.0, E, nu)
        a1[i], b1[i], d1[i] = h.a, h.b, h.approach
    return a1, b1, d1


def hertz_constants(A, B, E: float = E_STEEL, nu: float = NU_STEEL):
    """Hertz constants for arrays of curvature sums.

    Parameters
    ----------
    A, B : array_like
        Curvature sums along and across the rolling direction (1/m), > 0.
    E, nu : float
        Material of both bodies.

    Returns
    -------
    C_H, k_a, k_b : ndarray
        ``N = C_H delta^1.5`` (N/m^1.5); ``a = k_a N^(1/3)``, ``b = k_b N^(1/3)`` (m/N^(1/3)).
        Zero where ``A`` or ``B`` is not positive.
    """
    A = np.asarray(A, dtype=float)
    B = np.asarray(B, dtype=float)
    ok = (A > 0) & (B > 0) & np.isfinite(A) & np.isfinite(B)
    As = np.where(ok, A, 1.0)
    Bs = np.where(ok, B, 1.0)
    a1, b1, d1 = _hertz_shape(float(E), float(nu))
    lr = np.clip(np.log(Bs / As), _LOG_RHO[0], _LOG_RHO[-1])
    S = As + Bs
    ka = np.interp(lr, _LOG_RHO, a1) * S ** (-1.0 / 3.0)
    kb = np.interp(lr, _LOG_RHO, b1) * S ** (-1.0 / 3.0)
    kd = np.interp(lr, _LOG_RHO, d1) * S ** (1.0 / 3.0)
    CH = kd**-1.5
    return np.where(ok, CH, 0.0), np.where(ok, ka, 0.0), np.where(ok, kb, 0.0)


@lru_cache(maxsize=4)
def kalker_table(nu: float = NU_STEEL) -> np.ndarray:
    """Kalker's C11, C22, C23 on a grid of ``log(a/b)``: array (ng, 4) = [log g, C11, C22, C23]."""

    out = np.empty((_LOG_G.size, 4))
    for i, lg in enumerate(_LOG_G):
        c = kalker_coefficients(math.exp(lg), 1.0, nu)
        out[i] = (lg, c.C11, c.C22, c.C23)
    return out


@nb.njit(cache=True)
def kalker_interp(tab, a, b):  # pragma: no cover - compiled
    """Linear interpolation of (C11, C22, C23) in ``log(a/b)``, clamped to the grid."""
    lg = math.log(a / b)
    n = tab.shape[0]
    x0 = tab[0, 0]
    h = tab[1, 0] - x0
    u = (lg - x0) / h
    if u <= 0.0:
        return tab[0, 1], tab[0, 2], tab[0, 3]
    if u >= n - 1:
        return tab[n - 1, 1], tab[n - 1, 2], tab[n - 1, 3]
    i = int(u)
    w = u - i
    return (
        tab[i, 1] * (1 - w) + tab[i + 1, 1] * w,
        tab[i, 2] * (1 - w) + tab[i + 1, 2] * w,
        tab[i, 3] * (1 - w) + tab[i + 1, 3] * w,
    )


@nb.njit(cache=True)
def creep_forces(law, tab, G, mu, N, a, b, xi, eta, phi, nu=NU_STEEL, V=0.0):  # pragma: no cover - compiled
    """Creep forces ``(Fx, Fy)`` on the wheel in the contact-local frame (N).

    ``law`` is the ``code`` of a law of :data:`DYNAMICS_CREEP_LAWS`: :class:`KalkerLinearLaw` (0),
    :class:`ShenHedrickElkinsLaw` (1: Kalker linear + Shen-Hedrick-Elkins saturation) or
    :class:`PolachLaw` (2; see module docstring; ``nu`` Poisson's ratio and ``V`` rolling speed are used
    by Polach only).
    """
    if N <= 0.0:
        return 0.0, 0.0
    if law == _CODE_POLACH:
        Fx, Fy, _ = polach_nb(a, b, G, nu, N, mu, xi, eta, phi, V, 1.0, 1.0, 1.0, 0.0)
        return Fx, Fy
    c11, c22, c23 = kalker_interp(tab, a, b)
    ab = a * b
    Fx = -G * ab * c11 * xi
    Fy = -G * ab * c22 * eta - G * ab * math.sqrt(ab) * c23 * phi
    if law == _CODE_SHE:
        F = math.sqrt(Fx * Fx + Fy * Fy)
        lim = mu * N
        if F > 1e-12 * lim:
            beta = F / lim
            if beta <= 3.0:
                Fs = lim * (beta - beta * beta / 3.0 + beta * beta * beta / 27.0)
            else:
                Fs = lim
            s = Fs / F
            Fx *= s
            Fy *= s
    return Fx, Fy
