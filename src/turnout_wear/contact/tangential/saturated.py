"""Closed-form creep force models: Kalker linear, Shen-Hedrick-Elkins, Polach.

All use the patch's equivalent ellipse ``(patch.a, patch.b)`` only, not the pressure distribution.
Forces act on the wheel (positive creepage -> negative force), see :mod:`turnout_wear.conventions`.

The wear models need the traction and slip in every cell of the patch, which a closed-form law does not
give. :func:`with_cells` supplies them (simplification, stated here once): the slip field and the
stick/slip map are FASTSIM's on the same patch and creepages, and FASTSIM's cell tractions are scaled
by one factor so that their resultant equals the law's ``(Fx, Fy)``. The frictional work of the patch
(sum of traction times slip over the sliding cells) is then the law's force times FASTSIM's slip
field; where the laws agree with FASTSIM (small creepage, full slip) it is FASTSIM's.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, replace
from typing import ClassVar

from turnout_wear.contact.patch import ContactPatch, TangentialResult
from turnout_wear.contact.tangential.base import (
    TANGENTIAL_MODELS,
    V_DEFAULT,
    check_inputs,
    ensure_finite,
    kalker_linear_forces,
    zero_result,
)
from turnout_wear.contact.tangential.fastsim import Fastsim
from turnout_wear.conventions import E_STEEL, NU_STEEL


def with_cells(result: TangentialResult, patch: ContactPatch, xi: float, eta: float, phi: float, mu: float,
               E: float, nu: float, V: float) -> TangentialResult:
    """``result`` (the law's total forces) with per-cell traction, slip and stick/slip map.

    The cells are FASTSIM's (Kalker 1982, parabolic bound, single flexibility) on ``patch`` at the same
    creepages; the tractions are scaled by ``|F_law| / |F_fastsim|`` (resultants of ``(Fx, Fy)``), so
    that they integrate to the law's resultant force. The forces and moment returned are the law's.
    With no creep force from either, the cells are FASTSIM's (all zero).
    """
    fs = Fastsim().solve(patch, xi, eta, phi, mu, E=E, nu=nu, V=V)
    F_fs = math.hypot(fs.Fx, fs.Fy)
    k = math.hypot(result.Fx, result.Fy) / F_fs if F_fs > 0.0 else 0.0
    return replace(result, px=k * fs.px, py=k * fs.py, sx=fs.sx, sy=fs.sy, slip=fs.slip)


@TANGENTIAL_MODELS.register("kalker_linear")
@dataclass(frozen=True)
class KalkerLinear:
    """Kalker's linear theory (Kalker 1967; Kalker 1990, Sec. 2.2)::

        Fx = -G c^2 C11 xi,   Fy = -G c^2 (C22 eta + c C23 phi),   Mz = -G c^3 (-C23 eta + c C33 phi)

    Valid for vanishing creepage only: it has no friction limit (``|F|`` can exceed ``mu N``), so it is
    not a saturating model (``saturates = False``).
    """

    name: ClassVar[str] = "kalker_linear"
    references: ClassVar[tuple[str, ...]] = (
        "Kalker J.J. (1967) On the rolling contact of two elastic bodies in the presence of dry friction. "
        "PhD thesis, TH Delft.",
        "Kalker J.J. (1990) Three-Dimensional Elastic Bodies in Rolling Contact. Kluwer, Sec. 2.2.",
    )
    saturates: ClassVar[bool] = False
    linear_limit: ClassVar[bool] = True

    def solve(self, patch: ContactPatch, xi: float, eta: float, phi: float, mu: float, E: float = E_STEEL,
              nu: float = NU_STEEL, V: float = V_DEFAULT) -> TangentialResult:
        """Linear creep forces on the patch's equivalent ellipse."""
        xi, eta, phi, mu = check_inputs(patch, xi, eta, phi, mu, E, nu, V)
        lin = kalker_linear_forces(patch.a, patch.b, xi, eta, phi, E, nu)
        res = ensure_finite(TangentialResult(Fx=lin.Fx, Fy=lin.Fy, Mz=lin.Mz, model=self.name))
        return with_cells(res, patch, xi, eta, phi, mu, E, nu, V)


def she_factor(F_lin: float, mu_N: float) -> float:
    """Shen-Hedrick-Elkins (1983) reduction factor ``F_sat / F_lin``.

    Johnson-Vermeulen cubic: with ``beta = F_lin / (mu N)``, ``F_sat = mu N (beta - beta^2/3 + beta^3/27)``
    for ``beta <= 3`` and ``F_sat = mu N`` beyond.
    """
    if F_lin <= 0.0:
        return 1.0
    beta = F_lin / mu_N
    if beta <= 3.0:
        return 1.0 - beta / 3.0 + beta * beta / 27.0
    return 1.0 / beta


@TANGENTIAL_MODELS.register("shen_hedrick_elkins")
@dataclass(frozen=True)
class ShenHedrickElkins:
    """Shen, Hedrick & Elkins (1983): Kalker's linear forces scaled onto the Johnson-Vermeulen curve.

    Shen, Z.Y., Hedrick, J.K., Elkins, J.A. (1983), "A comparison of alternative creep force models for
    rail vehicle dynamic analysis", *Proc. 8th IAVSD Symposium*, 591-605. The resultant of the linear
    ``(Fx, Fy)`` (spin included in ``Fy``) is saturated by :func:`she_factor`; ``Fx``, ``Fy`` and ``Mz`` are
    all scaled by the same factor (a simplification: the spin moment has no separate saturation).
    """

    name: ClassVar[str] = "shen_hedrick_elkins"
    references: ClassVar[tuple[str, ...]] = (
        "Shen Z.Y., Hedrick J.K., Elkins J.A. (1983) A comparison of alternative creep force models for rail "
        "vehicle dynamic analysis. Proc. 8th IAVSD Symposium, 591-605.",
    )
    saturates: ClassVar[bool] = True
    linear_limit: ClassVar[bool] = True

    def solve(self, patch: ContactPatch, xi: float, eta: float, phi: float, mu: float, E: float = E_STEEL,
              nu: float = NU_STEEL, V: float = V_DEFAULT) -> TangentialResult:
        """Saturated linear creep forces."""
        xi, eta, phi, mu = check_inputs(patch, xi, eta, phi, mu, E, nu, V)
        if patch.N == 0.0:
            return with_cells(zero_result(self.name), patch, xi, eta, phi, mu, E, nu, V)
        lin = kalker_linear_forces(patch.a, patch.b, xi, eta, phi, E, nu)
        f = she_factor(math.hypot(lin.Fx, lin.Fy), mu * patch.N)
        res = ensure_finite(TangentialResult(Fx=f * lin.Fx, Fy=f * lin.Fy, Mz=f * lin.Mz, model=self.name))
        return with_cells(res, patch, xi, eta, phi, mu, E, nu, V)


@TANGENTIAL_MODELS.register("polach")
@dataclass(frozen=True)
class Polach:
    """Polach's creep force model with spin (Polach 1999) and the 2005 extension.

    Polach, O. (1999), "A fast wheel-rail forces calculation computer code", *Veh. Syst. Dyn.* 33 Suppl.,
    728-739; Polach, O. (2005), "Creep forces in simulations of traction vehicles running on adhesion
    limit", *Wear* 258, 992-1000.

    With ``s = sqrt(xi^2 + eta^2)``, ``C_jj = sqrt((C11 xi/s)^2 + (C22 eta/s)^2)`` and the gradient of the
    tangential stress ``eps = G pi a b C_jj s / (4 Q mu)``::

        F = 2 Q mu / pi * (kA eps / (1 + (kA eps)^2) + atan(kS eps)),   Fx = -F xi/s,  Fy = -F eta/s

    Spin (Polach 1999): ``s_yC = eta + phi a`` if ``|eta + phi a| > |eta|`` else ``eta``,
    ``s_C = sqrt(xi^2 + s_yC^2)``, ``eps_M = 8/3 G b sqrt(a b) C23 s_C / (Q mu (1 + 6.3 (1 - exp(-a/b))))``,
    ``delta = (eps_M^2 - 1)/(eps_M^2 + 1)``,
    ``K_M = |eps_M| (delta^3/3 - delta^2/2 + 1/6) - sqrt((1 - delta^2)^3)/3`` and
    ``Fy_S = -9/16 a Q mu K_M (1 + 6.3 (1 - exp(-a/b))) phi / s_C`` (sign: force on the wheel, here with
    ``K_M`` taken as ``|K_M|``).

    Friction falls with the slip velocity ``w = V s_C`` (Polach 2005): ``mu = mu0 ((1 - A) exp(-B w) + A)``.
    Defaults ``kA = kS = 1, A = 1`` give Polach's 1999 model with constant friction (which tends to Kalker
    linear for small creepage); Polach (2005) suggests e.g. ``kA = 1, kS = 0.4, A = 0.4, B = 0.6 s/m`` for
    dry rails.

    Simplifications: Polach gives no spin moment; ``Mz`` here is Kalker's linear ``Mz`` scaled by the
    ratio of the saturated to the linear resultant force. The resultant ``|F|`` is capped at ``mu N``
    (the spin term alone can exceed it slightly at large spin).
    """

    kA: float = 1.0
    kS: float = 1.0
    A: float = 1.0
    B: float = 0.0
    name: ClassVar[str] = "polach"
    references: ClassVar[tuple[str, ...]] = (
        "Polach O. (1999) A fast wheel-rail forces calculation computer code. Veh. Syst. Dyn. 33 Suppl., 728-739.",
        "Polach O. (2005) Creep forces in simulations of traction vehicles running on adhesion limit. Wear 258, "
        "992-1000.",
    )
    saturates: ClassVar[bool] = True
    linear_limit: ClassVar[bool] = True

    def __post_init__(self):
        for nm in ("kA", "kS"):
            v = getattr(self, nm)
            if not (math.isfinite(v) and 0.0 < v <= 1.0):
                raise ValueError(f"{nm} must lie in (0, 1], got {v!r}")
        if not (math.isfinite(self.A) and 0.0 <= self.A <= 1.0):
            raise ValueError(f"A must lie in [0, 1], got {self.A!r}")
        if not (math.isfinite(self.B) and self.B >= 0.0):
            raise ValueError(f"B must be >= 0 (s/m), got {self.B!r}")

    def friction(self, mu0: float, w: float) -> float:
        """Velocity-dependent friction ``mu0 ((1 - A) exp(-B w) + A)`` (Polach 2005, eq. 11), ``w`` in m/s."""
        return mu0 * ((1.0 - self.A) * math.exp(-self.B * w) + self.A)

    def solve(self, patch: ContactPatch, xi: float, eta: float, phi: float, mu: float, E: float = E_STEEL,
              nu: float = NU_STEEL, V: float = V_DEFAULT) -> TangentialResult:
        """Polach creep forces on the patch's equivalent ellipse."""
        xi, eta, phi, mu0 = check_inputs(patch, xi, eta, phi, mu, E, nu, V)
        Q = float(patch.N)
        a, b = patch.a, patch.b
        if Q == 0.0 or (xi == 0.0 and eta == 0.0 and phi == 0.0):
            return with_cells(zero_result(self.name), patch, xi, eta, phi, mu, E, nu, V)
        lin = kalker_linear_forces(a, b, xi, eta, phi, E, nu)
        G, co = lin.G, lin.coef
        s = math.hypot(xi, eta)
        syc = eta + phi * a if abs(eta + phi * a) > abs(eta) else eta
        sc = math.hypot(xi, syc)
        mu_ = self.friction(mu0, V * sc)
        Fx = Fy = 0.0
        if s > 0.0:
            cjj = math.hypot(co.C11 * xi / s, co.C22 * eta / s)
            eps = G * math.pi * a * b * cjj * s / (4.0 * Q * mu_)
            F = 2.0 * Q * mu_ / math.pi * (self.kA * eps / (1.0 + (self.kA * eps) ** 2) + math.atan(self.kS * eps))
            Fx = -F * xi / s
            Fy = -F * eta / s
        if phi != 0.0 and sc > 0.0:
            kspin = 1.0 + 6.3 * (1.0 - math.exp(-a / b))
            epsM = 8.0 / 3.0 * G * b * math.sqrt(a * b) / (Q * mu_) * co.C23 * sc / kspin
            d = (epsM * epsM - 1.0) / (epsM * epsM + 1.0)
            KM = abs(epsM) * (d**3 / 3.0 - d * d / 2.0 + 1.0 / 6.0) - math.sqrt(max(1.0 - d * d, 0.0) ** 3) / 3.0
            Fy += -9.0 / 16.0 * a * Q * mu_ * abs(KM) * kspin * phi / sc
        Fr = math.hypot(Fx, Fy)
        if Fr > mu_ * Q:
            Fx *= mu_ * Q / Fr
            Fy *= mu_ * Q / Fr
            Fr = mu_ * Q
        Flin = math.hypot(lin.Fx, lin.Fy)
        Mz = lin.Mz * (Fr / Flin) if Flin > 0.0 else 0.0
        res = ensure_finite(TangentialResult(Fx=Fx, Fy=Fy, Mz=Mz, model=self.name))
        return with_cells(res, patch, xi, eta, phi, mu, E, nu, V)
