"""Contact tables: the rigid contact solution tabulated over the lateral shift, per section along a route.

A :class:`ContactTable` holds, for one wheelset on one track section, the solution of
:func:`~turnout_wear.contact.geometry.search.contact_points` at each lateral shift (roll solved so that
both wheels touch). :class:`TurnoutContactTables` holds one table per section position ``x`` along a
turnout route. Both stack into :class:`StackedTables`, plain numpy arrays for compiled code, read with
:func:`interp_stacked` (bilinear in ``x`` and ``y``). Turnout tables are cached on disk, keyed by a hash
of the content of every input (profiles, distances, positions, options, code version).
"""

from __future__ import annotations

import hashlib
import os
from dataclasses import dataclass
from pathlib import Path
from typing import NamedTuple

import numpy as np

from turnout_wear.contact.geometry import kernels as kn
from turnout_wear.contact.geometry.search import MAX_GAP, PROMINENCE, STATUS_TEXT, prepared, roll_height
from turnout_wear.contact.geometry.wheelset import TrackSection, WheelsetGeometry, gauge_point

#: Bump when the table content or layout changes, so stale caches are not reused.
TABLE_VERSION = "geometry-tables-2"  # 2: profiles sampled on their splines (smooth gap functions)
#: Default lateral shifts of a table: -15 to +15 mm in 0.1 mm steps (m).
DEFAULT_Y = np.round(np.linspace(-15.0, 15.0, 301), 10) * 1e-3
#: Environment variable naming the cache directory.
CACHE_ENV = "TURNOUT_WEAR_CACHE"

_SLOT_FIELDS = {
    "active": kn.F_ACTIVE, "y_wheel": kn.F_YW, "y_rail": kn.F_YR, "z_rail": kn.F_ZR, "angle": kn.F_ANGLE,
    "rolling_radius": kn.F_RR, "gap": kn.F_GAP, "A": kn.F_A, "B": kn.F_B, "rail_index": kn.F_RAIL,
}


class StackedTables(NamedTuple):
    """Contact tables as plain arrays (numba friendly). Side 0 = left, 1 = right; K = 3 slots.

    ``x (nx,)`` section positions (m; a single 0 for one section), ``y (ny,)`` lateral shifts (m),
    ``roll, dz (nx, ny)`` rigid solution, and per slot ``(nx, ny, 2, K)``: ``active`` (0/1), ``y_wheel``,
    ``y_rail``, ``z_rail`` (m, the components' own profile frames), ``angle`` (rad, conventions sign),
    ``rolling_radius`` (m), ``gap`` (m, 0 for the points in contact), ``A``, ``B`` (Hertz curvature sums,
    1/m), ``rail_index`` (component index as float). ``status (nx, ny)``: 0 ok, 1 contact lost,
    2 flange climb, 3 both. Slots of a wheel are ordered from its field side to its flange.
    """

    x: np.ndarray
    y: np.ndarray
    roll: np.ndarray
    dz: np.ndarray
    active: np.ndarray
    y_wheel: np.ndarray
    y_rail: np.ndarray
    z_rail: np.ndarray
    angle: np.ndarray
    rolling_radius: np.ndarray
    gap: np.ndarray
    A: np.ndarray
    B: np.ndarray
    rail_index: np.ndarray
    status: np.ndarray


