"""Wheelset and track cross-section descriptions, and their placement in the track frame.

A :class:`WheelsetGeometry` holds the two wheel profiles (each in its own right-side profile frame,
:mod:`turnout_wear.conventions`), the flange-back distance and the nominal rolling radius. A
:class:`TrackSection` holds the rail components of each side (one plain rail, or several for a combined
switch/stock or wing/point rail section), the gauge and the rail cant.

Placement (track frame ``y`` left, ``z`` up; side sign ``sgn = +1`` left, ``-1`` right):

* wheel point at profile coordinate ``u`` (toward the field side) lies at wheelset body coordinate
  ``Y = sgn (fb / 2 + t + u)`` with ``t`` the taping-line distance from the flange back (70 mm), at
  radius ``r = r0 - z`` from the axle (the flange tip, ``z < 0``, has the largest radius);
* rail point at (canted) profile coordinate ``u`` lies at track ``y = sgn (off + u)``, where the offset
  ``off`` puts the gauge point (14 mm below the top of the reference component, on its gauge side) at
  ``|y| = gauge / 2``.
"""

from __future__ import annotations

import hashlib
import math
from dataclasses import dataclass, field
from functools import cached_property, lru_cache

import numpy as np

from turnout_wear.contact.geometry.kernels import pack, rail_envelope
from turnout_wear.conventions import GAUGE, GAUGE_POINT_DEPTH, RAIL_CANT_1_40
from turnout_wear.profiles.model import Profile

#: Default flange-back distance and nominal rolling radius per wheel profile name (m).
WHEEL_DEFAULTS = {"LMA": (1.353, 0.43), "S1002": (1.360, 0.46)}
#: Fallback when the profile name is unknown: the LMA values of the interface.
FALLBACK_WHEEL = (1.353, 0.43)
#: Distance of the taping line from the flange back (m), EN 13715 / LMA.
TAPING_FROM_BACK = 0.070
#: Arc-length step of the resampled wheel polyline used by the search kernels (m).
WHEEL_STEP = 1.0e-4
#: Lateral step of the rail envelope grid (m).
RAIL_STEP = 5.0e-5
#: Arc-length step (m) at which a rail component's smooth representation is sampled before its
#: envelope is taken on the :data:`RAIL_STEP` grid (:func:`smooth_component`).
RAIL_SAMPLE_STEP = 2.5e-5


def _wheel_defaults(wheel: Profile) -> tuple[float, float]:
    name = (wheel.name or "").upper()
    for key, val in WHEEL_DEFAULTS.items():
        if key in name:
            return val
    return FALLBACK_WHEEL


def _check_kind(p: Profile, kind: str, what: str) -> None:
    if not isinstance(p, Profile):
        raise TypeError(f"{what} must be a Profile, got {type(p).__name__}")
    if p.kind != kind:
        raise ValueError(f"{what} must be a {kind} profile, got kind {p.kind!r} ({p.name!r})")


@dataclass(frozen=True, eq=False)
class WheelsetGeometry:
    """A wheelset: two wheel profiles at a flange-back distance, nominal rolling radius.

    Parameters
    ----------
    wheel : Profile
        Right wheel profile (profile frame of :mod:`turnout_wear.conventions`); also used for the left
        wheel unless ``wheel_left`` is given.
    flange_back : float or None
        Distance between the flange backs (m); default from the profile: ``meta["flange_back"]``, else
        1.353 for LMA, 1.360 for S1002.
    r0 : float or None
        Nominal rolling radius at the taping line (m); default ``meta["r0"]``, else 0.43 LMA, 0.46 S1002.
    wheel_left : Profile or None
        Left wheel profile, in its own right-side profile frame (it is mirrored when placed).
    r0_left : float or None
        Rolling radius of the left wheel at its taping line (m) if it differs from ``r0`` (e.g. the
        EN 15302 test cases with 920/918 mm wheels).
    """

    wheel: Profile
    flange_back: float | None = None
    r0: float | None = None
    wheel_left: Profile | None = None
    r0_left: float | None = None

    def __post_init__(self) -> None:
        _check_kind(self.wheel, "wheel", "wheel")
        if self.wheel_left is not None:
            _check_kind(self.wheel_left, "wheel", "wheel_left")
        fb_def, r0_def = _wheel_defaults(self.wheel)
        fb = self.flange_back if self.flange_back is not None else self.wheel.meta.get("flange_back", fb_def)
        r0 = self.r0 if self.r0 is not None else self.wheel.meta.get("r0", r0_def)
        fb, r0 = float(fb), float(r0)
        if not 1.0 < fb < 1.7:
            raise ValueError(f"flange_back must be between 1.0 and 1.7 m, got {fb!r}")
        if not 0.2 < r0 < 0.7:
            raise ValueError(f"r0 must be between 0.2 and 0.7 m, got {r0!r}")
        r0l = r0 if self.r0_left is None else float(self.r0_left)
        if not 0.2 < r0l < 0.7:
            raise ValueError(f"r0_left must be between 0.2 and 0.7 m, got {r0l!r}")
        object.__setattr__(self, "flange_back", fb)
        object.__setattr__(self, "r0", r0)
        object.__setattr__(self, "r0_left", r0l)

    @property
    def left(self) -> Profile:
        """Left wheel profile (in its own profile frame)."""
        return self.wheel if self.wheel_left is None else self.wheel_left

    def taping(self, side: str) -> float:
        """Distance of the taping line from the flange back (m) of one wheel."""
        p = self.left if side == "left" else self.wheel
        return float(p.meta.get("flange_back_to_taping", TAPING_FROM_BACK))

    def content_hash(self) -> str:
        """Hash of everything that defines the wheelset geometry (profiles, distances)."""
        h = hashlib.sha256()
        for p in (self.wheel, self.left):
            h.update(_profile_bytes(p))
        h.update(np.array([self.flange_back, self.r0, self.r0_left, self.taping("left"),
                           self.taping("right")]).tobytes())
        return h.hexdigest()


