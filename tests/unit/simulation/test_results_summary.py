"""``summary.json`` is valid JSON (RFC 8259: no NaN, no Infinity): non-finite numbers are written as
null, and the file says where and why."""

import json
import math

import numpy as np
import pytest
import xarray as xr

from turnout_wear.simulation import _analytic
from turnout_wear.simulation.api import run_scenario
from turnout_wear.simulation.results import NULL_REASON, write_summary
from turnout_wear.simulation.scenario import default_scenario


def _strict_load(text: str):
    def refuse(name):
        raise AssertionError(f"invalid JSON constant {name}")

    return json.loads(text, parse_constant=refuse)


def _empty_dataset():
    return xr.Dataset({"reported": (("section",), np.array([False]))}, coords={"section": ["x000_left"]})


def test_nan_and_infinity_are_written_as_null_with_the_reason(tmp_path):
    extra = {"run_time_s": float("nan"), "stage_time_s": {"dynamics": float("inf"), "wear": 1.5},
             "rates": [1.0, float("-inf"), np.float64("nan")], "n_updates": np.int64(3)}
    p = tmp_path / "summary.json"
    summary = write_summary(_empty_dataset(), p, extra)
    data = _strict_load(p.read_text())
    assert data["run_time_s"] is None
    assert data["stage_time_s"] == {"dynamics": None, "wear": 1.5}
    assert data["rates"] == [1.0, None, None]
    assert data["n_updates"] == 3
    assert data["null_values"] == {"run_time_s": "nan", "stage_time_s.dynamics": "inf", "rates[1]": "-inf",
                                   "rates[2]": "nan"}
    assert data["null_reason"] == NULL_REASON and "JSON cannot hold" in NULL_REASON
    assert summary == data


def test_a_finite_summary_has_no_null_keys(tmp_path):
    p = tmp_path / "summary.json"
    write_summary(_empty_dataset(), p, {"run_time_s": 1.0})
    data = _strict_load(p.read_text())
    assert "null_values" not in data and "null_reason" not in data


def test_a_run_whose_results_hold_nan_writes_valid_json(tmp_path, monkeypatch):
    """End to end: a rate over a zero-tonnage snapshot interval is NaN; the run's summary.json stays
    valid JSON."""
    import turnout_wear.simulation.results as results

    real = results.wear_rates

    def rates_with_nan(tonnage, max_depth):
        r = real(tonnage, max_depth)
        return [math.nan] + list(r[1:]) if r else [math.nan]

    monkeypatch.setattr(results, "wear_rates", rates_with_nan)
    sc = default_scenario().with_overrides({"run.tonnage_Mt": 2.0, "run.snapshot_every_Mt": 1.0})
    summary = run_scenario(sc, tmp_path / "run", engine_factory=_analytic.build_run)
    data = _strict_load((tmp_path / "run" / "summary.json").read_text())
    name = next(iter(data["sections"]))
    assert data["sections"][name]["wear_rate_mm_per_Mt"][0] is None
    assert f"sections.{name}.wear_rate_mm_per_Mt[0]" in data["null_values"]
    assert summary["sections"][name]["max_depth_mm"] == pytest.approx(data["sections"][name]["max_depth_mm"])
