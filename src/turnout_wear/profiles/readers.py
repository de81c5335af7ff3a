"""Readers of wheel and rail profile files: plain text/CSV, SIMPACK, MiniProf, CONTACT slices.

Every reader returns :class:`~turnout_wear.profiles.model.Profile` objects in the frame of
:mod:`turnout_wear.conventions` (metres, ``y`` toward the field side, ``z`` up, points from the gauge
/ flange side to the field side). Every failure raises
:class:`~turnout_wear.errors.ProfileFormatError` (naming the file and, where it applies, the 1-based
line) or :class:`~turnout_wear.errors.UnitError`.

Orientation of the formats
--------------------------
* SIMPACK ``.prr`` / ``.prw``: profile frame with ``z`` **downward** (SIMPACK and CONTACT), ``y`` toward
  the field side for the right rail / the flange at ``y < 0`` for the wheel once the file's own
  ``mirror.y`` option is applied. The file's options are applied in SIMPACK's order (point distance,
  shift, rotate, y bounds, z clipping, mirror y, mirror z, inversion, unit factor
  ``units.len.f = l[user] / l[m]``), as CONTACT's ``read_simpack.m`` does; then ``z -> -z``.
* MiniProf ``.ban`` / ``.whl`` and plain text: the vertical direction is not fixed by the format, so
  it is detected (rail: the crown, highest point, lies inside the profile, not at an end; wheel: the
  flange tip, lowest point, lies inside and the side faces rise at the ends) - the heuristic of
  CONTACT's ``read_profile.m``. A wheel whose flange comes out at ``y > 0`` is mirrored.
* Files written by :func:`turnout_wear.profiles.writers.write_profile` (``# frame: turnout-wear``)
  are taken as they are.

Origins are not moved: a MiniProf wheel measured from its flange back keeps that origin (see
:func:`align_wheel`); ``meta["orientation"]`` records what was done.
"""

from __future__ import annotations

import json
import math
import re
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

from turnout_wear.errors import ProfileFormatError, UnitError
from turnout_wear.profiles.model import MAX_EXTENT, MIN_EXTENT, Profile

SIMPACK_EXT = {".prr": "rail", ".prw": "wheel"}
MINIPROF_EXT = {".ban": "rail", ".whl": "wheel"}
SLICES_EXT = {".slcs": "rail", ".slcw": "wheel"}
TEXT_EXT = {".txt", ".csv", ".dat", ".prf", ".tsv"}
#: Units accepted for text files: name -> millimetres per file unit.
UNITS = {"mm": 1.0, "m": 1000.0, "um": 1e-3}
#: Largest file accepted (bytes): profiles are small, a huge file is not one.
MAX_FILE_BYTES = 50_000_000
#: Smallest lateral width of a profile read from a file (mm): the narrowest real profile pieces
#: (EN 15302 Annex E benchmark strips) are 6.5 mm wide; a file narrower than this is not a surface.
MIN_WIDTH_MM = 2.0

_NUM = re.compile(r"^[+-]?(\d+\.?\d*|\.\d+)([eEdD][+-]?\d+)?$|^[+-]?(nan|inf|infinity)$", re.I)


# ======================================================================================== helpers
def _read_text(path: Path) -> str:
    try:
        size = path.stat().st_size
    except FileNotFoundError:
        raise ProfileFormatError("file not found", path) from None
    if path.is_dir():
        raise ProfileFormatError("is a directory, not a profile file", path)
    if size > MAX_FILE_BYTES:
        raise ProfileFormatError(f"file too large for a profile ({size} bytes)", path)
    raw = path.read_bytes()
    return decode_text(raw, path)


def decode_text(raw: bytes, path=None) -> str:
    """Text of a file: UTF-8 (a leading byte-order mark dropped) or UTF-16 with its byte-order mark;
    other bytes are replaced (numbers are ASCII). NUL bytes without a UTF-16 mark mean a binary file.

    Raises
    ------
    ProfileFormatError
        For a binary file.
    """
    if raw[:2] in (b"\xff\xfe", b"\xfe\xff"):
        return raw.decode("utf-16", errors="replace")
    if raw[:3] == b"\xef\xbb\xbf":
        raw = raw[3:]
    if b"\x00" in raw[:4096]:
        raise ProfileFormatError("binary file, not a text profile", path)
    return raw.decode("utf-8", errors="replace")


def _to_float(tok: str, path, line: int) -> float:
    if not _NUM.match(tok):
        raise ProfileFormatError(f"not a number: {tok!r}", path, line)
    v = float(tok.replace("d", "e").replace("D", "e"))
    if not math.isfinite(v):
        raise ProfileFormatError(f"non-finite value {tok!r}", path, line)
    return v


def _check_unit_scale(y_mm: np.ndarray, z_mm: np.ndarray, path, unit_given: bool) -> None:
    """Raise :class:`UnitError` when millimetre data are implausibly small or large."""
    with np.errstate(over="ignore", invalid="ignore"):  # 1e300-sized values: an infinite extent, refused
        extent_m = max(float(np.ptp(y_mm)), float(np.ptp(z_mm))) * 1e-3
    if MIN_EXTENT <= extent_m <= MAX_EXTENT:
        return
    if MIN_EXTENT <= extent_m * 1e3 <= MAX_EXTENT:
        hint = "the values look like metres: give the unit (unit='m', CLI --unit m)"
    elif MIN_EXTENT <= extent_m * 1e-3 <= MAX_EXTENT:
        hint = "the values look like micrometres (unit='um')"
    else:
        hint = "check the unit of the coordinates"
    what = "with the unit given" if unit_given else "read as millimetres"
    raise UnitError(f"profile is {extent_m * 1e3:g} mm across {what}; expected 5 to 500 mm", path, hint)


