"""Sweeps through a real Dask cluster: a LocalCluster (scheduler and workers in separate processes) and
a separately started ``dask scheduler`` / ``dask worker`` pair on the loopback interface.

The cases use the synthetic analytic engine (:mod:`turnout_wear.simulation._analytic`): its peak depth
follows the closed form d(n) = d0 (sqrt(1 + 2 r0 n / d0) - 1), so besides the consistency checks
(the combined results equal the individual runs, a resumed case equals an uninterrupted one) the
varied key can be checked against the law it enters.
"""

import json
import logging
import os
import signal
import socket
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import pytest

from turnout_wear.errors import ScenarioError
from turnout_wear.simulation import _analytic
from turnout_wear.simulation.api import run_scenario
from turnout_wear.simulation.sweep import load_sweep, parse_sweep, run_sweep

ENGINE = "turnout_wear.simulation._analytic:build_run"
SWEEP = """
[sweep]
name = "friction"
[base.run]
tonnage_Mt = 10.0
update_step_mm = 0.02
[grid]
"contact.friction" = [0.3, 0.4]
"""


@pytest.fixture(scope="module")
def client():
    from distributed import Client, LocalCluster

    with LocalCluster(n_workers=2, threads_per_worker=1, processes=True, host="127.0.0.1",
                      dashboard_address="127.0.0.1:0", silence_logs=logging.ERROR) as cluster, Client(cluster) as c:
        yield c


def _individual(case, tmp_path):
    return run_scenario(case.scenario, tmp_path / "single" / case.id, engine_factory=_analytic.build_run)


def test_combined_results_equal_the_individual_runs(client, tmp_path):
    sw = parse_sweep(SWEEP)
    seen = []
    outcome = run_sweep(sw, tmp_path / "out", client=client, engine_factory=ENGINE,
                        progress=lambda cid, st: seen.append((cid, st)))
    assert sorted(seen) == sorted((c.id, "complete") for c in sw.cases)
    ds = outcome.dataset
    for case in sw.cases:
        single = _individual(case, tmp_path)
        pos = {"contact.friction": case.scenario["contact.friction"]}
        for label, s in single["sections"].items():
            sel = ds.sel(pos).sel(section=label)
            assert float(sel["max_depth_mm"]) == pytest.approx(s["max_depth_mm"], rel=1e-12)
            assert [float(sel["wear_range_first_mm"]), float(sel["wear_range_last_mm"])] == \
                pytest.approx(s["wear_range_mm"], rel=1e-12)
            np.testing.assert_allclose(sel["wear_rate_mm_per_Mt"].values, s["wear_rate_mm_per_Mt"], rtol=1e-12)
        assert int(ds.sel(pos)["n_updates"]) == single["n_updates"]
        # the engine's closed form: the peak depth follows d0 (sqrt(1 + 2 r0 n / d0) - 1) within the
        # first-order error of the 0.02 mm update step
        r0, _, names, factors = _analytic.engine_parameters(case.scenario)
        eng = _analytic.AnalyticEngine(r0, _analytic.D0, 0.01, factors)
        exact = eng.exact_depth(names[0], 10e6 / 850.0) * 1e3
        assert float(ds.sel(pos).sel(section=names[0])["max_depth_mm"]) == pytest.approx(exact, rel=0.03)
    # the files written from the dataset
    import xarray as xr

    back = xr.open_dataset(tmp_path / "out" / "sweep.nc", engine="h5netcdf")
    np.testing.assert_array_equal(back["max_depth_mm"].values, ds["max_depth_mm"].values)
    back.close()
    rows = (tmp_path / "out" / "sweep.csv").read_text().splitlines()
    assert len(rows) == 1 + 2 * 2  # header + cases x sections
    # every case directory has the layout of `turnout-wear run`
    for case in sw.cases:
        d = tmp_path / "out" / "cases" / case.id
        assert {"scenario.toml", "summary.json", "results.nc", "run.json", "report.html"} <= \
            {p.name for p in d.iterdir()}
    # numba warm-up: once per worker process, although each worker may have run several cases
    calls = client.run(_analytic.warm_up_calls)
    assert len(calls) == 2 and set(calls.values()) == {1}


