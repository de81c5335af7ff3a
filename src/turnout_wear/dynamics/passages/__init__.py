"""Passage models: the state of every wheel as it crosses every worn section during one passage.

Chosen by name from :data:`PASSAGE_MODELS` (``dynamics.model``):

* ``multibody`` (:mod:`.multibody`): the vehicle-turnout dynamics (:mod:`turnout_wear.dynamics`) of the
  4-car unit, run on contact tables of the *current* (worn) sections over varied track irregularity;
  per section and wheel it gives the wheelset's lateral displacement and yaw, and per contact the
  normal load and creepages.
* ``quasi_static`` (:mod:`.quasi_static`): a screening model without time integration: centred wheelsets
  at Gauss-Hermite lateral positions, static loads, kinematic creepages.

Both take plain data and return :class:`~.base.PassageRecords` (:mod:`.base` states the interface); the
simulation stage turns them into patches and wear. Every public module of this package is imported here
(:meth:`~turnout_wear.registry.Registry.discover`): a new model is one new module whose class registers
itself.
"""

from turnout_wear.dynamics.passages.base import (
    PASSAGE_MODELS,
    ContactState,
    PassageConfig,
    PassageInputs,
    PassageRecords,
    PassageSection,
    WheelPass,
    gauss_hermite_positions,
    kinematic_creepages,
)

PASSAGE_MODELS.discover()

__all__ = [
    "PASSAGE_MODELS",
    "ContactState",
    "PassageConfig",
    "PassageInputs",
    "PassageRecords",
    "PassageSection",
    "WheelPass",
    "gauss_hermite_positions",
    "kinematic_creepages",
]