def _unit_factor(unit: str | None, y, z, path) -> float:
    """Millimetres per file unit; ``"auto"`` picks metres when the data are below 1 unit across."""
    if unit is None:
        return 1.0
    if unit == "auto":
        with np.errstate(over="ignore", invalid="ignore"):
            extent = max(float(np.ptp(y)), float(np.ptp(z))) if len(y) else 0.0
        return 1000.0 if 0 < extent < 1.0 else 1.0
    if unit not in UNITS:
        raise ProfileFormatError(f"unit must be one of {sorted(UNITS)} or 'auto', got {unit!r}", path)
    return UNITS[unit]


def _orient_z_up(y: np.ndarray, z: np.ndarray, kind: str) -> bool:
    """Whether ``z`` must be flipped for the profile to have ``z`` up (CONTACT's heuristic).

    Rail: the highest point (crown) lies inside the profile, not within 10 % of either end.
    Wheel: the side faces rise at the ends, so the lowest point (flange tip) is inside; when neither
    extreme is at an end, the profile's middle point is compared with the mid height.
    """
    n = z.size
    i_max, i_min = int(np.argmax(z)), int(np.argmin(z))

    def at_end(i, frac):
        return i < frac * n or i > (1.0 - frac) * n - 1

    if kind == "rail":
        return at_end(i_max, 0.1) and not at_end(i_min, 0.1)
    if at_end(i_max, 0.05):
        return False
    if at_end(i_min, 0.05):
        return True
    i_m = (i_min + i_max) // 2
    return bool(z[i_m] < 0.5 * (z[i_min] + z[i_max]))


def _finish(
    y_mm,
    z_mm,
    kind: str,
    path,
    *,
    name: str,
    source: str,
    meta: dict,
    frame: str,
    unit_given: bool = False,
    mirror_y: bool | None = None,
    lines: list[int] | None = None,
) -> Profile:
    """Convert file data (mm) to a :class:`Profile` in the conventions frame.

    ``frame``: ``"z_down"`` (SIMPACK/CONTACT: flip z), ``"z_up"`` (ours, as is) or ``"auto"``
    (detect the vertical direction, and mirror a wheel whose flange is at ``y > 0``).
    ``mirror_y``: True / False forces / forbids ``y -> -y`` (None: automatic for wheels in ``"auto"``).
    ``lines``: the file line of every point (so an error at a point names its line), if known.

    Besides the :class:`Profile` checks, the shape must fit the kind (:func:`check_kind_geometry`): a
    rail's running surface faces up and has no wheel flange, a wheel is no rail crown.
    """
    y = np.asarray(y_mm, float)
    z = np.asarray(z_mm, float)
    if y.size < 4:
        raise ProfileFormatError(f"{y.size} points, a profile needs at least 4", path)
    if lines is not None and len(lines) != y.size:
        lines = None
    _check_unit_scale(y, z, path, unit_given)
    width = float(np.ptp(y))
    if width < MIN_WIDTH_MM:
        raise ProfileFormatError(f"the profile is {width:g} mm wide (its points span {width:g} mm laterally, "
                                 f"{float(np.ptp(z)):g} mm vertically); a wheel or rail surface is at least "
                                 f"{MIN_WIDTH_MM:g} mm wide (y and z columns swapped or one repeated?)", path)
    order = np.arange(y.size)
    steps = []
    if frame == "z_down":
        z = -z
        steps.append("z flipped (file z downward)")
    elif frame == "auto":
        if _orient_z_up(y, z, kind):
            z = -z
            steps.append("z flipped (detected downward)")
    if mirror_y:
        y = -y
        steps.append("y mirrored (requested)")
    elif mirror_y is None and kind == "wheel" and frame == "auto":
        y_tip = y[int(np.argmin(z))]
        if y_tip > 0.5 * (y.min() + y.max()):
            y = -y
            steps.append("y mirrored (flange was at +y)")
    if y[0] > y[-1]:
        y, z, order = y[::-1], z[::-1], order[::-1]
        steps.append("order reversed")
    meta = dict(meta, orientation=steps)

    def line_of(k):
        return None if (k is None or lines is None) else lines[int(order[k])]

    try:
        prof = Profile(y * 1e-3, z * 1e-3, kind, name=name, source=source, meta=meta)
    except UnitError as exc:
        raise UnitError(exc.message, path, exc.suggestion) from None
    except ProfileFormatError as exc:
        raise ProfileFormatError(f"not a valid profile: {exc.message}", path, line_of(exc.point),
                                 None if exc.point is None else int(order[exc.point])) from None
    except ValueError as exc:
        raise ProfileFormatError(f"not a valid profile: {exc}", path) from None
    fault = check_kind_geometry(y, z, kind, detected=frame == "auto")
    if fault is not None:
        message, k = fault
        raise ProfileFormatError(message, path, line_of(k), int(order[k]))
    return prof


#: Shape tests of :func:`check_kind_geometry` (mm): arc length over which an end's rise is measured, the
#: rise that makes an end steep, the depth of a valley / height of a crown that counts, the flange height
#: and the tread length that make a flange.
_END_ARC_MM = 3.0
_STEEP_END_MM = 1.0
_RELIEF_MM = 5.0
_FLANGE_MM = 12.0
_TREAD_MM = 60.0


def _tread_mm(y: np.ndarray, z: np.ndarray, below_top: bool) -> float:
    """Lateral length (mm) of the shallow surface (slope under 1:4) lying 12 to 50 mm below the highest
    point (``below_top``) or above the lowest point: the tread beside a wheel's flange."""
    ref = float(z.max()) if below_top else float(z.min())
    depth = (ref - z) if below_top else (z - ref)
    dy, dz = np.diff(y), np.diff(z)
    mid = 0.5 * (depth[1:] + depth[:-1])
    sel = (np.abs(dz) < 0.25 * np.abs(dy)) & (mid >= _FLANGE_MM) & (mid <= 50.0)
    return float(np.abs(dy[sel]).sum())


