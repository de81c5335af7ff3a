"""The ``kalker_exact`` normal model: Kalker's exact half-space theory (NORM) on a rectangular grid built
from the contact point's undeformed gap.

The gap of a :class:`~turnout_wear.contact.patch.ContactPoint` is ``h(x, y) = h_lat(y) + A(y) x^2``:

* ``h_lat(y)``: the sampled lateral gap ``cp.gap_h`` at ``cp.gap_y`` (contact tangent plane, relative to
  the point; cubic-spline interpolation, shifted so that its smallest sample is zero; no contact outside
  the sampled range), or, where the point carries no samples (fewer than 5), Hertz's ``B y^2`` with the curvature sum
  ``B = cp.B``;
* ``A(y) = (k_w(y) + k_r) / 2``: the rolling-direction curvature sum, with the wheel's curvature
  ``cp.curv_wheel_roll`` scaled by ``rolling_radius / roll_radius_y`` where the rolling radius is sampled
  (as the semi-Hertz models), else constant ``cp.A``.

The potential contact area is a grid of ``ns`` elements across by ``nx`` along, on ``scale`` (default
1.1, as the CONTACT cases) times the bounding box of the contact: first Hertz's ellipse for the
curvatures at the point, then, if the computed contact touches the grid's edge or fills less than 80 %
of ``1/scale`` of it (a non-Hertzian gap), the box is moved or resized to ``scale`` times the computed
contact's box and the problem solved again (at most 8 times). Laterally the grid is limited to the
sampled range and the elements to the connected interval around the point where ``h_lat`` lies below
the approach (first twice Hertz's, then 1.25 times the computed one if that is larger; other
interpenetration regions are other contact points of the geometry search and carry their own share of
the load).

The patch keeps this grid: strip ``j`` is grid row ``j`` and spans the full potential contact
``[-half_x, half_x]`` with ``nx`` cells, pressure zero outside the contact (the layout of
:func:`~turnout_wear.contact.normal.hertz.elliptic_patch`), so FASTSIM and the wear models read it as any
other patch and the ``kalker_exact`` tangential model solves on it without interpolation. The
equivalent ellipse ``(a, b)`` (for FASTSIM's flexibilities and Kalker's coefficients) keeps the contact
area and takes the axis ratio from the pressure's second moments, ``a / b = sqrt(<x^2> / <y^2>)``
(Hertz: ``<x^2> = a^2 / 5``).

Simplifications: half-space (the contact angle does not vary across the patch: a conformal or flange
contact is treated in the one tangent plane of the point); equal materials; frictionless normal
problem (no coupling with the tangential tractions, exact for equal materials).
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import ClassVar

import numpy as np
from scipy.interpolate import CubicSpline

from turnout_wear.contact.exact.solver import Grid, NormalSolution, solve_normal
from turnout_wear.contact.normal.base import NORMAL_MODELS
from turnout_wear.contact.normal.hertz import _check_material, _check_positive, hertz
from turnout_wear.contact.normal.semi_hertz import _gap_of as semi_hertz_gap
from turnout_wear.contact.patch import ContactPatch, ContactPoint
from turnout_wear.conventions import E_STEEL, NU_STEEL
from turnout_wear.errors import ConvergenceError

#: Floor of the lateral curvature sum relative to ``A`` for the first (Hertz) box estimate.
B_FLOOR = 1e-3
#: Largest number of grid adjustments (re-solves) of one patch.
MAX_REGRID = 8


@dataclass(frozen=True)
class _Gap:
    """Lateral gap samples (relative to their minimum) and the rolling curvature sum, or a quadratic."""

    y: np.ndarray | None
    h: np.ndarray | None
    A: np.ndarray | float
    B: float
    y0: float

    def lateral(self, y: np.ndarray) -> np.ndarray:
        if self.y is None:
            return self.B * (y - self.y0) ** 2
        y = np.asarray(y, dtype=float)
        inside = (y >= self.y[0]) & (y <= self.y[-1])
        return np.where(inside, _spline(self.y, self.h)(np.clip(y, self.y[0], self.y[-1])), np.inf)

    def roll(self, y: np.ndarray) -> np.ndarray:
        if np.ndim(self.A) == 0:
            return np.full(np.shape(y), float(self.A))
        return np.interp(y, self.y, self.A)

    @property
    def A0(self) -> float:
        return float(self.roll(np.array([self.y0]))[0])


def _spline(y: np.ndarray, h: np.ndarray):
    """Cubic spline through the gap samples: a piecewise-linear gap would carry a saw-tooth of the sample
    spacing, which the exact theory resolves as roughness (about 1 % in the peak pressure for 0.1 mm
    samples of a 3 mm wide patch); the spline reproduces a quadratic gap exactly."""
    return CubicSpline(y, h)


def _gap_of(cp: ContactPoint) -> _Gap:
    """The gap of ``cp``: sampled (``gap_y``, ``gap_h``, at least 5 finite samples) or quadratic."""
    y = np.asarray(cp.gap_y, dtype=float)
    h = np.asarray(cp.gap_h, dtype=float)
    Bp = float(cp.B)
    if y.size >= 5 and y.shape == h.shape:
        # the sampled gap, relative to its minimum, with the rolling curvature across it: the semi-Hertz
        # models' own reading of a contact point
        g = semi_hertz_gap(cp)
        return _Gap(y=g.y, h=g.h, A=g.A, B=Bp, y0=g.y0)
    A = float(cp.A)
    if not (math.isfinite(A) and A > 0.0 and math.isfinite(Bp) and Bp > 0.0):
        raise ValueError("contact point needs gap_y/gap_h samples or positive curvature sums A, B")
    return _Gap(y=None, h=None, A=A, B=Bp, y0=0.0)


def _lateral_curvature(gap: _Gap) -> float:
    """``B`` at the point for the first box: ``cp.B`` if positive, else ``h''/2`` of the samples,
    floored at ``B_FLOOR A``."""
    A0 = gap.A0
    B = gap.B
    if not (math.isfinite(B) and B > 0.0) and gap.y is not None:
        d1 = np.gradient(gap.h, gap.y)
        B = float(0.5 * np.interp(gap.y0, gap.y, np.gradient(d1, gap.y)))
    if not math.isfinite(B):
        B = A0
    return max(B, B_FLOOR * A0)


def _row_mask(gap: _Gap, y: np.ndarray, bound: float) -> np.ndarray:
    """Rows ``y`` in the connected interval around the point where ``h_lat < bound``."""
    hl = gap.lateral(y)
    ok = hl < bound
    if not ok.any():
        return ok
    j0 = int(np.argmin(np.where(np.isfinite(hl), np.abs(y - gap.y0), np.inf)))
    if not ok[j0]:
        j0 = int(np.argmin(np.where(ok, np.abs(y - gap.y0), np.inf)))
    lo = j0
    while lo > 0 and ok[lo - 1]:
        lo -= 1
    hi = j0
    while hi < y.size - 1 and ok[hi + 1]:
        hi += 1
    out = np.zeros_like(ok)
    out[lo:hi + 1] = True
    return out


def equivalent_ellipse(patch_p: np.ndarray, x: np.ndarray, y: np.ndarray, dA: float) -> tuple[float, float]:
    """Semi-axes ``(a, b)`` (m) of the ellipse with the contact's area and the axis ratio of the pressure's
    second moments, ``a / b = sqrt(<x^2> / <y^2>)`` (moments about the pressure centroid).

    Parameters
    ----------
    patch_p : ndarray, shape (ny, nx)
        Pressure (Pa).
    x, y : ndarray, shape (nx,), (ny,)
        Element centres (m).
    dA : float
        Element area (m^2).
    """
    P = float(patch_p.sum())
    area = float(np.count_nonzero(patch_p > 0)) * dA
    if P <= 0.0 or area <= 0.0:
        return 0.0, 0.0
    X, Y = x[None, :], y[:, None]
    xc = float(np.sum(patch_p * X)) / P
    yc = float(np.sum(patch_p * Y)) / P
    mxx = float(np.sum(patch_p * (X - xc) ** 2)) / P
    myy = float(np.sum(patch_p * (Y - yc) ** 2)) / P
    # a single row or column of elements: the width of one element stands for the missing moment
    mxx = max(mxx, (x[1] - x[0]) ** 2 / 12.0 if x.size > 1 else 0.0)
    myy = max(myy, (y[1] - y[0]) ** 2 / 12.0 if y.size > 1 else 0.0)
    ratio = math.sqrt(mxx / myy) if myy > 0 else 1.0
    a = math.sqrt(area / math.pi * ratio)
    b = math.sqrt(area / math.pi / ratio)
    return a, b


@NORMAL_MODELS.register("kalker_exact")
@dataclass(frozen=True)
class KalkerExactNormal:
    """Kalker's exact normal contact (NORM) of two half-spaces on a grid (see the module docstring).

    Parameters
    ----------
    scale : float
        Size of the potential contact area relative to the contact's bounding box (>= 1; 1.1 in the
        CONTACT cases).
    tol : float
        Tolerance of the Polonsky-Keer iteration (relative pressure change).

    Notes
    -----
    ``solve(cp, N, E, nu, ns=40, nx=40)``: ``ns`` grid rows (strips) across, ``nx`` elements along the
    rolling direction.
    """

    scale: float = 1.1
    tol: float = 1e-9
    name: ClassVar[str] = "kalker_exact"
    references: ClassVar[tuple[str, ...]] = (
        "Kalker J.J. (1990) Three-Dimensional Elastic Bodies in Rolling Contact. Kluwer, Dordrecht, Ch. 5 "
        "(NORM).",
        "Polonsky I.A., Keer L.M. (1999) A numerical method for solving rough contact problems based on the "
        "multi-level multi-summation and conjugate gradient techniques. Wear 231, 206-219.",
        "Vollebregt E.A.H. (2014) A new solver for the elastic normal contact problem using conjugate "
        "gradients, deflation, and an FFT-based preconditioner. J. Comput. Phys. 257, 333-351.",
        "Love A.E.H. (1929) The stress produced in a semi-infinite solid by pressure on part of the boundary. "
        "Phil. Trans. R. Soc. London A 228, 377-420.",
    )

    def __post_init__(self):
        if not (math.isfinite(float(self.scale)) and float(self.scale) >= 1.0):
            raise ValueError(f"scale must be >= 1, got {self.scale!r}")
        if not (math.isfinite(float(self.tol)) and float(self.tol) > 0.0):
            raise ValueError(f"tol must be positive, got {self.tol!r}")

    def solve_grid(self, cp: ContactPoint, N: float, E: float = E_STEEL, nu: float = NU_STEEL, *,
                   ns: int = 40, nx: int = 40) -> NormalSolution:
        """The grid solution (pressure, approach, grid) behind :meth:`solve`."""
        N = _check_positive("N", N)
        _check_material(E, nu)
        if not (0.0 <= float(nu) < 0.5):
            raise ValueError(f"nu must lie in [0, 0.5), got {nu!r}")
        if ns < 1 or nx < 1:
            raise ValueError(f"ns and nx must be >= 1, got ns={ns}, nx={nx}")
        gap = _gap_of(cp)
        A0 = gap.A0
        hz = hertz(A0, _lateral_curvature(gap), N, E, nu)
        s = float(self.scale)
        half_x = s * hz.a
        y_lo, y_hi = gap.y0 - s * hz.b, gap.y0 + s * hz.b
        bound = 2.0 * hz.approach
        sol = None
        touch_x = touch_lo = touch_hi = False
        for _ in range(MAX_REGRID):
            if gap.y is not None:
                y_lo, y_hi = max(y_lo, float(gap.y[0])), min(y_hi, float(gap.y[-1]))
            grid = Grid.centred(nx, ns, half_x, y_lo, y_hi)
            X, Y = grid.x[None, :], grid.y[:, None]
            h = gap.lateral(grid.y)[:, None] + gap.roll(grid.y)[:, None] * X**2
            rows = _row_mask(gap, grid.y, bound)
            if not rows.any():
                raise ValueError(f"{self.name}: no interpenetration region around the contact point")
            mask = rows[:, None] & np.isfinite(h)
            p0 = np.sqrt(np.maximum(1.0 - (X / hz.a) ** 2 - ((Y - gap.y0) / hz.b) ** 2, 0.0))
            sol = solve_normal(h, grid, E, nu, load=N, mask=mask, p_init=p0 if np.any(p0 * mask) else None,
                               tol=self.tol)
            if sol.approach >= bound:
                # the lateral limit (rows where h_lat < bound) may have cut the contact: widen, solve again
                bound = 1.25 * sol.approach
                continue
            c = sol.contact
            rc = np.flatnonzero(c.any(axis=1))
            cc = np.flatnonzero(c.any(axis=0))
            touch_lo, touch_hi = bool(rc[0] == 0), bool(rc[-1] == ns - 1)
            touch_x = cc[0] == 0 or cc[-1] == nx - 1
            # the sampled gap ends where the contact may not extend further
            if gap.y is not None:
                touch_lo = touch_lo and grid.y0 > gap.y[0]
                touch_hi = touch_hi and grid.y0 + ns * grid.dy < gap.y[-1]
            cx = max(abs(grid.x[cc[0]] - 0.5 * grid.dx), abs(grid.x[cc[-1]] + 0.5 * grid.dx))
            cy_lo = grid.y[rc[0]] - 0.5 * grid.dy
            cy_hi = grid.y[rc[-1]] + 0.5 * grid.dy
            fill_x = cx / half_x
            fill_y = (cy_hi - cy_lo) / (y_hi - y_lo)
            if not (touch_x or touch_lo or touch_hi) and min(fill_x, fill_y) * s >= 0.8:
                return sol
            # enlarge a direction the contact reaches the edge in; resize one it fills too little to
            # scale x the contact's box (half an element of margin for the quantisation)
            if touch_x:
                half_x *= 1.6
            elif fill_x * s < 0.8:
                half_x = s * (cx + 0.5 * grid.dx)
            if touch_lo or touch_hi:
                width = y_hi - y_lo
                y_lo -= 0.6 * width if touch_lo else 0.0
                y_hi += 0.6 * width if touch_hi else 0.0
            elif fill_y * s < 0.8:
                yc, yw = 0.5 * (cy_lo + cy_hi), 0.5 * (cy_hi - cy_lo) + 0.5 * grid.dy
                y_lo, y_hi = yc - s * yw, yc + s * yw
        if touch_x or touch_lo or touch_hi or sol.approach >= bound:
            raise ConvergenceError(f"{self.name}: the contact area still reaches the edge of the grid after "
                                   f"{MAX_REGRID} enlargements")
        return sol

    def solve(self, cp: ContactPoint, N: float, E: float = E_STEEL, nu: float = NU_STEEL, *, ns: int = 40,
              nx: int = 40) -> ContactPatch:
        """Exact (half-space) contact patch carrying the normal load ``N`` (N) at ``cp``.

        Parameters
        ----------
        cp : ContactPoint
            Uses ``gap_y, gap_h`` (m) and the rolling curvatures (``roll_radius_y`` optional), or the
            curvature sums ``A, B`` (1/m) where no gap samples are given.
        N : float
            Normal load (N), > 0.
        E, nu : float
            Material of both bodies (Pa, -).
        ns, nx : int
            Grid elements across (strips) and along the rolling direction.

        Returns
        -------
        ContactPatch
            Strips = grid rows, each spanning the potential contact with ``nx`` cells; ``penetration``
            is the approach (m).

        Raises
        ------
        ValueError
            Bad load, material or gap data.
        ConvergenceError
            If the normal problem does not converge.
        """
        sol = self.solve_grid(cp, N, E, nu, ns=ns, nx=nx)
        grid = sol.grid
        a, b = equivalent_ellipse(sol.pn, grid.x, grid.y, grid.dA)
        y = grid.y.copy()
        half = grid.x0 + grid.mx * grid.dx
        return ContactPatch(
            N=float(N), y=y, dy=grid.dy, x_lead=np.full(grid.my, half), x_trail=np.full(grid.my, grid.x0),
            p=sol.pn.copy(), a=a, b=b, angle=cp.angle, s_rail=cp.s_rail + y,
            y_rail=cp.y_rail + y * math.cos(cp.angle), rail_index=cp.rail_index, model=self.name,
            penetration=sol.approach,
        )
