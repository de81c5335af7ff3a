"""What the wear engine refuses, and how it says so."""

from __future__ import annotations

import pytest

from turnout_wear.simulation.engine import build_run
from turnout_wear.simulation.scenario import default_scenario


def test_sections_of_one_side_only_are_refused_naming_the_position():
    sc = default_scenario().with_overrides({"dynamics.model": "quasi_static", "turnout.section_spacing_mm": 3000.0})
    setup = build_run(sc)
    left = [s for s in setup.sections if s.side == "left"][:2]
    with pytest.raises(ValueError, match="both sides"):
        setup.engine.wear_per_passage(left)
