"""Rigid wheel-rail contact geometry: multi-point contact search, contact tables, equivalent conicity.

Public API (``docs/architecture.md``, the ``contact.geometry`` row): :class:`WheelsetGeometry`,
:class:`TrackSection`, :func:`contact_points` -> :class:`WheelsetContact`, :func:`contact_table` ->
:class:`ContactTable`, :func:`turnout_tables` -> :class:`TurnoutContactTables`, :class:`StackedTables`,
:func:`interp_stacked` (numba), :func:`equivalent_conicity`. Method: ``docs/decisions/contact-geometry.md``.
"""

from turnout_wear.contact.geometry.conicity import equivalent_conicity
from turnout_wear.contact.geometry.kernels import K_SLOTS, interp_stacked
from turnout_wear.contact.geometry.search import WheelsetContact, contact_points
from turnout_wear.contact.geometry.tables import (
    ContactTable,
    StackedTables,
    TurnoutContactTables,
    cache_dir,
    contact_table,
    turnout_section,
    turnout_tables,
)
from turnout_wear.contact.geometry.wheelset import TrackSection, WheelsetGeometry, gauge_point

__all__ = [
    "K_SLOTS",
    "ContactTable",
    "StackedTables",
    "TrackSection",
    "TurnoutContactTables",
    "WheelsetContact",
    "WheelsetGeometry",
    "cache_dir",
    "contact_points",
    "contact_table",
    "equivalent_conicity",
    "gauge_point",
    "interp_stacked",
    "turnout_section",
    "turnout_tables",
]
