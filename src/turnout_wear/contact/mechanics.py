"""The one contact pipeline: geometry search -> load split -> normal model -> tangential model.

:func:`normal_patch` and :func:`solve_point` are what every caller uses for one loaded contact point:
``turnout-wear contact solve`` and the contact comparison (through :func:`solve_points` and
:func:`solve_wheel`) and the wear run's engine, so a patch and its forces are the same bit for bit
whoever asks.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, replace

from turnout_wear.contact.geometry import TrackSection, WheelsetGeometry, contact_points
from turnout_wear.contact.normal import NORMAL_MODELS, split_load
from turnout_wear.contact.normal.models import B_MIN
from turnout_wear.contact.patch import ContactPatch, ContactPoint, TangentialResult
from turnout_wear.contact.tangential import TANGENTIAL_MODELS
from turnout_wear.conventions import E_STEEL, NU_STEEL, RAIL_CANT_1_40
from turnout_wear.errors import ConvergenceError

#: Contact points whose undeformed gap exceeds this after the load split carry no load (m).
GAP_OPEN = 1e-12


@dataclass(frozen=True)
class PatchSolution:
    """One loaded contact patch of a wheel with its creep forces."""

    point: ContactPoint
    patch: ContactPatch
    forces: TangentialResult

    def as_dict(self) -> dict:
        """JSON-ready summary in boundary units (``y_rail_mm``, ``angle_deg``, ``N_N``, ...)."""
        return {
            "y_rail_mm": self.point.y_rail * 1e3,
            "rail_index": int(self.point.rail_index),
            "angle_deg": math.degrees(self.point.angle),
            "N_N": self.patch.N,
            "area_mm2": self.patch.area * 1e6,
            "pmax_MPa": self.patch.pmax / 1e6,
            "a_mm": self.patch.a * 1e3,
            "b_mm": self.patch.b * 1e3,
            "Fx_N": self.forces.Fx,
            "Fy_N": self.forces.Fy,
            "Mz_Nm": self.forces.Mz,
        }


def normal_patch(model, cp: ContactPoint, N: float, E: float = E_STEEL, nu: float = NU_STEEL, *, ns: int = 40,
                 nx: int = 40) -> tuple[ContactPatch, bool]:
    """The patch of ``model`` carrying ``N`` at ``cp``; Hertz with bounded curvatures where it cannot be
    built: ``(patch, fell_back)``.

    A semi-Hertz model needs the gap function around the point; at a rail corner or the end of a
    profile the search may cut it to a few samples, and on a jagged worn profile its load equilibrium
    may not converge. Such points fall back to a Hertz ellipse with curvature sums of at least
    :data:`~turnout_wear.contact.normal.models.B_MIN` (simplification: that patch is elliptic).
    """
    try:
        return model.solve(cp, N, E, nu, ns=ns, nx=nx), False
    except (ValueError, ConvergenceError):
        safe = replace(cp, curv_wheel_lat=max(cp.B, B_MIN) * 2.0 - cp.curv_rail_lat,
                       curv_wheel_roll=max(cp.A, B_MIN) * 2.0 - cp.curv_rail_roll)
        return NORMAL_MODELS.build("hertz").solve(safe, N, E, nu, ns=ns, nx=nx), True


def solve_point(cp: ContactPoint, N: float, xi: float, eta: float, phi: float, mu: float, normal_model,
                tangential_model, E: float = E_STEEL, nu: float = NU_STEEL, V: float = 1.0, *, ns: int = 40,
                nx: int = 40, patch: ContactPatch | None = None) -> PatchSolution:
    """Normal (:func:`normal_patch`, or the given ``patch``) and tangential contact of one loaded point."""
    if patch is None:
        patch, _ = normal_patch(normal_model, cp, N, E, nu, ns=ns, nx=nx)
    forces = tangential_model.solve(patch, xi, eta, phi, mu, E=E, nu=nu, V=V)
    return PatchSolution(point=cp, patch=patch, forces=forces)


def solve_points(points, N: float, *, xi: float, eta: float, phi: float, mu: float, normal: str = "kik_piotrowski",
                 tangential: str = "fastsim", E: float = E_STEEL, nu: float = NU_STEEL, V: float = 1.0,
                 ns: int = 40, nx: int = 40, normal_params: dict | None = None,
                 tangential_params: dict | None = None) -> list[PatchSolution]:
    """Split the wheel's normal load ``N`` over ``points`` and solve each loaded point.

    The same creepages ``(xi, eta, phi)`` are applied to every patch (simplification: a rigid wheelset
    gives each contact its own spin; pass the per-point values by calling this per point).
    """
    if not points:
        raise ValueError("no contact point: the wheel does not touch the rail")
    loads = split_load(points, N, E, nu)
    nmodel = NORMAL_MODELS.build(normal, normal_params)
    tmodel = TANGENTIAL_MODELS.build(tangential, tangential_params)
    out = []
    for cp, Ni in zip(points, loads):
        if Ni <= 0.0:
            continue
        out.append(solve_point(cp, float(Ni), xi, eta, phi, mu, nmodel, tmodel, E, nu, V, ns=ns, nx=nx))
    return out


def solve_wheel(wheel, rail, y: float, N: float, *, side: str = "right", xi: float = 0.0, eta: float = 0.0,
                phi: float = 0.0, mu: float = 0.3, normal: str = "kik_piotrowski", tangential: str = "fastsim",
                psi: float = 0.0, gauge: float = 1.435, cant: float = RAIL_CANT_1_40, E: float = E_STEEL,
                nu: float = NU_STEEL, rail_components: tuple | None = None,
                flange_back: float | None = None) -> list[PatchSolution]:
    """Contact search for a wheelset on a symmetric track, then normal and tangential contact of one wheel.

    Parameters
    ----------
    wheel, rail : Profile
        Wheel and rail profiles (``rail_components`` overrides ``rail`` with several components).
    y : float
        Lateral wheelset shift (m, positive to the left).
    N : float
        Normal load of the wheel (N), split over its contact points.
    side : {"left", "right"}
        Wheel whose contacts are solved.
    flange_back : float or None
        Flange-back distance (m); default the wheel profile's ``meta["back_to_back"]`` if present, else
        the geometry's default.
    """

    if side not in ("left", "right"):
        raise ValueError(f"side must be 'left' or 'right', got {side!r}")
    if flange_back is None:
        flange_back = wheel.meta.get("back_to_back")
    ws = WheelsetGeometry(wheel, flange_back=flange_back)
    section = TrackSection(tuple(rail_components) if rail_components else (rail,), gauge=gauge, cant=cant or None)
    wc = contact_points(ws, section, y, psi=psi)
    pts = wc.side(side)
    return solve_points(pts, N, xi=xi, eta=eta, phi=phi, mu=mu, normal=normal, tangential=tangential, E=E, nu=nu)