def check_kind_geometry(y_mm, z_mm, kind: str, detected: bool = False) -> tuple[str, int] | None:
    """Whether a profile (mm, conventions frame: ``z`` up, points from the gauge side) has the shape of
    its kind; ``(message, point index)`` of the fault, or None.

    Only a clear contradiction is a fault, so that flat, circular, grooved, worn and partial profiles
    (the CONTACT test bank) pass:

    * a rail whose running surface faces down (turned upside down, e.g. a ``.prr`` rotated by pi, or a
      wheel given as a rail): its lowest point lies inside, at least 5 mm below both ends, its highest
      point at an end, and an end rises steeply (over 1 mm in its last 3 mm), as a rail head's sides do
      when turned over (a grooved rail's ends are flat);
    * a rail with a wheel flange: its highest point in the outer 30 % of the width, at least 12 mm above
      both ends, beside at least 60 mm of shallow tread 12 to 50 mm lower (a wheel whose vertical
      direction was detected, which turns the flange up);
    * a wheel shaped as a rail crown (a rail given as a wheel, or a wheel turned upside down): its
      highest point inside, at least 5 mm above both ends, its lowest point at an end and an end falling
      steeply;
    * a wheel whose vertical direction was detected (``detected``: a text or MiniProf file read without
      ``z_up``) that came out as a valley at least 5 mm deep with no tread beside its lowest point: a rail
      head the wrong way up (a wheel's flange has a tread beside it; valley-shaped test wheels such as
      CONTACT's ``circ_r50.prw`` are SIMPACK files, whose vertical direction is given).
    """
    y = np.asarray(y_mm, float)
    z = np.asarray(z_mm, float)
    s = np.concatenate([[0.0], np.cumsum(np.hypot(np.diff(y), np.diff(z)))])
    length = float(s[-1])
    if not length > 0:
        return None
    d = min(_END_ARC_MM, 0.1 * length)
    rise0 = float(z[0] - np.interp(d, s, z))  # > 0: the profile rises toward its first end
    rise1 = float(z[-1] - np.interp(length - d, s, z))
    i_max, i_min = int(np.argmax(z)), int(np.argmin(z))

    def inside(i):
        return 0.1 < s[i] / length < 0.9

    ends_low, ends_high = min(z[0], z[-1]), max(z[0], z[-1])
    width = float(np.ptp(y))
    if kind == "rail":
        if (inside(i_min) and ends_low - z[i_min] >= _RELIEF_MM and not inside(i_max)
                and max(rise0, rise1) > _STEEP_END_MM):
            return (f"the rail's running surface faces down: its lowest point (point {i_min}, y = {y[i_min]:.2f} mm) "
                    f"lies inside, {ends_low - z[i_min]:.1f} mm below both ends, which rise like the sides of a "
                    "rail head turned over (a rail head is convex upward with its top at the highest points); "
                    "the profile is upside down (rotated by pi?) or a wheel profile", i_min)
        pos = (y[i_max] - y.min()) / width if width > 0 else 0.5
        if ((pos < 0.3 or pos > 0.7) and z[i_max] - ends_high >= _FLANGE_MM
                and _tread_mm(y, z, below_top=True) >= _TREAD_MM):
            return (f"a wheel profile, not a rail: its highest point (point {i_max}, y = {y[i_max]:.2f} mm) is a "
                    f"flange {z[i_max] - ends_high:.1f} mm above both ends near one side, beside "
                    f"{_tread_mm(y, z, True):.0f} mm of tread lower down (a rail head's top is its crown)", i_max)
        return None
    if (inside(i_max) and z[i_max] - ends_high >= _RELIEF_MM and not inside(i_min)
            and min(rise0, rise1) < -_STEEP_END_MM):
        return (f"a rail crown, not a wheel: its highest point (point {i_max}, y = {y[i_max]:.2f} mm) lies inside, "
                f"{z[i_max] - ends_high:.1f} mm above both ends, which fall like a rail head's sides, and it has "
                "no flange below its tread; a rail profile, or a wheel turned upside down", i_max)
    if (detected and inside(i_min) and ends_low - z[i_min] >= _RELIEF_MM
            and _tread_mm(y, z, below_top=False) < 20.0):
        return (f"a rail head, not a wheel: its extreme point (point {i_min}, y = {y[i_min]:.2f} mm) lies inside, "
                f"{ends_low - z[i_min]:.1f} mm from both ends, with no tread beside it as a wheel's flange has; a "
                "rail profile (if it is a wheel, give the file's vertical direction, z_up=True or False, or write "
                "it as a turnout-wear CSV with '# frame: turnout-wear')", i_min)
    return None


def _frame(z_up: bool | None) -> str:
    return "auto" if z_up is None else ("z_up" if z_up else "z_down")


def _kind_from(kind: str | None, ext: str, table: dict, path) -> str:
    if kind is not None:
        if kind not in ("wheel", "rail"):
            raise ProfileFormatError(f"kind must be 'wheel' or 'rail', got {kind!r}", path)
        return kind
    if ext in table:
        return table[ext]
    raise ProfileFormatError("cannot tell a wheel from a rail profile; give kind='wheel' or 'rail'", path)


