"""Contact tables of analytic wheel/rail shapes, in the ``StackedTables`` layout of the geometry stage.

Two shapes with closed-form contact geometry, used by the validation tests (Klingel, curving) and as a
fallback while measured-profile tables are not available:

* :func:`conical_tables`: conical treads of conicity ``lam`` on rails with a circular crown of radius
  ``R_rail``. The contact point on the rail is fixed (the rail normal at the cone angle), the rolling
  radii are ``r0 +- lam y``, the wheelset roll ``lam y / b0``; exact in the small-angle sense, linear
  in ``y`` (so bilinear table interpolation is exact).
* :func:`arc_tables`: circular-arc treads (concave, radius ``R_wheel``) on circular rail crowns
  (``R_rail < R_wheel``) with nominal contact angle ``delta0``: two-circle model. The contact lies on
  the line through both centres; the rigid solution (roll and height for both wheels touching) is
  solved by Newton's method for each ``y``. No flange: the table covers the tread only.

Layout (as ``contact.geometry.tables.StackedTables``): ``x (nx,)``, ``y (ny,)``, ``roll (nx,ny)``, ``dz (nx,ny)`` and
arrays ``(nx, ny, 2, K)`` (side 0 = left, 1 = right; K = 3 slots) ``active, y_wheel, y_rail, z_rail,
angle, rolling_radius, gap, A, B, rail_index``. Rails are placed with their reference points at
``+-b0`` (the nominal rolling circles), not at the real gauge; that is immaterial for these shapes.
"""

from __future__ import annotations

import math

import numpy as np

from turnout_wear.contact.geometry.kernels import K_SLOTS
from turnout_wear.contact.geometry.tables import StackedTables


def _empty(ny: int) -> dict[str, np.ndarray]:
    shp = (1, ny, 2, K_SLOTS)
    out = {k: np.zeros(shp) for k in StackedTables._fields if k not in ("x", "y", "roll", "dz", "status")}
    out["status"] = np.zeros((1, ny))
    return out


def _check_y(y) -> np.ndarray:
    y = np.asarray(y, dtype=float)
    if y.ndim != 1 or y.size < 2 or np.any(np.diff(y) <= 0):
        raise ValueError("y must be a strictly increasing 1-D array with at least 2 values")
    return y


def conical_tables(
    lam: float, y=None, r0: float = 0.43, b0: float = 0.7465, R_rail: float = 0.3
) -> StackedTables:
    """Tables of conical wheels (conicity ``lam``) on rails with crown radius ``R_rail``.

    Parameters
    ----------
    lam : float
        Conicity ``tan(delta0)``, > 0.
    y : array_like, optional
        Lateral wheelset displacements (m); default -15..15 mm in 0.5 mm.
    r0, b0 : float
        Nominal rolling radius and half distance of the rolling circles (m).
    R_rail : float
        Rail crown radius (m), sets the lateral curvature ``B = 1/(2 R_rail)``.

    Returns
    -------
    StackedTables
        ``rolling_radius = r0 - lam * y_wheel`` with ``y_wheel = -sigma y`` (sigma = +1 left, -1 right),
        ``roll = lam y / b0``, ``dz = 0``, ``angle = atan(lam)``.
    """
    if not lam > 0:
        raise ValueError(f"lam must be > 0, got {lam!r}")
    y = _check_y(np.arange(-0.015, 0.01501, 0.0005) if y is None else y)
    t = _empty(y.size)
    d0 = math.atan(lam)
    for s, sigma in enumerate((1.0, -1.0)):
        yw = -sigma * y
        r = r0 - lam * yw
        t["active"][0, :, s, 0] = 1.0
        t["y_wheel"][0, :, s, 0] = yw
        t["y_rail"][0, :, s, 0] = -R_rail * math.sin(d0)
        t["z_rail"][0, :, s, 0] = -R_rail * (1.0 - math.cos(d0))
        t["angle"][0, :, s, 0] = d0
        t["rolling_radius"][0, :, s, 0] = r
        t["A"][0, :, s, 0] = 0.5 * math.cos(d0) / r
        t["B"][0, :, s, 0] = 0.5 / R_rail
    roll = (lam * y / b0)[None, :]
    return StackedTables(np.zeros(1), y, roll, np.zeros((1, y.size)), **t)