def test_resumed_sweep_skips_finished_cases_and_resumes_interrupted_ones(client, tmp_path):
    sw = parse_sweep(SWEEP)
    out = tmp_path / "out"
    done, cut = sw.cases
    run_scenario(done.scenario, out / "cases" / done.id, engine_factory=_analytic.build_run)
    mtime = (out / "cases" / done.id / "summary.json").stat().st_mtime_ns

    class Interrupt(Exception):
        pass

    def stop_after_two(tonnage, n):
        if n == 2:
            raise Interrupt  # as if the machine went down after the second update

    with pytest.raises(Interrupt):
        run_scenario(cut.scenario, out / "cases" / cut.id, engine_factory=_analytic.build_run,
                     progress=stop_after_two)
    # the failure is recorded, the checkpoint stays: the sweep resumes the case from it
    status = json.loads((out / "cases" / cut.id / "run.json").read_text())
    assert status["status"] == "failed" and status["error"] == "Interrupt"
    assert (out / "cases" / cut.id / "checkpoint" / "state.json").exists()
    outcome = run_sweep(sw, out, client=client, engine_factory=ENGINE)
    assert outcome.records[done.id]["action"] == "skip"
    assert outcome.records[cut.id]["action"] == "resume"
    assert outcome.failed == []
    assert (out / "cases" / done.id / "summary.json").stat().st_mtime_ns == mtime
    # the resumed case ends where an uninterrupted run ends
    single = _individual(cut, tmp_path)
    got = json.loads((out / "cases" / cut.id / "summary.json").read_text())
    for label, s in single["sections"].items():
        assert got["sections"][label]["max_depth_mm"] == pytest.approx(s["max_depth_mm"], rel=1e-12)
        assert got["n_updates"] == single["n_updates"]
    # and a third run has nothing left to do
    again = run_sweep(sw, out, client=client, engine_factory=ENGINE)
    assert sorted(again.skipped) == sorted(c.id for c in sw.cases)


def test_a_failing_case_is_recorded_and_the_others_finish(client, tmp_path):
    """A case that fails while it runs (its turnout design file exists but is not valid TOML, which only
    building the turnout finds) is recorded with its error; the other cases finish."""
    bad = tmp_path / "broken_turnout.toml"
    bad.write_text("[turnout\nname = 'x'\n")
    sw = parse_sweep(f"""
[base.run]
tonnage_Mt = 10.0
[[cases]]
id = "ok-low"
"contact.friction" = 0.3
[[cases]]
id = "broken-turnout"
"turnout.name" = "{bad}"
[[cases]]
id = "ok-high"
"contact.friction" = 0.4
""")
    outcome = run_sweep(sw, tmp_path / "out", client=client, engine_factory=ENGINE)
    assert outcome.failed == ["broken-turnout"]
    assert "broken_turnout.toml" in outcome.records["broken-turnout"]["error"]
    err = (tmp_path / "out" / "cases" / "broken-turnout" / "error.txt").read_text()
    assert "ScenarioError" in err
    ds = outcome.dataset
    assert list(ds["status"].values) == ["complete", "failed", "complete"]
    assert np.isnan(ds["max_depth_mm"].sel(case="broken-turnout").values).all()
    assert np.isfinite(ds["max_depth_mm"].sel(case=["ok-low", "ok-high"]).values).all()
    # friction enters the analytic law linearly in r0, so the higher-friction case wears more
    assert (ds["max_depth_mm"].sel(case="ok-high") > ds["max_depth_mm"].sel(case="ok-low")).all()
    csv = (tmp_path / "out" / "sweep.csv").read_text()
    assert "broken-turnout,failed" in csv


def test_a_case_naming_a_missing_turnout_stops_the_sweep_before_any_case_runs(tmp_path):
    with pytest.raises(ScenarioError, match=r"turnout\.name.*no_such_turnout\.toml.*case missing-turnout"):
        parse_sweep("""
[[cases]]
id = "ok"
"contact.friction" = 0.3
[[cases]]
id = "missing-turnout"
"turnout.name" = "no_such_turnout.toml"
""")


# ------------------------------------------------------------------ a separately started scheduler
def _free_port() -> int:
    with socket.socket(socket.AF_INET, socket.SOCK_STREAM) as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def _stop(proc: subprocess.Popen) -> None:
    if proc.poll() is None:
        os.killpg(proc.pid, signal.SIGTERM)
        try:
            proc.wait(timeout=15)
        except subprocess.TimeoutExpired:
            os.killpg(proc.pid, signal.SIGKILL)
            proc.wait(timeout=5)


