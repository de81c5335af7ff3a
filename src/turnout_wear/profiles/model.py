"""The :class:`Profile`: one wheel or rail cross-section as an ordered polyline.

Frames, origins and signs are those of :mod:`turnout_wear.conventions` (right-side component, ``y``
positive toward the field side, ``z`` up, metres).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from functools import cached_property
from typing import Any

import numba as nb
import numpy as np
from scipy.interpolate import UnivariateSpline

from turnout_wear.errors import ProfileFormatError, UnitError

#: Accepted profile kinds.
KINDS = ("wheel", "rail")
#: Plausible overall size of a profile (m): 5 mm to 500 mm.
MIN_EXTENT = 0.005
MAX_EXTENT = 0.5
#: Minimum number of points.
MIN_POINTS = 4
#: Smallest lateral width (m) of a profile: below it the points stand on one vertical line (0 mm wide).
MIN_WIDTH = 1e-6
#: Turning angle between consecutive segments above which a vertex is a true kink (rad).
DEFAULT_KINK_ANGLE = math.radians(15.0)
#: Standard deviation of measurement noise assumed by the smoothing spline (m).
SPLINE_SIGMA = 1e-6


@nb.njit(cache=True)
def _first_self_intersection(y, z, touch=False):  # pragma: no cover - compiled
    """Index pair (i, j), i < j, of the first two non-adjacent segments that cross (smallest i, then
    smallest j), or (-1, -1).

    With ``touch`` (the check of a new :class:`Profile`) touching counts too: a vertex lying on another
    segment (a figure-eight whose crossing is a vertex of the polyline), two vertices at the same place,
    and collinear segments that overlap (the same path traced twice). Without it (the default, which
    :func:`turnout_wear.simulation.state.untangle` needs to cut a loop at a proper crossing) only a
    proper crossing counts.

    Segments ``i`` and ``j`` join points ``i, i+1`` and ``j, j+1``. Sweep over the segments sorted by
    their smallest ``y``: a segment is tested only against those whose ``y`` range overlaps its own, so
    a profile (nearly monotone in ``y``) costs O(n log n) instead of the O(n^2) of all pairs (a 10^6-point
    profile: seconds, not hours).
    """
    n = y.shape[0] - 1
    if n < 3:
        return -1, -1
    ylo = np.empty(n)
    yhi = np.empty(n)
    for k in range(n):
        ylo[k] = min(y[k], y[k + 1])
        yhi[k] = max(y[k], y[k + 1])
    order = np.argsort(ylo, kind="mergesort")
    best_i, best_j = -1, -1
    for a in range(n):
        i = order[a]
        for b in range(a + 1, n):
            j = order[b]
            if ylo[j] > yhi[i]:
                break
            p, q = (i, j) if i < j else (j, i)
            if q - p < 2:
                continue
            if best_i >= 0 and (p > best_i or (p == best_i and q >= best_j)):
                continue
            ay0, az0, ay1, az1 = y[p], z[p], y[p + 1], z[p + 1]
            by0, bz0, by1, bz1 = y[q], z[q], y[q + 1], z[q + 1]
            if max(bz0, bz1) < min(az0, az1) or min(bz0, bz1) > max(az0, az1):
                continue
            d1 = (by1 - by0) * (az0 - bz0) - (bz1 - bz0) * (ay0 - by0)
            d2 = (by1 - by0) * (az1 - bz0) - (bz1 - bz0) * (ay1 - by0)
            d3 = (ay1 - ay0) * (bz0 - az0) - (az1 - az0) * (by0 - ay0)
            d4 = (ay1 - ay0) * (bz1 - az0) - (az1 - az0) * (by1 - ay0)
            if d1 * d2 < 0.0 and d3 * d4 < 0.0:
                best_i, best_j = p, q
            elif touch and d1 * d2 <= 0.0 and d3 * d4 <= 0.0:
                # an end point on the other segment's line; for collinear segments (all four zero) the y
                # and z ranges, which overlap here, make it an overlap
                best_i, best_j = p, q
    return best_i, best_j


@nb.njit(cache=True)
def _envelope(y, z, yq, upper):  # pragma: no cover - compiled
    """Upper (``upper=True``) or lower envelope of the polyline at the query abscissae ``yq``.

    Returns NaN where no segment spans a query point.
    """
    out = np.full(yq.shape[0], np.nan)
    order = np.argsort(yq)
    ys = yq[order]
    for k in range(y.shape[0] - 1):
        y0, y1 = y[k], y[k + 1]
        z0, z1 = z[k], z[k + 1]
        lo = min(y0, y1)
        hi = max(y0, y1)
        start = np.searchsorted(ys, lo)
        for m in range(start, ys.shape[0]):
            q = ys[m]
            if q > hi:
                break
            if hi > lo:
                zz = z0 + (z1 - z0) * (q - y0) / (y1 - y0)
            else:
                zz = max(z0, z1) if upper else min(z0, z1)
            idx = order[m]
            cur = out[idx]
            if np.isnan(cur) or (upper and zz > cur) or ((not upper) and zz < cur):
                out[idx] = zz
    return out


def _as_points(values: Any, name: str) -> np.ndarray:
    try:
        arr = np.asarray(values, dtype=float)
    except (TypeError, ValueError, OverflowError) as exc:
        raise ProfileFormatError(f"{name} must be an array of numbers ({exc})") from None
    if arr.ndim != 1:
        raise ProfileFormatError(f"{name} must be one-dimensional, got shape {arr.shape}")
    return arr


def _drop_duplicate_points(y: np.ndarray, z: np.ndarray, tol: float = 1e-12):
    """Remove consecutive points closer than ``tol`` (m), which carry no geometry and break splines.

    Returns ``(y, z, index)``: ``index[k]`` is the position of kept point ``k`` in the given arrays (so a
    message can name the point the caller gave).
    """
    keep = np.ones(y.size, dtype=bool)
    with np.errstate(over="ignore", invalid="ignore"):
        d = np.hypot(np.diff(y), np.diff(z))
    keep[1:] = d > tol
    return y[keep], z[keep], np.flatnonzero(keep)


@dataclass(frozen=True, eq=False)
class Profile:
    """A wheel or rail cross-section profile.

    Parameters
    ----------
    y, z : array_like
        Ordered points (m) in the profile frame of :mod:`turnout_wear.conventions`, from the gauge
        (flange) side to the field side.
    kind : {"wheel", "rail"}
        What the profile describes.
    name : str
        Short name ("LMA", "CHN60", "switch rail 30 mm").
    source : str
        Where it comes from (file path, construction, citation).
    meta : dict
        Free metadata, e.g. ``{"inclined": True}`` for a rail already canted 1:40, ``"flange_back"``.

    Raises
    ------
    ProfileFormatError
        (a ``ValueError``) Non-numeric or non-finite values, too few points, mismatched lengths, unknown
        kind, no lateral width (all points on one vertical line), back-tracking (a spike, or the profile
        traced out and back) or a polyline that crosses or touches itself (a loop, a figure-eight, the
        same path traced twice). Its ``point`` attribute is the index, in the given arrays, of the point
        at fault (None if none is).
    UnitError
        An overall size outside 5-500 mm; the message suggests the likely unit.
    """

    y: np.ndarray
    z: np.ndarray
    kind: str
    name: str = ""
    source: str = ""
    meta: dict = field(default_factory=dict)

    def __post_init__(self) -> None:
        y = _as_points(self.y, "y")
        z = _as_points(self.z, "z")
        if y.shape != z.shape:
            raise ProfileFormatError(f"y and z differ in length ({y.size} vs {z.size})")
        if not isinstance(self.kind, str) or self.kind not in KINDS:
            raise ProfileFormatError(f"kind must be one of {KINDS}, got {self.kind!r}")
        if not (np.all(np.isfinite(y)) and np.all(np.isfinite(z))):
            bad = int(np.flatnonzero(~(np.isfinite(y) & np.isfinite(z)))[0])
            raise _point_error(f"profile {self.name!r}: non-finite coordinate at point {bad}", bad)
        y, z, index = _drop_duplicate_points(y, z)
        if y.size < MIN_POINTS:
            raise ProfileFormatError(f"profile {self.name!r}: {y.size} distinct points, need at least {MIN_POINTS}")
        with np.errstate(over="ignore", invalid="ignore"):
            extent = max(float(np.ptp(y)), float(np.ptp(z)))
        _check_extent(extent, self.name)
        if float(np.ptp(y)) < MIN_WIDTH:
            raise ProfileFormatError(
                f"profile {self.name!r} is {float(np.ptp(y)) * 1e3:g} mm wide: all its points lie on one vertical "
                f"line (y = {y[0] * 1e3:.3f} mm), which is not a wheel or rail surface")
        _check_no_backtracking(y, z, self.name, index)
        i, j = _first_self_intersection(y, z, True)
        if i >= 0:
            raise _point_error(
                f"profile {self.name!r} intersects itself: segment {int(index[i])} (y = {y[i] * 1e3:.3f} mm) "
                f"crosses or touches segment {int(index[j])} (y = {y[j] * 1e3:.3f} mm): a loop, a figure-eight "
                "or the same path traced twice", int(index[j]))
        y.flags.writeable = False
        z.flags.writeable = False
        object.__setattr__(self, "y", y)
        object.__setattr__(self, "z", z)
        object.__setattr__(self, "meta", dict(self.meta))

    # ------------------------------------------------------------------ basic geometry
    @property
    def n_points(self) -> int:
        """Number of points."""
        return int(self.y.size)

    @cached_property
    def s(self) -> np.ndarray:
        """Arc length from the first point (m)."""
        s = np.concatenate([[0.0], np.cumsum(np.hypot(np.diff(self.y), np.diff(self.z)))])
        s.flags.writeable = False
        return s

    @property
    def length(self) -> float:
        """Total arc length (m)."""
        return float(self.s[-1])

    def with_points(self, y: Any, z: Any, **changes: Any) -> Profile:
        """A copy with new points (and optionally other fields changed)."""
        kw = {"kind": self.kind, "name": self.name, "source": self.source, "meta": dict(self.meta)}
        kw.update(changes)
        return Profile(np.asarray(y, float), np.asarray(z, float), **kw)

    def _moved(self, y: np.ndarray, z: np.ndarray) -> Profile:
        """A copy with points moved by an isometry of this (validated) profile.

        A rigid motion cannot create a loop, a spike or a change of size, so the construction checks
        (an O(n^2) self-intersection search among them) are not repeated: rotating and shifting rails
        happens for every contact search.
        """
        new = object.__new__(Profile)
        y = np.ascontiguousarray(y, dtype=float)
        z = np.ascontiguousarray(z, dtype=float)
        y.flags.writeable = False
        z.flags.writeable = False
        for name, value in (("y", y), ("z", z), ("kind", self.kind), ("name", self.name),
                            ("source", self.source), ("meta", dict(self.meta))):
            object.__setattr__(new, name, value)
        return new

    def point_at(self, s: Any) -> tuple[np.ndarray, np.ndarray]:
        """Points at arc length(s) ``s`` (m), linear along the polyline.

        Between two points this is the chord, whose sag below the curve is ``kappa L^2 / 8`` for a
        spacing ``L`` at curvature ``kappa`` (2.3 um for the 0.6 mm spacing of the S1002 file at its
        50 1/m flange root). Contact geometry uses :meth:`smooth_point_at`.
        """
        s = np.asarray(s, float)
        return np.interp(s, self.s, self.y), np.interp(s, self.s, self.z)

    def smooth_point_at(self, s: Any) -> tuple[np.ndarray, np.ndarray]:
        """Points at arc length(s) ``s`` (m) on the profile's smooth representation.

        The smooth representation is the spline family the slopes and curvatures come from
        (:meth:`slope_angle`, :meth:`curvature`), passed through the points: splines ``y(s), z(s)`` of
        degree 5 (3 for 6-7 points), fitted separately between kinks, interpolating the points. For an
        exact profile (``meta["spline_sigma"] = 0``: the benchmark files, the constructed built-ins)
        it is the very spline of the curvatures. For a measured one (smoothing spline of noise level
        ``sigma``, default :data:`SPLINE_SIGMA`, for the curvatures) it is its interpolating sibling:
        the smoothing spline deviates from the points by about ``sigma`` and flattens arcs by a fraction
        of it, which at the micrometre level moves contact points (EN 15302 Delta_r: jumps displaced by
        more than the 0.1 mm of the reference tables with a 1 um smoothing spline on the standard's exact
        profiles), while the interpolating spline keeps every point and only removes the chord sag
        ``kappa L^2 / 8`` between them. ``s`` is the polyline's arc length, the splines' parameter.
        Pieces of fewer than 6 points have no spline and are the polyline itself (linear, as
        :meth:`point_at`); on a shared kink point the later piece's value is returned (the point itself).
        Outside ``[0, length]`` the end points are returned (:func:`numpy.interp` clamps), as
        :meth:`point_at`.

        Returns
        -------
        y, z : ndarray
            Coordinates (m), shape of ``s``.
        """
        sq = np.asarray(s, float)
        flat = np.atleast_1d(sq).ravel()
        y = np.interp(flat, self.s, self.y)
        z = np.interp(flat, self.s, self.z)
        pieces = self._geometry_pieces
        if pieces and flat.size:
            s_lo = np.array([self.s[a] for a, _, _, _ in pieces])
            s_hi = np.array([self.s[b] for _, b, _, _ in pieces])
            last = self.s[-1]
            # piece of every query: the last piece starting at or before it (the later piece owns a
            # shared kink point); queries beyond its end belong to no spline piece
            k = np.searchsorted(s_lo, flat, side="right") - 1
            inside = (k >= 0) & (flat >= 0.0) & (flat <= last)
            ki = k[inside]
            inside[inside] &= (flat[inside] < s_hi[ki]) | (s_hi[ki] >= last)
            idx = np.flatnonzero(inside)
            if idx.size:
                order = idx[np.argsort(k[idx], kind="stable")]
                ks = k[order]
                starts = np.flatnonzero(np.r_[True, ks[1:] != ks[:-1]])
                ends = np.r_[starts[1:], ks.size]
                for a, b in zip(starts, ends):
                    q = order[a:b]
                    _, _, sy, sz = pieces[int(ks[a])]
                    y[q] = sy(flat[q])
                    z[q] = sz(flat[q])
        if np.ndim(sq) == 0:
            return np.float64(y[0]), np.float64(z[0])
        return y.reshape(sq.shape), z.reshape(sq.shape)

    def smooth_polyline(self, step: float) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """The smooth representation (:meth:`smooth_point_at`) sampled at most ``step`` (m) apart.

        Samples at a uniform arc-length step, plus every point of the profile (kinks stay corners). A chord of this polyline sags ``kappa step^2 / 8`` below the smooth
        curve (0.004 um at 25 um and 50 1/m).

        Returns
        -------
        s, y, z : ndarray
            Arc-length parameter (the polyline's, m) and coordinates (m) of the samples, increasing
            ``s``.
        """
        if not step > 0:
            raise ValueError(f"step must be positive, got {step}")
        # the contact geometry samples the same rail component once per table and per passage
        # section: kept per step on the (immutable) profile, read-only
        cache = self.__dict__.setdefault("_smooth_polylines", {})
        key = float(step)
        if key not in cache:
            n = max(int(math.ceil(self.length / step)), 1)
            s_new = np.union1d(np.linspace(0.0, self.length, n + 1), self.s)
            y, z = self.smooth_point_at(s_new)
            for a in (s_new, y, z):
                a.flags.writeable = False
            cache[key] = (s_new, y, z)
        return cache[key]

    def resample(self, step: float) -> Profile:
        """Resample at a uniform arc-length step (m), keeping both end points.

        Kink vertices are kept as extra points so that machined corners are not cut.
        """
        if not step > 0:
            raise ValueError(f"step must be positive, got {step}")
        n = max(int(math.ceil(self.length / step)), 1)
        s_new = np.linspace(0.0, self.length, n + 1)
        if self.kinks.size:
            s_new = np.union1d(s_new, self.s[self.kinks])
        y, z = self.point_at(s_new)
        return self.with_points(y, z)

    # ------------------------------------------------------------------ kinks, slope, curvature
    def turning_angles(self) -> np.ndarray:
        """Turning angle at each interior vertex (rad, signed, counter-clockwise positive)."""
        dy, dz = np.diff(self.y), np.diff(self.z)
        theta = np.arctan2(dz, dy)
        return np.angle(np.exp(1j * np.diff(theta)))

    def find_kinks(self, threshold: float = DEFAULT_KINK_ANGLE) -> np.ndarray:
        """Indices of vertices whose turning angle exceeds ``threshold`` (rad): true corners."""
        return np.flatnonzero(np.abs(self.turning_angles()) > threshold) + 1

    @cached_property
    def kinks(self) -> np.ndarray:
        """Kink vertex indices: turning angle above ``meta["kink_angle_deg"]`` (default 15 degrees).

        Profiles constructed from arcs and lines (the built-ins) set a small threshold, so the slope
        discontinuity between two lines (LMA's 1:40 and 1:15 at 30 mm) counts as the corner it is.
        """
        thr = self.meta.get("kink_angle_deg")
        k = self.find_kinks() if thr is None else self.find_kinks(math.radians(float(thr)))
        k.flags.writeable = False
        return k

    @cached_property
    def _geometry_pieces(self) -> list:
        """The interpolating splines between kinks (:meth:`smooth_point_at`): :attr:`_spline_pieces` when
        the profile is exact (``spline_sigma = 0``), else fitted with ``sigma = 0``."""
        if float(self.meta.get("spline_sigma", SPLINE_SIGMA)) == 0.0:
            return self._spline_pieces
        return _piecewise_splines(self.s, self.y, self.z, self.kinks, 0.0)

    @cached_property
    def _spline_pieces(self) -> list:
        """The smoothing splines between kinks: ``(a, b, spline_y, spline_z)`` per piece of at least 6
        points (point indices ``a..b`` inclusive; :func:`_piecewise_splines`)."""
        sigma = float(self.meta.get("spline_sigma", SPLINE_SIGMA))
        return _piecewise_splines(self.s, self.y, self.z, self.kinks, sigma)

    @cached_property
    def _spline_derivatives(self) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
        """First and second derivatives of y(s), z(s) at the points, piecewise between kinks.

        The noise level of the smoothing spline is ``meta["spline_sigma"]`` (m) when given, else
        :data:`SPLINE_SIGMA`; exact constructed profiles use 0 (interpolating spline), since any
        smoothing blurs the curvature jumps at the tangent points of their arcs.
        """
        sigma = float(self.meta.get("spline_sigma", SPLINE_SIGMA))
        return _piecewise_spline_derivatives(self.s, self.y, self.z, self.kinks, sigma,
                                             splines=self._spline_pieces)

    def slope_angle(self) -> np.ndarray:
        """Tangent angle ``atan2(dz/ds, dy/ds)`` at every point (rad), from the smoothing spline."""
        dy, dz, _, _ = self._spline_derivatives
        return np.arctan2(dz, dy)

    def curvature(self) -> np.ndarray:
        """Signed curvature ``d(theta)/ds`` at every point (1/m).

        Positive when the profile turns counter-clockwise in the (y, z) plane as it is traversed
        (gauge side to field side). A rail crown (convex upward, traversed toward +y) therefore has
        negative curvature and a wheel tread that is concave toward the rail positive. Computed from a
        smoothing spline (noise level :data:`SPLINE_SIGMA`) fitted separately between kinks, so true
        corners are not smoothed away; at a kink the one-sided value of the piece that starts there is
        returned.
        """
        dy, dz, ddy, ddz = self._spline_derivatives
        return (dy * ddz - dz * ddy) / np.power(dy * dy + dz * dz, 1.5)

    def normals(self) -> np.ndarray:
        """Unit outward normals (pointing out of the material) at the points, shape (n, 2).

        For a rail the material lies below its top surface, for a wheel above its tread.
        """
        th = self.slope_angle()
        left = np.column_stack([-np.sin(th), np.cos(th)])
        return left if self.kind == "rail" else -left

    # ------------------------------------------------------------------ envelope
    def z_at(self, y: Any) -> np.ndarray:
        """Height of the contact surface at lateral position(s) ``y`` (m).

        The upper envelope for a rail (the surface a wheel can touch), the lower envelope for a wheel.
        NaN outside the profile's lateral range.
        """
        yq = np.atleast_1d(np.asarray(y, float))
        if np.all(np.diff(self.y) > 0):
            out = np.interp(yq, self.y, self.z, left=np.nan, right=np.nan)
        else:
            out = _envelope(self.y, self.z, np.ascontiguousarray(yq), self.kind == "rail")
        return out if np.ndim(y) else out[0]

    # ------------------------------------------------------------------ transforms
    def mirror(self) -> Profile:
        """Mirror image ``y -> -y``, point order reversed so it still runs toward increasing ``y``."""
        return self._moved(-self.y[::-1], self.z[::-1])

    def shift(self, dy: float = 0.0, dz: float = 0.0) -> Profile:
        """Translate by ``(dy, dz)`` (m)."""
        return self._moved(self.y + dy, self.z + dz)

    def rotate(self, angle: float, origin: tuple[float, float] = (0.0, 0.0)) -> Profile:
        """Rotate counter-clockwise by ``angle`` (rad) about ``origin`` in the (y, z) plane.

        A right-side rail canted 1:40 toward the track centre is ``rail.rotate(atan(1/40))``: its top
        normal then leans toward the gauge side (``-y``).
        """
        c, s = math.cos(angle), math.sin(angle)
        y0, z0 = origin
        dy, dz = self.y - y0, self.z - z0
        return self._moved(y0 + c * dy - s * dz, z0 + s * dy + c * dz)

    def clip_y(self, y_min: float, y_max: float) -> Profile:
        """The part of the profile with ``y_min <= y <= y_max``, interpolated at the cut ends.

        Only for profiles monotone in ``y`` over the kept range.
        """
        mask = (self.y >= y_min) & (self.y <= y_max)
        yy, zz = self.y[mask], self.z[mask]
        ends_y, ends_z = [], []
        for yc in (y_min, y_max):
            if self.y.min() < yc < self.y.max() and not np.any(np.isclose(yy, yc)):
                ends_y.append(yc)
                ends_z.append(float(self.z_at(yc)))
        y_all = np.concatenate([yy, ends_y])
        z_all = np.concatenate([zz, ends_z])
        order = np.argsort(y_all)
        return self.with_points(y_all[order], z_all[order])

    def __repr__(self) -> str:
        return (
            f"Profile({self.name!r}, kind={self.kind!r}, n={self.n_points}, "
            f"y=[{self.y.min() * 1e3:.2f}, {self.y.max() * 1e3:.2f}] mm, "
            f"z=[{self.z.min() * 1e3:.2f}, {self.z.max() * 1e3:.2f}] mm)"
        )


def _check_extent(extent: float, name: str) -> None:
    if MIN_EXTENT <= extent <= MAX_EXTENT:
        return
    if MIN_EXTENT * 1e3 <= extent <= MAX_EXTENT * 1e3:
        hint = "the values look like millimetres; profiles are given in metres inside the program"
    elif MIN_EXTENT * 1e-3 <= extent <= MAX_EXTENT * 1e-3:
        hint = "the values look like metres where millimetres were expected, or are 1000 times too small"
    elif MIN_EXTENT * 1e6 <= extent <= MAX_EXTENT * 1e6:
        hint = "the values look like micrometres"
    else:
        hint = "check the unit of the coordinates"
    raise UnitError(
        f"profile {name!r} is {extent:g} (in metres) across; a wheel or rail profile is 5 to 500 mm wide",
        suggestion=hint,
    )


def _point_error(message: str, point: int | None) -> ProfileFormatError:
    """A :class:`ProfileFormatError` that records the index of the point at fault (``.point``)."""
    return ProfileFormatError(message, point=point)


def _check_no_backtracking(y: np.ndarray, z: np.ndarray, name: str, index: np.ndarray | None = None) -> None:
    """Reject spikes: a segment that doubles back on the previous one (turning by more than 170 deg).

    A profile whose points run out and back over the same path (traced twice) turns by 180 deg where
    it turns back, so it is refused here, and the message says so when the next points retrace the
    previous ones.
    """
    dy, dz = np.diff(y), np.diff(z)
    with np.errstate(over="ignore", invalid="ignore", divide="ignore"):
        seg = np.hypot(dy, dz)
        cosang = (dy[:-1] * dy[1:] + dz[:-1] * dz[1:]) / (seg[:-1] * seg[1:])
    bad = np.flatnonzero(cosang < math.cos(math.radians(170.0)))
    if bad.size:
        k = int(bad[0]) + 1
        k_given = int(index[k]) if index is not None else k
        # retrace: the point after the turn lies (nearly) on the segment before it
        retrace = ""
        if k + 1 < y.size:
            ay, az, by, bz = y[k - 1], z[k - 1], y[k], z[k]
            py, pz = y[k + 1], z[k + 1]
            with np.errstate(over="ignore", invalid="ignore", divide="ignore"):
                cross = abs((by - ay) * (pz - az) - (bz - az) * (py - ay)) / max(seg[k - 1], 1e-300)
            if cross < 1e-3 * max(seg[k - 1], seg[k]):
                retrace = ": the points turn round and go back over the same path (the profile traced twice?)"
        raise _point_error(
            f"profile {name!r} back-tracks at point {k_given} (y = {y[k] * 1e3:.3f} mm, z = {z[k] * 1e3:.3f} mm)"
            f"{retrace or ': a spike'}", k_given)


def _piecewise_splines(s, y, z, kinks, sigma=SPLINE_SIGMA) -> list:
    """Smoothing splines ``y(s)``, ``z(s)`` of every piece between kinks with at least 6 points.

    Degree 5 (3 for 6-7 points), smoothing factor ``n sigma^2`` (scipy's ``UnivariateSpline``: the
    residual sum of squares of the ``n`` points, so ``sigma`` is the rms deviation from the points).

    Returns
    -------
    list of (a, b, spline_y, spline_z)
        Point indices ``a..b`` (inclusive) of the piece and its two splines, in profile order.
    """
    n = s.size
    bounds = np.concatenate([[0], np.asarray(kinks, int), [n - 1]])
    out = []
    for a, b in zip(bounds[:-1], bounds[1:]):
        if b - a + 1 >= 6:
            ss = s[a:b + 1]
            k = 5 if b - a + 1 >= 8 else 3
            smooth = (b - a + 1) * sigma**2
            out.append((int(a), int(b), UnivariateSpline(ss, y[a:b + 1], k=k, s=smooth),
                        UnivariateSpline(ss, z[a:b + 1], k=k, s=smooth)))
    return out


def _piecewise_spline_derivatives(s, y, z, kinks, sigma=SPLINE_SIGMA, splines=None):
    """First and second derivatives of ``y(s)`` and ``z(s)`` by smoothing splines between kinks.

    Neighbouring pieces share their boundary point; the later piece's value is kept there. Each piece
    therefore sets all its points but its last one (the last piece all of them). ``splines``: the
    pieces' splines if already fitted (:func:`_piecewise_splines` of the same arguments).
    """
    n = s.size
    out = [np.zeros(n) for _ in range(4)]
    bounds = np.concatenate([[0], np.asarray(kinks, int), [n - 1]])
    if splines is None:
        splines = _piecewise_splines(s, y, z, kinks, sigma)
    fitted = {a: (sy, sz) for a, _, sy, sz in splines}
    short: dict[int, list[np.ndarray]] = {}
    last = bounds.size - 2
    for j, (a, b) in enumerate(zip(bounds[:-1], bounds[1:])):
        idx = np.arange(a, b + 1)
        keep = idx if j == last else idx[:-1]
        if idx.size >= 6:
            ss = s[idx]
            for comp, sp in ((0, fitted[int(a)][0]), (1, fitted[int(a)][1])):
                out[comp][keep] = sp.derivative(1)(ss)[: keep.size]
                out[comp + 2][keep] = sp.derivative(2)(ss)[: keep.size]
        else:
            short.setdefault(idx.size, []).append(idx if j != last else np.append(idx, -1))
    # too few points for a spline: finite differences (a straight piece has zero curvature), for all
    # pieces of one length at once (worn profiles have hundreds of such pieces); the last piece of the
    # profile is marked by a trailing -1
    for m, pieces in short.items():
        final = [p for p in pieces if p[-1] == -1]
        rows = np.array([p for p in pieces if p[-1] != -1] + [p[:-1] for p in final])
        ss = s[rows]
        for comp, vals in ((0, y[rows]), (1, z[rows])):
            d1 = _rows_gradient(vals, ss) if m > 1 else np.zeros_like(vals)
            d2 = _rows_gradient(d1, ss) if m > 2 else np.zeros_like(vals)
            for o, d in ((comp, d1), (comp + 2, d2)):
                out[o][rows[:, :-1]] = d[:, :-1]
                if final:
                    out[o][rows[-1, -1]] = d[-1, -1]
    return out[0], out[1], out[2], out[3]


def _rows_gradient(f: np.ndarray, x: np.ndarray) -> np.ndarray:
    """``numpy.gradient(f[i], x[i])`` for every row ``i`` at once (second-order interior, first-order
    edges), with numpy's own formulas: the central difference where a row's spacing is uniform, the
    three-point non-uniform formula elsewhere (so the values are numpy's)."""
    dx = np.diff(x, axis=1)
    out = np.empty_like(f)
    out[:, 0] = (f[:, 1] - f[:, 0]) / dx[:, 0]
    out[:, -1] = (f[:, -1] - f[:, -2]) / dx[:, -1]
    if f.shape[1] > 2:
        dx1, dx2 = dx[:, :-1], dx[:, 1:]
        a = -(dx2) / (dx1 * (dx1 + dx2))
        b = (dx2 - dx1) / (dx1 * dx2)
        c = dx1 / (dx2 * (dx1 + dx2))
        inner = a * f[:, :-2] + b * f[:, 1:-1] + c * f[:, 2:]
        uniform = np.all(dx == dx[:, :1], axis=1)
        if np.any(uniform):
            central = (f[:, 2:] - f[:, :-2]) / (2.0 * dx[:, :1])
            inner[uniform] = central[uniform]
        out[:, 1:-1] = inner
    return out
