"""Common interface of the tangential contact models.

Every model is a frozen dataclass registered in :data:`TANGENTIAL_MODELS` (the contract:
:mod:`turnout_wear.registry`); an instance is called as
``model.solve(patch, xi, eta, phi, mu, E=..., nu=..., V=...)`` and returns a
:class:`~turnout_wear.contact.patch.TangentialResult` with the forces on the wheel in the contact-local
frame (:mod:`turnout_wear.conventions`): positive creepage gives negative force.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import ClassVar

from turnout_wear.contact.patch import ContactPatch, TangentialResult
from turnout_wear.contact.tangential.kalker_coefficients import CreepCoefficients, kalker_coefficients
from turnout_wear.conventions import E_STEEL, NU_STEEL, shear_modulus
from turnout_wear.registry import Registry

#: Tangential contact models, chosen by name (``contact.tangential``): ``fastsim``, ``kalker_linear``,
#: ``polach``, ``shen_hedrick_elkins``, ``none`` (every public module of this package) and
#: ``kalker_exact`` (:mod:`turnout_wear.contact.exact.tangential`). ``saturates``: the resultant force
#: is bounded by ``mu N``; ``linear_limit``: the forces tend to Kalker's linear theory at small creepage.
TANGENTIAL_MODELS = Registry(
    "tangential model",
    field="contact.tangential",
    params_field="contact.tangential_params",
    requires=("solve", "saturates", "linear_limit"),
    sources=("turnout_wear.contact.tangential", "turnout_wear.contact.exact.tangential"),
)

#: Default rolling speed (m/s) where a model needs one (velocity-dependent friction).
V_DEFAULT = 1.0


def check_finite(name: str, value: float) -> float:
    """Return ``float(value)``; raise ``ValueError`` naming ``name`` if it is NaN or infinite."""
    v = float(value)
    if not math.isfinite(v):
        raise ValueError(f"{name} must be finite, got {value!r}")
    return v


def check_scalar_inputs(
    patch: ContactPatch, xi: float, eta: float, phi: float, mu: float, E: float, nu: float, V: float
) -> tuple[float, float, float, float]:
    """:func:`check_inputs` without the scan of the patch pressure (for a caller that scans it in compiled
    code, then raises :func:`pressure_error`); returns ``(xi, eta, phi, mu)`` as floats."""
    xi = check_finite("xi", xi)
    eta = check_finite("eta", eta)
    phi = check_finite("phi", phi)
    mu = check_finite("mu", mu)
    if not (0.0 < mu <= 1.0):
        raise ValueError(f"mu must lie in (0, 1], got {mu!r}")
    N = float(patch.N)
    if not math.isfinite(N) or N < 0.0:
        raise ValueError(f"N (patch normal load) must be finite and >= 0, got {patch.N!r}")
    if not (math.isfinite(float(E)) and float(E) > 0.0):
        raise ValueError(f"E must be positive, got {E!r}")
    if not (0.0 <= float(nu) < 0.5):
        raise ValueError(f"nu must lie in [0, 0.5), got {nu!r}")
    if not (math.isfinite(float(V)) and float(V) >= 0.0):
        raise ValueError(f"V must be finite and >= 0, got {V!r}")
    if not (math.isfinite(patch.a) and math.isfinite(patch.b)) or patch.a <= 0.0 or patch.b <= 0.0:
        raise ValueError(f"patch has no area (semi-axes a={patch.a!r}, b={patch.b!r})")
    if patch.p.size == 0:
        raise ValueError("patch has no area (no cells)")
    return xi, eta, phi, mu


#: Codes of :func:`pressure_error`: the patch pressure is NaN, infinite or negative somewhere; no cell
#: has a positive pressure.
PRESSURE_BAD, PRESSURE_NONE = 1, 2


def pressure_error(code: int) -> ValueError:
    """The error :func:`check_inputs` raises for a bad patch pressure (``code`` as :data:`PRESSURE_BAD`)."""
    if code == PRESSURE_BAD:
        return ValueError("patch pressure must be finite and >= 0")
    return ValueError("patch has no area (no cell with positive pressure)")


def check_inputs(
    patch: ContactPatch, xi: float, eta: float, phi: float, mu: float, E: float, nu: float, V: float
) -> tuple[float, float, float, float]:
    """Validate the common inputs of :meth:`solve`; returns ``(xi, eta, phi, mu)`` as floats.

    Raises
    ------
    ValueError
        Naming the argument: NaN/inf creepage, ``mu`` outside ``(0, 1]``, negative or NaN load
        (``patch.N``), a patch with no area, non-positive ``E``, ``nu`` outside ``[0, 0.5)``, ``V < 0``.
    """
    xi, eta, phi, mu = check_scalar_inputs(patch, xi, eta, phi, mu, E, nu, V)
    pmax = float(patch.p.max())
    if not math.isfinite(pmax) or float(patch.p.min()) < 0.0:
        raise pressure_error(PRESSURE_BAD)
    if pmax <= 0.0:
        raise pressure_error(PRESSURE_NONE)
    return xi, eta, phi, mu


@dataclass(frozen=True)
class LinearForces:
    """Kalker's linear creep forces and the quantities they are built from."""

    Fx: float
    Fy: float
    Mz: float
    c: float
    G: float
    coef: CreepCoefficients