@dataclass(frozen=True, eq=False)
class TrackSection:
    """A track cross-section: rail components of each side, gauge, rail cant.

    Parameters
    ----------
    right : tuple of Profile
        Rail components of the right side, all in the right side's profile frame (one plain rail, or
        e.g. (stock rail, switch rail)).
    left : tuple of Profile or None
        Components of the left side in the left side's (mirrored, right-side style) profile frame;
        default: the same as ``right`` (a symmetric section).
    gauge : float
        Track gauge between the gauge points (m).
    cant : float or None
        Rail inclination (rad) applied to every component not flagged ``meta["inclined"]``; ``None`` or
        0 for none.
    gauge_component : int
        Index of the component whose gauge point sets the gauge (default 0, e.g. the stock rail, so the
        placement does not change along a switch).
    offset_right, offset_left : float or None
        Explicit distance from the track centre to the side's profile-frame origin (m), overriding the
        gauge-point placement (e.g. for sections whose reference rail is absent).
    """

    right: tuple
    left: tuple | None = None
    gauge: float = GAUGE
    cant: float | None = RAIL_CANT_1_40
    gauge_component: int = 0
    offset_right: float | None = None
    offset_left: float | None = None
    meta: dict = field(default_factory=dict)

    def __post_init__(self) -> None:
        right = (self.right,) if isinstance(self.right, Profile) else tuple(self.right)
        left = right if self.left is None else (
            (self.left,) if isinstance(self.left, Profile) else tuple(self.left))
        for side, comps in (("right", right), ("left", left)):
            if not comps:
                raise ValueError(f"{side} rail section has no components")
            for k, p in enumerate(comps):
                _check_kind(p, "rail", f"{side}[{k}]")
        if not 1.0 < float(self.gauge) < 1.8:
            raise ValueError(f"gauge must be between 1.0 and 1.8 m, got {self.gauge!r}")
        cant = 0.0 if self.cant is None else float(self.cant)
        if abs(cant) > 0.2:
            raise ValueError(f"cant must be a small angle in rad (|cant| < 0.2), got {cant!r}")
        for side, comps in (("right", right), ("left", left)):
            if not 0 <= self.gauge_component < len(comps):
                raise ValueError(f"gauge_component {self.gauge_component} out of range for {side} side")
        object.__setattr__(self, "right", right)
        object.__setattr__(self, "left", left)
        object.__setattr__(self, "gauge", float(self.gauge))
        object.__setattr__(self, "cant", cant)

    def components(self, side: str) -> tuple:
        """Rail components of ``side`` ("left" / "right")."""
        if side not in ("left", "right"):
            raise ValueError(f"side must be 'left' or 'right', got {side!r}")
        return self.left if side == "left" else self.right

    def component_cant(self, p: Profile) -> float:
        """Cant actually applied to one component (0 if it is already inclined)."""
        return 0.0 if p.meta.get("inclined", False) else self.cant

    def canted(self, side: str) -> list[Profile]:
        """Components of ``side`` rotated by their cant, in the side's profile frame."""
        out = []
        for p in self.components(side):
            c = self.component_cant(p)
            out.append(p.rotate(c) if c else p)
        return out

    def offset(self, side: str) -> float:
        """Distance from the track centre to the side's profile-frame origin (m)."""
        explicit = self.offset_left if side == "left" else self.offset_right
        if explicit is not None:
            return float(explicit)
        ref = self.canted(side)[self.gauge_component]
        yg = gauge_point(ref)
        return self.gauge / 2.0 - yg

    def content_hash(self) -> str:
        """Hash of everything that defines the section geometry."""
        h = hashlib.sha256()
        for side in ("right", "left"):
            for p in self.components(side):
                h.update(_profile_bytes(p))
                h.update(np.array([self.component_cant(p)]).tobytes())
            h.update(np.array([self.offset(side)]).tobytes())
        h.update(np.array([self.gauge]).tobytes())
        return h.hexdigest()