# ======================================================================================== text
def parse_text(
    text: str,
    kind: str | None = None,
    *,
    path=None,
    unit: str | None = None,
    name: str = "",
    mirror_y: bool | None = None,
    z_up: bool | None = None,
) -> Profile:
    """Parse a two-column ``y z`` profile table (CSV or whitespace separated).

    Comment lines start with ``#``, ``%``, ``!``, ``"`` or ``//``; a non-numeric header line before the
    data is allowed (a header naming ``z`` before ``y`` swaps the columns). Extra columns are ignored.
    Header comments ``# kind: ...``, ``# name: ...``, ``# unit: mm``, ``# frame: turnout-wear`` and
    ``# meta: {json}`` (as written by :func:`~turnout_wear.profiles.writers.write_profile`) are honoured.

    Parameters
    ----------
    text : str
        File contents.
    kind : {"wheel", "rail"} or None
        Profile kind; None takes it from a ``# kind:`` header.
    path : path-like, optional
        File name for messages.
    unit : {"mm", "m", "um", "auto"} or None
        Unit of the numbers; None: a ``# unit:`` header or millimetres (metre data then raise
        :class:`UnitError` suggesting ``unit='m'``).
    name : str
        Profile name (default: a ``# name:`` header or the file stem).
    mirror_y : bool or None
        Mirror ``y -> -y`` (None: only a wheel whose flange comes out at ``y > 0``).
    z_up : bool or None
        Vertical direction of the file: True up, False down (CONTACT's frame), None detect.
    """
    head: dict[str, str] = {}
    rows: list[tuple[float, float]] = []
    row_lines: list[int] = []
    swap = False
    header_seen = False
    for lineno, raw in enumerate(text.splitlines(), start=1):
        s = raw.strip()
        if not s:
            continue
        if s[0] in '#%!"' or s.startswith("//"):
            m = re.match(r"^[#%!\"/]+\s*([A-Za-z_]+)\s*[:=]\s*(.*)$", s)
            if m:
                head[m.group(1).lower()] = m.group(2).strip()
            continue
        toks = [t for t in re.split(r"[,;\s]+", s) if t]
        if not rows and not header_seen and toks and not _NUM.match(toks[0]):
            header_seen = True
            low = [t.lower() for t in toks]
            iy = next((i for i, t in enumerate(low) if t.startswith("y")), None)
            iz = next((i for i, t in enumerate(low) if t.startswith("z")), None)
            swap = iy is not None and iz is not None and iz < iy
            continue
        if len(toks) < 2:
            raise ProfileFormatError(f"expected two numbers (y z), got {s[:40]!r}", path, lineno)
        a, b = _to_float(toks[0], path, lineno), _to_float(toks[1], path, lineno)
        rows.append((b, a) if swap else (a, b))
        row_lines.append(lineno)
    if not rows:
        raise ProfileFormatError("no data lines", path)
    kind = kind or head.get("kind")
    if kind not in ("wheel", "rail"):
        raise ProfileFormatError(
            "cannot tell a wheel from a rail profile; give kind='wheel' or 'rail' (CLI --kind)", path
        )
    unit = unit or head.get("unit")
    data = np.array(rows)
    fac = _unit_factor(unit, data[:, 0], data[:, 1], path)
    with np.errstate(over="ignore"):  # absurd values overflow to inf, which the size check refuses
        data = data * fac
    fac = 1.0
    ours = head.get("frame", "").lower() == "turnout-wear"
    meta: dict[str, Any] = {}
    if "meta" in head:
        try:
            meta = dict(json.loads(head["meta"]))
        except (ValueError, TypeError):
            raise ProfileFormatError("the '# meta:' header is not a JSON object", path) from None
    meta["format"] = "text"
    stem = Path(str(path)).stem if path else ""
    return _finish(
        data[:, 0] * fac,
        data[:, 1] * fac,
        kind,
        path,
        name=name or head.get("name", stem),
        source=head.get("source", str(path) if path else "<text>"),
        meta=meta,
        frame="z_up" if ours else _frame(z_up),
        unit_given=unit is not None,
        mirror_y=mirror_y,
        lines=row_lines,
    )


# ======================================================================================== SIMPACK
_SIMPACK_REAL = {
    "approx.smooth", "point.dist.min", "shift.y", "shift.z", "rotate", "bound.y.min", "bound.y.max",
    "bound.z.min", "bound.z.max", "units.len.f", "units.ang.f",
}  # fmt: skip
_SIMPACK_INT = {"version", "type", "file.mtime", "mirror.y", "mirror.z", "inversion"}


def _simpack_value(key: str, val: str, path, line: int):
    if key in _SIMPACK_REAL or key in _SIMPACK_INT:
        tok = val.split()[0] if val.split() else ""
        v = _to_float(tok, path, line)
        return int(round(v)) if key in _SIMPACK_INT else v
    return val.strip().strip("'\"")