def _arc_side(sigma, y, dz, th, r0, b0, Rw, Rr, d0):
    """Contact of one side: gap, contact point, normal, for wheelset at (y, r0 + dz) rolled by th."""
    n0 = np.array([-sigma * math.sin(d0), math.cos(d0)])
    P0 = np.array([sigma * b0, 0.0])
    Cr = P0 - Rr * n0
    cw_rel = P0 - Rw * n0 - np.array([0.0, r0])
    c, s = math.cos(th), math.sin(th)
    O = np.array([y, r0 + dz])
    Cw = O + np.array([c * cw_rel[0] - s * cw_rel[1], s * cw_rel[0] + c * cw_rel[1]])
    d = Cr - Cw
    dist = math.hypot(d[0], d[1])
    gap = (Rw - Rr) - dist
    n = d / dist
    P = Cr + Rr * n
    return gap, P, n, O, (c, s), Cr


def arc_tables(
    R_wheel: float = 0.5,
    R_rail: float = 0.3,
    delta0: float = 0.02,
    y=None,
    r0: float = 0.43,
    b0: float = 0.7465,
) -> StackedTables:
    """Tables of the two-circle model (concave wheel arc ``R_wheel`` on rail crown ``R_rail``).

    Parameters
    ----------
    R_wheel, R_rail : float
        Lateral radii of wheel tread (concave) and rail crown (m), ``R_rail < R_wheel``.
    delta0 : float
        Contact angle at the centred position (rad).
    y : array_like, optional
        Lateral displacements (m); default -15..15 mm in 0.5 mm.
    r0, b0 : float
        Nominal rolling radius and half distance of rolling circles (m).

    Returns
    -------
    StackedTables
        Its linearised conicity is given by :func:`table_conicity`.
    """
    if not (0 < R_rail < R_wheel):
        raise ValueError("need 0 < R_rail < R_wheel")
    y = _check_y(np.arange(-0.015, 0.01501, 0.0005) if y is None else y)
    t = _empty(y.size)
    roll = np.zeros((1, y.size))
    dzs = np.zeros((1, y.size))
    for j, yy in enumerate(y):
        dz, th = 0.0, 0.0
        for _ in range(30):
            g = np.array([_arc_side(sg, yy, dz, th, r0, b0, R_wheel, R_rail, delta0)[0] for sg in (1.0, -1.0)])
            if np.max(np.abs(g)) < 1e-13:
                break
            J = np.empty((2, 2))
            for k, (ddz, dth) in enumerate(((1e-7, 0.0), (0.0, 1e-7))):
                gp = [_arc_side(sg, yy, dz + ddz, th + dth, r0, b0, R_wheel, R_rail, delta0)[0]
                      for sg in (1.0, -1.0)]
                J[:, k] = (np.array(gp) - g) / 1e-7
            step = np.linalg.solve(J, -g)
            dz += step[0]
            th += step[1]
        roll[0, j] = th
        dzs[0, j] = dz
        for s, sigma in enumerate((1.0, -1.0)):
            gap, P, n, O, (c, sn), Cr = _arc_side(sigma, yy, dz, th, r0, b0, R_wheel, R_rail, delta0)
            ey = np.array([c, sn])
            ez = np.array([-sn, c])
            rel = P - O
            r = -float(rel @ ez)
            ang = math.atan2(-sigma * n[0], n[1])
            t["active"][0, j, s, 0] = 1.0
            t["y_wheel"][0, j, s, 0] = sigma * (float(rel @ ey) - sigma * b0)
            t["y_rail"][0, j, s, 0] = sigma * (P[0] - Cr[0])
            t["z_rail"][0, j, s, 0] = P[1] - (Cr[1] + R_rail)
            t["angle"][0, j, s, 0] = ang
            t["rolling_radius"][0, j, s, 0] = r
            t["A"][0, j, s, 0] = 0.5 * math.cos(ang) / r
            t["B"][0, j, s, 0] = 0.5 * (1.0 / R_rail - 1.0 / R_wheel)
    return StackedTables(np.zeros(1), y, roll, dzs, **t)


def table_conicity(t: StackedTables, ix: int = 0) -> float:
    """Equivalent conicity at the centre of a table: ``(r_L - r_R) / (2 y)`` by a central difference of
    the rolling radii of slot 0 around ``y = 0`` (Klingel's linearisation)."""
    j = int(np.argmin(np.abs(t.y)))
    j0, j1 = max(j - 1, 0), min(j + 1, t.y.size - 1)
    r = t.rolling_radius[ix, :, :, 0]
    return float(((r[j1, 0] - r[j1, 1]) - (r[j0, 0] - r[j0, 1])) / (2.0 * (t.y[j1] - t.y[j0])))
