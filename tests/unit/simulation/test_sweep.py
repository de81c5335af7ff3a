"""Sweep files: grids and case lists, validated before anything runs (no cluster needed here)."""

import json

import numpy as np
import pytest

from turnout_wear.errors import RunExistsError, ScenarioError
from turnout_wear.simulation.sweep import (
    combine,
    load_sweep,
    parse_sweep,
    plan_cases,
    warm_up_worker,
    write_csv,
)

GRID = """
[sweep]
name = "speed-friction"
[base.run]
tonnage_Mt = 10.0
[grid]
"vehicle.speed_kmh" = [300.0, 350.0]
contact.friction = [0.3, 0.35, 0.4]
"""


def test_grid_is_the_full_product_in_row_major_order():
    sw = parse_sweep(GRID)
    assert sw.mode == "grid"
    assert sw.keys == ["vehicle.speed_kmh", "contact.friction"]
    assert len(sw.cases) == 2 * 3
    combos = [(c.scenario["vehicle.speed_kmh"], c.scenario["contact.friction"]) for c in sw.cases]
    assert combos == [(v, f) for v in (300.0, 350.0) for f in (0.3, 0.35, 0.4)]
    assert [c.index for c in sw.cases] == [(i, j) for i in range(2) for j in range(3)]
    # the base applies to every case; untouched keys keep the scenario defaults
    assert all(c.scenario["run.tonnage_Mt"] == 10.0 for c in sw.cases)
    assert all(c.scenario["wear.model"] == "wear_work" for c in sw.cases)
    assert len({c.id for c in sw.cases}) == 6


def test_case_list_with_ids_and_nested_keys():
    sw = parse_sweep("""
[[cases]]
id = "traction"
vehicle.model = "traction"
[[cases]]
"vehicle.model" = "traditional"
"wear.model" = "archard"
""")
    assert sw.mode == "cases"
    assert sw.keys == ["vehicle.model", "wear.model"]
    assert sw.cases[0].id == "traction"
    assert sw.cases[1].id == "vehicle-model-traditional__wear-model-archard"  # 'model' is ambiguous
    assert sw.cases[1].scenario["wear.model"] == "archard"


def test_base_scenario_file_relative_to_the_sweep_file(tmp_path):
    (tmp_path / "base.toml").write_text("[run]\ntonnage_Mt = 7.0\n[contact]\nfriction = 0.3\n")
    p = tmp_path / "s.toml"
    p.write_text('[sweep]\nbase = "base.toml"\n[base.contact]\nfriction = 0.32\n'
                 '[grid]\n"run.update_step_mm" = [0.05, 0.025]\n')
    sw = load_sweep(p)
    assert [c.scenario["run.tonnage_Mt"] for c in sw.cases] == [7.0, 7.0]
    assert [c.scenario["contact.friction"] for c in sw.cases] == [0.32, 0.32]  # inline wins over the file
    assert [c.scenario["run.update_step_mm"] for c in sw.cases] == [0.05, 0.025]


@pytest.mark.parametrize("text, field, words", [
    ('[grid]\n"vehicle.sped_kmh" = [300.0]\n', "vehicle.sped_kmh", "vehicle.speed_kmh"),
    ('[grid]\n"contact.friction" = [0.3, 1.5]\n', "contact.friction", "<= 1"),
    ('[grid]\n"wear.model" = ["wear_work", "archerd"]\n', "wear.model", "archard"),
    ('[grid]\n"vehicle.speed_kmh" = 300.0\n', "vehicle.speed_kmh", "non-empty list"),
    ('[grid]\n"vehicle.speed_kmh" = [300.0, 300.0]\n', "vehicle.speed_kmh", "repeated"),
    ('[[cases]]\n"turnout.route" = "curved"\n', "turnout.route", "diverging"),
    ('[[cases]]\nid = "a"\n[[cases]]\nid = "a"\n', "cases[1].id", "duplicate"),
    ('[[cases]]\nid = "a/b"\n', "cases[0].id", "valid case id"),
    ('[base.run]\ntonnage_Mt = -1.0\n[grid]\n"contact.friction" = [0.3]\n', "run.tonnage_Mt", "base"),
    ('[sweep]\nbsae = "x"\n[grid]\n"contact.friction" = [0.3]\n', "sweep.bsae", "unknown"),
    ('[grid]\n"contact.friction" = [0.3]\n[[cases]]\nid = "a"\n', "grid", "exactly one"),
    ('[axes]\n"contact.friction" = [0.3]\n', "axes", "unknown sweep table"),
])
def test_bad_sweeps_name_the_key(text, field, words):
    with pytest.raises(ScenarioError) as exc:
        parse_sweep(text, "sweep.toml")
    assert exc.value.field == field
    assert words in str(exc.value)