def parse_simpack(
    text: str, *, path=None, kind: str | None = None, name: str = "", mirror_y: bool | None = None
) -> Profile:
    """Parse a SIMPACK rail (``.prr``) or wheel (``.prw``) profile.

    Sections ``header.begin/end`` (``type`` 0 = rail, 1 = wheel), ``spline.begin/end`` with the options
    below and ``point.begin/end`` holding ``y z [weight]`` rows; ``!`` starts a comment. Options applied,
    in SIMPACK's order: ``point.dist.min`` (drop points closer in ``y``), ``shift.y/z``, ``rotate``
    (angle unit ``units.ang.f`` per rad), ``bound.y.min/max`` (drop points outside, when min < max),
    ``bound.z.min/max`` (clip), ``mirror.y``, ``mirror.z``, ``inversion`` (reverse order) and
    ``units.len.f`` (file length unit per metre, 1000 for mm). SIMPACK's ``z`` points down; the result is
    in the conventions frame (``z`` up). ``%`` also starts a comment (CONTACT's test files use it).
    ``mirror_y=True`` mirrors the result once more. Reference: CONTACT ``read_simpack.m`` (Vollebregt,
    Apache-2.0).
    """
    header: dict[str, Any] = {}
    spline: dict[str, Any] = {}
    pts: list[list[float]] = []
    section: list[str] = []
    point_lines: list[int] = []
    saw_point = False
    for lineno, raw in enumerate(text.splitlines(), start=1):
        s = re.split(r"[!%]", raw, maxsplit=1)[0].strip()
        if not s:
            continue
        low = s.lower()
        if low.endswith(".begin") and "=" not in s:
            sec = low[: -len(".begin")].strip()
            if sec not in ("header", "spline", "point"):
                raise ProfileFormatError(f"unknown section {sec!r}", path, lineno)
            if sec == "point":
                if "spline" not in section:
                    raise ProfileFormatError("point.begin outside spline.begin/end", path, lineno)
                saw_point = True
            section.append(sec)
            continue
        if low.endswith(".end") and "=" not in s:
            sec = low[: -len(".end")].strip()
            if not section or section[-1] != sec:
                raise ProfileFormatError(f"unexpected {s!r}", path, lineno)
            section.pop()
            continue
        if "=" in s:
            key, val = (t.strip() for t in s.split("=", 1))
            key = key.lower()
            if not section or section[-1] == "point":
                raise ProfileFormatError(f"keyword {key!r} outside a header/spline section", path, lineno)
            target = header if section[-1] == "header" else spline
            target[key] = _simpack_value(key, val, path, lineno)
            continue
        if section and section[-1] == "point":
            toks = s.replace(",", " ").split()
            if len(toks) < 2:
                raise ProfileFormatError(f"expected 'y z [weight]', got {s[:40]!r}", path, lineno)
            pts.append([_to_float(t, path, lineno) for t in toks[:2]])
            point_lines.append(lineno)
            continue
        raise ProfileFormatError(f"unexpected line {s[:40]!r}", path, lineno)
    if section:
        raise ProfileFormatError(f"file ends inside section {section[-1]!r} (truncated?)", path)
    if not saw_point:
        raise ProfileFormatError("no point.begin ... point.end section", path)
    if len(pts) < 4:
        raise ProfileFormatError(f"{len(pts)} points, a profile needs at least 4", path)
    if kind is None:
        t = header.get("type")
        if t in (0, 1):
            kind = "rail" if t == 0 else "wheel"
        else:
            kind = _kind_from(None, Path(str(path)).suffix.lower() if path else "", SIMPACK_EXT, path)
    p = np.array(pts)
    p = _simpack_modify(p, spline, path)
    lines = None
    if len(p) == len(point_lines):  # no point dropped by point.dist.min or bound.y: rows keep their lines
        lines = point_lines[::-1] if spline.get("inversion", 0) == 1 else point_lines
    meta = {"format": "simpack", "simpack": {"header": header, "spline": spline}}
    if spline.get("comment"):
        meta["comment"] = spline["comment"]
    stem = Path(str(path)).stem if path else ""
    return _finish(
        p[:, 0],
        p[:, 1],
        kind,
        path,
        name=name or stem,
        source=str(path) if path else "<text>",
        meta=meta,
        frame="z_down",
        unit_given=True,
        mirror_y=bool(mirror_y),
        lines=lines,
    )


def _simpack_modify(p: np.ndarray, o: dict, path) -> np.ndarray:
    """Apply the SIMPACK spline options to the raw points, returning millimetres (z still down)."""
    dmin = o.get("point.dist.min", 0.0)
    if dmin >= 1e-12:
        keep = [0]
        for i in range(1, len(p)):
            if abs(p[keep[-1], 0] - p[i, 0]) > dmin:
                keep.append(i)
        p = p[keep]
    p = p + np.array([o.get("shift.y", 0.0), o.get("shift.z", 0.0)])
    ang_f = o.get("units.ang.f", 1.0)
    if ang_f == 0:
        raise ProfileFormatError("units.ang.f must not be zero", path)
    rot = o.get("rotate", 0.0) / ang_f
    if rot:
        c, s = math.cos(rot), math.sin(rot)
        p = p @ np.array([[c, -s], [s, c]]).T
    ylo, yhi = o.get("bound.y.min", 1.0), o.get("bound.y.max", 0.0)
    if ylo < yhi:
        p = p[(p[:, 0] >= ylo) & (p[:, 0] <= yhi)]
    zlo, zhi = o.get("bound.z.min", 1.0), o.get("bound.z.max", 0.0)
    if zlo < zhi:
        p = np.column_stack([p[:, 0], np.clip(p[:, 1], zlo, zhi)])
    if o.get("mirror.y", 0) == 1:
        p = p * np.array([-1.0, 1.0])
    if o.get("mirror.z", 0) == 1:
        p = p * np.array([1.0, -1.0])
    if o.get("inversion", 0) == 1:
        p = p[::-1]
    f = o.get("units.len.f", 1000.0)
    if not f > 0:
        raise ProfileFormatError(f"units.len.f must be positive, got {f}", path)
    with np.errstate(over="ignore"):  # absurd values overflow to inf, which the size check refuses
        return 1000.0 * p / f


