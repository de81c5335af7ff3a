"""Contact tables along a turnout route on the *current* (worn) profiles, for the dynamics of the wear loop.

:class:`RouteTables` holds the new-profile tables of one wheelset, turnout and route
(:func:`~turnout_wear.contact.geometry.table_cache.cached_route_tables`: every ``dx`` along the route and
at the worn sections, refined to 0.025 m where the geometry changes fast; computed once per run, or read
from the on-disk cache) and stacks them with the tables of the worn sections
(:meth:`RouteTables.stacked`): at a worn section its own table on the current profiles; between worn
sections the new-profile table with the wear of its two neighbours interpolated at table level
(:func:`~turnout_wear.contact.geometry.component_tables.wear_corrected`: gaps and rigid position); outside
them the new-profile table. One slot per rail component and wheel zone
(:mod:`turnout_wear.contact.geometry.component_tables`).
"""

from __future__ import annotations

from collections.abc import Callable, Sequence

import numpy as np

from turnout_wear.contact.geometry import component_tables as ct
from turnout_wear.contact.geometry import table_cache as tc
from turnout_wear.contact.geometry.tables import turnout_section

#: Section spacing of the new-profile tables away from the worn sections (m).
ROUTE_DX = 0.5
#: Lateral shifts of the tables (m).
ROUTE_Y = np.arange(-0.015, 0.015001, 0.0005)
#: Name of the wear loop's route tables in the cache key (the key of the tables cached so far).
CACHE_LABEL = "route tables"


class RouteTables:
    """New-profile tables of a route, and their stack with the tables of the worn sections.

    Parameters
    ----------
    wheelset : WheelsetGeometry
    turnout : Turnout
    route : {"straight", "diverging"}
    y : ndarray
        Lateral grid (m).
    dx : float
        Section spacing of the new-profile tables (m).

    Attributes
    ----------
    plain : dict or None
        Position (m) -> new-profile :class:`~turnout_wear.contact.geometry.component_tables.ComponentTable`,
        made by the first :meth:`stacked` (None before; set it to None to build them again).
    cached : bool
        Whether :attr:`plain` came from the on-disk cache.
    """

    def __init__(self, wheelset, turnout, route: str, y: np.ndarray = ROUTE_Y, dx: float = ROUTE_DX):
        self.wheelset = wheelset
        self.turnout = turnout
        self.route = route
        self.y = y
        self.dx = dx
        self.plain: dict | None = None
        self.cached = False

    def new_table(self, x: float):
        """The new-profile table of the turnout's section at ``x`` (m)."""

        return ct.component_table(self.wheelset, turnout_section(self.turnout, x, self.route), self.y)

    def stacked(self, worn: Sequence[tuple[float, object, tuple]], map_fn: Callable | None = None):
        """The tables of the whole route with the worn sections ``worn`` (sorted by position).

        Parameters
        ----------
        worn : sequence of (x, TrackSection, labels)
            Position (m), the section on the current profiles and its component labels per side
            (``(left labels, right labels)``).
        map_fn : callable, optional
            ``map_fn(fn, items) -> list``: how the tables of many sections are computed (e.g. a parallel
            map); default serial.

        Returns
        -------
        ComponentStackedTables
        """

        def pmap(fn, items):
            return list(map_fn(fn, items)) if map_fn is not None else [fn(v) for v in items]

        xs = [float(x) for x, _, _ in worn]
        if self.plain is None:
            length = float(self.turnout.route_length(self.route))
            grid = [float(x) for x in np.arange(0.0, length + 1e-9, self.dx)]
            # the same for every run of this wheel, turnout and route: computed once, then read from disk
            self.plain, self.cached = tc.cached_route_tables(
                CACHE_LABEL, self.wheelset, self.turnout, self.route, self.y, sorted(set(grid) | set(xs)),
                map_fn=map_fn)

        def worn_table(item):
            _, section, labels = item
            return ct.component_table(self.wheelset, section, self.y, labels=labels)

        tabs_worn = dict(zip(xs, pmap(worn_table, list(worn)), strict=True))
        plain = self.plain
        for x in tabs_worn:
            if x not in plain:  # worn sections the cache has not seen: their new-profile table
                plain[x] = self.new_table(x)
        wx = np.array(sorted(tabs_worn))
        tabs = dict(tabs_worn)
        for x, tab in plain.items():
            if x in tabs_worn:
                continue
            if wx[0] < x < wx[-1]:
                i = int(np.searchsorted(wx, x))
                xa, xb = float(wx[i - 1]), float(wx[i])
                w = (x - xa) / (xb - xa)
                tabs[x] = ct.wear_corrected(tab, [(1.0 - w, tabs_worn[xa], plain[xa]),
                                                  (w, tabs_worn[xb], plain[xb])])
            else:
                tabs[x] = tab
        order = sorted(tabs)
        return ct.stack_components(np.asarray(order, float), [tabs[x] for x in order])
