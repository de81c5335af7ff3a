"""The wear laws: Archard (Jendel's wear map), wear index (USFD T-gamma), wear work, Zobory, none.

Each law is a frozen dataclass registered in :data:`~turnout_wear.wear.base.WEAR_MODELS`. Its
coefficients are dataclass fields with cited defaults; a scenario overrides them by keyword
(:func:`make_wear_model`). ``depth_increment(cells, material)`` returns the depth (m) removed from a
rail point crossing each cell once, *assuming the cell slides*; the base
(:func:`~turnout_wear.wear.base.patch_wear`) zeroes the sticking cells.

Unit conversions used below: 1 ug/(m mm^2) = 1e-9 kg / (1 m * 1e-6 m^2) = 1e-3 kg/m^3;
1 N/mm^2 = 1e6 Pa; 1 W/mm^2 = 1e6 W/m^2.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any, ClassVar

import numpy as np

from turnout_wear.wear.base import WEAR_MODELS, CellState, Material, check_positive

#: One microgram per metre rolled per mm^2 of contact, in SI (kg/m^3).
UG_PER_M_MM2 = 1e-3
#: One N/mm^2 in Pa.
N_PER_MM2 = 1e6


@WEAR_MODELS.register("none")
@dataclass(frozen=True)
class NoWear:
    """Switch wear off: zero depth everywhere."""

    name: ClassVar[str] = "none"
    #: what it stands in for: the wear step of the paper's simulation loop, here left out
    references: ClassVar[tuple[str, ...]] = (
        "The reproduced paper (turnout-wear-paper.txt), section 'Simulation program for turnout rail wear' "
        "(the wear step of the loop; 'none' leaves it out, e.g. to study the contact alone).",
    )

    def depth_increment(self, cells: CellState, material: Material) -> np.ndarray:
        """Zero depth (m), shape of the patch."""
        return np.zeros_like(cells.p)


@WEAR_MODELS.register("archard")
@dataclass(frozen=True)
class Archard:
    """Archard's law with the wear coefficient from Jendel's wear map.

    Per cell: ``dV/dA = k(p/H, v_s) * p * |s| dx / H`` (m), i.e. Archard's ``V = k N d / H`` applied to
    the cell load ``p dA`` and the distance ``d = |s| dx`` the rail point slides in the cell.
    Jendel's map (derived from Lim and Ashby's wear maps and KTH pin-on-disc tests) chooses ``k``:

    ==========================  ===========================  ==========================
    region                      condition                    ``k`` (range in the map)
    ==========================  ===========================  ==========================
    K1 (seizure)                ``p > 0.8 H``                300-400 x 1e-4
    K2                          ``v_s < 0.2 m/s``            1-10 x 1e-4
    K3                          ``0.2 <= v_s <= 0.7 m/s``    30-40 x 1e-4
    K4                          ``v_s > 0.7 m/s``            1-10 x 1e-4
    ==========================  ===========================  ==========================

    Defaults are the mid-points of the ranges (dry contact). Sources: Jendel (2002); the same
    table in Enblom and Berg (2005). The values are transcribed from the secondary literature as
    recalled; the original table could not be re-checked while writing this module.

    Simplifications: one hardness for the rail (the worn body); no humidity/lubrication factor.
    """

    k1: float = 350e-4
    k2: float = 5.5e-4
    k3: float = 35e-4
    k4: float = 5.5e-4
    v_low: float = 0.2
    v_high: float = 0.7
    p_ratio: float = 0.8

    name: ClassVar[str] = "archard"
    references: ClassVar[tuple[str, ...]] = (
        "Archard J.F. (1953) Contact and rubbing of flat surfaces. J. Appl. Phys. 24, 981-988.",
        "Jendel T. (2002) Prediction of wheel profile wear - comparisons with field measurements. "
        "Wear 253, 89-99.",
        "Enblom R., Berg M. (2005) Simulation of railway wheel profile development due to wear - "
        "influence of disc braking and contact environment. Wear 258, 1055-1063.",
    )

    def __post_init__(self) -> None:
        check_positive(self, "k1", "k2", "k3", "k4", "v_low", "v_high", "p_ratio")
        if self.v_high < self.v_low:
            raise ValueError("Archard.v_high must be >= v_low")

    def coefficient(self, p: np.ndarray, v_slip: np.ndarray, hardness: float) -> np.ndarray:
        """Jendel's wear coefficient ``k`` (dimensionless) for pressure ``p`` (Pa) and slip speed (m/s)."""
        k = np.where(v_slip < self.v_low, self.k2, np.where(v_slip <= self.v_high, self.k3, self.k4))
        return np.where(p > self.p_ratio * hardness, self.k1, k)

    def depth_increment(self, cells: CellState, material: Material) -> np.ndarray:
        """Depth (m) per cell crossing: ``k p |s| dx / H``."""
        k = self.coefficient(cells.p, cells.slip_velocity, material.hardness)
        return k * cells.p * cells.sliding_distance / material.hardness


