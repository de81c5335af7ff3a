"""The evolving rail geometry of a wear prediction.

Each worn **section** (a position ``x`` along the route, one side of the track) has one or more rail
**components** (stock rail and switch rail, wing rail and point rail). Each component keeps its new
profile resampled on a fixed arc-length grid (the *base* points) and the total wear depth at those points;
the current profile is the base moved along its inward normals by the depth. Wear from a passage is
accumulated on the same grid, so depths from different updates add exactly, and the worn profile is
always a function of the new one and the depth.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from turnout_wear.profiles import Profile
from turnout_wear.profiles.model import _first_self_intersection

#: Arc-length step of the base grid (m).
BASE_STEP = 1e-4


@dataclass
class ComponentState:
    """One rail component of a worn section.

    Attributes
    ----------
    base : Profile
        New profile on a uniform arc-length grid.
    depth : ndarray
        Total wear depth at the base points (m), along the inward normal.
    label : str
        "stock", "switch", "wing", "point", ...
    """

    base: Profile
    depth: np.ndarray
    label: str = ""
    _current: Profile | None = field(default=None, repr=False, compare=False)

    @classmethod
    def new(cls, profile: Profile, label: str = "", step: float = BASE_STEP) -> ComponentState:
        base = profile.resample(step)
        return cls(base=base, depth=np.zeros(base.n_points), label=label)

    @property
    def s(self) -> np.ndarray:
        """Arc length of the base points (m)."""
        return self.base.s

    def current(self) -> Profile:
        """The worn profile: base points moved inward (against the outward normal) by ``depth``.

        Built (and validated: wear must not fold the profile) once per depth state.
        """
        if not np.any(self.depth):
            return self.base
        if self._current is None:
            n = self.base.normals()
            y, z = untangle(self.base.y - n[:, 0] * self.depth, self.base.z - n[:, 1] * self.depth)
            self._current = self.base.with_points(y, z, source=f"{self.base.source} (worn)")
        return self._current

    def add(self, depth: np.ndarray) -> None:
        """Add a depth increment (m) given at the base points."""
        if depth.shape != self.depth.shape:
            raise ValueError(f"depth increment has shape {depth.shape}, expected {self.depth.shape}")
        if np.any(depth < 0) or not np.all(np.isfinite(depth)):
            raise ValueError("a wear depth increment must be finite and non-negative")
        self.depth = self.depth + depth
        self._current = None


def untangle(y: np.ndarray, z: np.ndarray, max_iter: int = 200) -> tuple[np.ndarray, np.ndarray]:
    """Remove the loops and spikes that moving points inward along their normals makes at corners.

    At a convex corner (a kink, where the normals of the two faces differ) the faces offset inward
    cross each other and form a swallowtail; the worn surface is its outer boundary, so each loop is cut
    at the crossing of its two segments and each spike (a segment doubling back by more than 170
    degrees) loses its tip.
    """
    y, z = np.asarray(y, float), np.asarray(z, float)
    cos_lim = np.cos(np.radians(170.0))
    for _ in range(max_iter):
        dy, dz = np.diff(y), np.diff(z)
        seg = np.hypot(dy, dz)
        keep = np.ones(y.size, bool)
        keep[1:][seg <= 1e-12] = False
        if not keep.all():
            y, z = y[keep], z[keep]
            continue
        c = (dy[:-1] * dy[1:] + dz[:-1] * dz[1:]) / (seg[:-1] * seg[1:])
        spikes = np.flatnonzero(c < cos_lim)
        if spikes.size:
            k = int(spikes[0]) + 1
            y, z = np.delete(y, k), np.delete(z, k)
            continue
        i, j = _first_self_intersection(np.ascontiguousarray(y), np.ascontiguousarray(z))
        if i < 0:
            return y, z
        # intersection of segments i and j, then drop the loop between them
        p, r = np.array([y[i], z[i]]), np.array([dy[i], dz[i]])
        q, sv = np.array([y[j], z[j]]), np.array([dy[j], dz[j]])
        def cross(a, b):
            return a[0] * b[1] - a[1] * b[0]

        t = cross(q - p, sv) / cross(r, sv)
        x = p + t * r
        y = np.concatenate([y[: i + 1], [x[0]], y[j + 1:]])
        z = np.concatenate([z[: i + 1], [x[1]], z[j + 1:]])
    raise ValueError("could not remove the loops of a worn profile (wear deeper than the corner allows?)")


@dataclass
class SectionState:
    """A worn section: position along the route, side, and its rail components."""

    name: str
    x: float
    side: str
    components: list[ComponentState] = field(default_factory=list)

    def current_profiles(self) -> tuple[Profile, ...]:
        """The current (worn) profiles of the components."""
        return tuple(c.current() for c in self.components)

    @property
    def max_depth(self) -> float:
        """Largest total depth over the components (m)."""
        return max((float(c.depth.max()) for c in self.components), default=0.0)


def _deepest(increments: dict[str, list[np.ndarray]]) -> tuple[str, float]:
    """(section name, depth) of the largest depth in per-section, per-component increments ("", 0)."""
    best, name = 0.0, ""
    for sec, comps in increments.items():
        for d in comps:
            if d.size:
                m = float(np.max(d))
                if m > best:
                    best, name = m, sec
    return name, best


def max_increment(increments: dict[str, list[np.ndarray]]) -> float:
    """Largest depth in a set of per-section, per-component depth increments (m)."""
    return _deepest(increments)[1]


def deepest_section(increments: dict[str, list[np.ndarray]]) -> str:
    """Name of the section holding the largest depth of ``increments`` ("" if nothing wears): where
    the wear of an update interval is deepest, i.e. which section sets the interval's length."""
    return _deepest(increments)[0]
