"""Normal contact: Hertz (:mod:`.hertz`, :mod:`.models`) and semi-Hertz (:mod:`.semi_hertz`) models and
Kalker's exact one (:mod:`turnout_wear.contact.exact.normal`), chosen by name from :data:`NORMAL_MODELS`
(``hertz``, ``kik_piotrowski``, ``stripes``, ``kalker_exact``).

Every public module of this package is imported here (:meth:`~turnout_wear.registry.Registry.discover`):
a new model is one new module whose class registers itself.
"""

from turnout_wear.contact.normal.base import NORMAL_MODELS
from turnout_wear.contact.normal.models import split_load

NORMAL_MODELS.discover()

__all__ = ["NORMAL_MODELS", "split_load"]