@WEAR_MODELS.register("wear_index")
@dataclass(frozen=True)
class WearIndex:
    """Wear index (T-gamma) model with the USFD wear function.

    The local wear index is the frictional energy per unit area and per metre rolled,
    ``T gamma / A = |tau . s|`` (N/mm^2 in the function). The USFD function gives the mass lost per
    metre rolled per mm^2 of contact (ug/(m mm^2)):

    ==============================  =====================================
    ``T gamma / A`` (N/mm^2)         wear rate ``K`` (ug/(m mm^2))
    ==============================  =====================================
    ``< 10.4``  (mild)               ``5.3 T gamma / A``
    ``10.4 - 77.2``  (severe)        ``55.0``
    ``> 77.2``  (catastrophic)       ``61.9 T gamma / A - 4778.7``
    ==============================  =====================================

    Per cell the depth is ``K dx / rho`` (the rail point is in the cell over ``dx`` of rolling).
    Sources: Lewis and Dwyer-Joyce (2004) twin-disc tests (R8T wheel on UIC60 900A rail), the function
    as used by Braghin et al. (2006). As printed, the catastrophic branch starts from about zero at
    77.2 N/mm^2 (61.9 * 77.2 = 4778.7); with ``continuous=True`` (default) the rate is kept at least at
    the severe plateau there, a documented deviation that avoids a non-physical drop.

    Simplification: the function was measured for the wheel steel of the twin-disc pair; we apply it
    to the U71Mn rail steel.
    """

    t1: float = 10.4
    t2: float = 77.2
    k_mild: float = 5.3
    k_severe: float = 55.0
    k_cat: float = 61.9
    k_cat_offset: float = 4778.7
    continuous: bool = True

    name: ClassVar[str] = "wear_index"
    references: ClassVar[tuple[str, ...]] = (
        "Lewis R., Dwyer-Joyce R.S. (2004) Wear mechanisms and transitions in railway wheel steels. "
        "Proc. IMechE Part J 218, 467-478.",
        "Braghin F., Lewis R., Dwyer-Joyce R.S., Bruni S. (2006) A mathematical model to predict railway "
        "wheel profile evolution due to wear. Wear 261, 1253-1264.",
    )

    def __post_init__(self) -> None:
        check_positive(self, "t1", "t2", "k_mild", "k_severe", "k_cat")
        if self.t2 < self.t1:
            raise ValueError("WearIndex.t2 must be >= t1")

    def rate(self, tgamma_a: np.ndarray) -> np.ndarray:
        """USFD wear rate (ug/(m mm^2)) for ``T gamma / A`` in N/mm^2."""
        x = np.asarray(tgamma_a, float)
        cat = self.k_cat * x - self.k_cat_offset
        if self.continuous:
            cat = np.maximum(cat, self.k_severe)
        return np.where(x < self.t1, self.k_mild * x, np.where(x <= self.t2, self.k_severe, cat))

    def depth_increment(self, cells: CellState, material: Material) -> np.ndarray:
        """Depth (m) per cell crossing: ``K(T gamma/A) dx / rho``."""
        K = self.rate(cells.friction_per_length / N_PER_MM2) * UG_PER_M_MM2
        return K * cells.dx / material.density


