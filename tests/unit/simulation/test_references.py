"""The literature of a run's models reaches summary.json."""

from __future__ import annotations

import pytest

from turnout_wear.simulation.scenario import default_scenario


def test_references_cover_every_model_family_of_a_multibody_run():
    """summary.json's references: contact, wear and smoothing models, the passage model, the dynamics'
    creep law and the irregularity spectrum, each with at least one entry naming its source."""
    from turnout_wear.simulation.models import Models, run_references

    sc = default_scenario()
    refs = run_references(sc, Models.from_scenario(sc))
    assert set(refs) == {
        "normal",
        "tangential",
        "wear",
        "smoothing",
        "passage",
        "dynamics_creep_law",
        "irregularity",
    }
    assert all(v and all(isinstance(r, str) and len(r) > 20 for r in v) for v in refs.values())
    assert any("Shen" in r for r in refs["dynamics_creep_law"])
    off = sc.with_overrides({"dynamics.irregularity": "none"})
    assert "irregularity" not in run_references(off, Models.from_scenario(off))


@pytest.mark.parametrize(
    "overrides",
    [
        {},
        {"dynamics.model": "quasi_static"},
        {"contact.tangential": "none", "wear.model": "none", "smoothing.method": "none"},
    ],
)
def test_no_model_family_of_a_run_has_an_empty_list(overrides):
    """Every model a run uses is cited, the null models and a quasi-static passage included (which runs no
    dynamics, so cites no creep law of it)."""
    from turnout_wear.simulation.models import Models, run_references

    sc = default_scenario().with_overrides(overrides)
    refs = run_references(sc, Models.from_scenario(sc))
    assert {"normal", "tangential", "wear", "smoothing", "passage"} <= set(refs)
    assert ("dynamics_creep_law" in refs) == (sc["dynamics.model"] == "multibody")
    assert all(v and all(isinstance(r, str) and len(r) > 20 for r in v) for v in refs.values())
