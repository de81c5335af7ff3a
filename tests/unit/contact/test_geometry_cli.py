"""``turnout-wear contact geometry|conicity|table`` run as a user would (subprocess)."""

from __future__ import annotations

import json
import shutil
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest


def _exe() -> str:
    exe = shutil.which("turnout-wear") or str(Path(sys.executable).parent / "turnout-wear")
    if not Path(exe).exists():
        pytest.skip("turnout-wear entry point not installed")
    return exe


def _run(*args, cwd=None):
    return subprocess.run([_exe(), *args], capture_output=True, text=True, cwd=cwd, timeout=300)


def test_geometry_json_schema_and_symmetry(tmp_path):
    p = _run("contact", "geometry", "S1002", "UIC60", "--y", "-10:10:0.5", "--json",
             "--csv", str(tmp_path / "g.csv"), "--plot", str(tmp_path / "g.png"))
    assert p.returncode == 0, p.stderr
    rows = json.loads(p.stdout)
    assert len(rows) == 41
    assert set(rows[0]) == {"y_mm", "roll_rad", "delta_r_mm", "contacts"}
    for r in rows:
        assert {c["side"] for c in r["contacts"]} == {"left", "right"}
        for c in r["contacts"]:
            assert set(c) == {"side", "y_rail_mm", "y_wheel_mm", "angle_deg", "rolling_radius_mm"}
    by_y = {r["y_mm"]: r for r in rows}
    # mirror symmetry of a symmetric wheelset and track (a conservation law, not a captured value)
    for y in (2.0, 5.5, 9.0):
        a, b = by_y[y], by_y[-y]
        assert a["delta_r_mm"] == pytest.approx(-b["delta_r_mm"], abs=1e-6)
        assert a["roll_rad"] == pytest.approx(-b["roll_rad"], abs=1e-9)
        la = [c for c in a["contacts"] if c["side"] == "left"][0]
        rb = [c for c in b["contacts"] if c["side"] == "right"][0]
        assert la["y_wheel_mm"] == pytest.approx(rb["y_wheel_mm"], abs=1e-6)
        assert la["angle_deg"] == pytest.approx(rb["angle_deg"], abs=1e-6)
    # the roll is solved to equal gaps within 1e-10 m (starting from the previous shift's roll), i.e. to
    # about 1e-10 rad; near the centre dDelta_r/droll is about 0.15 m: Delta_r(0) = 0 within 1e-7 mm
    assert by_y[0.0]["delta_r_mm"] == pytest.approx(0.0, abs=1e-7)
    assert (tmp_path / "g.png").stat().st_size > 1000
    lines = (tmp_path / "g.csv").read_text().splitlines()
    assert lines[0].startswith("y_mm,roll_rad,delta_r_mm") and len(lines) == 42


def test_geometry_options_change_the_result():
    base = json.loads(_run("contact", "geometry", "LMA", "CHN60", "--y", "3", "--json").stdout)
    wide = json.loads(_run("contact", "geometry", "LMA", "CHN60", "--y", "3", "--json",
                           "--gauge-mm", "1437").stdout)
    flat = json.loads(_run("contact", "geometry", "LMA", "CHN60", "--y", "3", "--json",
                           "--cant", "none").stdout)
    assert len(base) == 1 and base[0]["y_mm"] == 3.0
    # 2 mm more gauge moves the rail 1 mm outward under each wheel
    lb = [c for c in base[0]["contacts"] if c["side"] == "left"][0]
    lw = [c for c in wide[0]["contacts"] if c["side"] == "left"][0]
    assert lw["y_rail_mm"] != pytest.approx(lb["y_rail_mm"], abs=1e-3)
    assert flat[0]["delta_r_mm"] != pytest.approx(base[0]["delta_r_mm"], abs=1e-4)


def test_conicity_json():
    p = _run("contact", "conicity", "S1002", "UIC60", "--json")
    assert p.returncode == 0, p.stderr
    d = json.loads(p.stdout)
    assert set(d) == {"amplitude_mm", "conicity"}
    assert d["amplitude_mm"][0] == pytest.approx(1.0) and len(d["amplitude_mm"]) == 66
    tg = np.array([np.nan if v is None else v for v in d["conicity"]])
    assert np.all(np.isfinite(tg[:40])) and np.all((tg[:40] > 0.01) & (tg[:40] < 1.0))


def test_bad_profile_name_is_a_clean_error():
    p = _run("contact", "geometry", "NOPE", "UIC60")
    assert p.returncode == 2 and "NOPE" in p.stderr and "Traceback" not in p.stderr


@pytest.mark.slow
def test_table_cn18(tmp_path):
    env_cache = tmp_path / "cache"
    p = subprocess.run([_exe(), "contact", "table", "--turnout", "CN18", "--route", "straight",
                        "--out", str(tmp_path / "out"), "--y", "-12:12:0.2"], capture_output=True, text=True,
                       env={**__import__("os").environ, "TURNOUT_WEAR_CACHE": str(env_cache)}, timeout=600)
    assert p.returncode == 0, p.stderr
    out = tmp_path / "out"
    st = np.load(out / "contact_tables_straight.npz")
    assert st["active"].shape[1:] == (121, 2, 3)
    assert list(out.glob("contact_pairs_*.png"))
    assert "multi-point contact at" in p.stdout
