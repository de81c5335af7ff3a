"""Distances between profiles, for comparing a profile with a reference coordinate set."""

from __future__ import annotations

import numpy as np
from scipy.spatial import cKDTree

from turnout_wear.profiles.model import Profile


def distance_to_profile(profile: Profile, y, z) -> np.ndarray:
    """Shortest distance (m) from the points ``(y, z)`` (m) to the polyline of ``profile``.

    For each point the nearest vertex is found (k-d tree) and the distance to the two segments
    meeting there is taken, which is the exact point-to-polyline distance whenever the nearest
    segment ends at the nearest vertex (always so for polylines sampled finer than their radius of
    curvature). This is the *normal* distance for points off the interior of a segment.
    """
    q = np.column_stack([np.asarray(y, float).ravel(), np.asarray(z, float).ravel()])
    p = np.column_stack([profile.y, profile.z])
    _, k = cKDTree(p).query(q)
    best = np.full(q.shape[0], np.inf)
    for off in (-1, 0):
        i = np.clip(k + off, 0, p.shape[0] - 2)
        a, b = p[i], p[i + 1]
        ab = b - a
        t = np.clip(np.einsum("ij,ij->i", q - a, ab) / np.einsum("ij,ij->i", ab, ab), 0.0, 1.0)
        d = np.hypot(*(q - (a + t[:, None] * ab)).T)
        best = np.minimum(best, d)
    return best.reshape(np.shape(y))