def kalker_linear_forces(a: float, b: float, xi: float, eta: float, phi: float, E: float, nu: float) -> LinearForces:
    """Kalker's linear theory (Kalker 1967; 1990 Sec. 2.2), forces on the wheel.

    ``Fx = -G c^2 C11 xi``, ``Fy = -G c^2 (C22 eta + c C23 phi)``, ``Mz = -G c^3 (-C23 eta + c C33 phi)``,
    ``c = sqrt(a b)``, ``G = E / (2 (1 + nu))``.
    """
    G = shear_modulus(E, nu)
    co = kalker_coefficients(a, b, nu)
    c = math.sqrt(a * b)
    Fx = -G * c * c * co.C11 * xi
    Fy = -G * c * c * (co.C22 * eta + c * co.C23 * phi)
    Mz = -G * c**3 * (-co.C23 * eta + c * co.C33 * phi)
    return LinearForces(Fx=Fx, Fy=Fy, Mz=Mz, c=c, G=G, coef=co)


def zero_result(model: str) -> TangentialResult:
    """No creep force (zero creepage or zero load)."""
    return TangentialResult(Fx=0.0, Fy=0.0, Mz=0.0, model=model)


def ensure_finite(res: TangentialResult) -> TangentialResult:
    """Raise rather than return NaN silently."""
    if not (math.isfinite(res.Fx) and math.isfinite(res.Fy) and math.isfinite(res.Mz)):
        raise FloatingPointError(f"tangential model {res.model!r} produced a non-finite force: {res}")
    return res


def solve_tangential(
    name: str,
    patch: ContactPatch,
    xi: float,
    eta: float,
    phi: float,
    mu: float,
    E: float = E_STEEL,
    nu: float = NU_STEEL,
    V: float = V_DEFAULT,
    **params,
) -> TangentialResult:
    """Build the model registered under ``name`` with ``params`` and solve one contact."""
    model = TANGENTIAL_MODELS.build(name, params)
    return model.solve(patch, xi, eta, phi, mu, E=E, nu=nu, V=V)


@TANGENTIAL_MODELS.register("none")
@dataclass(frozen=True)
class NoTangential:
    """Frictionless contact: no creep force (switches tangential contact off)."""

    name: ClassVar[str] = "none"
    #: what it stands in for: the frictionless contact of Hertz's theory
    references: ClassVar[tuple[str, ...]] = (
        "Johnson K.L. (1985) Contact Mechanics. Cambridge University Press, ch. 4 (frictionless contact of "
        "elastic solids: no tangential traction).",
    )
    saturates: ClassVar[bool] = True
    linear_limit: ClassVar[bool] = False

    def solve(self, patch, xi, eta, phi, mu, E=E_STEEL, nu=NU_STEEL, V=V_DEFAULT) -> TangentialResult:
        """Validate the inputs and return zero forces."""
        check_inputs(patch, xi, eta, phi, mu, E, nu, V)
        return zero_result(self.name)