def gauge_point(rail: Profile, depth: float = GAUGE_POINT_DEPTH) -> float:
    """Lateral coordinate of the gauge point of a (canted) rail profile (m, profile frame).

    The gauge point is the point of the gauge face at ``depth`` (14 mm) below the top of the rail
    (EN 13715, EN 15302). The top of the rail is the profile frame's ``z = 0`` (the crown, per
    :mod:`turnout_wear.conventions`; canting about the origin keeps it there), not the highest point of
    an inclined profile: for the EN 15302 Rail A (inclined 1:20, highest point 0.49 mm above its origin)
    the two differ by 0.16 mm of gauge. The crossing of ``z = -depth`` is searched from the highest point
    toward the gauge side (decreasing index).

    Raises
    ------
    ValueError
        If the profile does not reach ``depth`` below its top on the gauge side.
    """
    zl = -depth
    y, z = rail.y, rail.z
    i_top = int(np.argmax(z))
    # walk from the top toward the gauge side (decreasing index) until the level is crossed
    for k in range(i_top, 0, -1):
        if (z[k] - zl) * (z[k - 1] - zl) <= 0.0 and z[k] != z[k - 1]:
            t = (zl - z[k]) / (z[k - 1] - z[k])
            return float(y[k] + t * (y[k - 1] - y[k]))
    raise ValueError(
        f"rail profile {rail.name!r} does not reach {depth * 1e3:.1f} mm below its top on the gauge side; "
        "cannot place it by its gauge point (give offset_right/offset_left)"
    )


def _profile_bytes(p: Profile) -> bytes:
    return p.y.tobytes() + p.z.tobytes() + repr(sorted((k, repr(v)) for k, v in p.meta.items())).encode()


# --------------------------------------------------------------------------- numeric preparation
@dataclass(frozen=True, eq=False)
class PreparedWheel:
    """Resampled wheel of one side, as arrays for the kernels (all SI).

    ``Y`` body lateral coordinate, ``r`` radius, ``drdY`` slope of the radius, ``u``/``z`` profile
    coordinates, ``kappa`` lateral curvature (positive convex toward the rail).
    """

    u: np.ndarray
    z: np.ndarray
    Y: np.ndarray
    r: np.ndarray
    drdY: np.ndarray
    kappa: np.ndarray
    u_flank: float
    a_flank: float = 1.2


@dataclass(frozen=True, eq=False)
class PreparedRail:
    """Rail envelope of one side on a uniform grid of canted profile coordinate ``u``.

    ``z`` is the upper envelope (NaN where no component), ``comp`` the component index, ``alpha`` the
    tangent angle (rad, canted frame), ``kappa`` the lateral curvature (positive convex toward the
    wheel), ``s`` the arc length on the component.
    """

    u0: float
    h: float
    z: np.ndarray
    comp: np.ndarray
    alpha: np.ndarray
    kappa: np.ndarray
    s: np.ndarray
    offset: float
    comp_cant: np.ndarray


def prepare_wheel(wheel: Profile, side: str, flange_back: float, r0: float, taping: float) -> PreparedWheel:
    """Resample a wheel at :data:`WHEEL_STEP` and express it in wheelset body coordinates.

    The points are taken on the profile's smooth representation (:meth:`Profile.smooth_point_at`: the
    splines between kinks through the points, those of the slopes and curvatures for an exact profile),
    not on the chords between the file's points: a chord
    0.6 mm long sags 2.3 um below the S1002 flange root (50 1/m), which made the gap function of a
    flange contact deviate from its parabola by 0.5 um rms (against a virtual penetration of 17 um)
    and the semi-Hertz patches jump by 20 % from one shift to the next
    (``docs/decisions/semi-hertz-smooth-gap.md``).
    """
    sgn = 1.0 if side == "left" else -1.0
    ang = wheel.slope_angle()
    kap = wheel.curvature()
    n = max(int(math.ceil(wheel.length / WHEEL_STEP)), 4)
    s_new = np.linspace(0.0, wheel.length, n + 1)
    u, z = wheel.smooth_point_at(s_new)
    a = np.interp(s_new, wheel.s, np.unwrap(ang))
    k = np.interp(s_new, wheel.s, kap)
    dzdu = np.tan(np.clip(a, -1.5607, 1.5607))
    Y = sgn * (flange_back / 2.0 + taping + u)
    r = r0 - z
    drdY = -dzdu * sgn
    # steepest point of the flange flank (largest slope on the flange side): beyond it, toward the tip,
    # a contact means the wheel is climbing
    flange = u < 0.0
    if np.any(flange):
        i = int(np.argmax(a[flange]))
        u_flank, a_flank = float(u[flange][i]), float(a[flange][i])
    else:
        u_flank, a_flank = -np.inf, math.pi / 2
    return PreparedWheel(u, z, Y, r, drdY, k, u_flank, a_flank)


