"""End-to-end wear prediction on the built-in turnout with the quasi-static passage model.

Checks laws the loop must obey whatever the models: wear grows monotonically with tonnage, it never
appears where no wheel touched (the field side of the stock rail, the web), every file of the run
directory is written, and a run directory is never overwritten without --force.
"""

import json
import subprocess
import sys

import numpy as np
import pytest
import xarray as xr

from turnout_wear.errors import RunExistsError
from turnout_wear.simulation.api import run_scenario
from turnout_wear.simulation.scenario import default_scenario

pytestmark = pytest.mark.slow


def short_scenario(**kw):
    over = {"dynamics.model": "quasi_static", "run.tonnage_Mt": 2.0, "run.snapshot_every_Mt": 1.0,
            "turnout.section_spacing_mm": 3000.0}
    over.update(kw)
    return default_scenario().with_overrides(over)


@pytest.fixture(scope="module")
def run_dir(tmp_path_factory):
    out = tmp_path_factory.mktemp("run") / "r"
    run_scenario(short_scenario(), out)
    return out


def test_run_directory_is_complete(run_dir):
    for name in ("scenario.toml", "results.nc", "summary.json", "report.html", "run.json",
                 "section_straight_4821.csv"):
        assert (run_dir / name).exists(), name
    # a finished run has nothing to resume: its checkpoint is gone unless asked to stay
    assert not (run_dir / "checkpoint").exists()
    s = json.loads((run_dir / "summary.json").read_text())
    sec = s["sections"]["straight_4821"]
    for key in ("max_depth_mm", "wear_range_mm", "wear_rate_mm_per_Mt", "n_updates"):
        assert key in sec
    assert s["route"] == "straight" and s["model"] == "traction" and s["tonnage_Mt"] == pytest.approx(2.0)
    assert len(sec["wear_rate_mm_per_Mt"]) == 2
    # the component holding the maximum is named, and holds it
    name, _, comp = sec["max_depth_rail"].partition("/")
    assert name == "straight_4821" and sec["max_depth_by_component_mm"][comp] == sec["max_depth_mm"]
    # strict JSON (RFC 8259): no NaN or Infinity tokens, an unworn component's band is null

    def refuse(token):
        raise ValueError(f"invalid JSON constant {token}")

    json.loads((run_dir / "summary.json").read_text(), parse_constant=refuse)
    # the literature of every model family the run used
    refs = s["references"]
    assert set(refs) == {"normal", "tangential", "wear", "smoothing", "passage"}
    assert all(len(v) >= 1 for v in refs.values())


def test_wear_grows_monotonically_and_stays_where_wheels_touch(run_dir):
    ds = xr.open_dataset(run_dir / "results.nc", engine="h5netcdf")
    depth = ds["depth_mm"].values  # (section, tonnage, point)
    with np.errstate(invalid="ignore"):
        assert np.all(np.nan_to_num(np.diff(depth, axis=1)) >= -1e-12)
    assert float(np.nanmax(depth[:, -1])) > 0
    # nothing below the head: points more than 20 mm under the rail top are never worn
    z = ds["z_new_mm"].values
    low = z < -20.0
    assert np.all(np.nan_to_num(depth[:, -1][low]) == 0)
    ds.close()


def test_existing_run_is_not_overwritten(run_dir):
    with pytest.raises(RunExistsError):
        run_scenario(short_scenario(), run_dir)


def test_cli_run_and_resume(tmp_path):
    exe = [sys.executable, "-m", "turnout_wear.cli.main"]
    sc = tmp_path / "s.toml"
    subprocess.run(exe + ["scenario", "init", str(sc)], check=True, capture_output=True, text=True)
    text = sc.read_text()
    text = text.replace("tonnage_Mt = 30.0", "tonnage_Mt = 1.0").replace("section_spacing_mm = 500.0",
                                                                         "section_spacing_mm = 4000.0")
    sc.write_text(text)
    out = tmp_path / "run"
    p = subprocess.run(exe + ["run", str(sc), "--out", str(out), "--quiet"], capture_output=True, text=True)
    assert p.returncode == 0, p.stderr
    assert "straight_4821: max depth" in p.stdout
    again = subprocess.run(exe + ["run", str(sc), "--out", str(out), "--quiet"], capture_output=True, text=True)
    assert again.returncode == 2 and "--force" in again.stderr


