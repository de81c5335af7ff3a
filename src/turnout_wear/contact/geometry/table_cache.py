"""On-disk cache of new-profile contact tables, keyed by their content.

The contact tables of a turnout route with its *new* profiles (about 630 positions, 7-15 s) are the same
for every run, study case and ``turnout-wear dynamics`` call with the same wheel, turnout, route and
grids. They are stored once under :func:`~turnout_wear.contact.geometry.tables.cache_dir` as
``component-tables/<key>.npz``, where the key is the SHA-256 of

* everything the tables are computed from: the wheel profile's points and the wheelset's dimensions,
  the turnout design (its dataclass representation: every value of its file), the rail profiles it is
  built from, the route, the lateral grid and the positions;
* the source code that computes them (the contact-geometry, profile and turnout modules): a changed
  algorithm never reads tables of the old one.

Writes go to a temporary file renamed into place (atomic); an unreadable or inconsistent entry is
recomputed and overwritten, never trusted. ``TURNOUT_WEAR_NO_TABLE_CACHE=1`` turns the cache off.

:func:`cached_route_tables` is the one way a route's new-profile tables are made: the sections at the
given positions, refined in the switch and frog transfer zones, from the cache or built and stored (the
dynamics' route setup and the wear loop's route tables both use it).
"""

from __future__ import annotations

import functools
import hashlib
import json
import os
import tempfile
import zipfile
from collections.abc import Callable
from pathlib import Path

import numpy as np

import turnout_wear
from turnout_wear.contact.geometry import component_tables as ct
from turnout_wear.contact.geometry.component_tables import ComponentTable
from turnout_wear.contact.geometry.tables import cache_dir, turnout_section

#: Environment variable that disables the cache (any non-empty value other than "0").
NO_CACHE_ENV = "TURNOUT_WEAR_NO_TABLE_CACHE"
#: Version of the file layout below.
FORMAT = 1
#: Entries kept in the cache directory (the newest by modification time; about 35 MB each): entries of
#: older code versions are never read again, so they are removed when a new one is written.
MAX_ENTRIES = 12
_ARRAYS = ("y", "roll", "dz", "fields", "status", "crown")


@functools.lru_cache(maxsize=1)
def code_fingerprint() -> str:
    """SHA-256 of the source of the modules that compute contact tables (geometry, profiles, turnout)."""

    root = Path(turnout_wear.__file__).parent
    h = hashlib.sha256()
    for sub in ("contact/geometry", "profiles", "turnout"):
        for p in sorted((root / sub).glob("*.py")):
            h.update(p.name.encode())
            h.update(p.read_bytes())
    return h.hexdigest()


def content_key(*parts) -> str:
    """SHA-256 (hex) of ``parts``: arrays by dtype, shape and bytes, everything else by ``repr``."""
    h = hashlib.sha256()
    h.update(f"format {FORMAT}\n{code_fingerprint()}\n".encode())
    _feed(h, parts)
    return h.hexdigest()


def _feed(h, part) -> None:
    """Hash ``part`` into ``h``: arrays by dtype, shape and every byte (their repr is truncated), tuples
    and lists element by element, anything else by ``repr``."""
    if isinstance(part, np.ndarray):
        a = np.ascontiguousarray(part)
        h.update(f"array {a.dtype.str} {a.shape}\n".encode())
        h.update(a.tobytes())
    elif isinstance(part, tuple | list):
        h.update(f"{type(part).__name__} {len(part)}\n".encode())
        for p in part:
            _feed(h, p)
    else:
        h.update(f"{part!r}\n".encode())


def wheelset_parts(ws) -> tuple:
    """What a wheelset's tables depend on: its wheel profiles' points and its dimensions."""
    parts = [ws.wheel.y, ws.wheel.z, ws.flange_back, ws.r0, ws.r0_left]
    if ws.wheel_left is not None:
        parts += [ws.wheel_left.y, ws.wheel_left.z]
    return tuple(parts)


def turnout_parts(turnout) -> tuple:
    """What a turnout's sections depend on: its design (every value) and the rail profiles it is made of."""
    return (repr(turnout.design), turnout.method, turnout.stock_profile.y, turnout.stock_profile.z,
            turnout.stock.y, turnout.stock.z)


def cache_enabled() -> bool:
    """False when ``TURNOUT_WEAR_NO_TABLE_CACHE`` is set (to anything but 0)."""
    return os.environ.get(NO_CACHE_ENV, "") in ("", "0")


def _path(key: str, cache: Path | None) -> Path:

    return Path(cache or cache_dir()) / "component-tables" / f"{key}.npz"