@dataclass(frozen=True, eq=False)
class ContactTable:
    """Rigid contact solution over lateral shifts for one wheelset on one section.

    Attributes
    ----------
    y : ndarray (ny,)
        Lateral shifts (m).
    roll, dz : ndarray (ny,)
        Roll angle (rad) and vertical position (m) of the wheelset.
    fields : ndarray (ny, 2, K, N_FIELDS)
        Raw per-slot output of the kernel (see :mod:`.kernels` field indices).
    n_points : ndarray (ny, 2)
        Number of contact points of the left and right wheel.
    status : ndarray (ny,)
        0 ok, 1 contact lost, 2 flange climb, 3 both.
    """

    y: np.ndarray
    roll: np.ndarray
    dz: np.ndarray
    fields: np.ndarray
    n_points: np.ndarray
    status: np.ndarray

    def field(self, name: str) -> np.ndarray:
        """A per-slot field, shape (ny, 2, K)."""
        return self.fields[..., _SLOT_FIELDS[name]]

    def _main(self, name: str) -> np.ndarray:
        """Field of the closest point of each wheel (smallest gap), shape (ny, 2)."""
        gap = np.where(self.field("active") > 0, self.field("gap"), np.inf)
        k = np.argmin(gap, axis=2)
        vals = np.take_along_axis(self.field(name), k[..., None], axis=2)[..., 0]
        return np.where(np.isfinite(np.min(gap, axis=2)), vals, np.nan)

    @property
    def delta_r(self) -> np.ndarray:
        """Rolling radius difference ``r_left - r_right`` of the closest points (m); NaN where lost."""
        rr = self._main("rolling_radius")
        return rr[:, 0] - rr[:, 1]

    @property
    def angle(self) -> np.ndarray:
        """Contact angle of the closest point of each wheel (rad), shape (ny, 2)."""
        return self._main("angle")

    @property
    def y_wheel(self) -> np.ndarray:
        """Wheel-profile position of the closest point (m), shape (ny, 2)."""
        return self._main("y_wheel")

    @property
    def y_rail(self) -> np.ndarray:
        """Rail-profile position of the closest point (m), shape (ny, 2)."""
        return self._main("y_rail")

    def messages(self) -> list[str]:
        """One line per shift range with a problem (contact loss, flange climb)."""
        out = []
        for st in (1, 2, 3):
            sel = self.status == st
            if np.any(sel):
                ys = self.y[sel] * 1e3
                out.append(f"{STATUS_TEXT[st]} at {sel.sum()} shift(s), y = {ys.min():.1f} .. {ys.max():.1f} mm")
        return out

    def stack(self, x: float = 0.0) -> StackedTables:
        """As :class:`StackedTables` with ``nx = 1``."""
        return _stack(np.array([float(x)]), [self])


def contact_table(wheelset: WheelsetGeometry, section: TrackSection, y=None, psi: float = 0.0,
                  max_gap: float = MAX_GAP, prominence: float = PROMINENCE,
                  shift_ref: str = "axle") -> ContactTable:
    """Tabulate the rigid contact over lateral shifts ``y`` (m; default -15..15 mm, 0.1 mm).

    The roll is solved at every shift so that both wheels touch (see :mod:`.kernels`).
    """
    ys = DEFAULT_Y if y is None else np.ascontiguousarray(np.asarray(y, float))
    if ys.ndim != 1 or ys.size < 2 or not np.all(np.isfinite(ys)) or np.any(np.diff(ys) <= 0):
        raise ValueError("y must be a finite, strictly increasing 1-d array of at least 2 shifts (m)")
    if np.max(np.abs(ys)) > 0.05:
        raise ValueError("y must stay within +-50 mm (values are in metres)")
    prep = prepared(wheelset, section)
    sl, sr, r0 = prep.packed
    out, roll, dz, npts, status = kn.solve_table(sl, sr, r0, ys, float(psi), float(max_gap),
                                                 float(prominence), roll_height(shift_ref, r0))
    return ContactTable(ys.copy(), roll, dz, out, npts, status)


def _stack(x: np.ndarray, tables: list[ContactTable]) -> StackedTables:
    ys = tables[0].y
    for t in tables:
        if t.y.shape != ys.shape or not np.allclose(t.y, ys):
            raise ValueError("all tables must share the same lateral shifts")
    f = np.stack([t.fields for t in tables])  # (nx, ny, 2, K, NF)
    per = {name: np.ascontiguousarray(f[..., idx]) for name, idx in _SLOT_FIELDS.items()}
    return StackedTables(
        x=np.asarray(x, float), y=ys.copy(),
        roll=np.stack([t.roll for t in tables]), dz=np.stack([t.dz for t in tables]),
        status=np.stack([t.status.astype(float) for t in tables]), **per,
    )


# --------------------------------------------------------------------------- turnout tables
@dataclass(frozen=True, eq=False)
class TurnoutContactTables:
    """One contact table per section position ``x`` along a turnout route."""

    x: np.ndarray
    route: str
    tables: tuple
    stacked: StackedTables

    def stack(self) -> StackedTables:
        """All tables as :class:`StackedTables` (nx sections)."""
        return self.stacked

    def at(self, x: float, y: float) -> dict:
        """Bilinear interpolation of every slot field at ``(x, y)`` (m); arrays of shape (2, K)."""
        st = self.stacked
        out = {}
        for name in _SLOT_FIELDS:
            arr = getattr(st, name)
            nx, ny = arr.shape[:2]
            out[name] = kn.interp_stacked(st.x, st.y, arr.reshape(nx, ny, -1), float(x), float(y)).reshape(2, -1)
        for name in ("roll", "dz"):
            arr = getattr(st, name)
            out[name] = float(kn.interp_stacked(st.x, st.y, arr[..., None], float(x), float(y))[0])
        return out


