"""Rigid multi-point wheel-rail contact search for one wheelset position.

:func:`contact_points` returns every contact point (gap at a local minimum within ``max_gap``) of both
wheels, as :class:`~turnout_wear.contact.patch.ContactPoint` with the undeformed gap function across the
potential patch for semi-Hertz models. The method is described in :mod:`.kernels`.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from functools import lru_cache

import numpy as np

from turnout_wear.contact.geometry import kernels as kn
from turnout_wear.contact.geometry.wheelset import Prepared, TrackSection, WheelsetGeometry, prepare
from turnout_wear.contact.patch import ContactPoint

#: Default separation threshold: local gap minima up to this gap are reported (m).
MAX_GAP = 0.5e-3
#: Two minima count as separate contact points only if the gap rises by this much between them (m).
PROMINENCE = 5.0e-6
#: Half-width of the gap function across the potential patch (m) and its step. 20 mm: a near-conformal
#: tread patch reaches 14 mm across (S1002 on UIC60 at 0.5 mm shift; docs/decisions/semi-hertz-smooth-gap.md).
PATCH_HALF_WIDTH = 20.0e-3
PATCH_STEP = 0.1e-3
SIDES = ("left", "right")
STATUS_TEXT = {
    0: "",
    1: "contact lost: a wheel has no rail below it or the wheelset cannot rest on both rails",
    2: "flange climb: a contact point lies beyond the steepest point of the flange flank (derailment risk)",
    3: "contact lost and flange climb",
}


@dataclass(frozen=True)
class WheelsetContact:
    """Result of the rigid contact search at one wheelset position.

    Attributes
    ----------
    y, psi : float
        Lateral shift (m, positive to the left) and yaw (rad) of the wheelset.
    roll : float
        Roll angle (rad, positive left wheel up), solved or given.
    dz : float
        Vertical position of the axle centre relative to ``r0`` above the rail-top datum (m).
    points : list of ContactPoint
        All contact points, left wheel first, each wheel's from its field side to its flange.
    lost, flange_climb : bool
        Flags; ``message`` says what happened.
    """

    y: float
    psi: float
    roll: float
    dz: float
    points: list = field(default_factory=list)
    lost: bool = False
    flange_climb: bool = False
    message: str = ""

    def side(self, side: str) -> list:
        """Contact points of one wheel."""
        return [p for p in self.points if p.side == side]

    @property
    def delta_r(self) -> float:
        """Rolling radius difference ``r_left - r_right`` of the closest contact points (m)."""
        rr = []
        for s in SIDES:
            pts = self.side(s)
            if not pts:
                return math.nan
            rr.append(min(pts, key=lambda p: p.gap).rolling_radius)
        return rr[0] - rr[1]


@lru_cache(maxsize=64)
def prepared(wheelset: WheelsetGeometry, section: TrackSection) -> Prepared:
    """Kernel arrays for a wheelset on a section (cached per object pair)."""
    return prepare(wheelset, section)


@lru_cache(maxsize=64)
def _rail_nodes(wheelset: WheelsetGeometry, section: TrackSection) -> tuple:
    """Rail envelope nodes of both sides (:func:`.kernels.rail_nodes`), cached per object pair."""
    sl, sr, _ = prepared(wheelset, section).packed
    return kn.rail_nodes(sl), kn.rail_nodes(sr)


def _check_args(y: float, psi: float, roll) -> None:
    if not np.isfinite(y) or abs(y) > 0.05:
        raise ValueError(f"y must be a finite lateral shift below 50 mm (in m), got {y!r}")
    if not np.isfinite(psi) or abs(psi) > 0.1:
        raise ValueError(f"psi must be a finite yaw angle below 0.1 rad, got {psi!r}")
    if roll is not None and (not np.isfinite(roll) or abs(roll) > 0.1):
        raise ValueError(f"roll must be a finite angle below 0.1 rad, got {roll!r}")


def contact_points(wheelset: WheelsetGeometry, section: TrackSection, y: float, psi: float = 0.0,
                   roll: float | None = None, max_gap: float = MAX_GAP, prominence: float = PROMINENCE,
                   gap_function: bool = True, shift_ref: str = "axle") -> WheelsetContact:
    """Find all wheel-rail contact points of a rigid wheelset on rigid rails.

    Parameters
    ----------
    wheelset : WheelsetGeometry
    section : TrackSection
    y : float
        Lateral shift of the wheelset (m), positive to the left (track frame).
    psi : float
        Yaw angle (rad), positive nose to the left.
    roll : float or None
        Roll angle (rad); ``None`` solves it so that both wheels touch the rails.
    max_gap : float
        Separation threshold (m): local gap minima up to this are reported as (near) contact points.
    prominence : float
        Minimum rise of the gap between two minima for them to count as separate points (m).
    gap_function : bool
        Also compute the undeformed gap function across each potential patch (``gap_y``, ``gap_h``,
        ``roll_radius_y``).
    shift_ref : {"axle", "rail"}
        Which point of the wheelset ``y`` displaces: the axle centre (default, as in multibody codes and
        the Manchester benchmark) or the point at rail level below it (the wheelset then rolls about
        that point, so the roll does not add ``r0 * roll`` to the lateral shift of the contact points).

    Returns
    -------
    WheelsetContact
    """
    _check_args(y, psi, roll)
    prep = prepared(wheelset, section)
    sl, sr, r0 = prep.packed
    hroll = roll_height(shift_ref, r0)
    args = (sl, sr, r0, float(y), float(psi), 0.0 if roll is None else float(roll), roll is not None,
            float(max_gap), float(prominence), hroll, np.zeros((2, kn.K_SLOTS, kn.N_FIELDS)))
    if gap_function:
        th, dz, status, counts, gaps = _solve_with_gap_functions(args, _rail_nodes(wheelset, section))
    else:
        th, dz, nl, nr, status = kn.solve_shift(*args)
        counts, gaps = (int(nl), int(nr)), None
    out = args[-1]
    points = []
    for k, side in enumerate(SIDES):
        for m in range(counts[k]):
            points.append(_make_point(side, out[k, m], gaps[k][m] if gaps is not None else None))
    return WheelsetContact(float(y), float(psi), float(th), float(dz), points,
                           lost=bool(status & 1), flange_climb=bool(status & 2), message=STATUS_TEXT[status])


def roll_height(shift_ref: str, r0: float) -> float:
    """Height below the axle of the point whose lateral displacement is ``y`` (m)."""
    if shift_ref == "axle":
        return 0.0
    if shift_ref == "rail":
        return float(r0)
    raise ValueError(f"shift_ref must be 'axle' or 'rail', got {shift_ref!r}")


def _make_point(side: str, f: np.ndarray, gap) -> ContactPoint:
    v = f.tolist()
    gy, gh, rry = gap if gap is not None else (np.zeros(0), np.zeros(0), np.zeros(0))
    return ContactPoint(
        side=side, rail_index=int(v[kn.F_RAIL]), y_wheel=v[kn.F_YW], z_wheel=v[kn.F_ZW],
        y_rail=v[kn.F_YR], z_rail=v[kn.F_ZR], s_rail=v[kn.F_S],
        angle=v[kn.F_ANGLE], rolling_radius=v[kn.F_RR], gap=v[kn.F_GAP],
        curv_wheel_lat=v[kn.F_KW], curv_rail_lat=v[kn.F_KR],
        curv_wheel_roll=v[kn.F_KROLLW], curv_rail_roll=0.0,
        gap_y=gy, gap_h=gh, roll_radius_y=rry,
    )


@lru_cache(maxsize=1)
def patch_grid() -> tuple[np.ndarray, int]:
    """Tangent coordinates of the gap function (m, uniform, read-only) and the index of the one nearest 0."""
    t = np.arange(-PATCH_HALF_WIDTH, PATCH_HALF_WIDTH + 0.5 * PATCH_STEP, PATCH_STEP)
    t.flags.writeable = False
    return t, int(np.argmin(np.abs(t)))


def _solve_with_gap_functions(args, rails):
    """:func:`.kernels.solve_shift` and the undeformed gap functions of all points in one compiled call.

    Both profiles are expressed in the local frame of the contact point (``t`` along the common tangent
    toward the field side, ``n`` along the normal toward the wheel); the gap is ``n_wheel(t) - n_rail(t)``
    on a uniform ``t`` grid (:func:`patch_grid`), cut on each side at the ridge into a neighbouring basin
    (a descent of more than the search's ``prominence``) so that the function stays in this point's
    basin (a neighbouring contact point has its own) while micrometre bumps of a worn profile do not
    truncate it. This is the gap
    definition of the semi-Hertzian methods (Kik & Piotrowski 1996; Ayasse & Chollet 2005).

    Returns
    -------
    theta, dz, status, counts, gaps
        As :func:`.kernels.solve_shift` (which fills the point array ``args[-1]``), the numbers of points
        per side as ints, and ``gaps[side][slot] = (gap_y, gap_h, roll_radius_y)`` (1-D arrays, m; empty where the point's own
        position is outside the monotone part of a profile).
    """
    t, i0 = patch_grid()
    shape = (2, kn.K_SLOTS, t.size)
    H = np.empty(shape)
    RR = np.empty(shape)
    lohi = np.zeros((2, kn.K_SLOTS, 2), dtype=np.int64)
    th, dz, nl, nr, status = kn.solve_shift_gap(*args, t, i0, H, RR, lohi, rails[0], rails[1])
    counts = (int(nl), int(nr))
    gaps = []
    for k in range(2):
        side = []
        for m in range(counts[k]):
            lo, hi = lohi[k, m].tolist()
            if hi < lo:
                side.append((np.zeros(0), np.zeros(0), np.zeros(0)))
            else:
                # copies: a point must not share (and keep alive) the whole output buffers
                side.append((t[lo:hi + 1].copy(), H[k, m, lo:hi + 1].copy(), RR[k, m, lo:hi + 1].copy()))
        gaps.append(side)
    return th, dz, status, counts, gaps