@WEAR_MODELS.register("wear_work")
@dataclass(frozen=True)
class WearWork:
    """Wear-work model: worn volume proportional to the frictional work, with one coefficient.

    ``dV = k_w dW_f``; per cell the frictional work per unit area is ``|tau . s| dx`` (J/m^2), so the
    depth is ``k_w |tau . s| dx`` (m). Unlike the wear index there are no regime transitions: this is
    the first part of Krause and Poll's (1986) wear model, "the wear quantities [...] are first of
    all proportional to the frictional work" (taken as the paper's ref. 33; the reference list is not
    in our copy of the paper); their second part, a proportionality
    factor that changes between mild and severe wear with the frictional power per contact area, is
    what the :class:`Zobory` law adds.

    **Default ``k_w`` is DERIVED, not a published wear-work coefficient.** No coefficient published
    for a wear-work law (Krause and Poll 1986; the paper's ref. 35, Li; the turnout wear-work studies)
    could be retrieved. The default is the one published energy wear coefficient at hand: the mild
    regime slope of the USFD wear function, 5.3 ug/(m mm^2) per N/mm^2 of ``T gamma / A`` (Lewis and
    Dwyer-Joyce 2004, R8T wheel on UIC60 900A rail twin-disc tests, as tabulated by Braghin et al.
    2006), i.e. 5.3 ug of steel per joule of frictional energy = 5.3e-9 kg/J, divided by the density
    7850 kg/m^3: ``k_w = 6.752e-13 m^3/J`` (= 6.752e-4 mm^3/(N m)). Consequences: ``wear_work``
    coincides with ``wear_index`` wherever ``T gamma / A < 10.4 N/mm^2``; the coefficient was measured
    on wheel steel, not on U71Mn rail. Override it (``make_wear_model("wear_work", k_w=...)``) when
    a measured value exists.

    Searched without result (2026-12-13, two sessions, about 87 look-ups of the project's stored
    public corpora): a wear-work (frictional-work) coefficient in mm^3/(N m) or kg/J for rail steel,
    U71Mn or 60 kg/m rails (Krause and Poll 1986; the turnout wear-work studies of Wang Ping, Xu
    Jingmang, Ma Xiaochuan and Li; Chinese-language theses). The corpora hold only titles or opening
    pages of these papers; the log is in docs/decisions/wear-models.md.
    """

    k_w: float = 5.3e-9 / 7850.0

    name: ClassVar[str] = "wear_work"
    references: ClassVar[tuple[str, ...]] = (
        "Krause H., Poll G. (1986) Wear of wheel-rail surfaces. Wear 113, 103-122 (form of the law).",
        "Lewis R., Dwyer-Joyce R.S. (2004) Wear mechanisms and transitions in railway wheel steels. "
        "Proc. IMechE Part J 218, 467-478 (mild-regime energy coefficient 5.3 ug/(m mm^2) per N/mm^2).",
        "Braghin F., Lewis R., Dwyer-Joyce R.S., Bruni S. (2006) A mathematical model to predict railway "
        "wheel profile evolution due to wear. Wear 261, 1253-1264 (the same coefficient, tabulated).",
        "DERIVED DEFAULT: k_w = 5.3e-9 kg/J / 7850 kg/m^3 is the USFD mild-regime slope, not a published "
        "wear-work coefficient (none could be retrieved); see docs/decisions/wear-models.md.",
    )

    def __post_init__(self) -> None:
        check_positive(self, "k_w")

    def depth_increment(self, cells: CellState, material: Material) -> np.ndarray:
        """Depth (m) per cell crossing: ``k_w |tau . s| dx``."""
        return self.k_w * cells.friction_per_length * cells.dx


