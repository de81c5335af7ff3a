"""The registry of the normal contact models.

Every model is a frozen dataclass registered in :data:`NORMAL_MODELS` (the contract:
:mod:`turnout_wear.registry`); an instance is called as ``model.solve(cp, N, E, nu, ns=..., nx=...)``
with a :class:`~turnout_wear.contact.patch.ContactPoint` and its normal load ``N`` (N) and returns a
:class:`~turnout_wear.contact.patch.ContactPatch`.
"""

from __future__ import annotations

from turnout_wear.registry import Registry

#: Normal contact models, chosen by name (``contact.normal``): every public module of this package and
#: Kalker's exact model (:mod:`turnout_wear.contact.exact.normal`).
NORMAL_MODELS = Registry(
    "normal model",
    field="contact.normal",
    params_field="contact.normal_params",
    requires=("solve",),
    sources=("turnout_wear.contact.normal", "turnout_wear.contact.exact.normal"),
)
