"""The ``kalker_exact`` tangential model: Kalker's exact theory of steady rolling (TANG) on any patch.

The tangential problem is solved on a rectangular grid (:func:`~.solver.solve_tangential`):

* a patch that already is a uniform grid (every strip spans the same ``[x_trail, x_lead]``, strips
  equally spaced: the ``kalker_exact`` normal model's patches and
  :func:`~turnout_wear.contact.normal.hertz.elliptic_patch`, CONTACT's layout) is used as it is, with its
  pressure;
* a strip patch (semi-Hertz models, :func:`~turnout_wear.contact.normal.hertz.elliptic_strip_patch`:
  each strip spans its own chord) is mapped to a grid with the strips as rows and ``max(nx, 2)`` equal
  elements over the patch's longest extent along ``x``. The pressure of each strip is interpolated
  linearly at the element centres (zero at the strip's ends) and scaled so that every row carries its
  strip's load. The tractions are mapped back conservatively: each element's traction times its length
  is shared among the strip cells it overlaps, in proportion to the overlap (each strip then carries
  the force of its grid row), then put on the cell's bound ``mu p`` where the cell slides and clipped to
  it elsewhere, so that Coulomb's law holds on the patch's own pressure and ``|F| <= mu N`` (``= mu N``
  at full slip). The
  slip, the stick/slip flags and the slip velocity of a cell are those of the grid element nearest to
  its centre (in contact).

Forces and moment are the sums over the patch cells, ``Fx = sum px dA``, ``Fy = sum py dA``,
``Mz = sum (x py - y px) dA`` (about the patch origin, the contact point), so the cell tractions
integrate to the returned resultants.

Simplifications: those of :mod:`.solver` (half-spaces, equal materials, steady rolling, piecewise-constant
tractions); for strip patches, in addition, the interpolation between the patch and the grid (an
approximation of the order of the element size at the patch edge).
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import ClassVar

import numpy as np

from turnout_wear.contact.exact.solver import SPIN_OFFSET_CONTACT, Grid, solve_tangential
from turnout_wear.contact.patch import ContactPatch, TangentialResult
from turnout_wear.contact.tangential.base import TANGENTIAL_MODELS, V_DEFAULT, check_inputs, ensure_finite
from turnout_wear.conventions import E_STEEL, NU_STEEL


def _is_grid(patch: ContactPatch) -> bool:
    """True if every strip spans the same ``[x_trail, x_lead]`` and the strips are equally spaced."""
    xt, xl = np.asarray(patch.x_trail), np.asarray(patch.x_lead)
    length = float(xl[0] - xt[0]) if xl.size else 0.0
    if length <= 0.0:
        return False
    tol = 1e-9 * length
    if np.any(np.abs(xt - xt[0]) > tol) or np.any(np.abs(xl - xl[0]) > tol):
        return False
    return _strips_uniform(patch)


def _strips_uniform(patch: ContactPatch) -> bool:
    y = np.asarray(patch.y)
    if y.size < 2:
        return True
    return bool(np.all(np.abs(np.diff(y) - patch.dy) <= 1e-6 * patch.dy))


@dataclass(frozen=True)
class _Map:
    """A patch mapped to a grid: the grid, its pressure, and (for strip patches) the cell positions."""

    grid: Grid
    pn: np.ndarray
    identity: bool
    xc: np.ndarray | None = None  # patch cell centres (ns, nx)
    cell: np.ndarray | None = None  # grid column of the nearest element in contact, (ns, nx)


def _to_grid(patch: ContactPatch, refine: int = 1) -> _Map:
    """Map ``patch`` to a rectangular grid (see the module docstring)."""
    ns, nx = patch.p.shape
    if _is_grid(patch):
        grid = Grid(mx=nx, my=ns, dx=float(patch.x_lead[0] - patch.x_trail[0]) / nx, dy=float(patch.dy),
                    x0=float(patch.x_trail[0]), y0=float(patch.y[0]) - 0.5 * float(patch.dy))
        return _Map(grid=grid, pn=np.ascontiguousarray(patch.p, dtype=float), identity=True)
    if not _strips_uniform(patch):
        raise ValueError("kalker_exact needs equally spaced strips (spacing dy) to build its grid")
    live = patch.x_lead > patch.x_trail
    x_lo = float(np.min(patch.x_trail[live]))
    x_hi = float(np.max(patch.x_lead[live]))
    mx = max(refine * nx, 2)
    grid = Grid(mx=mx, my=ns, dx=(x_hi - x_lo) / mx, dy=float(patch.dy), x0=x_lo,
                y0=float(patch.y[0]) - 0.5 * float(patch.dy))
    xg = grid.x
    xc = patch.x
    dxs = patch.dx
    pn = np.zeros((ns, mx))
    for j in range(ns):
        if not live[j]:
            continue
        row = patch.p[j]
        load = float(np.sum(row)) * dxs[j]
        if load <= 0.0:
            continue
        xs = np.concatenate(([patch.x_trail[j]], xc[j], [patch.x_lead[j]]))
        ps = np.concatenate(([0.0], row, [0.0]))
        v = np.interp(xg, xs, ps, left=0.0, right=0.0)
        tot = float(np.sum(v)) * grid.dx
        if tot > 0.0:
            pn[j] = v * (load / tot)
        else:  # a strip shorter than one element: its load goes to the element holding its centre
            i = int(np.clip((0.5 * (patch.x_trail[j] + patch.x_lead[j]) - x_lo) // grid.dx, 0, mx - 1))
            pn[j, i] = load / grid.dx
    contact = pn > 0.0
    cell = np.zeros((ns, nx), dtype=np.int64)
    for j in range(ns):
        idx = np.flatnonzero(contact[j])
        if idx.size == 0:
            continue
        near = np.clip(np.rint((xc[j] - grid.x0) / grid.dx - 0.5).astype(np.int64), 0, mx - 1)
        pos = np.searchsorted(idx, near)
        lo = idx[np.clip(pos - 1, 0, idx.size - 1)]
        hi = idx[np.clip(pos, 0, idx.size - 1)]
        cell[j] = np.where(np.abs(hi - near) <= np.abs(near - lo), hi, lo)
    return _Map(grid=grid, pn=pn, identity=False, xc=xc, cell=cell)


def _overlap(patch: ContactPatch, j: int, grid: Grid) -> np.ndarray:
    """Share of every grid element of row ``j`` that falls in each cell of strip ``j``: ``W[k, i]``, each
    column (element) summing to 1 where the element overlaps the strip (0 elsewhere)."""
    nx = patch.nx
    dxj = float(patch.dx[j])
    e0 = patch.x_trail[j] + dxj * np.arange(nx)  # cell edges
    g0 = grid.x0 + grid.dx * np.arange(grid.mx)
    ov = np.maximum(np.minimum(e0[:, None] + dxj, g0[None, :] + grid.dx) - np.maximum(e0[:, None], g0[None, :]), 0.0)
    tot = ov.sum(axis=0)
    return np.where(tot > 0.0, ov / np.where(tot > 0.0, tot, 1.0), 0.0)


def _from_grid(m: _Map, patch: ContactPatch, p: np.ndarray, s: np.ndarray, slip: np.ndarray, mu: float):
    """Cell fields of ``patch`` from the grid solution (``p``, ``s``: (2, my, mx); ``slip``: (my, mx)).

    Strip patches: every element's traction times its length is shared among the cells it overlaps in
    proportion to the overlap (so each strip carries the force of its grid row), then put on the cell's
    bound ``mu p`` where the cell slides (Coulomb on the patch's own pressure) and clipped to it elsewhere.
    """
    if m.identity:
        return p[0].copy(), p[1].copy(), s[0].copy(), s[1].copy(), slip.copy()
    ns, nx = patch.p.shape
    px, py, sx, sy = (np.zeros((ns, nx)) for _ in range(4))
    sl = np.zeros((ns, nx), dtype=bool)
    contact = m.pn > 0.0
    bound = mu * patch.p
    for j in range(ns):
        if not contact[j].any() or patch.dx[j] <= 0.0:
            continue
        W = _overlap(patch, j, m.grid) * (m.grid.dx / float(patch.dx[j]))
        cells = patch.p[j] > 0.0
        px[j] = np.where(cells, W @ p[0, j], 0.0)
        py[j] = np.where(cells, W @ p[1, j], 0.0)
        k = m.cell[j]
        sl[j] = slip[j, k] & cells
        # a sliding cell that no element in contact overlaps (the end of a strip shorter than an
        # element) takes the traction direction of its nearest element
        lone = sl[j] & (px[j] == 0.0) & (py[j] == 0.0)
        px[j] = np.where(lone, p[0, j, k], px[j])
        py[j] = np.where(lone, p[1, j, k], py[j])
        sx[j] = np.where(sl[j], s[0, j, k], 0.0)
        sy[j] = np.where(sl[j], s[1, j, k], 0.0)
    mag = np.hypot(px, py)
    with np.errstate(divide="ignore", invalid="ignore"):
        on_bound = bound / np.where(mag > 0.0, mag, 1.0)
    fac = np.where(sl & (mag > 0.0), on_bound, np.where(mag > bound, on_bound, 1.0))
    return px * fac, py * fac, sx, sy, sl


@TANGENTIAL_MODELS.register("kalker_exact")
@dataclass(frozen=True)
class KalkerExact:
    """Kalker's exact three-dimensional theory of steady rolling with Coulomb friction (CONTACT's method,
    our implementation): half-space influence coefficients, FFT, Anderson-accelerated marching (see
    :mod:`turnout_wear.contact.exact.solver` and the module docstring).

    Parameters
    ----------
    spin_offset : float
        Position of the spin rigid slip ``phi x`` within an element, in element lengths; 1/6 is
        CONTACT's default (``facphi``), with which the forces equal CONTACT's on the same grid.
    tol : float
        Convergence tolerance (RMS fixed-point residual relative to ``mu max(p)``).
    max_iter : int
        Maximum iterations (FFT convolutions) of the tangential solver.

    Notes
    -----
    Forces on the wheel, positive creepage gives negative force (:mod:`turnout_wear.conventions`). The
    friction coefficient is constant (no velocity dependence; ``V`` is validated only). The creep forces
    converge to Kalker's linear theory for vanishing creepage and to ``mu N`` at full slip. The contact
    must be non-conformal (half-space approximation).
    """

    spin_offset: float = SPIN_OFFSET_CONTACT
    tol: float = 1e-8
    max_iter: int = 400
    name: ClassVar[str] = "kalker_exact"
    references: ClassVar[tuple[str, ...]] = (
        "Kalker J.J. (1990) Three-Dimensional Elastic Bodies in Rolling Contact. Kluwer, Dordrecht, Ch. 5 "
        "(TANG, steady rolling).",
        "Vollebregt E.A.H. User guide for CONTACT, Vollebregt & Kalker's rolling and sliding contact model. "
        "Technical report TR09-03, VORtech, Delft.",
        "Love A.E.H. (1929) The stress produced in a semi-infinite solid by pressure on part of the boundary. "
        "Phil. Trans. R. Soc. London A 228, 377-420.",
        "Walker H.F., Ni P. (2011) Anderson acceleration for fixed-point iterations. SIAM J. Numer. Anal. "
        "49(4), 1715-1735.",
    )
    saturates: ClassVar[bool] = True
    linear_limit: ClassVar[bool] = True

    def __post_init__(self):
        if not math.isfinite(float(self.spin_offset)):
            raise ValueError(f"spin_offset must be finite, got {self.spin_offset!r}")
        if not (math.isfinite(float(self.tol)) and float(self.tol) > 0.0):
            raise ValueError(f"tol must be positive, got {self.tol!r}")
        if int(self.max_iter) < 1:
            raise ValueError(f"max_iter must be >= 1, got {self.max_iter!r}")

    def solve(self, patch: ContactPatch, xi: float, eta: float, phi: float, mu: float, E: float = E_STEEL,
              nu: float = NU_STEEL, V: float = V_DEFAULT) -> TangentialResult:
        """Creep forces and per-cell traction, slip and stick/slip map on ``patch``.

        Parameters
        ----------
        patch : ContactPatch
        xi, eta : float
            Longitudinal and lateral creepage (-).
        phi : float
            Spin creepage (rad/m).
        mu : float
            Coulomb friction coefficient.
        E, nu : float
            Material of both bodies (Pa, -).
        V : float
            Rolling speed (m/s), validated only.

        Returns
        -------
        TangentialResult
            ``px, py`` (Pa), ``sx, sy`` (-) and ``slip`` on the patch cells.

        Raises
        ------
        ValueError
            Bad input (see :func:`~turnout_wear.contact.tangential.base.check_inputs`), or a patch whose
            strips are not equally spaced.
        ConvergenceError
            If the tangential iteration does not converge.
        """
        xi, eta, phi, mu = check_inputs(patch, xi, eta, phi, mu, E, nu, V)
        shape = patch.p.shape
        if xi == 0.0 and eta == 0.0 and phi == 0.0:
            z = np.zeros(shape)
            return TangentialResult(Fx=0.0, Fy=0.0, Mz=0.0, px=z, py=z.copy(), sx=z.copy(), sy=z.copy(),
                                    slip=np.zeros(shape, dtype=bool), model=self.name)
        m = _to_grid(patch)
        sol = solve_tangential(m.pn, m.grid, xi, eta, phi, mu, float(E), float(nu), spin_offset=float(self.spin_offset),
                               tol=float(self.tol), max_iter=int(self.max_iter))
        px, py, sx, sy, slip = _from_grid(m, patch, sol.p, sol.s, sol.slip, mu)
        dA = patch.dx[:, None] * patch.dy
        x = patch.x
        y = patch.y[:, None]
        Fx = float(np.sum(px * dA))
        Fy = float(np.sum(py * dA))
        Mz = float(np.sum((x * py - y * px) * dA))
        return ensure_finite(TangentialResult(Fx=Fx, Fy=Fy, Mz=Mz, px=px, py=py, sx=sx, sy=sy, slip=slip,
                                              model=self.name))
