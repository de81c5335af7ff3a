"""The quasi-static passage model: a screening model, no time integration.

Every wheelset runs centred at a set of lateral positions drawn from a normal distribution
(Gauss-Hermite points, standard deviation ``lateral_spread_m``) with zero yaw, its static wheel load
split over the contact points by their gaps, creepages from rigid-wheelset kinematics and, in the
traction model, the relative spin that makes the creep forces of each powered wheelset balance its
share of the running resistance. No dynamic load variation, no yaw or lateral creepage, and on the
diverging route a mean offset from the pure-rolling condition ``delta_r = 2 b0 r0 / R`` rather than
from curving dynamics.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from typing import ClassVar

import numpy as np

from turnout_wear.contact.geometry import contact_points
from turnout_wear.contact.normal import split_load
from turnout_wear.contact.tangential.kalker_coefficients import kalker_coefficients
from turnout_wear.conventions import G_ACC
from turnout_wear.dynamics.passages.base import (
    PASSAGE_MODELS,
    ContactState,
    PassageInputs,
    PassageRecords,
    PassageSection,
    WheelPass,
    gauss_hermite_positions,
    kinematic_creepages,
)


@PASSAGE_MODELS.register("quasi_static")
@dataclass(frozen=True)
class QuasiStaticPassage:
    """Screening passage model (module docstring).

    Parameters
    ----------
    lateral_spread_m : float
        Standard deviation of the wheelsets' lateral position (m; scenario
        ``dynamics.lateral_spread_mm``).
    """

    lateral_spread_m: float = 2e-3

    name: ClassVar[str] = "quasi_static"
    references: ClassVar[tuple[str, ...]] = (
        "The reproduced paper (turnout-wear-paper.txt), section 'Train dynamic model' (traction force "
        "balancing the running resistance of eq. (1)).",
        "Kalker J.J. (1990) Three-Dimensional Elastic Bodies in Rolling Contact. Kluwer, Sec. 2.2 (the linear "
        "creep coefficient C11 of the traction balance).",
        "Abramowitz M., Stegun I.A. (1964) Handbook of Mathematical Functions. NBS, eq. 25.4.46 (Gauss-Hermite "
        "quadrature, here in the probabilists' form, over the normal distribution of lateral positions).",
    )
    #: Gauss-Hermite points of the lateral-position distribution.
    N_LATERAL_POINTS: ClassVar[int] = 5

    def __post_init__(self):
        if not self.lateral_spread_m >= 0:
            raise ValueError(f"lateral_spread_m must be >= 0, got {self.lateral_spread_m!r}")

    @staticmethod
    def traction_per_powered_wheelset(inputs: PassageInputs) -> float:
        """Traction force (N) of each powered wheelset balancing the unit's running resistance."""
        train, cfg = inputs.train, inputs.config
        n_powered = 4 * sum(train.powered)
        if cfg.longitudinal != "traction" or n_powered == 0:
            return 0.0
        R = train.resistance.force(cfg.speed_kmh / 3.6, train.mass * G_ACC)
        return R / n_powered

    @staticmethod
    def mean_offset(inputs: PassageInputs, section, kappa: float) -> float:
        """Lateral position of pure rolling on a curve, ``delta_r(y) = -2 b0 r0 kappa`` (0 on straight)."""
        if abs(kappa) < 1e-9:
            return 0.0

        ws = inputs.wheelset
        ys = np.linspace(-0.012, 0.012, 49)
        dr = np.array([contact_points(ws, section, float(y), gap_function=False).delta_r for y in ys])
        target = -2.0 * inputs.config.rail_offset_m * ws.r0 * kappa
        ok = np.isfinite(dr)
        ys, dr = ys[ok], dr[ok]
        order = np.argsort(dr)
        return float(np.clip(np.interp(target, dr[order], ys[order]), ys.min(), ys.max()))

    @staticmethod
    def loaded_points(inputs: PassageInputs, wc) -> dict[str, list]:
        """Per side, ``(point, N, patch, fell_back)`` of every loaded contact point of a wheelset: the
        static wheel load split over the points by their gaps, the patch of the run's normal model."""

        cfg = inputs.config
        out = {}
        for side in ("left", "right"):
            pts = wc.side(side)
            out[side] = []
            if not pts:
                continue
            loads = split_load(pts, cfg.wheel_load_N, cfg.E_Pa, cfg.nu, vertical=True)
            for p, N in zip(pts, loads, strict=True):
                if N <= 0:
                    continue
                patch, fell_back = inputs.normal_patch(p, float(N))
                out[side].append((p, float(N), patch, fell_back))
        return out

    @staticmethod
    def linear_stiffness(inputs: PassageInputs, loaded: dict[str, list]) -> tuple[float, float]:
        """Sums ``S1 = sum k_i (r0 - r_i) / r0`` and ``S2 = sum k_i r_i / r0`` of a wheelset's contacts.

        ``k_i = G a_i b_i C11_i`` is the longitudinal creep stiffness of contact ``i`` (Kalker's linear
        theory, on the patch of the run's normal model), so the relative spin that makes the creep
        forces balance a traction ``F`` is ``omega = (F + S1) / S2``.
        """

        cfg = inputs.config
        G = cfg.E_Pa / (2 * (1 + cfg.nu))
        r0 = inputs.wheelset.r0
        S1 = S2 = 0.0
        for side in ("left", "right"):
            for p, _, patch, _ in loaded[side]:
                k = G * patch.a * patch.b * kalker_coefficients(patch.a, patch.b, cfg.nu).C11
                S1 += k * (r0 - p.rolling_radius) / r0
                S2 += k * p.rolling_radius / r0
        return S1, S2

    def passes(self, inputs: PassageInputs, sections: Sequence[PassageSection], update_index: int = 0,
               map_fn=None) -> PassageRecords:
        """WheelPass records per section; ``update_index`` and ``map_fn`` are accepted and not used
        (nothing is random; the sections are cheap)."""

        cfg, ws, train = inputs.config, inputs.wheelset, inputs.train
        n_ws = 4 * train.n_cars
        n_powered = 4 * sum(train.powered)
        V = cfg.speed_m_s
        F = self.traction_per_powered_wheelset(inputs)
        out = []
        for sec in sections:
            kappa = sec.curvature_per_m
            ys, wts = gauss_hermite_positions(self.mean_offset(inputs, sec.track, kappa), self.lateral_spread_m,
                                              self.N_LATERAL_POINTS)
            recs = []
            for y, w in zip(ys, wts, strict=True):
                wc = contact_points(ws, sec.track, float(y))
                loaded = self.loaded_points(inputs, wc)
                S1, S2 = self.linear_stiffness(inputs, loaded)
                for powered, count in ((True, n_powered), (False, n_ws - n_powered)):
                    if count == 0:
                        continue
                    omega = ((F if powered else 0.0) + S1) / S2 if S2 > 0 else 0.0
                    pair = []
                    for side in ("left", "right"):
                        contacts = [
                            ContactState(N, *kinematic_creepages(p.angle, p.rolling_radius, cfg.rail_offset_m + p.y_rail,
                                                                 side, r0=ws.r0, omega=omega, psi=0.0, curvature=kappa),
                                         y_rail=p.y_rail, rail_index=p.rail_index, point=p, patch=patch,
                                         patch_fallback=fell_back)
                            for p, N, patch, fell_back in loaded[side]]
                        pair.append(WheelPass("unit", side, float(y), 0.0, V, weight=w * count, contacts=contacts,
                                              wheelset_contact=wc))
                    recs.append(pair)
            out.append(recs)
        return PassageRecords(out)