# ======================================================================================== MiniProf
def parse_miniprof(
    text: str,
    *,
    path=None,
    kind: str | None = None,
    unit: str | None = None,
    name: str = "",
    mirror_y: bool | None = None,
    z_up: bool | None = None,
) -> Profile:
    """Parse a MiniProf text export (``.ban`` rail, ``.whl`` wheel).

    ``Key=Value`` header lines, comments after ``"``, ``!`` or ``%``, data rows of numbers separated by
    blanks or commas whose columns are named by ``ColumnDef`` (``X`` lateral, ``Y`` vertical; default
    ``X,Y``). Old-style files (``MINIPROF`` in the first lines) start the data after the first empty
    line. Text after the numbers of a data row is ignored (as C ``sscanf`` does). Multi-profile ``.mpt``
    files (``[FileInfo]``) are not supported. Reference: CONTACT ``read_miniprof.m`` (Vollebregt,
    Apache-2.0).

    The lateral direction of a MiniProf file depends on how the instrument was set up (which rail,
    which side): a rail keeps the file's ``y`` unless ``mirror_y=True`` (e.g. CONTACT's
    ``MBench_UIC60_v3.ban`` is the y-mirror image of ``MBench_UIC60_v3.prr``). A wheel is mirrored
    automatically when its flange comes out at ``y > 0``.
    """
    lines = text.splitlines()
    old = any("MINIPROF" in ln for ln in lines[:3])  # case-sensitive, as in read_miniprof.m
    if any("[FileInfo]" in ln for ln in lines[:3]):
        raise ProfileFormatError("multi-profile MiniProf files (.mpt) are not supported", path, 1)
    head: dict[str, str] = {}
    rows: list[list[float]] = []
    row_lines: list[int] = []
    in_data = not old
    ncol = None
    trailing = 0
    for lineno, raw in enumerate(lines, start=1):
        s = re.split(r"[\"!%]", raw, maxsplit=1)[0].strip()
        if not s:
            if old:
                in_data = True
            continue
        if "=" in s:
            k, v = s.split("=", 1)
            head[k.strip().lower()] = v.strip()
            continue
        if not in_data:
            continue
        toks = [t for t in re.split(r"[,\s]+", s) if t]
        if not _NUM.match(toks[0]):
            if rows:
                raise ProfileFormatError(f"unexpected text in the data: {s[:40]!r}", path, lineno)
            continue  # old-style free-text header line
        vals = []
        for tok in toks:
            if not _NUM.match(tok) and all(not _NUM.match(x) for x in toks[len(vals) :]):
                trailing += 1
                break
            vals.append(_to_float(tok, path, lineno))
        if len(vals) < 2:
            raise ProfileFormatError(f"expected at least two numbers, got {s[:40]!r}", path, lineno)
        if ncol is None:
            ncol = len(vals)
        elif len(vals) != ncol:
            raise ProfileFormatError(f"{len(vals)} columns where {ncol} were found before", path, lineno)
        rows.append(vals)
        row_lines.append(lineno)
    if not rows:
        raise ProfileFormatError("no data lines", path)
    if "xypoints" in head:
        try:
            n_decl = int(float(head["xypoints"]))
        except ValueError:
            raise ProfileFormatError(f"XYPoints={head['xypoints']!r} is not a number", path) from None
        # a small shortfall is common in real exports (CONTACT's MBench_UIC60_v3.ban declares 495 and
        # holds 476 points) and is kept, recorded in the metadata; a file missing more than a tenth of
        # its declared points, or holding more, is truncated or spliced
        if len(rows) > n_decl or len(rows) < 0.9 * n_decl:
            raise ProfileFormatError(f"the header says XYPoints={n_decl} but the file holds {len(rows)} points "
                                     "(truncated or edited?)", path)
    cols = [c.strip().upper() for c in head.get("columndef", "X,Y").split(",")]
    if "X" not in cols or "Y" not in cols:
        raise ProfileFormatError(f"ColumnDef {head.get('columndef')!r} lacks X and Y", path)
    ix, iy = cols.index("X"), cols.index("Y")
    if max(ix, iy) >= ncol:
        raise ProfileFormatError(f"ColumnDef names {len(cols)} columns, the data have {ncol}", path)
    data = np.array(rows)
    ext = Path(str(path)).suffix.lower() if path else ""
    kind = _kind_from(kind, ext, MINIPROF_EXT, path)
    fac = _unit_factor(unit, data[:, ix], data[:, iy], path)
    with np.errstate(over="ignore"):  # absurd values overflow to inf, which the size check refuses
        data = data * fac
    fac = 1.0
    stem = Path(str(path)).stem if path else ""
    keep = {k: v for k, v in head.items() if k in ("columndef", "date", "mpdn", "programname", "xypoints")}
    if "xypoints" in head and int(float(head["xypoints"])) != len(rows):
        keep["xypoints_found"] = str(len(rows))
    return _finish(
        data[:, ix] * fac,
        data[:, iy] * fac,
        kind,
        path,
        name=name or stem,
        source=str(path) if path else "<text>",
        meta={"format": "miniprof", "miniprof": keep, "rows_with_trailing_text": trailing},
        frame=_frame(z_up),
        unit_given=unit is not None,
        mirror_y=mirror_y,
        lines=row_lines,
    )


# ======================================================================================== dispatch
def detect_format(path, text: str | None = None) -> str:
    """The format of a profile file: ``"simpack"``, ``"miniprof"``, ``"slices"`` or ``"text"``.

    By extension first, then by content (``header.begin``/``point.begin`` -> SIMPACK, ``Key=Value`` lines
    with ``ColumnDef`` / ``XYPoints`` -> MiniProf).
    """
    ext = Path(str(path)).suffix.lower()
    if ext in SIMPACK_EXT:
        return "simpack"
    if ext in MINIPROF_EXT:
        return "miniprof"
    if ext in SLICES_EXT:
        return "slices"
    if text is not None:
        low = text[:20000].lower()
        if "point.begin" in low and "spline.begin" in low:
            return "simpack"
        if "columndef" in low or "xypoints" in low or "miniprof" in low:
            return "miniprof"
    return "text"


