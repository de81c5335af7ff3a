"""Plain-track contact tables from the geometry stage's rigid contact search.

A stop-gap until ``contact_table(...).stack()`` of :mod:`turnout_wear.contact.geometry` exists: for each
lateral shift ``y`` it calls :func:`turnout_wear.contact.geometry.contact_points` and packs the points
into the ``StackedTables`` layout (slots filled per side in the order the search returns them, at most
three).

Limitation (shared with any table that has no near points): when the rigid solution moves from the
tread to the flange, the tread point it leaves is not reported with its (positive) gap, so the elastic
model cannot carry load on tread and flange at once; flange contact therefore comes out too stiff. Use
these tables for tread-contact runs (straight track, stability); turnout runs need the geometry stage's
tables with near points.
"""

from __future__ import annotations

import numpy as np

from turnout_wear.contact.geometry import TrackSection, WheelsetGeometry, contact_points
from turnout_wear.dynamics.analytic_tables import K_SLOTS, StackedTables
from turnout_wear.profiles import builtin_profile


def plain_track_tables(wheel: str = "LMA", rail: str = "CHN60", y=None, cant: float | None = None) -> StackedTables:
    """Tables of built-in ``wheel`` on built-in ``rail`` (both sides), plain track.

    Parameters
    ----------
    wheel, rail : str
        Built-in profile names (:func:`turnout_wear.profiles.builtin_profile`).
    y : array_like, optional
        Lateral shifts (m); default -12..12 mm in 0.25 mm.
    cant : float, optional
        Rail cant (rad); default the geometry stage's (1:40).
    """

    y = np.arange(-0.012, 0.012001, 0.00025) if y is None else np.asarray(y, float)
    ws = WheelsetGeometry(builtin_profile(wheel))
    kw = {} if cant is None else {"cant": cant}
    sec = TrackSection(right=(builtin_profile(rail),), **kw)
    shp = (1, y.size, 2, K_SLOTS)
    f = {k: np.zeros(shp) for k in StackedTables._fields if k not in ("x", "y", "roll", "dz", "status")}
    f["status"] = np.zeros((1, y.size))
    roll = np.zeros((1, y.size))
    dz = np.zeros((1, y.size))
    for j, yy in enumerate(y):
        c = contact_points(ws, sec, float(yy), gap_function=False)
        roll[0, j] = c.roll
        dz[0, j] = c.dz
        for s, side in enumerate(("left", "right")):
            pts = sorted(c.side(side), key=lambda p: p.gap)[:K_SLOTS]
            pts.sort(key=lambda p: -p.y_wheel)
            for k, p in enumerate(pts):
                f["active"][0, j, s, k] = 1.0
                f["y_wheel"][0, j, s, k] = p.y_wheel
                f["y_rail"][0, j, s, k] = p.y_rail
                f["z_rail"][0, j, s, k] = p.z_rail
                f["angle"][0, j, s, k] = p.angle
                f["rolling_radius"][0, j, s, k] = p.rolling_radius
                f["gap"][0, j, s, k] = p.gap
                f["A"][0, j, s, k] = p.A
                f["B"][0, j, s, k] = p.B
                f["rail_index"][0, j, s, k] = p.rail_index
    return StackedTables(np.zeros(1), y, roll, dz, **f)
