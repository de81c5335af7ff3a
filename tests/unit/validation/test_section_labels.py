"""`turnout-wear run-info` and `validate --list`: the labels `validate --section` takes, on a small
results file of the run layout (turnout_wear.simulation.results), and the error for an unknown label."""

import json

import numpy as np
import pytest
import xarray as xr
from click.testing import CliRunner
from validation_cases import measured_profile, rail_head, write_results

from turnout_wear.cli.main import cli
from turnout_wear.profiles import write_profile
from turnout_wear.validation.sections import (
    MAX_LISTED,
    read_run_info,
    results_path,
    shell_quote,
    unknown_section_message,
)

#: label, x (m), side, component, reported: file order as the loop writes it (by position, left first)
ENTRIES = [
    ("x000000_left", 0.0, "left", "stock rail", False),
    ("x000000_right", 0.0, "right", "switch rail", False),
    ("x000000_right/stock rail", 0.0, "right", "stock rail", False),
    ("straight_4821", 4.821, "right", "switch rail", True),
    ("straight_4821/stock rail", 4.821, "right", "stock rail", True),
]
DEPTH_LAST = [0.003, 0.0, 0.004, 0.0147, 0.0]  # mm at the last snapshot


def write_run(directory, entries=ENTRIES):
    """A run directory holding a results.nc of the run layout (new profile: the constructed head)."""
    directory.mkdir(parents=True, exist_ok=True)
    head = rail_head(step=1e-3)
    n, ne = head.n_points, len(entries)
    t = np.array([0.0, 0.5, 1.0])
    depth = np.zeros((ne, t.size, n))
    for i in range(ne):
        depth[i, :, n // 2] = np.array([0.0, 0.5, 1.0]) * DEPTH_LAST[i % len(DEPTH_LAST)]
    yy = np.tile(head.y * 1e3, (ne, 1))
    zz = np.tile(head.z * 1e3, (ne, 1))
    ds = xr.Dataset(
        {
            "y_mm": (("section", "point"), yy),
            "z_new_mm": (("section", "point"), zz),
            "depth_mm": (("section", "tonnage_Mt", "point"), depth),
            "y_worn_mm": (("section", "tonnage_Mt", "point"), np.repeat(yy[:, None], t.size, 1)),
            "z_worn_mm": (("section", "tonnage_Mt", "point"), np.repeat(zz[:, None], t.size, 1) - depth),
            "max_depth_mm": (("section", "tonnage_Mt"), depth.max(axis=2)),
            "x_m": (("section",), np.array([e[1] for e in entries])),
            "side": (("section",), np.array([e[2] for e in entries])),
            "component": (("section",), np.array([e[3] for e in entries])),
            "reported": (("section",), np.array([e[4] for e in entries])),
        },
        coords={"section": np.array([e[0] for e in entries]), "tonnage_Mt": t},
        attrs={"route": "straight", "model": "traction", "speed_kmh": 350.0, "tonnage_target_Mt": 1.0,
               "stopped_reason": "tonnage reached",
               "models": json.dumps({"passage": "quasi_static", "wear": "wear_work"})},
    )
    ds.to_netcdf(directory / "results.nc", engine="h5netcdf")
    (directory / "run.json").write_text(json.dumps({"status": "complete"}))
    return directory


@pytest.fixture
def run_dir(tmp_path):
    return write_run(tmp_path / "run")


def test_read_run_info_lists_reported_entries_first(run_dir):
    for where in (run_dir, run_dir / "results.nc"):
        info = read_run_info(where)
        assert info.results == run_dir / "results.nc" and info.run_dir == run_dir
        assert (info.route, info.model, info.speed_kmh) == ("straight", "traction", 350.0)
        assert info.snapshots_Mt == (0.0, 0.5, 1.0) and info.tonnage_Mt == 1.0
        assert info.labels[:2] == ["straight_4821", "straight_4821/stock rail"]
        assert sorted(info.labels) == sorted(e[0] for e in ENTRIES)
        assert [e.label for e in info.reported] == ["straight_4821", "straight_4821/stock rail"]
        e = info.entries[1]
        assert (e.section, e.x_m, e.side, e.component) == ("straight_4821", 4.821, "right", "stock rail")
        assert info.entries[0].max_depth_mm == pytest.approx(0.0147)
        assert e.section_arg == '--section "straight_4821/stock rail"'
        json.dumps(info.to_dict())  # JSON-ready


def test_shell_quote():
    assert shell_quote("straight_4821") == "straight_4821"
    assert shell_quote("straight_4821/stock rail") == '"straight_4821/stock rail"'
    assert shell_quote('a "b"') == "'a \"b\"'"


def test_run_info_cli_prints_metadata_table_and_section_arguments(run_dir):
    r = CliRunner().invoke(cli, ["run-info", str(run_dir)])
    assert r.exit_code == 0, r.output
    out = r.output
    for text in ("route:     straight, vehicle model traction, 350 km/h", "tonnage:   1 Mt of 1 Mt (tonnage reached)",
                 "snapshots: 0, 0.5, 1 Mt", "models:    passage quasi_static, wear wear_work",
                 "results entries: 5 (2 reported, marked *)", '--section "straight_4821/stock rail"',
                 f"turnout-wear validate {run_dir / 'results.nc'} example:straight_4821 --section straight_4821"):
        assert text in out, text
    rows = [ln for ln in out.splitlines() if ln.strip().startswith("*")]
    assert len(rows) == 2 and "straight_4821" in rows[0] and "0.0147" in rows[0] and "4.821" in rows[0]
    # reported rows come first in the table
    table = [ln for ln in out.splitlines() if "--section x0" in ln or "--section straight" in ln
             or '--section "' in ln]
    assert "straight_4821" in table[0] and "straight_4821/stock rail" in table[1]
    only = CliRunner().invoke(cli, ["run-info", str(run_dir), "--reported"])
    assert only.exit_code == 0 and "x000000_left" not in only.output
    js = CliRunner().invoke(cli, ["run-info", str(run_dir / "results.nc"), "--json"])
    d = json.loads(js.output)
    assert d["entries"][1]["section_arg"] == '--section "straight_4821/stock rail"'


def test_validate_list_needs_no_measured_profile(run_dir):
    r = CliRunner().invoke(cli, ["validate", "--list", str(run_dir / "results.nc")])
    assert r.exit_code == 0, r.output
    for lab, *_ in ENTRIES:
        assert lab in r.output
    assert '--section "x000000_right/stock rail"' in r.output
    js = CliRunner().invoke(cli, ["validate", str(run_dir), "--list", "--json"])
    assert [e["label"] for e in json.loads(js.output)][:2] == ["straight_4821", "straight_4821/stock rail"]


def test_validate_without_section_or_profile_says_what_to_give(run_dir):
    r = CliRunner().invoke(cli, ["validate", str(run_dir), "example:straight_4821"])
    assert r.exit_code == 2 and "missing --section" in r.output and "--section straight_4821" in r.output
    r = CliRunner().invoke(cli, ["validate", str(run_dir), "--section", "straight_4821"])
    assert r.exit_code == 2 and "MEASURED_PROFILE" in r.output and "example:straight_4821" in r.output
    r = CliRunner().invoke(cli, ["validate", str(run_dir), "example:nope", "--section", "straight_4821"])
    assert r.exit_code == 2 and "available: straight_4821" in r.output


def test_unknown_section_lists_the_valid_labels(run_dir, tmp_path):
    csv = write_profile(measured_profile(), tmp_path / "m.csv")
    # the --help example of old, and a component spelt short
    for bad, near in (("straight_switch_4821", "--section straight_4821"),
                      ("straight_4821/stock", '--section "straight_4821/stock rail"')):
        r = CliRunner().invoke(cli, ["validate", str(run_dir / "results.nc"), str(csv), "--section", bad])
        assert r.exit_code == 2, r.output
        msg = " ".join(r.output.split())
        assert f"{bad!r} is not a results entry" in msg and "did you mean" in msg and near in msg
        assert 'reported: straight_4821, "straight_4821/stock rail"' in msg
        for lab, *_ in ENTRIES:
            assert shell_quote(lab) in msg
        assert "Traceback" not in r.output


def test_unknown_section_with_many_entries_points_to_the_list():
    labels = [f"x{i:06d}_left" for i in range(MAX_LISTED + 5)] + ["straight_4821"]
    msg = unknown_section_message("straight_482", labels, ["straight_4821"], "r/results.nc")
    assert "--section straight_4821" in msg and f"{len(labels)} entries, reported: straight_4821" in msg
    assert "turnout-wear validate --list r/results.nc" in msg and "x000010_left" not in msg


def test_results_file_of_the_bare_contract(tmp_path):
    """The validation contract's variables only (no x_m, side, component, reported): still listed."""
    path = write_results(tmp_path / "results.nc", rail_head(step=1e-3))
    info = read_run_info(path)
    assert info.labels == ["straight_switch_4821", "curved_switch_7927"]
    assert info.entries[0].x_m is None and info.entries[0].component == "" and not info.reported
    assert info.entries[0].max_depth_mm > 0 and info.entries[1].max_depth_mm == 0
    r = CliRunner().invoke(cli, ["run-info", str(path)])
    assert r.exit_code == 0 and "--section straight_switch_4821" in r.output


def test_run_directory_without_results(tmp_path):
    d = tmp_path / "r"
    d.mkdir()
    (d / "run.json").write_text(json.dumps({"status": "running"}))
    with pytest.raises(FileNotFoundError, match="status 'running'"):
        results_path(d)
    r = CliRunner().invoke(cli, ["run-info", str(d)])
    assert r.exit_code == 2 and "holds no results.nc" in r.output
