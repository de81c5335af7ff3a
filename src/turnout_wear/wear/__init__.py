"""Wear stage: how much rail material one wheel passage removes, and where on the profile.

Models (chosen by name, :data:`WEAR_MODELS`): ``archard`` (Jendel's wear map), ``wear_index`` (USFD
T-gamma function), ``wear_work``, ``zobory`` and ``none``. Wear occurs only in the sliding cells of a
patch (:func:`sliding_mask`).

Every public module of this package is imported here (:meth:`~turnout_wear.registry.Registry.discover`):
a new model is one new module whose class registers itself.
"""

from turnout_wear.wear.base import (
    RAIL_U71MN,
    WEAR_MODELS,
    WHEEL_ER8,
    CellState,
    Material,
    PatchWear,
    cell_state,
    patch_wear,
    sliding_mask,
)
from turnout_wear.wear.mapping import (
    PassageWear,
    apply_wear,
    spread_on_grid,
    wear_by_component,
    wear_depth_against_y,
    wear_depth_on_profile,
)
from turnout_wear.wear.models import Archard, NoWear, WearIndex, WearWork, Zobory, make_wear_model

WEAR_MODELS.discover()

__all__ = [
    "WEAR_MODELS",
    "RAIL_U71MN",
    "WHEEL_ER8",
    "Archard",
    "CellState",
    "Material",
    "NoWear",
    "PassageWear",
    "PatchWear",
    "WearIndex",
    "WearWork",
    "Zobory",
    "apply_wear",
    "cell_state",
    "make_wear_model",
    "patch_wear",
    "sliding_mask",
    "spread_on_grid",
    "wear_by_component",
    "wear_depth_against_y",
    "wear_depth_on_profile",
]
