"""The Hertz normal model (``hertz``) and the load split over several contact points.

The normal models (``hertz`` here, ``kik_piotrowski`` and ``stripes`` in :mod:`.semi_hertz`,
``kalker_exact`` in :mod:`turnout_wear.contact.exact.normal`) are frozen dataclasses registered in
:data:`~.base.NORMAL_MODELS`, each with ``solve(cp: ContactPoint, N, E=..., nu=..., ns=..., nx=...) ->
ContactPatch``. Several contact points of one wheel: distribute the wheel load with :func:`split_load`
and solve each point with its share.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass
from typing import ClassVar

import numpy as np
from scipy.optimize import brentq

from turnout_wear.contact.normal.base import NORMAL_MODELS
from turnout_wear.contact.normal.hertz import _check_material, _check_positive, _strip_patch, hertz
from turnout_wear.contact.patch import ContactPatch, ContactPoint
from turnout_wear.conventions import E_STEEL, NU_STEEL
from turnout_wear.errors import ConvergenceError

__all__ = ["B_MIN", "NORMAL_MODELS", "HertzNormal", "split_load"]


@NORMAL_MODELS.register("hertz")
@dataclass(frozen=True)
class HertzNormal:
    """Hertz's ellipse from the curvature sums at the contact point (:func:`~.hertz.hertz`), discretised
    strip-wise (each strip spans its chord, ``ns`` strips, ``nx`` cells)."""

    name: ClassVar[str] = "hertz"
    references: ClassVar[tuple[str, ...]] = (
        "Hertz H. (1882) Ueber die Beruehrung fester elastischer Koerper. J. reine angew. Math. 92, 156-171.",
        "Johnson K.L. (1985) Contact Mechanics. Cambridge University Press, ch. 4.",
    )

    def solve(self, cp: ContactPoint, N: float, E: float = E_STEEL, nu: float = NU_STEEL, *, ns: int = 40,
              nx: int = 40) -> ContactPatch:
        """Hertz patch carrying ``N`` at ``cp`` (uses ``cp.A``, ``cp.B``)."""
        h = hertz(cp.A, cp.B, N, E, nu)
        return _strip_patch(h.a, h.b, h.N, ns, nx, "hertz", cp.angle, "hertz", h.approach, s0=cp.s_rail,
                            y0=cp.y_rail, rail_index=cp.rail_index)


def _no_carrier(points: Sequence[ContactPoint]) -> ConvergenceError:
    return ConvergenceError(f"no contact point can carry the vertical wheel load (contact angles "
                            f"{', '.join(f'{math.degrees(p.angle):.0f}' for p in points)} deg)")


#: Smallest curvature sum (1/m) used for the contact stiffness in :func:`split_load`.
B_MIN = 1.0


def split_load(points: Sequence[ContactPoint], N: float, E: float = E_STEEL, nu: float = NU_STEEL, *,
               vertical: bool = False) -> np.ndarray:
    """Distribute a wheel load over several contact points from their undeformed gaps.

    All points share one rigid approach ``d`` of wheel and rail; point ``i`` is compressed by
    ``delta_i = d - (gap_i - min gap)`` and carries Hertz's ``N_i = K_i delta_i^(3/2)`` with
    ``K_i = N_ref / delta_ref^(3/2)`` from its curvature sums (Hertz: ``delta ~ N^(2/3)``). ``d`` solves
    ``sum N_i = N`` (or ``sum N_i cos(angle_i) = N`` with ``vertical=True``, ``N`` then being the vertical
    wheel load).

    Simplification: the approach is taken along each point's own normal, i.e. the normals are treated
    as parallel for the compatibility condition.

    Parameters
    ----------
    points : sequence of ContactPoint
    N : float
        Total normal (or vertical) load (N), > 0.

    Returns
    -------
    ndarray
        Normal load of each point (N); zero for points that stay open.
    """
    N = _check_positive("N", N)
    _check_material(E, nu)
    if len(points) == 0:
        raise ValueError("points must hold at least one contact point")
    if len(points) == 1:
        # one point carries the whole load: the checks below without their arrays (the common case)
        p = points[0]
        if not math.isfinite(float(p.gap)):
            raise ValueError("gap of a contact point is NaN")
        w0 = math.cos(p.angle) if vertical else 1.0
        if not w0 > 0.0:
            raise _no_carrier(points)
        return np.array([N / w0])
    gaps = np.array([float(p.gap) for p in points])
    if not np.all(np.isfinite(gaps)):
        raise ValueError("gap of a contact point is NaN")
    w = np.array([math.cos(p.angle) for p in points]) if vertical else np.ones(len(points))
    # with a vertical load, a point whose normal points below the horizontal (contact angle beyond
    # 90 deg, e.g. under a rounded edge) cannot be pressed by it: it stays open
    carries = w > 0.0
    if not carries.any():
        raise _no_carrier(points)
    g = np.where(carries, gaps - gaps[carries].min(), np.inf)
    K = np.zeros(len(points))
    for i, p in enumerate(points):
        if not carries[i]:
            continue
        # a point at a profile corner or in a conformal zone can carry a non-positive (or undefined)
        # curvature sum from the splines although the gap has a minimum there; its stiffness is then
        # taken at B_MIN (Hertz's stiffness varies only with the cube root of the curvature ratio)
        A = p.A if math.isfinite(p.A) else B_MIN
        B = p.B if math.isfinite(p.B) else B_MIN
        ref = hertz(max(A, B_MIN), max(B, B_MIN), 1.0e4, E, nu)
        K[i] = ref.N / ref.approach**1.5

    def compressed(d: float) -> np.ndarray:
        return np.where(carries, np.maximum(d - np.where(carries, g, 0.0), 0.0), 0.0)

    def total(d: float) -> float:
        return float(np.sum(w * K * compressed(d) ** 1.5)) - N

    i0 = int(np.argmin(g))
    hi = (N / (w[i0] * K[i0])) ** (2.0 / 3.0) + float(np.max(g[carries]))
    d = brentq(total, 0.0, hi * 1.01 + 1e-12, xtol=1e-15, rtol=1e-13)
    return K * compressed(d) ** 1.5