def save_tables(key: str, tables: dict[float, ComponentTable], cache: Path | None = None) -> Path | None:
    """Write ``tables`` (position -> table) under ``key``; None if the directory cannot be written."""
    path = _path(key, cache)
    data: dict[str, np.ndarray] = {"x": np.array(list(tables), float)}
    meta = []
    for i, t in enumerate(tables.values()):
        for name in _ARRAYS:
            data[f"t{i}_{name}"] = getattr(t, name)
        if t.centre is not None:
            data[f"t{i}_centre"] = t.centre
        meta.append({"labels": t.labels, "centre": t.centre is not None})
    data["meta"] = np.array(json.dumps({"key": key, "tables": meta}))
    try:
        path.parent.mkdir(parents=True, exist_ok=True)
        fd, tmp = tempfile.mkstemp(dir=path.parent, suffix=".tmp")
        with os.fdopen(fd, "wb") as fh:
            np.savez(fh, **data)
        os.replace(tmp, path)
        _prune(path.parent)
    except OSError:
        return None
    return path


def _prune(directory: Path, keep: int = MAX_ENTRIES) -> None:
    """Remove all but the ``keep`` newest entries of ``directory`` (and stale temporary files)."""
    entries = sorted(directory.glob("*.npz"), key=lambda p: p.stat().st_mtime, reverse=True)
    for p in entries[keep:]:
        p.unlink(missing_ok=True)


def _labels(value):
    """JSON lists back to the tuples the tables hold (labels are nested tuples of strings)."""
    if isinstance(value, list):
        return tuple(_labels(v) for v in value)
    return value


def load_tables(key: str, cache: Path | None = None) -> dict[float, ComponentTable] | None:
    """The tables stored under ``key``, or None (absent, unreadable, or not the entry of ``key``)."""
    path = _path(key, cache)
    if not path.is_file():
        return None
    try:
        with np.load(path, allow_pickle=False) as z:
            meta = json.loads(str(z["meta"]))
            if meta.get("key") != key:
                return None
            xs = z["x"]
            out = {}
            for i, (x, m) in enumerate(zip(xs, meta["tables"], strict=True)):
                arrays = {name: z[f"t{i}_{name}"] for name in _ARRAYS}
                out[float(x)] = ComponentTable(**arrays, labels=_labels(m["labels"]),
                                               centre=z[f"t{i}_centre"] if m["centre"] else None)
            return out
    except (OSError, ValueError, KeyError, TypeError, EOFError, zipfile.BadZipFile):
        return None


def cached_route_tables(label: str, wheelset, turnout, route: str, y, positions, *, map_fn=None,
                        cache: Path | None = None) -> tuple[dict[float, ComponentTable], bool]:
    """``(tables, hit)``: the new-profile per-component tables of ``route`` through ``turnout``.

    One table per position of ``positions`` (m, sorted), plus the sections
    :func:`~turnout_wear.contact.geometry.component_tables.refined_positions` adds in the transfer zones,
    each of the turnout's section at that position (:func:`~turnout_wear.contact.geometry.tables.
    turnout_section`) on the lateral grid ``y`` (m). Read from the cache under the key of ``label`` (the
    caller's name of the set, part of the key), the wheelset, the turnout, the route, ``y`` and the
    positions, or built and stored there.

    Parameters
    ----------
    label : str
        Name of the table set in the cache key (``"route tables"``: the wear loop's;
        ``"dynamics route tables"``: :func:`turnout_wear.dynamics.routes.route_setup`'s).
    wheelset : WheelsetGeometry
    turnout : Turnout
    route : {"straight", "diverging"}
    y : array_like
        Lateral grid (m).
    positions : sequence of float
        Route positions of the sections (m), sorted.
    map_fn : callable, optional
        ``map_fn(fn, items) -> list``: how the tables of many sections are computed (e.g. a parallel
        map); default serial.
    cache : Path, optional
        Cache directory; default :func:`~turnout_wear.contact.geometry.tables.cache_dir`.
    """

    y = np.asarray(y, float)
    xs = [float(x) for x in positions]

    def make(x):
        return ct.component_table(wheelset, turnout_section(turnout, float(x), route), y)

    def build():
        # one potential contact per rail component and wheel zone, slots of consistent identity,
        # refined in the switch and frog transfer zones
        tabs = dict(zip(xs, map_fn(make, xs) if map_fn is not None else [make(x) for x in xs], strict=True))
        return ct.refined_positions(tabs, make, map_fn=map_fn)

    key = content_key(label, wheelset_parts(wheelset), turnout_parts(turnout), route, y, np.array(xs))
    return cached_tables(key, build, cache)


def cached_tables(key: str, build: Callable[[], dict[float, ComponentTable]],
                  cache: Path | None = None) -> tuple[dict[float, ComponentTable], bool]:
    """``(tables, hit)``: the tables under ``key`` from the cache, or ``build()`` stored under it."""
    if cache_enabled():
        hit = load_tables(key, cache)
        if hit is not None:
            return hit, True
    tables = build()
    if cache_enabled():
        save_tables(key, tables, cache)
    return tables, False
