"""Alignment of a measured (worn) rail profile to the new design profile, and the measured wear depth.

The paper aligns "all rail cross-sectional profiles ... to a universal reference baseline" before
computing wear depths (section "Validation of turnout simulation program based on field
measurements"). We do it as profilometer software does (e.g. MiniProf's alignment on the unworn lower
gauge face and field side): a rigid two-dimensional transform (rotation ``angle`` and translation
``dy, dz``) of the measured profile that minimises the normal distances of its points in *unworn
reference regions* to the new profile, in a robust least-squares sense (soft-l1 loss, so a few outliers
or a partly worn region do not pull the fit; ``scipy.optimize.least_squares``).

After alignment the measured wear depth at each point ``P`` of the new profile is the distance ``t``
along the new profile's inward normal ``-n(P)`` to the aligned measured polyline: the nearest
intersection of the line ``P - t n`` with it (positive = material removed, negative = material added,
e.g. plastic flow), as in :mod:`turnout_wear.conventions` ("Wear").

Simplifications: the transform is rigid (no scale, no shear: a profilometer is assumed calibrated);
reference regions must be genuinely unworn; a measured left-rail profile must be mirrored to the
right-side frame first (``Profile.mirror``).
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path

import numpy as np
from scipy.optimize import least_squares
from scipy.spatial import cKDTree

from turnout_wear.profiles import Profile, read_profile

#: Default depth below the crown top below which the new profile is taken as unworn (m), for the
#: automatic reference regions: 20 mm, below the gauge point (14 mm) and the flange contact band.
REFERENCE_DEPTH = 0.020
#: Scale of the soft-l1 loss (m): residuals well above 20 um are down-weighted.
LOSS_SCALE = 2e-5
#: Largest acceptable RMS distance of the reference points after alignment (m): 0.1 mm, ten times a
#: profilometer's accuracy; more means the regions are worn or the profile is mirrored or foreign.
MAX_RMS = 1e-4
#: Largest |depth| searched along the normal (m).
MAX_DEPTH = 0.005
#: Level below the crown top at which the head width is taken for the initial guess (m).
_GUESS_LEVEL = 0.010

#: A reference region: the box ``(y_min, y_max, z_min, z_max)`` (m) in the new profile's frame.
Box = tuple[float, float, float, float]


@dataclass(frozen=True)
class Alignment:
    """A rigid transform ``p' = R(angle) p + (dy, dz)`` of the measured profile.

    Attributes
    ----------
    angle : float
        Counter-clockwise rotation about the origin of the profile frame (rad).
    dy, dz : float
        Translation applied after the rotation (m).
    regions : tuple of Box
        Reference regions used (m).
    n_reference : int
        Number of measured points in the reference regions at the solution.
    rms_residual : float
        RMS normal distance of those points to the new profile (m).
    sigma : (float, float, float)
        Standard uncertainties of the rotation (rad) and of the translation at the centroid of the
        reference points (m, m), from the Gauss-Newton covariance ``s^2 (J^T J)^-1`` of the fit. A
        rail head's near-vertical side faces fix ``dz`` much less well than ``dy``.
    """

    angle: float
    dy: float
    dz: float
    regions: tuple[Box, ...]
    n_reference: int
    rms_residual: float
    sigma: tuple[float, float, float]

    def apply(self, profile: Profile) -> Profile:
        """The profile transformed by this alignment."""
        return profile.rotate(self.angle, (0.0, 0.0)).shift(self.dy, self.dz)

    def apply_points(self, y, z) -> tuple[np.ndarray, np.ndarray]:
        """Transform raw points (m)."""
        return _transform(np.asarray(y, float), np.asarray(z, float), self.angle, self.dy, self.dz)


def _transform(y, z, angle, dy, dz):
    c, s = math.cos(angle), math.sin(angle)
    return c * y - s * z + dy, s * y + c * z + dz


def _segments(profile: Profile) -> tuple[np.ndarray, np.ndarray]:
    a = np.column_stack([profile.y[:-1], profile.z[:-1]])
    e = np.column_stack([np.diff(profile.y), np.diff(profile.z)])
    return a, e


def signed_distance(y, z, profile: Profile, chunk: int = 256) -> np.ndarray:
    """Signed distance of points to the polyline of ``profile`` (m), positive outside the material.

    The distance is to the nearest point of the nearest segment; the sign is that of the projection of
    the offset on the segment's outward normal (left of the traversal direction for a rail, right of it
    for a wheel, as in :meth:`Profile.normals`).

    Parameters
    ----------
    y, z : array_like
        Points (m), shape (m,).
    profile : Profile
        The reference polyline.
    chunk : int
        Points processed at a time (memory ``chunk * n_segments``).
    """
    y = np.asarray(y, float)
    z = np.asarray(z, float)
    a, e = _segments(profile)
    ee = np.einsum("ij,ij->i", e, e)
    side = 1.0 if profile.kind == "rail" else -1.0
    out = np.empty(y.size)
    for k in range(0, y.size, chunk):
        py = y[k : k + chunk, None] - a[None, :, 0]
        pz = z[k : k + chunk, None] - a[None, :, 1]
        u = np.clip((py * e[None, :, 0] + pz * e[None, :, 1]) / ee[None, :], 0.0, 1.0)
        ry = py - u * e[None, :, 0]
        rz = pz - u * e[None, :, 1]
        d2 = ry * ry + rz * rz
        j = np.argmin(d2, axis=1)
        rows = np.arange(j.size)
        # left normal of segment j is (-e_z, e_y)
        cross = -ry[rows, j] * e[j, 1] + rz[rows, j] * e[j, 0]
        out[k : k + chunk] = side * np.sign(cross) * np.sqrt(d2[rows, j])
    return out


class _NearDistance:
    """:func:`signed_distance` restricted to the segments next to the ``k`` nearest vertices (k-d
    tree), for the many evaluations of a fit. Equal to the exhaustive search whenever the nearest
    segment has one of those vertices as an end, which holds for points close to a finely sampled
    polyline (the reference points of an alignment)."""

    def __init__(self, profile: Profile, k: int = 6):
        self.p = np.column_stack([profile.y, profile.z])
        self.tree = cKDTree(self.p)
        self.k = min(k, self.p.shape[0])
        self.side = 1.0 if profile.kind == "rail" else -1.0

    def __call__(self, y, z) -> np.ndarray:
        q = np.column_stack([y, z])
        _, idx = self.tree.query(q, k=self.k)
        idx = np.atleast_2d(idx)
        n_seg = self.p.shape[0] - 1
        seg = np.clip(np.concatenate([idx - 1, idx], axis=1), 0, n_seg - 1)
        a = self.p[seg]
        e = self.p[seg + 1] - a
        w = q[:, None, :] - a
        u = np.clip(np.einsum("mkj,mkj->mk", w, e) / np.einsum("mkj,mkj->mk", e, e), 0.0, 1.0)
        r = w - u[..., None] * e
        d2 = np.einsum("mkj,mkj->mk", r, r)
        j = np.argmin(d2, axis=1)
        rows = np.arange(j.size)
        rr, ee = r[rows, j], e[rows, j]
        cross = -rr[:, 0] * ee[:, 1] + rr[:, 1] * ee[:, 0]
        return self.side * np.sign(cross) * np.sqrt(d2[rows, j])


def automatic_regions(new: Profile, depth: float = REFERENCE_DEPTH) -> tuple[Box, ...]:
    """Reference regions below the worn zone: the new profile deeper than ``depth`` under its top.

    Two boxes, one on each side of the highest point (gauge side: the points before it, field side:
    the points after it), each spanning the extent of the new profile's points at
    ``z <= z_top - depth``. This is the lower gauge face and the lower field side of a rail head,
    which wheels do not touch.

    Raises
    ------
    ValueError
        If the new profile does not reach ``depth`` below its top on both sides: the reference regions
        must then be given.
    """
    if not depth > 0:
        raise ValueError(f"depth must be positive, got {depth}")
    i_top = int(np.argmax(new.z))
    z_top = float(new.z[i_top])
    low = new.z <= z_top - depth
    # split by point order, not by y: the top may be the corner of a vertical machined face
    before = np.arange(new.n_points) < i_top
    boxes = []
    for name, mask in (("gauge", low & before), ("field", low & ~before)):
        if np.count_nonzero(mask) < 3:
            raise ValueError(
                f"regions: the new profile {new.name!r} has no {name}-side part deeper than "
                f"{depth * 1e3:g} mm below its top; give the unworn reference regions explicitly"
            )
        pad = 1e-3
        boxes.append(
            (
                float(new.y[mask].min()) - pad,
                float(new.y[mask].max()) + pad,
                float(new.z[mask].min()) - pad,
                z_top - depth,
            )
        )
    return tuple(boxes)


def _in_boxes(y, z, boxes: Sequence[Box]) -> np.ndarray:
    mask = np.zeros(y.shape, dtype=bool)
    for y0, y1, z0, z1 in boxes:
        mask |= (y >= y0) & (y <= y1) & (z >= z0) & (z <= z1)
    return mask


def _level_midpoint(profile: Profile, level: float) -> float | None:
    """Mid-point in y of the outermost crossings of the horizontal line z = level."""
    dz = profile.z - level
    idx = np.flatnonzero(np.sign(dz[:-1]) != np.sign(dz[1:]))
    if idx.size < 2:
        return None
    ys = []
    for i in (idx[0], idx[-1]):
        t = dz[i] / (dz[i] - dz[i + 1])
        ys.append(profile.y[i] + t * (profile.y[i + 1] - profile.y[i]))
    return 0.5 * (ys[0] + ys[1])


def initial_guess(measured: Profile, new: Profile) -> tuple[float, float]:
    """A translation (dy, dz) (m) that roughly superposes the heads: tops at equal height, head
    centres (mid-width 10 mm below the top) at equal ``y``."""
    dz = float(new.z.max() - measured.z.max())
    m_new = _level_midpoint(new, float(new.z.max()) - _GUESS_LEVEL)
    m_meas = _level_midpoint(measured, float(measured.z.max()) - _GUESS_LEVEL)
    if m_new is None or m_meas is None:
        dy = float(new.y[np.argmax(new.z)] - measured.y[np.argmax(measured.z)])
    else:
        dy = m_new - m_meas
    return dy, dz


def align_profile(
    measured: Profile,
    new: Profile,
    regions: Sequence[Box] | None = None,
    *,
    reference_depth: float = REFERENCE_DEPTH,
    guess: tuple[float, float, float] | None = None,
    loss_scale: float = LOSS_SCALE,
    max_iter: int = 5,
    max_rms: float = MAX_RMS,
) -> Alignment:
    """Rigidly align a measured rail profile to the new profile on unworn reference regions.

    Minimises ``sum rho(d_i^2)`` over ``(angle, dy, dz)``, with ``d_i`` the signed normal distance
    (:func:`signed_distance`) of the transformed measured point ``i`` in the reference regions to the
    new profile and ``rho`` the soft-l1 loss ``2 f^2 (sqrt(1 + d^2/f^2) - 1)`` of scale
    ``f = loss_scale`` (Triggs et al., *Bundle adjustment - a modern synthesis*, 2000; as implemented
    in ``scipy.optimize.least_squares``). The rotation is parametrised about the centroid of the
    reference points so that angle and translation are decoupled; the selection of reference points is
    redone with the updated transform until it no longer changes.

    Parameters
    ----------
    measured, new : Profile
        Rail profiles in the same (right-side) frame, m.
    regions : sequence of (y_min, y_max, z_min, z_max), optional
        Unworn reference regions in the new profile's frame (m). Default :func:`automatic_regions`.
    reference_depth : float
        Depth (m) below the top for the automatic regions.
    guess : (angle, dy, dz), optional
        Starting transform; default no rotation and :func:`initial_guess`.
    loss_scale : float
        Soft-l1 scale (m).
    max_iter : int
        Maximum number of reselect-and-refit rounds.
    max_rms : float
        Largest acceptable RMS residual (m) of the reference points.

    Raises
    ------
    ValueError
        Fewer than 3 measured points fall in the reference regions, the regions leave the rotation or
        a shift undetermined (e.g. a flat reference fixes no ``dy``), the fit leaves an RMS residual
        above ``max_rms``, or the profiles are not rails.
    """
    if measured.kind != "rail" or new.kind != "rail":
        raise ValueError("measured and new must be rail profiles")
    boxes = tuple(automatic_regions(new, reference_depth) if regions is None else regions)
    for b in boxes:
        if len(b) != 4 or not (b[0] < b[1] and b[2] < b[3]):
            raise ValueError(f"regions: bad box {b!r}, expected (y_min, y_max, z_min, z_max) with min < max")
    if guess is None:
        angle0, (dy0, dz0) = 0.0, initial_guess(measured, new)
    else:
        angle0, dy0, dz0 = (float(v) for v in guess)
    my, mz = np.asarray(measured.y), np.asarray(measured.z)
    x = np.array([angle0, dy0, dz0])
    sel = None
    for _ in range(max_iter):
        ty, tz = _transform(my, mz, *x)
        new_sel = _in_boxes(ty, tz, boxes)
        if np.count_nonzero(new_sel) < 3:
            raise ValueError(
                f"regions: only {np.count_nonzero(new_sel)} measured points lie in the reference regions "
                f"{[tuple(round(v * 1e3, 3) for v in b) for b in boxes]} (mm); check the regions, the guess, and "
                "whether the measured profile is of this rail and not mirrored"
            )
        if sel is not None and np.array_equal(new_sel, sel):
            break
        sel = new_sel
        x, sigma, free = _fit(my[sel], mz[sel], new, x, loss_scale, least_squares)
    ty, tz = _transform(my[sel], mz[sel], *x)
    res = signed_distance(ty, tz, new)
    rms = float(np.sqrt(np.mean(res**2)))
    if rms > max_rms:
        raise ValueError(
            f"measured: after alignment the reference points lie {rms * 1e3:.3f} mm (RMS) from the new "
            f"profile, more than {max_rms * 1e3:g} mm: the reference regions are worn, or the measured "
            "profile is of another rail or mirrored (a left-rail measurement needs mirroring)"
        )
    if free is not None:
        raise ValueError(
            f"regions: the reference regions do not determine the {free} of the measured profile; "
            "choose regions on both sides of the head, including inclined faces"
        )
    return Alignment(
        angle=float(x[0]),
        dy=float(x[1]),
        dz=float(x[2]),
        regions=boxes,
        n_reference=int(np.count_nonzero(sel)),
        rms_residual=rms,
        sigma=tuple(float(v) for v in sigma),
    )


def _fit(py, pz, new, x0, loss_scale, least_squares):
    """One robust fit of (angle, dy, dz) on fixed points, parametrised about their centroid."""
    cy, cz = float(py.mean()), float(pz.mean())
    # p' = R (p - c) + c + t  <=>  R p + (c - R c + t): start from the transform x0
    a0 = x0[0]
    c0, s0 = math.cos(a0), math.sin(a0)
    t0 = np.array([x0[1] - (cy - (c0 * cy - s0 * cz)), x0[2] - (cz - (s0 * cy + c0 * cz))])

    dist = _NearDistance(new)

    def residual(v):
        c, s = math.cos(v[0]), math.sin(v[0])
        qy = c * (py - cy) - s * (pz - cz) + cy + v[1]
        qz = s * (py - cy) + c * (pz - cz) + cz + v[2]
        return dist(qy, qz)

    sol = least_squares(
        residual,
        np.array([a0, t0[0], t0[1]]),
        loss="soft_l1",
        f_scale=loss_scale,
        x_scale=np.array([1e-3, 1e-4, 1e-4]),
        diff_step=1e-6,
        xtol=1e-12,
        ftol=1e-12,
        gtol=1e-12,
    )
    sigma, free = _uncertainty(sol.jac, sol.fun, np.array([1e-3, 1e-4, 1e-4]))
    a, ty, tz = sol.x
    c, s = math.cos(a), math.sin(a)
    return np.array([a, cy - (c * cy - s * cz) + ty, cz - (s * cy + c * cz) + tz]), sigma, free


def _uncertainty(jac, res, scale) -> tuple[np.ndarray, str | None]:
    """Standard uncertainties of (angle, dy, dz) about the reference centroid, ``s^2 (J^T J)^-1``,
    and the name of the parameter left free by the reference regions, if any.

    A parameter combination is free when the smallest singular value of the column-scaled Jacobian is
    below 1e-6 of the largest (e.g. a flat reference fixes no lateral shift).
    """
    js = jac * scale[None, :]
    _, sv, vt = np.linalg.svd(js, full_matrices=False)
    if sv[-1] < 1e-6 * sv[0]:
        names = ("rotation", "lateral shift dy", "vertical shift dz")
        return np.full(3, np.inf), names[int(np.argmax(np.abs(vt[-1])))]
    dof = max(res.size - 3, 1)
    s2 = float(np.sum(res**2)) / dof
    cov = s2 * (vt.T / sv**2) @ vt
    return np.sqrt(np.diag(cov)) * scale, None


def normal_depth(new: Profile, worn: Profile, max_depth: float = MAX_DEPTH, chunk: int = 256) -> np.ndarray:
    """Depth of ``worn`` below ``new`` along the new profile's inward normal at each of its points (m).

    For each point ``P`` of ``new`` with unit outward normal ``n`` (:meth:`Profile.normals`), the
    nearest intersection ``t`` (smallest ``|t|``, ``|t| <= max_depth``) of the line ``P - t n`` with a
    segment of the ``worn`` polyline. Positive = material removed.

    Returns
    -------
    ndarray, shape (new.n_points,)
        Depth (m); NaN where the worn profile does not cross the normal within ``max_depth`` (not
        covered by the measurement).
    """
    n = new.normals()
    a, e = _segments(worn)
    out = np.full(new.n_points, np.nan)
    for k in range(0, new.n_points, chunk):
        py = new.y[k : k + chunk, None]
        pz = new.z[k : k + chunk, None]
        ny = n[k : k + chunk, 0][:, None]
        nz = n[k : k + chunk, 1][:, None]
        wy = a[None, :, 0] - py
        wz = a[None, :, 1] - pz
        ey, ez = e[None, :, 0], e[None, :, 1]
        # P - t n = A + u e  <=>  t n + u e = P - A = -w
        det = ny * ez - nz * ey
        with np.errstate(divide="ignore", invalid="ignore"):
            t = (-wy * ez + wz * ey) / det
            u = (-ny * wz + nz * wy) / det
        # a small tolerance on u so that a normal passing exactly through a vertex is not lost to rounding
        ok = (det != 0) & (u >= -1e-9) & (u <= 1.0 + 1e-9) & (np.abs(t) <= max_depth)
        t = np.where(ok, t, np.inf)
        j = np.argmin(np.abs(t), axis=1)
        best = t[np.arange(j.size), j]
        out[k : k + chunk] = np.where(np.isfinite(best), best, np.nan)
    return out


@dataclass(frozen=True, eq=False)
class MeasuredWear:
    """A measured profile aligned to the new one, and its wear depth at the new profile's points.

    Attributes
    ----------
    alignment : Alignment
    aligned : Profile
        The measured profile after alignment.
    y, s : ndarray
        Lateral position and arc length (m) of the new profile's points.
    depth : ndarray
        Measured depth (m) at those points (NaN where not covered).
    """

    alignment: Alignment
    aligned: Profile
    y: np.ndarray
    s: np.ndarray
    depth: np.ndarray


def measured_wear(
    measured: Profile,
    new: Profile,
    regions: Sequence[Box] | None = None,
    *,
    reference_depth: float = REFERENCE_DEPTH,
    max_depth: float = MAX_DEPTH,
) -> MeasuredWear:
    """Align ``measured`` to ``new`` (:func:`align_profile`) and compute its depth (:func:`normal_depth`)."""
    al = align_profile(measured, new, regions, reference_depth=reference_depth)
    aligned = al.apply(measured)
    depth = normal_depth(new, aligned, max_depth=max_depth)
    return MeasuredWear(alignment=al, aligned=aligned, y=np.asarray(new.y), s=np.asarray(new.s), depth=depth)


def surface_indices(profile: Profile, tol: float = 1e-6) -> np.ndarray:
    """Indices of the longest run of consecutive points on the upper envelope with increasing ``y``.

    This is the part of a rail profile a wheel can touch, over which depth is a function of ``y``.
    """
    on_top = profile.z >= profile.z_at(profile.y) - tol
    best = (0, 0)
    start = None
    for i in range(profile.n_points):
        cont = on_top[i] and (start is not None and profile.y[i] > profile.y[i - 1])
        if on_top[i] and not cont:
            start = i
        elif not on_top[i]:
            start = None
        if start is not None and i + 1 - start > best[1] - best[0]:
            best = (start, i + 1)
    return np.arange(*best)


def measured_wear_depth(
    new: Profile,
    measured: Profile | str | Path,
    regions: Sequence[Box] | None = None,
    *,
    reference_depth: float = REFERENCE_DEPTH,
) -> float:
    """Maximum measured wear depth (m) of a worn profile against the new one, over the contact surface.

    ``measured`` is a :class:`Profile` or a profile file (read with
    :func:`turnout_wear.profiles.read_profile` as a rail). The profile is aligned with
    :func:`align_profile`; the depth is :func:`normal_depth` at the new profile's points of
    :func:`surface_indices` (the part a wheel can touch).

    Raises
    ------
    ValueError
        If the alignment fails or no point of the contact surface is covered by the measurement.
    """
    if not isinstance(measured, Profile):
        measured = read_profile(measured, kind="rail")
    mw = measured_wear(measured, new, regions, reference_depth=reference_depth)
    d = mw.depth[surface_indices(new)]
    if not np.any(np.isfinite(d)):
        raise ValueError("measured: the measured profile does not cover the contact surface of the new profile")
    return float(np.nanmax(d))
