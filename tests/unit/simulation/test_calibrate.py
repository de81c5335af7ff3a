"""Calibration recovers the factor of a known power law D = c f^k (closed form)."""

import pytest

from turnout_wear.simulation.calibrate import fit_coefficient_scale
from turnout_wear.simulation.scenario import default_scenario

#: A section of the CN18 design: the scenario refuses a report section the turnout does not have.
SECTION = "straight_4821"


def fake_runner(c, k):
    def runner(sc, out, force=True):
        f = sc["wear.coefficient_scale"]
        return {"sections": {SECTION: {"max_depth_mm": c * f**k}}}

    return runner


@pytest.mark.parametrize("k", [1.0, 0.8, 1.2])
def test_secant_on_log_depth_recovers_a_power_law(tmp_path, k):
    c, target = 0.25, 0.44
    res = fit_coefficient_scale(default_scenario(), target, SECTION, tmp_path, runner=fake_runner(c, k), rtol=1e-3)
    assert res.factor == pytest.approx((target / c) ** (1 / k), rel=2e-3)
    assert res.sensitivity == pytest.approx(k, rel=1e-6)
    assert (tmp_path / "calibrated.toml").exists()
