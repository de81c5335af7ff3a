"""Contact tables per rail component, with slots of consistent identity along ``x`` and ``y``.

The tables of :mod:`.tables` hold the local minima of the gap between a wheel and the *upper envelope*
of all rail components of a side, numbered per table node. Where one component takes over from another
(the switch rail from the stock rail, the point rail from the wing rail) the component that is left
lies below the envelope and its point is missing, and a slot may hold different points at neighbouring
nodes. An elastic multi-point contact model interpolating such tables sees forces jump.

Here every rail component is a potential contact of its own: at the rigid solution of the whole
section (roll and vertical position from :func:`.kernels.solve_shift`), the gap of the wheel to *each
component alone* is evaluated (the component's own upper envelope, whether or not it is the top of the
section), and its local minima are split by the position on the wheel into a tread/throat zone
(``u >= u_split``) and a flange-flank zone (``u < u_split``), keeping the lowest minimum of each zone.
A slot is ``2 * track + zone``, where a *track* is one physical rail followed along the route: the
components of neighbouring sections are matched by the lateral position of their crown (e.g. switch
rail -> closure rail, closure rail -> wing rail). The gap of a slot is therefore continuous in ``x`` and
``y`` wherever its rail exists (the minimum of a continuous function over a fixed set), and the load
passes from one rail to the other elastically, through the gaps.

Simplifications: the gap is vertical (as in :mod:`.kernels`); a zone keeps only its lowest local minimum
(a third point on the same rail and zone is dropped); the split ``u_split`` is fixed per wheel profile
(default: where the flange flank becomes steeper than 50 deg, about 35 mm from the taping line on LMA).
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import NamedTuple

import numba as nb
import numpy as np

from turnout_wear.contact.geometry import kernels as kn
from turnout_wear.contact.geometry.kernels import rail_envelope
from turnout_wear.contact.geometry.search import PROMINENCE, prepared, roll_height
from turnout_wear.contact.geometry.tables import _SLOT_FIELDS, DEFAULT_Y, StackedTables, turnout_section
from turnout_wear.contact.geometry.wheelset import (
    WHEEL_STEP,
    TrackSection,
    WheelsetGeometry,
    smooth_component,
)

#: Local minima up to this gap are reported per component (m): far enough for every point a dynamic
#: run can reach, so that points appear with a large gap (no force jump).
COMPONENT_MAX_GAP = 10.0e-3
#: Flank angle (rad) beyond which a wheel point belongs to the flange zone.
FLANGE_ZONE_ANGLE = math.radians(50.0)
#: Components of neighbouring sections whose crowns lie closer than this laterally (m) are one rail.
TRACK_MATCH = 0.020


#: :class:`~.tables.StackedTables` fields, with slots of consistent identity (see module doc).
#:
#: Slot ``2 t + z`` of a side is zone ``z`` (0 tread/throat, 1 flange flank) of rail track ``t``.
#: ``track_y (nx, 2, n_tracks)``: lateral crown position of each track's component from the track
#: centre (m, NaN where absent); ``y_centre (nx, ny, 2, K)``: the crown of the slot's component in the
#: side's profile frame (m), the centre about which that rail rolls. ``consistent_slots`` tells the
#: dynamics that a slot may be interpolated between table nodes.
ComponentStackedTables = NamedTuple(
    "ComponentStackedTables",
    [*((f, np.ndarray) for f in StackedTables._fields), ("track_y", np.ndarray), ("y_centre", np.ndarray),
     ("consistent_slots", bool)],
)
ComponentStackedTables.__new__.__defaults__ = (True,)


@dataclass(frozen=True, eq=False)
class ComponentTable:
    """Per-component contact table of one section (slots ``2 k + zone`` for section component ``k``).

    ``fields (ny, 2, 2 n_comp, N_FIELDS)``; ``crown (2, n_comp)`` lateral crown position of each
    component (side profile frame, canted, m; NaN for sides with fewer components).
    """

    y: np.ndarray
    roll: np.ndarray
    dz: np.ndarray
    fields: np.ndarray
    status: np.ndarray
    crown: np.ndarray
    labels: tuple | None = None
    centre: np.ndarray | None = None

    def field(self, name: str) -> np.ndarray:
        """A per-slot field, shape (ny, 2, 2 n_comp)."""
        return self.fields[..., _SLOT_FIELDS[name]]


def flange_split(wheel, angle: float = FLANGE_ZONE_ANGLE) -> float:
    """Wheel-profile coordinate (m) where the flange flank first gets steeper than ``angle``.

    Scanned from the taping line (``u = 0``) toward the flange (``u < 0``).
    """
    u = np.asarray(wheel.y, float)
    a = np.unwrap(np.asarray(wheel.slope_angle(), float))
    sel = np.nonzero(u < 0.0)[0]
    order = sel[np.argsort(-u[sel])]
    for i in order:
        if a[i] >= angle:
            return float(u[i])
    raise ValueError(f"wheel profile {wheel.name!r} has no flange flank steeper than {math.degrees(angle):.0f} deg")


def _component_rails(section: TrackSection, side: str, grid_u0: float, h: float, n: int):
    """Envelope arrays of every component of one side alone on the side's ``u`` grid, and the lateral
    crown position of each (distance of its highest point from the track centre, m)."""
    comps = section.canted(side)
    raw = section.components(side)
    grid = grid_u0 + h * np.arange(n)
    m = len(comps)
    z = np.full((m, n), -kn.BIG)
    comp = np.full((m, n), -1, dtype=np.int64)
    alpha = np.zeros((m, n))
    kappa = np.zeros((m, n))
    s = np.zeros((m, n))
    crown = np.zeros(m)
    centre = np.zeros(m)
    for k, (p, p0) in enumerate(zip(comps, raw)):
        zk, sk = rail_envelope(*smooth_component(p0, section.component_cant(p0)), grid)
        ok = np.isfinite(zk)
        ang = np.unwrap(p0.slope_angle()) + section.component_cant(p0)
        z[k, ok] = zk[ok]
        comp[k, ok] = k
        s[k, ok] = sk[ok]
        alpha[k, ok] = np.interp(sk[ok], p0.s, ang)
        kappa[k, ok] = np.interp(sk[ok], p0.s, -p0.curvature())
        centre[k] = float(p.y[int(np.argmax(p.z))])
        crown[k] = centre[k] + section.offset(side)
    return z, comp, alpha, kappa, s, crown, centre


#: Half-width of the stencil of the separation curvature (m of wheel arc length).
CURVATURE_STENCIL = 1.0e-3


@nb.njit(cache=True)
def _separation_curvature(u, g, yt, row):  # pragma: no cover - compiled
    """Replace the lateral curvature sum ``B`` of a point by that of the undeformed separation.

    ``B = g'' cos^3(alpha) / 2`` with ``g''`` the second difference of the vertical gap along the lateral
    track coordinate over +-:data:`CURVATURE_STENCIL` around the point (Hertz's ``B`` is half the
    curvature of the separation in the normal plane; Johnson 1985, Sec. 4.1). Unlike the sum of the two
    profile curvatures at the point, it stays meaningful where the point sits on a corner of a profile
    (the edge of a planed switch rail, a polyline vertex), where the profile curvature flips sign
    between neighbouring positions. Kept as is where the stencil leaves the rail.
    """
    n = u.shape[0]
    i = 0
    best = 1.0e9
    for k in range(n):
        d = abs(u[k] - row[kn.F_YW])
        if d < best:
            best = d
            i = k
    h = int(round(CURVATURE_STENCIL / WHEEL_STEP))
    if i - h < 0 or i + h >= n or h < 1:
        return
    gm = g[i - h]
    g0 = g[i]
    gp = g[i + h]
    if gm >= 0.5 * kn.BIG or gp >= 0.5 * kn.BIG or g0 >= 0.5 * kn.BIG:
        return
    ym = yt[i - h]
    y0 = yt[i]
    yp = yt[i + h]
    if abs(yp - y0) < 1e-9 or abs(y0 - ym) < 1e-9 or abs(yp - ym) < 1e-9:
        return
    g2 = 2.0 * ((gp - g0) / (yp - y0) - (g0 - gm) / (y0 - ym)) / (yp - ym)
    ca = math.cos(row[kn.F_ANGLE])
    row[kn.F_B] = 0.5 * g2 * ca * ca * ca


@nb.njit(cache=True)
def _side_components(s, sgn, y, r0, cpsi, spsi, th, dz, zc, cc, ac, kc, sc, usplit, max_gap, prominence,
                     out):  # pragma: no cover - compiled
    """Fill ``out[2 k + zone]`` with the lowest local minimum of the gap to component ``k`` per zone."""
    n = s[0].shape[0]
    g = np.empty(n)
    yt = np.empty(n)
    zt = np.empty(n)
    tmp = np.zeros((kn.K_SLOTS, kn.N_FIELDS))
    cth = math.cos(th)
    sth = math.sin(th)
    out[:, :] = 0.0
    for k in range(zc.shape[0]):
        sk = (s[0], s[1], s[2], s[3], s[4], s[5], s[6], s[7], s[8], zc[k], cc[k], ac[k], kc[k], sc[k], s[14],
              s[15])
        best = kn.side_gap(s[0], s[1], s[2], y, r0, cpsi, spsi, cth, sth, sgn, s[14], s[7], s[8], zc[k], g, yt,
                           zt)
        if best < 0:
            continue
        na, _ = kn.extract(sk, sgn, g, yt, zt, dz, max_gap, prominence, tmp)
        for m in range(na):
            _separation_curvature(s[3], g, yt, tmp[m])
            zone = 0 if tmp[m, kn.F_YW] >= usplit else 1
            slot = 2 * k + zone
            if out[slot, kn.F_ACTIVE] == 0.0 or tmp[m, kn.F_GAP] < out[slot, kn.F_GAP]:
                for f in range(kn.N_FIELDS):
                    out[slot, f] = tmp[m, f]


@nb.njit(cache=True)
def solve_component_table(sl, sr, r0, ys, psi, hroll, max_gap, prominence, zl, cl, al, kl, sl_, zr, cr, ar,
                          kr, sr_, usl, usr, kmax):  # pragma: no cover - compiled
    """Rigid solution of the whole section at every shift, then the per-component points of each side.

    Returns ``(out (ny, 2, kmax, N_FIELDS), roll, dz, status)``.
    """
    m = ys.shape[0]
    out = np.zeros((m, 2, kmax, kn.N_FIELDS))
    roll = np.zeros(m)
    dzs = np.zeros(m)
    status = np.zeros(m, dtype=np.int64)
    rig = np.zeros((2, kn.K_SLOTS, kn.N_FIELDS))
    cpsi = math.cos(psi)
    spsi = math.sin(psi)
    guess = 0.0
    for j in range(m):
        th, dz, nl, nr, st = kn.solve_shift(sl, sr, r0, ys[j], psi, guess, False, kn.BIG, prominence, hroll,
                                            rig)
        guess = th if (st & 1) == 0 else 0.0
        roll[j] = th
        dzs[j] = dz
        status[j] = st
        if nl == 0 and nr == 0:
            continue
        yy = ys[j] - hroll * math.sin(th)
        _side_components(sl, 1.0, yy, r0, cpsi, spsi, th, dz, zl, cl, al, kl, sl_, usl, max_gap, prominence,
                         out[j, 0, :2 * zl.shape[0]])
        _side_components(sr, -1.0, yy, r0, cpsi, spsi, th, dz, zr, cr, ar, kr, sr_, usr, max_gap, prominence,
                         out[j, 1, :2 * zr.shape[0]])
    return out, roll, dzs, status


def component_table(wheelset: WheelsetGeometry, section: TrackSection, y=None, psi: float = 0.0,
                    max_gap: float = COMPONENT_MAX_GAP, prominence: float = PROMINENCE,
                    shift_ref: str = "axle", u_split: tuple[float, float] | None = None,
                    labels: tuple | None = None) -> ComponentTable:
    """Per-component contact table of a wheelset on one section over lateral shifts ``y`` (m).

    Parameters
    ----------
    wheelset, section :
        As for :func:`~.tables.contact_table`.
    y : array_like, optional
        Lateral shifts (m), strictly increasing; default -15..15 mm at 0.1 mm.
    max_gap : float
        Local gap minima up to this (m) are reported.
    u_split : (float, float), optional
        Tread/flange zone split on the left and right wheel (profile coordinate, m); default
        :func:`flange_split` of each wheel.
    labels : (tuple, tuple), optional
        Component labels of the left and right side (for :func:`match_tracks`); default
        ``section.meta["labels"]`` if present.
    """
    ys = DEFAULT_Y if y is None else np.ascontiguousarray(np.asarray(y, float))
    if ys.ndim != 1 or ys.size < 2 or not np.all(np.isfinite(ys)) or np.any(np.diff(ys) <= 0):
        raise ValueError("y must be a finite, strictly increasing 1-d array of at least 2 shifts (m)")
    if np.max(np.abs(ys)) > 0.05:
        raise ValueError("y must stay within +-50 mm (values are in metres)")
    if not max_gap > 0:
        raise ValueError(f"max_gap must be > 0 (m), got {max_gap!r}")
    if u_split is None:
        u_split = (flange_split(wheelset.left), flange_split(wheelset.wheel))
    prep = prepared(wheelset, section)
    sl, sr, r0 = prep.packed
    per = []
    crowns = []
    centres = []
    for k, side in enumerate(("left", "right")):
        rail = prep.rails[k]
        z, comp, alpha, kappa, s, crown, centre = _component_rails(section, side, rail.u0, rail.h, rail.z.size)
        per.append((z, comp, alpha, kappa, s))
        crowns.append(crown)
        centres.append(centre)
    ncomp = max(len(c) for c in crowns)
    out, roll, dz, status = solve_component_table(
        sl, sr, r0, ys, float(psi), roll_height(shift_ref, r0), float(max_gap), float(prominence),
        *per[0], *per[1], float(u_split[0]), float(u_split[1]), 2 * ncomp)
    crown = np.full((2, ncomp), np.nan)
    centre = np.full((2, ncomp), np.nan)
    for k in range(2):
        crown[k, :crowns[k].size] = crowns[k]
        centre[k, :centres[k].size] = centres[k]
    if labels is None and "labels" in section.meta:
        labels = (tuple(section.meta["labels"]["left"]), tuple(section.meta["labels"]["right"]))
    return ComponentTable(ys.copy(), roll, dz, out, status, crown, labels, centre)


#: Which rail a component continues when its label appears (in order of preference), e.g. the switch
#: rail becomes the closure rail at the heel, the closure rail the wing rail at the frog throat.
CONTINUES = {
    "closure rail": ("switch rail", "stock rail"),
    "wing rail": ("closure rail", "rail"),
    "rail": ("point rail", "closure rail", "stock rail", "wing rail"),
}


def match_tracks(crowns: list[np.ndarray], labels: list[tuple] | None = None, tol: float = TRACK_MATCH
                 ) -> tuple[list[np.ndarray], int]:
    """Follow the rail components of one side along the sections (track identity).

    A component continues the track of the previous section's component with the same label, else
    the one it continues by :data:`CONTINUES`, else the one whose crown lies nearest within ``tol``;
    otherwise it starts a new track.

    Parameters
    ----------
    crowns : list of ndarray
        Per section (in ``x`` order) the lateral crown positions of its components (m; NaN = absent).
    labels : list of tuple of str, optional
        Per section the component labels ("switch rail", "stock rail", "closure rail", ...).
    tol : float
        Geometric matching distance (m).

    Returns
    -------
    tracks : list of ndarray of int
        Per section, the track number of each component (-1 where absent).
    n_tracks : int
        Number of tracks used. A track number freed by a rail that ends is not reused at the next
        section, so that no slot holds two different rails at neighbouring table nodes.
    """
    out = []
    prev: dict[int, tuple[float, str]] = {}
    blocked: set[int] = set()
    n_tracks = 0
    for i_sec, cr in enumerate(crowns):
        labs = list(labels[i_sec]) if labels is not None else [""] * cr.size
        labs += [""] * (cr.size - len(labs))
        ids = np.full(cr.size, -1, dtype=np.int64)
        used: set[int] = set()
        present = [i for i in range(cr.size) if np.isfinite(cr[i])]

        for i in present:  # same label
            for t, (_, lab) in prev.items():
                if labs[i] and lab == labs[i] and t not in used and ids[i] < 0:
                    ids[i] = t
                    used.add(t)
        for i in present:  # continuation of another rail
            if ids[i] >= 0:
                continue
            for src in CONTINUES.get(labs[i], ()):
                cand = [t for t, (_, lab) in prev.items() if lab == src and t not in used]
                if cand:
                    ids[i] = cand[0]
                    used.add(cand[0])
                    break
        pairs = sorted((abs(cr[i] - py), i, t) for i in present if ids[i] < 0 for t, (py, _) in prev.items()
                       if t not in used and abs(cr[i] - py) < tol)
        for _, i, t in pairs:  # nearest crown
            if ids[i] < 0 and t not in used:
                ids[i] = t
                used.add(t)
        taken = used | blocked
        for i in present:  # a new rail
            if ids[i] < 0:
                t = 0
                while t in taken:
                    t += 1
                ids[i] = t
                used.add(t)
                taken.add(t)
        n_tracks = max([n_tracks] + [int(t) + 1 for t in ids if t >= 0])
        blocked = set(prev) - used
        prev = {int(ids[i]): (float(cr[i]), labs[i]) for i in present}
        out.append(ids)
    return out, n_tracks


def stack_components(x, tables: list[ComponentTable]) -> ComponentStackedTables:
    """Stack per-section component tables into consistent slots (see :func:`match_tracks`)."""
    xs = np.asarray(x, float)
    if xs.ndim != 1 or xs.size != len(tables) or xs.size < 1 or np.any(np.diff(xs) <= 0):
        raise ValueError("x must be strictly increasing with one position per table (m)")
    ys = tables[0].y
    for t in tables:
        if t.y.shape != ys.shape or not np.allclose(t.y, ys):
            raise ValueError("all tables must share the same lateral shifts")
    tracks = []
    nt = 0
    for side in range(2):
        labs = [t.labels[side] if t.labels is not None else () for t in tables]
        ids, n = match_tracks([t.crown[side] for t in tables], labs if any(labs) else None)
        tracks.append(ids)
        nt = max(nt, n)
    K = 2 * nt
    nx, ny = xs.size, ys.size
    f = np.zeros((nx, ny, 2, K, kn.N_FIELDS))
    track_y = np.full((nx, 2, nt), np.nan)
    y_centre = np.zeros((nx, ny, 2, K))
    for i, t in enumerate(tables):
        for side in range(2):
            for k, tr in enumerate(tracks[side][i]):
                if tr < 0:
                    continue
                f[i, :, side, 2 * tr:2 * tr + 2] = t.fields[:, side, 2 * k:2 * k + 2]
                track_y[i, side, tr] = t.crown[side, k]
                if t.centre is not None:
                    y_centre[i, :, side, 2 * tr:2 * tr + 2] = t.centre[side, k]
    per = {name: np.ascontiguousarray(f[..., idx]) for name, idx in _SLOT_FIELDS.items()}
    return ComponentStackedTables(
        x=xs.copy(), y=ys.copy(), roll=np.stack([t.roll for t in tables]), dz=np.stack([t.dz for t in tables]),
        status=np.stack([t.status.astype(float) for t in tables]), track_y=track_y, y_centre=y_centre,
        consistent_slots=True,
        **per)


def component_turnout_tables(turnout, route: str, wheelset: WheelsetGeometry, x, y=None, **kw
                             ) -> ComponentStackedTables:
    """Component tables at section positions ``x`` (m) of a turnout route (sections from
    :func:`~.tables.turnout_section`)."""
    xs = np.asarray(x, float)
    tabs = [component_table(wheelset, turnout_section(turnout, float(xx), route), y, **kw) for xx in xs]
    return stack_components(xs, tabs)


# --------------------------------------------------------------------------- refinement along x
#: A table cell is refined when a slot's gap near contact changes by more than this between its ends (m).
REFINE_GAP_JUMP = 0.25e-3
#: Only gaps below this count for refinement (m): points further away carry no load.
REFINE_NEAR = 2.0e-3
#: Section spacing of refined cells (m).
REFINE_DX = 0.025


def _slots_by_label(t: ComponentTable, side: int) -> dict:
    labs = t.labels[side] if t.labels is not None else tuple(str(k) for k in range(t.crown.shape[1]))
    return {lab: k for k, lab in enumerate(labs) if np.isfinite(t.crown[side, k])}


def needs_refinement(a: ComponentTable, b: ComponentTable, jump: float = REFINE_GAP_JUMP,
                     near: float = REFINE_NEAR) -> bool:
    """Whether the geometry between two neighbouring sections changes too fast for linear interpolation.

    True when, at some lateral shift, a slot of a rail present in both sections has a gap below
    ``near`` at one end and changes by more than ``jump``, or a slot is active near contact at one end
    only (a rail taking over, e.g. the switch or point rail rising), or the rigid vertical position
    changes by more than ``jump``.
    """
    if np.nanmax(np.abs(a.dz - b.dz)) > jump:
        return True
    for side in range(2):
        la, lb = _slots_by_label(a, side), _slots_by_label(b, side)
        for lab in set(la) | set(lb):
            for zone in range(2):
                ga = gb = None
                if lab in la:
                    s = 2 * la[lab] + zone
                    ga = np.where(a.fields[:, side, s, kn.F_ACTIVE] > 0, a.fields[:, side, s, kn.F_GAP], np.inf)
                if lab in lb:
                    s = 2 * lb[lab] + zone
                    gb = np.where(b.fields[:, side, s, kn.F_ACTIVE] > 0, b.fields[:, side, s, kn.F_GAP], np.inf)
                if ga is None or gb is None:
                    g = ga if ga is not None else gb
                    if np.any(g < near):
                        return True
                    continue
                close = np.minimum(ga, gb) < near
                with np.errstate(invalid="ignore"):
                    d = np.abs(ga - gb)
                if np.any(close & ~(d <= jump)):
                    return True
    return False


def refined_positions(tables: dict, make, dx: float = REFINE_DX, jump: float = REFINE_GAP_JUMP,
                      map_fn=None) -> dict:
    """Add sections inside the cells that :func:`needs_refinement` flags (one pass).

    Parameters
    ----------
    tables : dict
        ``{x: ComponentTable}`` of the coarse sections.
    make : callable
        ``make(x) -> ComponentTable`` for a new position.
    dx : float
        Largest spacing inside a refined cell (m).
    map_fn : callable, optional
        ``map_fn(make, positions) -> list of tables`` in the order of ``positions`` (e.g. a parallel
        map); default: the built-in serial map.

    Returns
    -------
    dict
        The input tables plus the new ones.
    """
    xs = sorted(tables)
    out = dict(tables)
    new: list[float] = []
    for xa, xb in zip(xs[:-1], xs[1:]):
        if xb - xa <= 1.01 * dx or not needs_refinement(tables[xa], tables[xb], jump):
            continue
        n = int(math.ceil((xb - xa) / dx))
        new.extend(float(xx) for xx in np.linspace(xa, xb, n + 1)[1:-1])
    made = map_fn(make, new) if map_fn is not None else [make(x) for x in new]
    out.update(zip(new, made, strict=True))
    return out


def wear_corrected(new: ComponentTable, corr: list) -> ComponentTable:
    """A new-profile table with the gap and rigid-position changes of worn neighbours applied.

    ``corr`` is a list of ``(weight, worn ComponentTable, new ComponentTable)`` at neighbouring
    positions; for every rail (by label) and zone, ``sum(weight (gap_worn - gap_new))`` is added to the
    slot's gap, and likewise for the rigid ``dz`` and ``roll``. This interpolates the wear of the worn
    sections to a section between them at the level of the table (the contact position and angle stay
    those of the new profile: a simplification for sections that are not themselves worn).
    """
    f = new.fields.copy()
    dz = new.dz.copy()
    roll = new.roll.copy()
    for wgt, worn, ref in corr:
        if wgt == 0.0:
            continue
        dz += wgt * (worn.dz - ref.dz)
        roll += wgt * (worn.roll - ref.roll)
        for side in range(2):
            ln, lw, lr = _slots_by_label(new, side), _slots_by_label(worn, side), _slots_by_label(ref, side)
            for lab, k in ln.items():
                if lab not in lw or lab not in lr:
                    continue
                for zone in range(2):
                    s, sw, sr = 2 * k + zone, 2 * lw[lab] + zone, 2 * lr[lab] + zone
                    both = (worn.fields[:, side, sw, kn.F_ACTIVE] > 0) & (ref.fields[:, side, sr, kn.F_ACTIVE] > 0)
                    d = np.where(both, worn.fields[:, side, sw, kn.F_GAP] - ref.fields[:, side, sr, kn.F_GAP], 0.0)
                    f[:, side, s, kn.F_GAP] = np.maximum(f[:, side, s, kn.F_GAP] + wgt * d, 0.0)
    return ComponentTable(new.y, roll, dz, f, new.status, new.crown, new.labels, new.centre)


def component_route_tables(turnout, route: str, wheelset: WheelsetGeometry, x, y=None,
                           refine_dx: float = REFINE_DX, map_fn=None, **kw) -> ComponentStackedTables:
    """Component tables along a turnout route at positions ``x`` (m), refined where the geometry
    changes fast (switch and frog transfer zones, see :func:`refined_positions`). ``map_fn(make,
    positions)`` may compute the tables of a list of positions (e.g. in parallel), in order."""
    def make(xx):
        return component_table(wheelset, turnout_section(turnout, float(xx), route), y, **kw)

    xs = [float(xx) for xx in np.asarray(x, float)]
    tabs = dict(zip(xs, map_fn(make, xs) if map_fn is not None else [make(xx) for xx in xs], strict=True))
    if refine_dx > 0:
        tabs = refined_positions(tabs, make, refine_dx, map_fn=map_fn)
    order = sorted(tabs)
    return stack_components(np.asarray(order), [tabs[xx] for xx in order])