def test_sweep_against_a_separately_started_scheduler(tmp_path):
    dask = str(Path(sys.executable).with_name("dask"))
    tw = str(Path(sys.executable).with_name("turnout-wear"))
    port = _free_port()
    address = f"tcp://127.0.0.1:{port}"
    procs = []
    log = open(tmp_path / "dask.log", "w")  # closed in finally
    try:
        procs.append(subprocess.Popen(
            [dask, "scheduler", "--host", "127.0.0.1", "--port", str(port), "--no-dashboard"],
            stdout=log, stderr=subprocess.STDOUT, start_new_session=True))
        procs.append(subprocess.Popen(
            [dask, "worker", address, "--host", "127.0.0.1", "--nworkers", "1", "--nthreads", "1",
             "--no-dashboard", "--death-timeout", "60"],
            stdout=log, stderr=subprocess.STDOUT, start_new_session=True))
        from distributed import Client

        deadline = time.monotonic() + 60
        while True:  # the scheduler may need a moment before it accepts connections
            try:
                with Client(address, timeout="5s") as c:
                    c.wait_for_workers(1, timeout=60)
                break
            except OSError:
                if time.monotonic() > deadline:
                    raise
                time.sleep(0.5)
        sweep_file = tmp_path / "s.toml"
        sweep_file.write_text(SWEEP)
        out = tmp_path / "out"
        cmd = [tw, "sweep", str(sweep_file), "--out", str(out), "--scheduler", address, "--engine", ENGINE,
               "--quiet"]
        res = subprocess.run(cmd, capture_output=True, text=True, timeout=180)
        assert res.returncode == 0, res.stderr + (tmp_path / "dask.log").read_text()[-3000:]
        assert "2 of 2 cases complete" in res.stdout
        assert (out / "sweep.nc").is_file() and (out / "sweep.csv").is_file()
        figs = {p.name for p in (out / "figures").iterdir()}
        assert "max_depth_mm_vs_contact-friction.png" in figs and len(figs) == 3
        # the same results as the cases run one by one in this process (one case, to keep the test short)
        sw = load_sweep(sweep_file)
        single = _individual(sw.cases[-1], tmp_path)
        got = json.loads((out / "cases" / sw.cases[-1].id / "summary.json").read_text())
        for label, s in single["sections"].items():
            assert got["sections"][label]["max_depth_mm"] == pytest.approx(s["max_depth_mm"], rel=1e-12)
        # run again: everything is skipped, nothing recomputed
        res2 = subprocess.run(cmd, capture_output=True, text=True, timeout=120)
        assert res2.returncode == 0 and "(2 already finished)" in res2.stdout
        # forecast per sweep case through the CLI
        fc = subprocess.run([tw, "forecast", str(out), "--limit-mm", "0.05", "--json"],
                            capture_output=True, text=True, timeout=60)
        assert fc.returncode == 0, fc.stderr
        cases = json.loads(fc.stdout)["cases"]
        assert set(cases) == {c.id for c in sw.cases}
        for fcs in cases.values():
            assert all(f["reached"] and not f["extrapolated"] and 0 < f["tonnage_Mt"] < 10 for f in fcs)
    finally:
        for p in reversed(procs):
            _stop(p)
        log.close()


# ---------------------------------------------------------------------------- the real engine
@pytest.mark.slow
def test_two_case_sweep_with_the_real_engine(tmp_path):
    # quasi_static passage model: the fastest real passage; the sweep machinery is what is tested here
    sw = parse_sweep("""
[base.run]
tonnage_Mt = 0.2
snapshot_every_Mt = 0.1
[base.dynamics]
model = "quasi_static"
[grid]
"vehicle.model" = ["traction", "traditional"]
""")
    outcome = run_sweep(sw, tmp_path / "out", n_workers=2)
    assert outcome.failed == [], outcome.records
    # the combined table equals a run of the same scenario made on its own, in this process
    case = sw.cases[1]
    single = run_scenario(case.scenario, tmp_path / "single")
    assert single["sections"]
    for label, s in single["sections"].items():
        v = outcome.dataset.sel({"vehicle.model": case.scenario["vehicle.model"], "section": label})
        assert float(v["max_depth_mm"]) == pytest.approx(s["max_depth_mm"], rel=1e-9, abs=1e-12)
        assert s["max_depth_mm"] >= 0.0
