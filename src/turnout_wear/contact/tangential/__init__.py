"""Tangential contact models (creep forces), one interface, chosen by name from :data:`TANGENTIAL_MODELS`.

``fastsim`` (Kalker 1982, strip-wise on any patch), ``kalker_linear``, ``polach``,
``shen_hedrick_elkins``, ``kalker_exact`` (Kalker's exact theory, :mod:`turnout_wear.contact.exact`) and
``none``.

Every public module of this package is imported here (:meth:`~turnout_wear.registry.Registry.discover`):
a new model is one new module whose class registers itself.
"""

from turnout_wear.contact.tangential.base import TANGENTIAL_MODELS, solve_tangential

TANGENTIAL_MODELS.discover()

__all__ = ["TANGENTIAL_MODELS", "solve_tangential"]
