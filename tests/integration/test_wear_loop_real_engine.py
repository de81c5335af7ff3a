"""The wear loop with the real engine: update-step convergence, and kill-and-resume giving identical results."""

import json
import os
import signal
import subprocess
import sys
import time

import numpy as np
import pytest
import xarray as xr

from turnout_wear.simulation.api import run_scenario
from turnout_wear.simulation.scenario import default_scenario, write_scenario

pytestmark = pytest.mark.slow


def scenario(**kw):
    over = {"dynamics.model": "quasi_static", "run.tonnage_Mt": 3.0, "run.snapshot_every_Mt": 1.5,
            "turnout.section_spacing_mm": 3000.0}
    over.update(kw)
    return default_scenario().with_overrides(over)


def test_halving_the_update_step_with_the_real_engine(tmp_path):
    """Halving the paper's 0.05 mm update step with the real engine (quasi-static passages, 3 m sections,
    5 Mt, to keep CI short): both runs start from the same new profiles, so the first interval of the
    halved step is exactly half; both wear the straight switch rail at the measured section (the
    paper's contact); and the depths stay within 50 % of each other.

    Why so loose: on the built-in CN18 the quasi-static model's five fixed wheel positions put the
    tread on the blade's 2 mm rounded back edge, whose wear moves the contact by millimetres per
    0.05 mm (the paper's Fig. 8), and this screening model is not converged in the step there
    (measured at 5 Mt: 0.123 / 0.092 / 0.102 / 0.118 mm for steps 0.05 / 0.025 / 0.0125 / 0.00625 mm;
    the same within 2 % with generic-CPU numba and OpenBLAS kernels up to 0.025 mm). Beyond about
    10 Mt its result depends on the last digits of one CPU (30 Mt: 0.46 / 0.50 mm on one machine
    configuration, 0.65 / 0.40 on another), so the test stops at 5 Mt. The loop's first-order
    convergence is tested against a closed form in tests/unit/simulation/test_loop.py."""
    full = {"run.tonnage_Mt": 5.0, "run.snapshot_every_Mt": 5.0}
    a = run_scenario(scenario(**full, **{"run.update_step_mm": 0.05}), tmp_path / "a")
    b = run_scenario(scenario(**full, **{"run.update_step_mm": 0.025}), tmp_path / "b")
    sa, sb = a["sections"]["straight_4821"], b["sections"]["straight_4821"]
    da, db = sa["max_depth_mm"], sb["max_depth_mm"]
    assert da > 0 and db > 0
    assert sa["max_depth_rail"] == sb["max_depth_rail"] == "straight_4821/switch rail"
    # both start from the same new profiles, so the first interval of the halved step is exactly half
    pa, pb = (xr.open_dataset(tmp_path / k / "results.nc")["update_passages"].values for k in "ab")
    assert pb[0] == pytest.approx(0.5 * pa[0], rel=1e-9)
    assert abs(da - db) / db < 0.5
    # every interval names the section that set it, one of the run's sections
    ds = xr.open_dataset(tmp_path / "a" / "results.nc")
    names = {str(v).split("/")[0] for v in ds["section"].values}
    assert ds["update_max_section"].size == pa.size and set(map(str, ds["update_max_section"].values)) <= names


def test_killed_run_resumes_to_the_same_result(tmp_path):
    sc = scenario()
    full = run_scenario(sc, tmp_path / "full")
    path = tmp_path / "s.toml"
    write_scenario(sc, path)
    out = tmp_path / "killed"
    exe = [sys.executable, "-m", "turnout_wear.cli.main"]
    proc = subprocess.Popen(exe + ["run", str(path), "--out", str(out), "--quiet"],
                            stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    state = out / "checkpoint" / "state.json"
    t0 = time.time()
    while time.time() - t0 < 120:
        if state.exists() and json.loads(state.read_text())["history"]:
            break
        time.sleep(0.05)
    os.kill(proc.pid, signal.SIGKILL)
    proc.wait()
    assert not (out / "summary.json").exists(), "the run finished before it could be killed"
    p = subprocess.run(exe + ["run", "--resume", str(out), "--quiet"], capture_output=True, text=True)
    assert p.returncode == 0, p.stderr
    resumed = json.loads((out / "summary.json").read_text())
    assert resumed["sections"] == full["sections"]
    a = xr.open_dataset(tmp_path / "full" / "results.nc", engine="h5netcdf")
    b = xr.open_dataset(out / "results.nc", engine="h5netcdf")
    np.testing.assert_array_equal(a["depth_mm"].values, b["depth_mm"].values)
    a.close()
    b.close()