def read_profile(
    path,
    kind: str | None = None,
    *,
    unit: str | None = None,
    name: str = "",
    mirror_y: bool | None = None,
    z_up: bool | None = None,
) -> Profile:
    """Read a profile file of any supported format (see :func:`detect_format`).

    Parameters
    ----------
    path : path-like
        The file.
    kind : {"wheel", "rail"} or None
        Override the kind the format or extension implies (needed for plain text without a header).
    unit : {"mm", "m", "um", "auto"} or None
        Unit of text and MiniProf files (SIMPACK files carry their own factor). None = millimetres.
    name : str
        Profile name (default: the file stem).
    mirror_y : bool or None
        Mirror ``y -> -y`` after the format's own conversion; None = automatic (only wheels whose
        flange comes out at ``y > 0`` in text/MiniProf files).
    z_up : bool or None
        Vertical direction of a text/MiniProf file: True up, False down (CONTACT's frame), None
        detect (CONTACT's heuristic, see the module notes; unreliable for multi-part crossing
        sections). SIMPACK files are always z down.

    Raises
    ------
    ProfileFormatError
        The file cannot be read as a profile (message names file and line).
    UnitError
        Implausible size for the unit (e.g. a file in metres read as mm); the message suggests the unit.
    """
    path = Path(path)
    text = _read_text(path)
    fmt = detect_format(path, text)
    if fmt == "simpack":
        return parse_simpack(text, path=path, kind=kind, name=name, mirror_y=mirror_y)
    if fmt == "miniprof":
        return parse_miniprof(text, path=path, kind=kind, unit=unit, name=name, mirror_y=mirror_y, z_up=z_up)
    if fmt == "slices":
        raise ProfileFormatError("a slices file holds many profiles: use read_slices()", path)
    return parse_text(
        text, kind=kind or _ext_kind(path), path=path, unit=unit, name=name, mirror_y=mirror_y, z_up=z_up
    )


def _ext_kind(path: Path) -> str | None:
    ext = path.suffix.lower()
    return {".whe": "wheel", ".rai": "rail", **SIMPACK_EXT, **MINIPROF_EXT}.get(ext)


# ======================================================================================== slices
@dataclass(frozen=True, eq=False)
class ProfileSlices:
    """A variable profile: cross-sections at positions along the track (CONTACT ``.slcs``).

    Attributes
    ----------
    positions : ndarray, shape (n,)
        Slice positions along the track, ``u = U_SCALE (u_slc + U_OFFSET)`` converted to metres,
        strictly increasing.
    profiles : list of Profile
        One profile per slice, in the conventions frame.
    feature_points : ndarray, shape (n, NFEAT) or None
        Arc-length positions (m, summed chord length from the first point) of the features that split
        each slice into parts; negative = feature absent (an interruption). None when NFEAT <= 1.
    path : str
        The slices file.
    kinks, accelerations : tuple of int
        Part numbers P with a kink / an acceleration from part P to P+1 (``P_KINK``, ``P_ACCEL``).
    interpolation : int
        ``U_INTPOL``: 1 interpolating, 2 approximating spline along the track.
    """

    positions: np.ndarray
    profiles: list
    feature_points: np.ndarray | None
    path: str
    kinks: tuple = ()
    accelerations: tuple = ()
    interpolation: int = 1
    meta: dict = field(default_factory=dict)

    def __len__(self) -> int:
        return len(self.profiles)

    def __iter__(self):
        """Iterate over ``(position, profile)`` pairs."""
        return iter(zip(self.positions.tolist(), self.profiles))


def _slices_lines(text: str):
    for lineno, raw in enumerate(text.splitlines(), start=1):
        s = raw.split("%", 1)[0].strip()
        if s:
            yield lineno, s


def _numbers(s: str, path, line: int, n_min: int, what: str) -> list[float]:
    toks = s.split()
    vals = []
    for t in toks:
        if not _NUM.match(t):
            break  # trailing description text such as "NSLC"
        vals.append(_to_float(t, path, line))
    if len(vals) < n_min:
        raise ProfileFormatError(f"expected {what}, got {s[:50]!r}", path, line)
    return vals


