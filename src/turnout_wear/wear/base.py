"""The part every wear model shares: material, per-cell contact state, and "wear only where it slips".

A wear model is a small frozen dataclass that turns the state of one contact-patch cell (pressure,
traction, slip) into the depth removed from a rail material point that crosses that cell once. This
module builds that per-cell state from a :class:`~turnout_wear.contact.patch.ContactPatch` and its
:class:`~turnout_wear.contact.patch.TangentialResult`, applies the model **only to sliding cells**, and
integrates along the rolling direction to a depth per strip.

Kinematics of one passage (rail at rest, patch moving at the rolling speed ``V``): a rail point on
strip ``j`` stays in cell ``i`` for the time ``dt = dx_j / V``; the local slip velocity is
``V |s|`` with ``s = (sx, sy)`` the slip divided by ``V``; so in that cell the point slides the distance
``|s| dx_j`` and receives the frictional energy per unit area ``|tau . s| dx_j``. Summing the depth
increments of the cells of a strip gives the depth per strip (volume per unit area, m). The volume
removed per metre rolled is ``sum_j depth_j dy`` (m^3/m).
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

import numpy as np

from turnout_wear.contact.patch import ContactPatch, TangentialResult
from turnout_wear.conventions import (
    E_STEEL,
    HB_RAIL_U71MN,
    HB_WHEEL_ER8,
    NU_STEEL,
    RHO_STEEL,
    brinell_to_pa,
)
from turnout_wear.registry import Registry

#: The wear models, chosen by name (scenario key ``wear.model``; the contract:
#: :mod:`turnout_wear.registry`): every public module of this package. A model's
#: ``depth_increment(cells, material)`` gives the depth (m) per sliding cell crossed.
WEAR_MODELS = Registry(
    "wear model",
    field="wear.model",
    params_field="wear.coefficients",
    requires=("depth_increment",),
    sources=("turnout_wear.wear",),
)


@dataclass(frozen=True)
class Material:
    """Properties of the body being worn.

    Attributes
    ----------
    hardness : float
        Hardness (Pa), used by Archard's law and Jendel's wear map.
    density : float
        Density (kg/m^3), to turn a mass loss into a volume.
    E, nu : float
        Young's modulus (Pa) and Poisson's ratio (recorded; not used by the wear laws).
    name : str
        Short name for reports.
    """

    hardness: float = brinell_to_pa(HB_RAIL_U71MN)
    density: float = RHO_STEEL
    E: float = E_STEEL
    nu: float = NU_STEEL
    name: str = "U71Mn rail, 300 HB"

    def __post_init__(self) -> None:
        check_positive(self, "hardness", "density", "E")


def check_positive(obj: Any, *names: str) -> None:
    """Validate fields of a material or wear model: each positive and finite.

    Raises
    ------
    ValueError
        ``"{Class}.{name} must be positive and finite, got {value!r}"`` for the first that is not.
    """
    for name in names:
        v = getattr(obj, name)
        if not (np.isfinite(v) and v > 0):
            raise ValueError(f"{type(obj).__name__}.{name} must be positive and finite, got {v!r}")


#: U71Mn rail steel (GB/T 2585-2007), 300 HB; the paper's material data (E 206 GPa, nu 0.3, 7850 kg/m^3).
RAIL_U71MN = Material()
#: ER8 wheel steel (EN 13262), 280 HB.
WHEEL_ER8 = Material(hardness=brinell_to_pa(HB_WHEEL_ER8), name="ER8 wheel, 280 HB")


@dataclass(frozen=True)
class CellState:
    """State of the sliding cells of one patch, as seen by a wear law (all arrays shape (ns, nx)).

    Attributes
    ----------
    p : ndarray
        Normal pressure (Pa).
    tau : ndarray
        Magnitude of the tangential traction (Pa).
    slip : ndarray
        Magnitude of the local slip divided by the rolling speed, ``|s|`` (dimensionless).
    friction_per_length : ndarray
        Frictional energy per unit area and per metre rolled, ``|tau . s|`` (Pa = J/m^3); the local
        ``T gamma / A``.
    dx : ndarray
        Cell length along the rolling direction (m), broadcast to (ns, nx).
    V : float
        Rolling speed (m/s).
    """

    p: np.ndarray
    tau: np.ndarray
    slip: np.ndarray
    friction_per_length: np.ndarray
    dx: np.ndarray
    V: float

    @property
    def slip_velocity(self) -> np.ndarray:
        """Sliding velocity ``V |s|`` (m/s)."""
        return self.V * self.slip

    @property
    def sliding_distance(self) -> np.ndarray:
        """Distance a rail point slides while crossing the cell, ``|s| dx`` (m)."""
        return self.slip * self.dx

    @property
    def friction_power_density(self) -> np.ndarray:
        """Frictional power per unit area ``|tau . s| V`` (W/m^2)."""
        return self.friction_per_length * self.V

    @property
    def dwell_time(self) -> np.ndarray:
        """Time a rail point spends in the cell, ``dx / V`` (s)."""
        return self.dx / self.V


@dataclass(frozen=True)
class PatchWear:
    """Wear of the rail from one patch in one wheel passage.

    Attributes
    ----------
    depth_cell : ndarray (ns, nx)
        Depth removed while crossing each cell (m); zero in sticking cells.
    depth_strip : ndarray (ns,)
        Depth removed per strip by one passage (m): the sum over the cells of the strip.
    y : ndarray (ns,)
        Strip centres in the contact-local frame (m).
    dy : float
        Strip width (m).
    s_rail, y_rail : ndarray (ns,)
        Strip centres on the rail profile (arc length, lateral), copied from the patch (may be empty).
    angle : float
        Contact angle of the patch (rad).
    rail_index : int
        Component of the rail section worn.
    model : str
        Wear model name.
    """

    depth_cell: np.ndarray
    depth_strip: np.ndarray
    y: np.ndarray
    dy: float
    s_rail: np.ndarray
    y_rail: np.ndarray
    angle: float
    rail_index: int
    model: str

    @property
    def volume_per_length(self) -> float:
        """Volume removed per metre of rail rolled over (m^3/m = m^2): ``sum_j depth_j dy``."""
        return float(np.sum(self.depth_strip) * self.dy)

    @property
    def max_depth(self) -> float:
        """Largest strip depth (m)."""
        return float(self.depth_strip.max()) if self.depth_strip.size else 0.0


def sliding_mask(patch: ContactPatch, tr: TangentialResult, *, checked: bool = False) -> np.ndarray:
    """Cells where wear may occur: in contact (``p > 0``), flagged sliding, with non-zero slip.

    This is the one statement of the rule "wear only where the patch slips, never in the stick zone"
    (paper, "Comparison of the turnout wear models": no wear is observed in the adhesion zone).
    ``checked=True``: the inputs were already validated (:func:`cell_state`), not again.

    Raises
    ------
    ValueError
        If the tangential result does not resolve the cells (``slip``, ``sx``, ``sy``, ``px``, ``py``).
    """
    if not checked:
        _check_resolved(patch, tr)
    slip = np.hypot(tr.sx, tr.sy)
    return np.asarray(tr.slip, bool) & (patch.p > 0.0) & (slip > 0.0)


def _check_resolved(patch: ContactPatch, tr: TangentialResult) -> None:
    for name in ("px", "py", "sx", "sy", "slip"):
        arr = getattr(tr, name)
        if arr is None:
            raise ValueError(
                f"tr.{name} is None: a wear model needs a tangential model that resolves the cells "
                f"(e.g. FASTSIM), not only the total forces (model {tr.model!r})"
            )
        if np.shape(arr) != patch.p.shape:
            raise ValueError(f"tr.{name} has shape {np.shape(arr)}, patch.p has {patch.p.shape}")
    # one reduction over all arrays (NaN and inf propagate through the sum); the slow path names one
    if not math.isfinite(float(np.sum(tr.px)) + float(np.sum(tr.py)) + float(np.sum(tr.sx)) + float(np.sum(tr.sy))):
        for name in ("px", "py", "sx", "sy"):
            if not np.all(np.isfinite(getattr(tr, name))):
                raise ValueError(f"tr.{name} holds non-finite values")
    if not np.all(np.isfinite(patch.p)):
        raise ValueError("patch.p holds non-finite values")


def cell_state(patch: ContactPatch, tr: TangentialResult, V: float) -> CellState:
    """Per-cell state seen by the wear laws.

    Parameters
    ----------
    patch, tr
        The normal patch and its tangential solution.
    V : float
        Rolling speed (m/s), positive.
    """
    if not (np.isfinite(V) and V > 0):
        raise ValueError(f"V (rolling speed) must be positive and finite, got {V!r}")
    _check_resolved(patch, tr)
    px, py = np.asarray(tr.px, float), np.asarray(tr.py, float)
    sx, sy = np.asarray(tr.sx, float), np.asarray(tr.sy, float)
    dx = np.broadcast_to(patch.dx[:, None], patch.p.shape)
    return CellState(
        p=np.asarray(patch.p, float),
        tau=np.hypot(px, py),
        slip=np.hypot(sx, sy),
        # |tau . s|: in a sliding cell traction opposes slip, so this equals |tau| |s|.
        friction_per_length=np.abs(px * sx + py * sy),
        dx=dx,
        V=float(V),
    )


def patch_wear(
    model,
    patch: ContactPatch,
    tr: TangentialResult,
    V: float,
    material: Material = RAIL_U71MN,
) -> PatchWear:
    """Rail wear of one patch in one passage, with wear only in the sliding cells.

    Parameters
    ----------
    model
        A wear model instance (from :data:`WEAR_MODELS`), with ``depth_increment(cells, material)``.
    patch, tr
        Normal patch and tangential result with resolved cells.
    V : float
        Rolling speed (m/s).
    material : Material
        The worn body (default: U71Mn rail).

    Returns
    -------
    PatchWear
        Depth per cell and per strip (m) and the mapping data of the strips.
    """
    cells = cell_state(patch, tr, V)
    mask = sliding_mask(patch, tr, checked=True)
    depth = np.zeros(patch.p.shape)
    if mask.any():
        d = np.asarray(model.depth_increment(cells, material), float)
        if d.shape != depth.shape:
            raise ValueError(f"{type(model).__name__}.depth_increment returned shape {d.shape}")
        depth = np.where(mask, d, 0.0)
        if np.any(depth < 0) or not np.all(np.isfinite(depth)):
            raise ValueError(f"{type(model).__name__} produced negative or non-finite wear")
    s_rail = np.asarray(patch.s_rail, float)
    y_rail = np.asarray(patch.y_rail, float)
    return PatchWear(
        depth_cell=depth,
        depth_strip=depth.sum(axis=1),
        y=np.asarray(patch.y, float),
        dy=float(patch.dy),
        s_rail=s_rail,
        y_rail=y_rail,
        angle=float(patch.angle),
        rail_index=int(patch.rail_index),
        model=getattr(model, "name", type(model).__name__),
    )
