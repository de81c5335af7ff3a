"""Every registered model cites its literature, so a run can record which papers it used; a model that
switches a stage off ("none") cites what it stands in for."""

import pytest

from turnout_wear.contact.normal import NORMAL_MODELS
from turnout_wear.contact.tangential import TANGENTIAL_MODELS
from turnout_wear.dynamics.contact_law import DYNAMICS_CREEP_LAWS
from turnout_wear.smoothing import SMOOTHERS
from turnout_wear.wear import WEAR_MODELS

FAMILIES = {
    "normal": NORMAL_MODELS,
    "tangential": TANGENTIAL_MODELS,
    "wear": WEAR_MODELS,
    "smoothing": SMOOTHERS,
    "dynamics_creep_law": DYNAMICS_CREEP_LAWS,
}


@pytest.mark.parametrize("family, name", [(f, n) for f, reg in FAMILIES.items() for n in reg.names()])
def test_every_model_has_references(family, name):
    refs = FAMILIES[family].get(name).references
    assert isinstance(refs, tuple)
    assert len(refs) >= 1 and all(isinstance(r, str) and len(r) > 20 for r in refs)