@pytest.mark.parametrize("law", ["kalker_linear", "polach", "shen_hedrick_elkins"])
def test_every_creep_law_with_friction_runs_a_wear_prediction(tmp_path, law):
    """The closed-form creep laws used to end every run ('tr.px is None'): each now predicts wear
    (finite, positive, on the section's rails) and the run records the law."""
    s = run_scenario(short_scenario(**{"contact.tangential": law, "run.tonnage_Mt": 0.5,
                                       "run.snapshot_every_Mt": 0.5}), tmp_path / law)
    d = s["sections"]["straight_4821"]["max_depth_mm"]
    assert np.isfinite(d) and d > 0
    meta = json.loads((tmp_path / law / "summary.json").read_text())
    assert law in json.dumps(meta)


def test_resume_of_an_edited_scenario_is_refused_naming_the_key(tmp_path):
    from turnout_wear.errors import CheckpointError

    out = tmp_path / "r"
    run_scenario(short_scenario(**{"run.tonnage_Mt": 0.5, "run.snapshot_every_Mt": 0.5}), out, keep_checkpoint=True)
    toml = (out / "scenario.toml").read_text()
    assert 'model = "wear_work"' in toml
    (out / "scenario.toml").write_text(toml.replace('model = "wear_work"', 'model = "archard"'))
    with pytest.raises(CheckpointError, match=r"wear\.model"):
        run_scenario(None, out, resume=True)


def test_resume_with_a_scenario_or_overrides_is_a_usage_error(tmp_path):
    r = subprocess.run([sys.executable, "-m", "turnout_wear", "run", "x.toml", "--resume", str(tmp_path),
                        "--tonnage-Mt", "0.3"], capture_output=True, text=True, timeout=120)
    assert r.returncode != 0 and "--resume continues the run" in r.stderr


def test_results_netcdf_has_cf_attributes_and_is_compressed(run_dir):
    """CF conventions: units and long_name on every variable and coordinate, the global attributes;
    the float arrays are compressed (smaller than their raw size)."""
    ds = xr.open_dataset(run_dir / "results.nc", engine="h5netcdf")
    for name in list(ds.data_vars) + list(ds.coords):
        assert "units" in ds[name].attrs and "long_name" in ds[name].attrs, name
    assert ds["depth_mm"].attrs["units"] == "mm" and ds["x_m"].attrs["units"] == "m"
    for key in ("Conventions", "title", "history", "source"):
        assert key in ds.attrs
    assert ds.attrs["Conventions"].startswith("CF-")
    raw = sum(v.nbytes for v in ds.data_vars.values())
    ds.close()
    assert (run_dir / "results.nc").stat().st_size < raw


def test_section_ids_are_file_safe_unique_and_name_the_csv_files(run_dir, tmp_path):
    """Every results entry has a ``section_id`` of letters, digits and ``_ . -`` only (safe as a file name
    on any system), unique, beside its readable label; the section CSVs are named by it, and
    ``profile export`` accepts it in place of the readable label."""
    import re

    ds = xr.open_dataset(run_dir / "results.nc", engine="h5netcdf")
    labels = [str(s) for s in ds["section"].values]
    ids = [str(s) for s in ds["section_id"].values]
    reported = [lab for lab, r in zip(labels, ds["reported"].values, strict=True) if r]
    ds.close()
    assert any("/" in lab or " " in lab for lab in labels)  # the readable labels need the ids
    assert all(re.fullmatch(r"[A-Za-z0-9_.-]+", i) for i in ids)
    assert len(set(ids)) == len(ids)
    csv_names = {p.name for p in run_dir.glob("section_*.csv")} | {p.name for p in run_dir.rglob("section_*.csv")}
    for lab in reported:
        assert f"section_{ids[labels.index(lab)]}.csv" in csv_names, (lab, sorted(csv_names))
    other = next(i for lab, i in zip(labels, ids, strict=True) if "/" in lab)
    out = tmp_path / "by_id.csv"
    r = subprocess.run([sys.executable, "-m", "turnout_wear", "profile", "export", str(run_dir), "--section",
                        other, "--format", "csv", "--out", str(out)], capture_output=True, text=True, timeout=120)
    assert r.returncode == 0, r.stderr
    assert out.stat().st_size > 0


