"""``turnout-wear sweep`` (scenario sweeps on Dask) and ``turnout-wear forecast`` (grinding forecast)."""

from __future__ import annotations

import json
from pathlib import Path

import click

from turnout_wear.simulation.forecast import forecast_run, forecast_sweep, is_sweep_dir

# The stage modules (simulation.sweep, plotting) are imported inside the commands, not here: each costs
# 0.5-2 s to import (numba-compiled kernels, scipy, matplotlib, xarray), which every `turnout-wear --help`
# would pay; so is tqdm (with tqdm.auto about 60 ms).


@click.command("sweep")
@click.argument("sweep_file", type=click.Path(exists=True, dir_okay=False))
@click.option("--out", "out_dir", required=True, type=click.Path(file_okay=False),
              help="Sweep directory: cases/<id>/ run directories, sweep.nc, sweep.csv, figures/.")
@click.option("--scheduler", default=None, metavar="ADDRESS",
              help="Send the cases to this running Dask scheduler (tcp://host:8786) instead of a local cluster.")
@click.option("--workers", "n_workers", type=click.IntRange(min=1), default=None,
              help="Worker processes of the local cluster (default: one per CPU, at most one per case).")
@click.option("--force", is_flag=True, help="Rerun every case, including finished ones.")
@click.option("--engine", default=None, metavar="MODULE:ATTR",
              help="Engine factory ((scenario, workers=n) -> RunSetup) instead of the physics engine; e.g. "
                   "turnout_wear.simulation._analytic:build_run, the synthetic test engine.")
@click.option("--no-figures", is_flag=True, help="Do not draw the figures.")
@click.option("--quiet", is_flag=True, help="No progress bar.")
def sweep(sweep_file, out_dir, scheduler, n_workers, force, engine, no_figures, quiet):
    """Run every case of SWEEP_FILE (a base scenario and the keys to vary) on Dask.

    Finished cases in --out are skipped, so an interrupted sweep resumes when run again; a failing
    case is recorded (cases/<id>/error.txt and sweep.csv) and the others go on. Exit code 1 if any
    case failed.
    """
    try:  # the optional extra (dask.distributed), which turnout_wear.simulation.sweep needs
        from turnout_wear.simulation.sweep import load_sweep, plan_cases, resolve_engine_factory, run_sweep
    except ModuleNotFoundError as exc:
        if (exc.name or "").partition(".")[0] not in ("dask", "distributed"):
            raise
        raise click.ClickException(
            f"sweeps run on Dask, which is not installed ({exc.name or exc}); install the extra: "
            "pip install 'turnout-wear[sweep]'"
        ) from None

    if scheduler is not None and n_workers is not None:
        raise click.UsageError("--workers sizes the local cluster; with --scheduler the cluster's workers are used")
    sw = load_sweep(sweep_file)
    if engine is not None:
        resolve_engine_factory(engine)  # fail here, before any worker starts, if it cannot be loaded
    out = Path(out_dir)
    plan = plan_cases(sw, out, force)
    n_skip = sum(1 for a in plan.values() if a == "skip")
    bar = None
    if not quiet:
        from tqdm.auto import tqdm

        bar = tqdm(total=len(sw.cases), initial=n_skip, desc="cases", unit="case")

    def progress(case_id: str, status: str) -> None:
        if bar is not None:
            bar.update(1)
            if status != "complete":
                bar.write(f"case {case_id} failed")

    try:
        outcome = run_sweep(sw, out, scheduler=scheduler, n_workers=n_workers, force=force,
                            engine_factory=engine, progress=progress)
    finally:
        if bar is not None:
            bar.close()
    if not no_figures:
        from turnout_wear.plotting.sweep import plot_sweep

        plot_sweep(outcome.dataset, sw.keys, out / "figures")
    n = len(sw.cases)
    n_fail = len(outcome.failed)
    click.echo(f"{n - n_fail} of {n} cases complete ({len(outcome.skipped)} already finished), {n_fail} failed; "
               f"results in {out / 'sweep.nc'} and {out / 'sweep.csv'}")
    for cid in outcome.failed:
        click.echo(f"  failed: {cid}: {outcome.records[cid]['error']}  (see {out / 'cases' / cid / 'error.txt'})")
    if n_fail:
        raise _CasesFailed(f"{n_fail} of {n} cases failed")


class _CasesFailed(click.ClickException):
    """Some cases failed: exit code 1 (the results of the others are written)."""

    exit_code = 1


@click.command("forecast")
@click.argument("run_dir", type=click.Path(exists=True, file_okay=False))
@click.option("--limit-mm", "limit_mm", type=float, required=True, help="Depth limit (grinding criterion), mm.")
@click.option("--extrapolate", is_flag=True,
              help="Beyond the simulated tonnage, continue the last interval's wear rate (marked extrapolated).")
@click.option("--json", "as_json", is_flag=True, help="Print JSON.")
def forecast(run_dir, limit_mm, extrapolate, as_json):
    """Tonnage at which each section's maximum depth reaches --limit-mm, for a run or every case of a sweep."""
    if not (limit_mm > 0 and limit_mm < float("inf")):
        raise click.BadParameter(f"must be a finite depth > 0 mm, got {limit_mm}", param_hint="--limit-mm")
    if is_sweep_dir(run_dir):
        per_case = forecast_sweep(run_dir, limit_mm, extrapolate)
        if as_json:
            click.echo(json.dumps({"limit_mm": limit_mm, "cases": {
                cid: ([f.to_dict() for f in v] if isinstance(v, list) else {"error": v})
                for cid, v in per_case.items()}}, indent=1))
            return
        for cid, v in per_case.items():
            if isinstance(v, str):
                click.echo(f"{cid}: {v}")
                continue
            for f in v:
                click.echo(f"{cid}: {f.section}: {f.message}")
        return
    fcs = forecast_run(run_dir, limit_mm, extrapolate)
    if as_json:
        click.echo(json.dumps({"limit_mm": limit_mm, "sections": [f.to_dict() for f in fcs]}, indent=1))
        return
    for f in fcs:
        click.echo(f"{f.section}: {f.message}")


COMMANDS = [sweep, forecast]