def read_slices(path, *, unit: str | None = "auto", kind: str | None = None) -> ProfileSlices:
    """Read a CONTACT variable-profile file (``.slcs`` rail, ``.slcw`` wheel).

    Layout (comments after ``%``): ``U_OFFSET U_SCALE`` (slice position unit in mm per file unit),
    ``NSLC``, ``NFEAT NKINK NACCEL``, ``U_INTPOL``; then NSLC lines ``u_slc 'file'`` (file names relative
    to the slices file), one line of NKINK part numbers if NKINK > 0, one of NACCEL part numbers if
    NACCEL > 0, and if NFEAT > 1 NSLC lines ``u_slc s_f(1..NFEAT)`` (feature positions, mm of summed
    chord length; negative = absent). Reference: CONTACT user guide, "Specification of the file
    <varprof>.slcs", and ``read_slices.m`` (Vollebregt, Apache-2.0).

    Parameters
    ----------
    unit : {"mm", "m", "auto"} or None
        Unit of the per-slice coordinate files. CONTACT gives it outside the slices file (its ``.inp``),
        so the default ``"auto"`` takes metres for slices less than 1 unit across, else mm.
        For ``.slcw`` files the positions are angles (rad) and are returned as such.

    The slice files are in CONTACT's profile frame (``z`` down, ``y`` as in the conventions) whatever
    their format, so they are converted with ``z -> -z`` and no orientation heuristics (which fail on
    nose + wing rail sections).
    """
    path = Path(path)
    text = _read_text(path)
    kind = _kind_from(kind, path.suffix.lower(), SLICES_EXT, path)
    it = _slices_lines(text)

    def nxt(what):
        try:
            return next(it)
        except StopIteration:
            raise ProfileFormatError(f"file ends before {what} (truncated?)", path) from None

    ln, s = nxt("U_OFFSET U_SCALE")
    u_off, u_scale = _numbers(s, path, ln, 2, "U_OFFSET U_SCALE")[:2]
    ln, s = nxt("NSLC")
    nslc = _count(_numbers(s, path, ln, 1, "NSLC")[0], path, ln, "NSLC", 1)
    ln, s = nxt("NFEAT NKINK NACCEL")
    v = _numbers(s, path, ln, 1, "NFEAT [NKINK NACCEL]") + [0.0, 0.0]
    nfeat = _count(v[0], path, ln, "NFEAT", 0)
    nkink, naccel = _count(v[1], path, ln, "NKINK", 0), _count(v[2], path, ln, "NACCEL", 0)
    ln, s = nxt("U_INTPOL")
    intpol = _count(_numbers(s, path, ln, 1, "U_INTPOL")[0], path, ln, "U_INTPOL", 1)
    if intpol not in (1, 2):
        raise ProfileFormatError(f"U_INTPOL must be 1 or 2, got {intpol}", path, ln)
    u_list, files, lines = [], [], []
    for _ in range(nslc):
        ln, s = nxt(f"{nslc} slice lines")
        m = re.match(r"^([^'\"]*)(['\"])(.*?)\2", s)
        if not m or not m.group(3).strip():
            raise ProfileFormatError(f"expected u_slc 'file', got {s[:50]!r}", path, ln)
        u_list.append(_numbers(m.group(1), path, ln, 1, "a slice position before the file name")[0])
        files.append(m.group(3).strip())
        lines.append(ln)
    kinks = accel = ()
    if nkink > 0:
        ln, s = nxt("P_KINK")
        kinks = tuple(int(x) for x in _numbers(s, path, ln, nkink, f"{nkink} P_KINK values")[:nkink])
    if naccel > 0:
        ln, s = nxt("P_ACCEL")
        accel = tuple(int(x) for x in _numbers(s, path, ln, naccel, f"{naccel} P_ACCEL values")[:naccel])
    u = np.asarray(u_list)
    if np.any(np.diff(u) * u_scale < 1e-3):
        k = int(np.flatnonzero(np.diff(u) * u_scale < 1e-3)[0])
        raise ProfileFormatError("slice positions must increase strictly", path, lines[k + 1])
    feats = None
    if nfeat > 1:
        feats = np.full((nslc, nfeat), np.nan)
        for _ in range(nslc):
            ln, s = nxt(f"{nslc} feature lines")
            vals = _numbers(s, path, ln, nfeat + 1, f"u_slc and {nfeat} feature positions")
            if len(vals) != nfeat + 1:
                raise ProfileFormatError(f"{len(vals) - 1} feature positions, NFEAT = {nfeat}", path, ln)
            hit = np.flatnonzero(np.abs(u - vals[0]) * u_scale < 1e-3)
            if hit.size != 1 or not np.all(np.isnan(feats[hit[0]])):
                raise ProfileFormatError(f"feature line for unknown or repeated slice {vals[0]}", path, ln)
            feats[hit[0]] = vals[1:]
        feats = np.where(feats < 0, -1.0, feats * 1e-3)
    profiles = []
    base = path.parent.resolve()
    allowed = set(SIMPACK_EXT) | set(MINIPROF_EXT) | TEXT_EXT
    for f, ln in zip(files, lines):
        fp = (path.parent / f).resolve()
        # a slices file names profile files beside it, never anything else on the machine (and the
        # error for a wrong file must not echo its content)
        if base not in fp.parents:
            raise ProfileFormatError(f"slice file {f!r} lies outside the folder of the slices file", path, ln)
        if fp.suffix.lower() not in allowed:
            raise ProfileFormatError(f"slice file {f!r} is not a profile file ({', '.join(sorted(allowed))})",
                                     path, ln)
        try:
            prof = read_profile(fp, kind=kind, unit=unit, z_up=False, mirror_y=False)
        except ProfileFormatError as exc:
            raise ProfileFormatError(f"slice file {f!r}: {exc}", path, ln) from None
        except UnitError as exc:
            raise UnitError(f"slice file {f!r}: {exc.message}", path, exc.suggestion) from None
        profiles.append(prof)
    pos = u_scale * (u + u_off)
    pos = pos * 1e-3 if kind == "rail" else pos
    return ProfileSlices(
        positions=pos,
        profiles=profiles,
        feature_points=feats,
        path=str(path),
        kinks=kinks,
        accelerations=accel,
        interpolation=intpol,
        meta={"files": files, "u_offset": u_off, "u_scale": u_scale},
    )


def _count(v: float, path, line: int, what: str, lo: int) -> int:
    if v != int(v) or v < lo or v > 100000:
        raise ProfileFormatError(f"{what} must be an integer >= {lo}, got {v:g}", path, line)
    return int(v)


# ======================================================================================== utilities
def align_wheel(profile: Profile, flange_back_to_taping: float = 0.070) -> Profile:
    """Move a wheel profile so that its taping line is at the origin.

    The flange back is taken as the smallest ``y`` of the profile; the taping line lies
    ``flange_back_to_taping`` (m) from it toward the field side, and ``z`` is shifted to zero there.
    """
    if profile.kind != "wheel":
        raise ValueError("align_wheel needs a wheel profile")
    y0 = float(profile.y.min()) + flange_back_to_taping
    z0 = float(profile.z_at(y0))
    if not math.isfinite(z0):
        raise ValueError(
            f"the profile does not reach the taping line {flange_back_to_taping * 1e3:g} mm from its back"
        )
    meta = dict(profile.meta, flange_back_to_taping=flange_back_to_taping, aligned_shift=(-y0, -z0))
    return profile.with_points(profile.y - y0, profile.z - z0, meta=meta)
