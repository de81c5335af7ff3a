"""What a user follows after a run: `run-info` names the --section labels, `validate` compares the
shipped SYNTHETIC example profile with the run (a short quasi-static run on the built-in turnout)."""

import json
import subprocess
import sys

import pytest

from turnout_wear.simulation.api import run_scenario
from turnout_wear.simulation.scenario import default_scenario

pytestmark = pytest.mark.slow

EXE = [sys.executable, "-m", "turnout_wear.cli.main"]


PROGRESS: list[tuple[float, object]] = []


@pytest.fixture(scope="module")
def run_dir(tmp_path_factory):
    out = tmp_path_factory.mktemp("run_info") / "r"
    run_scenario(default_scenario().with_overrides({
        "dynamics.model": "quasi_static", "run.tonnage_Mt": 1.0, "run.snapshot_every_Mt": 0.5,
        "turnout.section_spacing_mm": 4000.0,
    }), out, progress=lambda t, n: PROGRESS.append((t, n)))
    return out


def test_progress_says_what_the_run_does_within_each_update(run_dir):
    texts = [n for _, n in PROGRESS if isinstance(n, str)]
    assert texts[0] == "building the turnout sections" and texts[1].startswith("first passage: compiling")
    updates = [(t, n) for t, n in PROGRESS if not isinstance(n, str)]
    assert [n for _, n in updates] == list(range(1, len(updates) + 1)) and updates[-1][0] == pytest.approx(1.0)
    # before every update the positions of the passage are counted up to all of them
    i_prev = 0
    for t, n in updates:
        i = PROGRESS.index((t, n))
        done = [x for _, x in PROGRESS[i_prev:i] if isinstance(x, str) and x.startswith("contact and wear")]
        assert done and done[-1].endswith("done")
        k, of = done[-1].split("positions ")[1].split(" done")[0].split(" of ")
        assert k == of
        i_prev = i


def _cli(*args):
    return subprocess.run([*EXE, *args], capture_output=True, text=True, timeout=600)


def test_run_info_names_the_labels_validate_takes(run_dir):
    p = _cli("run-info", str(run_dir))
    assert p.returncode == 0, p.stderr
    out = p.stdout
    assert "route:     straight, vehicle model traction, 350 km/h" in out
    assert "snapshots: 0, 0.5, 1 Mt" in out and "passage quasi_static" in out
    starred = [ln for ln in out.splitlines() if ln.lstrip().startswith("*")]
    assert [ln.split()[1] for ln in starred] == ["straight_4821", "straight_4821/stock"]
    assert "--section straight_4821" in starred[0] and "switch rail" in starred[0] and "4.821" in starred[0]
    assert '--section "straight_4821/stock rail"' in starred[1]
    assert "example:straight_4821 --section straight_4821" in out
    js = json.loads(_cli("run-info", str(run_dir / "results.nc"), "--json").stdout)
    labels = {e["label"]: e for e in js["entries"]}
    assert labels["straight_4821"]["component"] == "switch rail" and labels["straight_4821"]["reported"]
    assert labels["straight_4821"]["max_depth_mm"] > 0 and js["tonnage_Mt"] == pytest.approx(1.0)
    lst = _cli("validate", "--list", str(run_dir / "results.nc"))
    assert lst.returncode == 0
    assert all(e["section_arg"] in lst.stdout for e in js["entries"])


def test_validate_the_shipped_example_against_the_run(run_dir):
    out = run_dir.parent / "val"
    p = _cli("validate", str(run_dir / "results.nc"), "example:straight_4821", "--section", "straight_4821",
             "--out", str(out), "--json")
    assert p.returncode == 0, p.stderr
    assert "SYNTHETIC" in p.stderr  # said on every use
    res = json.loads(p.stdout)
    assert res["measured_synthetic"] is True and res["measured_profile"].endswith("straight_4821_synthetic_30Mt.csv")
    assert res["max_depth_measured_mm"] == pytest.approx(0.44, abs=0.02)
    assert res["alignment"]["angle_rad"] == pytest.approx(-2e-3, abs=1e-4)
    assert 0 < res["max_depth_predicted_mm"] < res["max_depth_measured_mm"]  # 1 Mt against 30 Mt
    assert (out / "validation_straight_4821.png").exists()
    # the table form, and the other component named as run-info prints it
    t = _cli("validate", str(run_dir), "example:straight_4821", "--section", "straight_4821")
    assert t.returncode == 0 and "| measured | 0.4" in t.stdout
    bad = _cli("validate", str(run_dir), "example:straight_4821", "--section", "straight_switch_4821")
    assert bad.returncode == 2 and "--section straight_4821" in bad.stderr
    assert '"straight_4821/stock rail"' in bad.stderr and "Traceback" not in bad.stderr