def cache_dir() -> Path:
    """Directory of the on-disk table cache: ``$TURNOUT_WEAR_CACHE`` or ``~/.cache/turnout-wear``."""
    env = os.environ.get(CACHE_ENV)
    if env:
        return Path(env).expanduser()
    base = os.environ.get("XDG_CACHE_HOME") or str(Path.home() / ".cache")
    return Path(base) / "turnout-wear"


def turnout_section(turnout, x: float, route: str, gauge: float | None = None,
                    cant: float | None = None) -> TrackSection:
    """The :class:`TrackSection` of a turnout at ``x`` on ``route``.

    Both sides are placed like the plain reference rail of the turnout's sections (the side offset of
    plain track), so that machined switch/point rails keep their design position relative to it.
    """
    lay = getattr(turnout, "layout", None)
    g = float(gauge if gauge is not None else getattr(lay, "gauge", 1.435))
    c = float(cant if cant is not None else getattr(lay, "cant", 0.0))
    secs = {s: turnout.section(x, route, s) for s in ("left", "right")}
    offs = {}
    for s, sec in secs.items():
        ref = sec.reference if sec.reference is not None else sec.components[-1]
        ref_c = ref.rotate(c) if (c and not ref.meta.get("inclined", False)) else ref
        offs[s] = g / 2.0 - gauge_point(ref_c)
    return TrackSection(tuple(secs["right"].components), tuple(secs["left"].components), gauge=g, cant=c,
                        offset_right=offs["right"], offset_left=offs["left"],
                        meta={"x": float(x), "route": route,
                              "labels": {s: tuple(v.labels) for s, v in secs.items()}})


def turnout_tables(turnout, route: str, wheelset: WheelsetGeometry, x=None, y=None, psi: float = 0.0,
                   max_gap: float = MAX_GAP, prominence: float = PROMINENCE, shift_ref: str = "axle",
                   use_cache: bool = True, cache: Path | None = None) -> TurnoutContactTables:
    """Contact tables of a wheelset at every section position ``x`` of a turnout route.

    Parameters
    ----------
    turnout : turnout_wear.turnout.Turnout
        Anything with ``section(x, route, side)`` returning rail sections (``components``,
        ``reference``) and optionally ``section_positions(route)`` and ``layout.gauge/cant``.
    route : str
        "straight" or "diverging".
    wheelset : WheelsetGeometry
    x : array_like or None
        Section positions (m); default ``turnout.section_positions(route)``.
    y : array_like or None
        Lateral shifts (m); default -15..15 mm at 0.1 mm.
    use_cache, cache :
        Read/write the on-disk cache (default directory :func:`cache_dir`).
    """
    if x is None:
        if not hasattr(turnout, "section_positions"):
            raise ValueError("x must be given for a turnout without section_positions()")
        x = turnout.section_positions(route)
    xs = np.asarray(x, float)
    if xs.ndim != 1 or xs.size < 1 or not np.all(np.isfinite(xs)) or np.any(np.diff(xs) <= 0):
        raise ValueError("x must be a finite, strictly increasing 1-d array (m)")
    ys = DEFAULT_Y if y is None else np.asarray(y, float)
    sections = [turnout_section(turnout, float(xx), route) for xx in xs]
    h = hashlib.sha256()
    h.update(TABLE_VERSION.encode())
    h.update(wheelset.content_hash().encode())
    for s in sections:
        h.update(s.content_hash().encode())
    h.update(xs.tobytes() + ys.tobytes() + np.array([psi, max_gap, prominence]).tobytes() + shift_ref.encode())
    key = h.hexdigest()[:32]
    path = Path(cache or cache_dir()) / "contact-tables" / f"{key}.npz"
    if use_cache and path.is_file():
        try:
            with np.load(path) as d:
                stacked = StackedTables(**{k: d[k] for k in StackedTables._fields})
            return TurnoutContactTables(xs, route, (), stacked)
        except (OSError, KeyError, ValueError):
            pass  # unreadable cache entry: recompute and overwrite
    tables = tuple(contact_table(wheelset, s, ys, psi, max_gap, prominence, shift_ref) for s in sections)
    stacked = _stack(xs, list(tables))
    if use_cache:
        path.parent.mkdir(parents=True, exist_ok=True)
        tmp = path.with_suffix(".tmp.npz")
        np.savez(tmp, **stacked._asdict())
        os.replace(tmp, path)
    return TurnoutContactTables(xs, route, tables, stacked)