@pytest.mark.parametrize("fmt", ["csv", "prr", "ban"])
def test_profile_export_round_trips_through_our_readers(run_dir, tmp_path, fmt):
    """The exported worn profile reads back (our readers) to the worn coordinates of results.nc
    within the digits written (1 um), for CSV, SIMPACK and MiniProf."""
    from turnout_wear.profiles import read_profile

    out = tmp_path / f"w.{fmt}"
    r = subprocess.run([sys.executable, "-m", "turnout_wear", "profile", "export", str(run_dir), "--section",
                        "straight_4821", "--format", fmt, "--out", str(out)], capture_output=True, text=True,
                       timeout=120)
    assert r.returncode == 0, r.stderr
    back = read_profile(out, kind="rail")
    ds = xr.open_dataset(run_dir / "results.nc", engine="h5netcdf")
    sel = ds.sel(section="straight_4821")
    ok = np.isfinite(sel["y_worn_mm"].values[-1])
    y, z = sel["y_worn_mm"].values[-1][ok] * 1e-3, sel["z_worn_mm"].values[-1][ok] * 1e-3
    ds.close()
    assert back.n_points == y.size
    assert np.allclose(back.y, y, atol=1e-6) and np.allclose(back.z, z, atol=1e-6)


def test_a_run_with_a_measured_wheel_file(tmp_path):
    """A wheel profile from a file (here S1002 written as a MiniProf .whl) runs end to end and is the
    one the run's notes name."""
    from turnout_wear.profiles import builtin_profile, write_profile

    write_profile(builtin_profile("S1002"), tmp_path / "measured.whl")
    s = run_scenario(short_scenario(**{"vehicle.wheel": str(tmp_path / "measured.whl"), "run.tonnage_Mt": 0.5,
                                       "run.snapshot_every_Mt": 0.5}), tmp_path / "r")
    assert s["sections"]["straight_4821"]["max_depth_mm"] > 0
    assert any("S1002" in n or "measured" in n for n in s["notes"])


def test_a_run_with_a_rail_profile_file(tmp_path):
    """The turnout built from a rail profile file (here CHN60 written as a SIMPACK .prr): its sections
    are those of the design's own CHN60 within the file's digits (1 um), the run wears the switch rail
    and the notes name the file. (The depths are not those of the built-in: a file profile is taken as
    measured data, its curvature from a smoothing spline of 1 um noise, where the built-in's exact arcs
    use an interpolating one.) A rail file holding a wheel, or a malformed one, is refused when the
    scenario is read, naming the key or the file and line."""
    from turnout_wear.errors import ProfileFormatError, ScenarioError
    from turnout_wear.profiles import builtin_profile, read_profile, write_profile
    from turnout_wear.simulation.scenario import parse_scenario_dict
    from turnout_wear.turnout import builtin_turnout

    write_profile(builtin_profile("CHN60"), tmp_path / "rail.prr")
    own = builtin_turnout().named_section("straight_4821")
    made = builtin_turnout(rail=read_profile(tmp_path / "rail.prr", kind="rail")).named_section("straight_4821")
    for a, b in zip(own.components, made.components, strict=True):
        assert np.nanmax(np.abs(a.z_at(a.y) - b.z_at(a.y))) < 1e-6
    kw = {"run.tonnage_Mt": 0.5, "run.snapshot_every_Mt": 0.5}
    s_file = run_scenario(short_scenario(**{"turnout.rail": str(tmp_path / "rail.prr"), **kw}), tmp_path / "f")
    assert s_file["sections"]["straight_4821"]["max_depth_mm"] > 0
    assert any("rail.prr" in n for n in s_file["notes"])
    write_profile(builtin_profile("LMA"), tmp_path / "wheel.whl")
    with pytest.raises((ScenarioError, ProfileFormatError)) as ei:
        parse_scenario_dict({"turnout": {"rail": str(tmp_path / "wheel.whl")}})
    assert "wheel.whl" in str(ei.value)
    (tmp_path / "bad.prr").write_text("1.0 2.0\nthree 4.0\n")
    with pytest.raises(ProfileFormatError, match="bad.prr"):
        parse_scenario_dict({"turnout": {"rail": str(tmp_path / "bad.prr")}})


def test_checkpoint_is_kept_when_asked(tmp_path):
    out = tmp_path / "kept"
    run_scenario(short_scenario(**{"run.tonnage_Mt": 0.5, "run.snapshot_every_Mt": 0.5}), out, keep_checkpoint=True)
    state = json.loads((out / "checkpoint" / "state.json").read_text())
    assert state["history"] and json.loads((out / "run.json").read_text())["status"] == "complete"