def test_a_bad_case_anywhere_fails_before_anything_runs(tmp_path):
    # the last grid value is invalid: parsing fails, so no case directory can have been made
    with pytest.raises(ScenarioError):
        parse_sweep('[grid]\n"run.update_step_mm" = [0.05, 0.02, 2.0]\n')


def _fake_summary(depths, tonnage):
    rates = list(np.diff(depths) / np.diff(tonnage))
    return {"sections": {"s1": {"max_depth_mm": depths[-1], "wear_range_mm": [-5.0, 6.0],
                                "wear_rate_mm_per_Mt": rates, "snapshot_tonnage_Mt": tonnage,
                                "max_depth_at_snapshots_mm": depths, "n_updates": 3}},
            "tonnage_Mt": tonnage[-1], "n_updates": 3, "run_time_s": 1.0}


def test_combine_places_each_case_at_its_grid_position_and_marks_failures(tmp_path):
    sw = parse_sweep('[grid]\n"vehicle.speed_kmh" = [300.0, 350.0]\n"vehicle.model" = ["traction", "traditional"]\n')
    summaries, records = {}, {}
    for k, c in enumerate(sw.cases):
        records[c.id] = {"status": "complete", "error": ""}
        if k == 3:
            records[c.id] = {"status": "failed", "error": "ContactLossError: flange climb"}
            continue
        summaries[c.id] = _fake_summary([0.0, 0.1 * (k + 1), 0.15 * (k + 1)], [0.0, 5.0, 10.0])
    ds = combine(sw, summaries, records)
    assert ds["max_depth_mm"].dims == ("vehicle.speed_kmh", "vehicle.model", "section")
    v = ds["max_depth_mm"].sel({"vehicle.speed_kmh": 350.0, "vehicle.model": "traction", "section": "s1"})
    assert float(v) == pytest.approx(0.15 * 3)
    r = ds["wear_rate_mm_per_Mt"].sel({"vehicle.speed_kmh": 300.0, "vehicle.model": "traditional", "section": "s1"})
    np.testing.assert_allclose(r.values, [0.2 / 5, 0.1 / 5])
    bad = ds.sel({"vehicle.speed_kmh": 350.0, "vehicle.model": "traditional"})
    assert str(bad["status"].values) == "failed" and np.isnan(bad["max_depth_mm"].values).all()
    ds.to_netcdf(tmp_path / "s.nc", engine="h5netcdf")  # dotted dimension names are valid NetCDF
    write_csv(ds, sw.keys, tmp_path / "s.csv")
    rows = (tmp_path / "s.csv").read_text().splitlines()
    assert rows[0].startswith("case_id,status,vehicle.speed_kmh,vehicle.model,section,max_depth_mm")
    assert "wear_rate_mm_per_Mt_0-5Mt" in rows[0] and "wear_rate_mm_per_Mt_5-10Mt" in rows[0]
    assert len(rows) == 1 + 4 and "flange climb" in rows[-1]


def test_plan_refuses_a_directory_holding_another_scenario(tmp_path):
    sw = parse_sweep('[[cases]]\nid = "a"\n"contact.friction" = 0.3\n')
    d = tmp_path / "cases" / "a"
    d.mkdir(parents=True)
    from turnout_wear.simulation.scenario import default_scenario, write_scenario

    write_scenario(default_scenario(), d / "scenario.toml")  # friction 0.35, not 0.3
    (d / "run.json").write_text(json.dumps({"status": "complete"}))
    (d / "summary.json").write_text(json.dumps({"sections": {}}))
    with pytest.raises(RunExistsError):
        plan_cases(sw, tmp_path)
    assert plan_cases(sw, tmp_path, force=True) == {"a": "run"}
    write_scenario(sw.cases[0].scenario, d / "scenario.toml")
    assert plan_cases(sw, tmp_path) == {"a": "skip"}


def test_sweep_command_refuses_a_bad_key_before_starting_a_cluster(tmp_path):
    import subprocess
    import sys
    from pathlib import Path

    p = tmp_path / "s.toml"
    p.write_text('[grid]\n"contact.fricton" = [0.3, 0.4]\n')
    tw = str(Path(sys.executable).with_name("turnout-wear"))
    res = subprocess.run([tw, "sweep", str(p), "--out", str(tmp_path / "out")], capture_output=True, text=True,
                         timeout=60)
    assert "contact.fricton" in res.stderr and "did you mean contact.friction" in res.stderr
    assert not (tmp_path / "out").exists()
    assert res.returncode == 2


def test_warm_up_of_an_engine_named_by_the_user_that_does_not_load_is_a_typed_error():
    """Not a silent no-op: the name given with --engine does not import (say, on a remote worker)."""
    with pytest.raises(ScenarioError, match="--engine.*no_such_engine_module"):
        warm_up_worker("no_such_engine_module:build_run")
