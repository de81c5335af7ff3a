"""Contact tables and curvature for a run over a turnout route.

Uses the turnout stage (``turnout_wear.turnout.builtin_turnout``) for the route curvature and the
contact-geometry stage for the tables of LMA wheels on the turnout's rails: per-component tables with
slots of consistent identity, refined in the switch and frog transfer zones
(:func:`turnout_wear.contact.geometry.component_tables.component_route_tables`); ``tables="analytic"``
uses the analytic two-circle model of :mod:`turnout_wear.dynamics.analytic_tables` (no flange, no
switch or frog) instead; the label says which.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from turnout_wear.contact.geometry import WheelsetGeometry
from turnout_wear.contact.geometry import component_tables as ct
from turnout_wear.contact.geometry.table_cache import cached_route_tables
from turnout_wear.dynamics.analytic_tables import arc_tables
from turnout_wear.errors import ScenarioError
from turnout_wear.profiles import builtin_profile
from turnout_wear.turnout import builtin_turnout

ROUTES = ("straight", "diverging")
DEFAULT_Y = np.arange(-0.015, 0.015001, 0.0005)


@dataclass(frozen=True)
class RouteSetup:
    """What :func:`turnout_wear.dynamics.simulate.simulate` needs for a route.

    Attributes
    ----------
    tables : StackedTables
    kappa : (ndarray, ndarray)
        Curvature knots along ``x`` (m, 1/m).
    x_start, x_end : float
        Route extent covered by the tables (m).
    label : str
        Where the tables come from.
    """

    tables: object
    kappa: tuple[np.ndarray, np.ndarray]
    x_start: float
    x_end: float
    label: str


def _turnout(name: str):

    return builtin_turnout(name)


def _kappa_from_turnout(turnout, route: str):
    if route == "straight":
        return np.array([0.0]), np.array([0.0])
    lc = turnout.layout.lead_curve
    k = lc.sign / lc.radius
    s = [lc.start, lc.start + lc.transition, lc.end, lc.end + 1e-6]
    return np.array(s), np.array([0.0, k, k, 0.0])


def _geometry_tables(turnout, route: str, y: np.ndarray, dx: float, map_fn=None):
    """Measured-profile turnout tables from the geometry stage: the sections every ``dx`` refined in the
    switch and frog transfer zones (:func:`~turnout_wear.contact.geometry.table_cache.cached_route_tables`),
    the same for every call with this wheel, turnout, route and grid: computed once, then read."""

    ws = WheelsetGeometry(builtin_profile("LMA"))
    length = float(turnout.route_length(route))
    xs = [float(v) for v in np.arange(0.0, length + 1e-9, dx)]
    tabs, _ = cached_route_tables("dynamics route tables", ws, turnout, route, y, xs, map_fn=map_fn)
    order = sorted(tabs)
    return ct.stack_components(np.asarray(order), [tabs[v] for v in order])


def route_setup(route: str, turnout: str = "CN18", tables: str = "auto", y=None, dx: float = 0.5,
                map_fn=None) -> RouteSetup:
    """Tables and curvature for ``route`` through the built-in turnout.

    Parameters
    ----------
    route : {"straight", "diverging"}
    turnout : str
        Built-in turnout name.
    tables : {"auto", "analytic"}
        ``auto``: the geometry stage's tables of the LMA wheel on the turnout's rails;
        ``analytic``: the two-circle plain-track tables.
    y : array_like, optional
        Lateral grid of the tables (m).
    dx : float
        Longitudinal spacing of table sections (m).
    map_fn : callable, optional
        ``map_fn(fn, items) -> list``: how the tables of many sections are computed (e.g. a parallel
        map); default serial.
    """
    if route not in ROUTES:
        raise ScenarioError("route", f"unknown route {route!r} (valid: {', '.join(ROUTES)})")
    if tables not in ("auto", "analytic"):
        raise ScenarioError("tables", f"unknown tables {tables!r} (valid: auto, analytic)")
    y = DEFAULT_Y if y is None else np.asarray(y, float)
    to = _turnout(turnout)
    kappa = _kappa_from_turnout(to, route)
    if tables == "auto":
        st = _geometry_tables(to, route, y, dx, map_fn)
        return RouteSetup(st, kappa, float(st.x[0]), float(st.x[-1]), f"{turnout} {route}: LMA on turnout rails")
    label = ("analytic two-circle tables (plain track, no switch/frog, no flange); "
             f"curvature of {turnout} {route} route")
    return RouteSetup(arc_tables(y=y), kappa, 0.0, float(to.route_length(route)), label)
