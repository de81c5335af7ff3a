"""Calibration end to end: a "measurement" made by the program itself with a known coefficient scale
is recovered by ``turnout-wear calibrate`` starting from scale 1 (a constructed case with a known answer).
"""

import json
import subprocess
import sys

import numpy as np
import pytest
import xarray as xr

from turnout_wear.profiles import write_profile
from turnout_wear.simulation.api import run_scenario
from turnout_wear.simulation.scenario import default_scenario, write_scenario
from turnout_wear.simulation.sections import new_section_profile

pytestmark = pytest.mark.slow

TRUE_SCALE = 1.6


def test_calibrate_recovers_a_known_scale(tmp_path):
    sc = default_scenario().with_overrides({
        "dynamics.model": "quasi_static", "run.tonnage_Mt": 1.0, "run.snapshot_every_Mt": 1.0,
        "turnout.section_spacing_mm": 4000.0,
    })
    truth = run_scenario(sc.with_overrides({"wear.coefficient_scale": TRUE_SCALE}), tmp_path / "truth")
    comps = truth["sections"]["straight_4821"]["max_depth_by_component_mm"]
    comp = max(comps, key=comps.get)
    ds = xr.open_dataset(tmp_path / "truth" / "results.nc", engine="h5netcdf")
    label = "straight_4821" if comp == "switch rail" else f"straight_4821/{comp}"
    sel = ds.sel(section=label).isel(tonnage_Mt=-1)
    ok = np.isfinite(sel["y_worn_mm"].values)
    new = new_section_profile(sc, "straight_4821", comp)
    worn = new.with_points(sel["y_worn_mm"].values[ok] * 1e-3, sel["z_worn_mm"].values[ok] * 1e-3)
    ds.close()
    measured = tmp_path / "measured.csv"
    write_profile(worn, measured)
    scen = tmp_path / "s.toml"
    write_scenario(sc, scen)
    p = subprocess.run([sys.executable, "-m", "turnout_wear.cli.main", "calibrate", str(scen), str(measured),
                        "--section", "straight_4821", "--component", comp, "--out", str(tmp_path / "cal"),
                        "--aligned", "--json"], capture_output=True, text=True)
    assert p.returncode == 0, p.stderr
    # progress on stderr: a line when each evaluated case starts and ends, with its factor and time
    assert "calibrate run_0 (run 1 of at most 5): coefficient scale 1.0000" in p.stderr
    assert "calibrate run_0: max depth" in p.stderr and "s elapsed" in p.stderr
    res = json.loads(p.stdout.strip().splitlines()[-1])
    # the measured maximum is read back along the normals of the new profile (sub-micrometre), hence 3 %
    assert res["factor"] == pytest.approx(TRUE_SCALE, rel=0.03)
    assert 0.5 < res["sensitivity_dlnD_dlnf"] < 1.5
    assert (tmp_path / "cal" / "calibrated.toml").exists()


def test_calibrate_takes_the_shipped_example_and_says_it_is_synthetic(tmp_path):
    """``example:straight_4821`` as MEASURED; one run allowed (a 1 Mt run is far from the example's 0.44
    mm), so it stops after reporting that run, saying how to loosen the fit."""
    sc = default_scenario().with_overrides({
        "dynamics.model": "quasi_static", "run.tonnage_Mt": 1.0, "run.snapshot_every_Mt": 1.0,
        "turnout.section_spacing_mm": 4000.0,
    })
    scen = tmp_path / "s.toml"
    write_scenario(sc, scen)
    p = subprocess.run([sys.executable, "-m", "turnout_wear.cli.main", "calibrate", str(scen), "example:straight_4821",
                        "--section", "straight_4821", "--out", str(tmp_path / "cal"), "--max-runs", "1"],
                       capture_output=True, text=True)
    assert p.returncode == 2, p.stderr
    assert "SYNTHETIC example profile" in p.stderr
    assert "calibrate run_0 (run 1 of at most 1)" in p.stderr and "calibrate run_0: max depth" in p.stderr
    assert "target 0.43" in p.stderr or "target 0.44" in p.stderr
    assert "--rtol" in p.stderr and "Traceback" not in p.stderr