def smooth_component(p0: Profile, cant: float) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """A rail component's smooth representation, canted, as a dense polyline for its envelope.

    The uncanted profile ``p0``'s spline (:meth:`Profile.smooth_polyline`, every
    :data:`RAIL_SAMPLE_STEP` of arc length and at every file point) rotated by ``cant`` (rad) about
    the profile origin, as :meth:`Profile.rotate`. Returns ``(y, z, s)``: coordinates in the side's
    canted profile frame and the arc length on ``p0`` (m).
    """
    s, y, z = p0.smooth_polyline(RAIL_SAMPLE_STEP)
    if cant:
        c, sn = math.cos(cant), math.sin(cant)
        y, z = c * y - sn * z, sn * y + c * z
    return np.ascontiguousarray(y), np.ascontiguousarray(z), np.ascontiguousarray(s)


def prepare_rail(section: TrackSection, side: str) -> PreparedRail:
    """Upper envelope of the canted rail components of one side on a uniform ``u`` grid.

    Taken from each component's smooth representation (:func:`smooth_component`), so that the rail
    surface between the grid nodes carries no chord sag of the file's points (see
    :func:`prepare_wheel`).
    """
    comps = section.canted(side)
    raw = section.components(side)
    u_min = min(float(p.y.min()) for p in comps)
    u_max = max(float(p.y.max()) for p in comps)
    n = int(math.ceil((u_max - u_min) / RAIL_STEP)) + 1
    grid = u_min + RAIL_STEP * np.arange(n)
    z = np.full(n, np.nan)
    comp = np.full(n, -1, dtype=np.int64)
    s = np.zeros(n)
    alpha = np.zeros(n)
    kappa = np.zeros(n)
    cants = np.array([section.component_cant(p) for p in raw])
    for k, p0 in enumerate(raw):
        zk, sk = rail_envelope(*smooth_component(p0, float(cants[k])), grid)
        better = np.isfinite(zk) & (~np.isfinite(z) | (zk > z))
        if not np.any(better):
            continue
        ang = np.unwrap(p0.slope_angle()) + cants[k]
        kap = -p0.curvature()
        z[better] = zk[better]
        comp[better] = k
        s[better] = sk[better]
        alpha[better] = np.interp(sk[better], p0.s, ang)
        kappa[better] = np.interp(sk[better], p0.s, kap)
    return PreparedRail(u_min, RAIL_STEP, z, comp, alpha, kappa, s, section.offset(side), cants)


@dataclass(frozen=True, eq=False)
class Prepared:
    """Both sides of a wheelset on a section, ready for the kernels (index 0 left, 1 right)."""

    wheels: tuple
    rails: tuple
    r0_mean: float

    @cached_property
    def packed(self):
        """Arrays in the order the kernels take them."""
        return pack(self)


@lru_cache(maxsize=16)
def prepared_wheels(wheelset: WheelsetGeometry) -> tuple[PreparedWheel, PreparedWheel]:
    """Both wheels of ``wheelset`` prepared (:func:`prepare_wheel`), once per wheelset object: they do
    not depend on the section, and a wear update prepares every worn section with the same wheels. The
    arrays are read-only, since every section prepared with this wheelset shares them."""
    wl = prepare_wheel(wheelset.left, "left", wheelset.flange_back, wheelset.r0_left, wheelset.taping("left"))
    wr = prepare_wheel(wheelset.wheel, "right", wheelset.flange_back, wheelset.r0, wheelset.taping("right"))
    for w in (wl, wr):
        for v in vars(w).values():
            if isinstance(v, np.ndarray):
                v.setflags(write=False)
    return wl, wr


def prepare(wheelset: WheelsetGeometry, section: TrackSection) -> Prepared:
    """Prepare a wheelset on a section for the search kernels."""
    wl, wr = prepared_wheels(wheelset)
    rl = prepare_rail(section, "left")
    rr = prepare_rail(section, "right")
    return Prepared((wl, wr), (rl, rr), 0.5 * (wheelset.r0 + wheelset.r0_left))