@WEAR_MODELS.register("zobory")
@dataclass(frozen=True)
class Zobory:
    """Zobory's model: mass wear rate per unit area from the frictional power density, with thresholds.

    ``dm/(dA dt) = k(P_f) P_f`` with ``P_f = |tau . s| V`` (W/m^2) and a piecewise-constant coefficient:
    zero below ``pf0`` (no wear), ``k_mild`` up to ``pf1``, ``k_severe`` above. Per cell the depth is
    ``k(P_f) P_f (dx / V) / rho``; within one regime this equals ``k |tau . s| dx / rho``, the frictional
    work law. The form follows Zobory (1997); the regime change with the frictional power per contact
    area is Krause and Poll's (1986) observation (surface temperature, approximated by frictional power
    over contact area, governs the mild/severe transition).

    **PLACEHOLDER COEFFICIENTS.** Zobory's published coefficient values (and those of Szabo and
    Zobory, and of Krause and Poll) could not be retrieved. Status of each default:

    * ``k_mild`` = 5.3e-9 kg/J: a published energy wear coefficient, but the USFD mild-regime slope
      (Lewis and Dwyer-Joyce 2004; Braghin et al. 2006), not Zobory's value;
    * ``pf1`` (mild/severe threshold): by default (``None``) **derived**, not Zobory's: the USFD
      mild/severe transition ``T gamma / A = 10.4 N/mm^2`` (Lewis and Dwyer-Joyce 2004) expressed as a
      frictional power density at the cell's rolling speed, ``pf1 = 10.4e6 N/m^2 * V`` (since
      ``P_f / V = |tau . s|`` is exactly ``T gamma / A`` per unit area), so the regimes fall where the
      measured wear regimes of rail steel change, at any speed (at 350 km/h about 1000 W/mm^2; the
      earlier placeholder 4 W/mm^2 put every cell of a high-speed contact in the severe regime). A
      number overrides it (W/m^2);
    * ``k_severe`` = 10 ``k_mild``: UNSOURCED placeholder (severe wear taken one order of magnitude
      above mild; the USFD severe-regime rate is about ten times the mild one at the transition);
    * ``pf0`` = 0: no lower threshold (placeholder).

    With these defaults Zobory coincides with the wear-work model where ``T gamma / A < 10.4 N/mm^2``
    and is ten times it above. Do not draw conclusions from its absolute values until published
    coefficients replace them.

    Searched without result (2026-12-13, two sessions, about 87 look-ups of the project's stored
    public corpora): Zobory's (1997) frictional-power-density thresholds and per-regime wear
    coefficients, also as tabulated by Szabo and Zobory, Pombo et al. (2010, 2011), Enblom (2009),
    Ignesti et al. (2012), Bosso et al. (2022) and Chinese wheel/turnout wear studies, and Krause and
    Poll's (1986) mild/severe transition value of frictional power per contact area. The corpora hold
    only titles, abstracts or opening pages of these papers, and no public code implements the law;
    the log is in docs/decisions/wear-models.md.
    """

    k_mild: float = 5.3e-9
    k_severe: float = 5.3e-8
    pf0: float = 0.0
    pf1: float | None = None
    #: USFD mild/severe transition of T gamma / A (N/m^2) that sets the default pf1 = t1_usfd * V
    t1_usfd: float = 10.4e6

    name: ClassVar[str] = "zobory"
    references: ClassVar[tuple[str, ...]] = (
        "Zobory I. (1997) Prediction of wheel/rail profile wear. Vehicle System Dynamics 28, 221-259 "
        "(form of the law).",
        "Krause H., Poll G. (1986) Wear of wheel-rail surfaces. Wear 113, 103-122 (mild/severe transition "
        "governed by frictional power per contact area).",
        "Lewis R., Dwyer-Joyce R.S. (2004) Proc. IMechE Part J 218, 467-478 (source of k_mild, the USFD "
        "mild-regime slope 5.3 ug/J).",
        "PLACEHOLDER COEFFICIENTS: k_severe = 10 k_mild and pf0 = 0 are unsourced, and the default "
        "pf1 is derived from the USFD transition T gamma / A = 10.4 N/mm^2 at the rolling speed, not "
        "Zobory's; his published values could not be retrieved; see docs/decisions/wear-models.md.",
    )

    def __post_init__(self) -> None:
        check_positive(self, "k_mild", "k_severe", "t1_usfd")
        if self.pf1 is not None:
            check_positive(self, "pf1")
            if self.pf0 < 0 or self.pf0 > self.pf1:
                raise ValueError("Zobory.pf0 must satisfy 0 <= pf0 <= pf1")
        elif self.pf0 < 0:
            raise ValueError("Zobory.pf0 must be >= 0")

    def threshold(self, V: float) -> float:
        """Mild/severe threshold ``pf1`` (W/m^2) at rolling speed ``V`` (m/s): the given one, or the
        USFD transition ``t1_usfd * V``."""
        return float(self.pf1) if self.pf1 is not None else self.t1_usfd * float(V)

    def coefficient(self, pf: np.ndarray, V: float = 1.0) -> np.ndarray:
        """Mass wear coefficient (kg/J) at frictional power density ``pf`` (W/m^2), speed ``V`` (m/s)."""
        k = np.where(pf < self.threshold(V), self.k_mild, self.k_severe)
        return np.where(pf < self.pf0, 0.0, k)

    def depth_increment(self, cells: CellState, material: Material) -> np.ndarray:
        """Depth (m) per cell crossing: ``k(P_f) P_f (dx/V) / rho``."""
        pf = cells.friction_power_density
        return self.coefficient(pf, cells.V) * pf * cells.dwell_time / material.density


def make_wear_model(name: str, **params: Any):
    """Build the wear model registered as ``name`` with coefficient overrides.

    Raises
    ------
    ScenarioError
        Unknown model name (with a "did you mean"); unknown coefficient (naming it and listing the valid
        ones) or an invalid value (:meth:`~turnout_wear.registry.Registry.build`).
    """
    return WEAR_MODELS.build(name, params)
