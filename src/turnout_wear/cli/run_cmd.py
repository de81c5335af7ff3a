"""``turnout-wear run``, ``scenario init``, ``study paper`` and ``calibrate``: the wear prediction."""

from __future__ import annotations

import json
import sys
import time
from pathlib import Path

import click
import numpy as np

from turnout_wear.cli.validate_cmd import MEASURED as _MEASURED  # a file or example:NAME
from turnout_wear.errors import RunExistsError, ScenarioError

# The stage modules (simulation, validation, profiles) are imported inside the commands, not here: each
# costs 0.5-2 s to import (numba-compiled kernels, scipy, matplotlib, xarray), which every `turnout-wear
# --help` would pay; so is tqdm (with tqdm.auto about 60 ms).


def _load(scenario_path: str | None):
    from turnout_wear.simulation.scenario import default_scenario, load_scenario

    return default_scenario() if scenario_path is None else load_scenario(scenario_path)


def _progress_bar(total_Mt: float, desc: str):
    from tqdm.auto import tqdm

    bar = tqdm(total=round(total_Mt, 6), desc=desc, unit="Mt", bar_format=(
        "{desc}: {percentage:3.0f}%|{bar}| {n:.2f}/{total:.2f} Mt [{elapsed}]{postfix}"))
    marks: list[tuple[float, float]] = []  # (time, tonnage) after each update
    state = {"updates": "", "eta": ""}

    def show(doing: str = "") -> None:
        parts = [p for p in (state["updates"], doing, state["eta"]) if p]
        bar.set_postfix_str(", ".join(parts))
        bar.refresh()

    def update(tonnage: float, n_updates: int | str) -> None:
        """Progress after a profile update, or (``n_updates`` a string) what the run is doing now."""
        if isinstance(n_updates, str):
            show(n_updates)
            return
        bar.n = round(min(tonnage, total_Mt), 6)
        marks.append((time.perf_counter(), tonnage))
        state["updates"] = f"{n_updates} updates"
        state["eta"] = _eta(marks, total_Mt, bar.start_t)
        show()

    return bar, update


def _eta(marks: list[tuple[float, float]], total_Mt: float, start: float) -> str:
    """Time left, from the measured rate of the updates after the first (the first also compiles and
    builds the route's tables), or of the first alone while it is the only one."""
    (t1, m1), (tn, mn) = marks[0], marks[-1]
    if len(marks) > 1 and mn > m1:
        rate = (mn - m1) / (tn - t1)
    elif mn > 0:
        rate = mn / max(tn - start, 1e-9)
    else:
        return ""
    left = max(total_Mt - mn, 0.0) / rate
    return f"ETA {int(left // 60)}:{int(left % 60):02d}"


@click.command("run")
@click.argument("scenario", required=False, type=click.Path(dir_okay=False))
@click.option("--out", "out_dir", default="turnout-wear-run", show_default=True, type=click.Path(file_okay=False),
              help="Run directory for results, figures, report and checkpoints.")
@click.option("--resume", "resume_dir", default=None, type=click.Path(file_okay=False),
              help="Continue the interrupted run in this directory (uses its scenario.toml).")
@click.option("--force", is_flag=True, help="Overwrite an existing run directory.")
@click.option("--tonnage-Mt", "tonnage", type=float, default=None, help="Override run.tonnage_Mt.")
@click.option("--quiet", is_flag=True, help="No progress bar.")
@click.option("--workers", type=click.IntRange(0, 256), default=0, show_default=True,
              help="Processes sharing each passage's sections and contact tables (0: the available CPUs, "
                   "at most 4). Results do not depend on it.")
@click.option("--keep-checkpoint", is_flag=True,
              help="Keep the wear loop's checkpoint after the run has finished (removed by default).")
def run(scenario, out_dir, resume_dir, force, tonnage, quiet, workers, keep_checkpoint):
    """Predict rail wear for SCENARIO (default: the built-in CN18 study, straight route, 350 km/h, 30 Mt)."""
    from turnout_wear.simulation.api import run_scenario

    if resume_dir is not None:
        if scenario is not None or tonnage is not None or force:
            given = [n for n, v in (("SCENARIO", scenario), ("--tonnage-Mt", tonnage), ("--force", force or None))
                     if v is not None]
            raise click.UsageError(f"--resume continues the run with the scenario stored in {resume_dir}; "
                                   f"{', '.join(given)} cannot change it (start a new run instead)")
        out, sc = Path(resume_dir), None
        from turnout_wear.simulation.scenario import load_scenario

        total = load_scenario(out / "scenario.toml")["run.tonnage_Mt"] if (out / "scenario.toml").exists() else 1.0
    else:
        out, sc = Path(out_dir), _load(scenario)
        if tonnage is not None:
            sc = sc.with_overrides({"run.tonnage_Mt": tonnage})
        total = sc["run.tonnage_Mt"]
    bar, update = (None, None) if quiet else _progress_bar(total, "wear")
    try:
        summary = run_scenario(sc, out, force=force, resume=resume_dir is not None, progress=update,
                               workers=workers, keep_checkpoint=keep_checkpoint)
    finally:
        if bar is not None:
            bar.close()
    for name, s in summary["sections"].items():
        rng = s["wear_range_mm"]
        band = f"wear range {rng[0]:.2f} .. {rng[1]:.2f} mm" if rng else "no wear above 0.01 mm"
        click.echo(f"{name}: max depth {s['max_depth_mm']:.4f} mm on {s['max_depth_rail']}, {band}")
    if summary.get("stopped_reason", "tonnage reached") != "tonnage reached":
        click.echo(f"warning: {summary['stopped_reason']}", err=True)
    click.echo(f"results in {out} ({summary['n_updates']} updates, {summary['run_time_s']:.1f} s); "
               f"open {out / 'report.html'}")


@click.group("scenario")
def scenario():
    """Scenario files."""


@scenario.command("init")
@click.argument("file", type=click.Path(dir_okay=False))
@click.option("--force", is_flag=True, help="Overwrite FILE.")
def scenario_init(file, force):
    """Write the default scenario, with a comment on every key, to FILE."""
    from turnout_wear.simulation.scenario import default_scenario, write_scenario

    p = Path(file)
    if p.exists() and not force:
        raise RunExistsError(f"{p} exists; use --force to overwrite")
    write_scenario(default_scenario(), p)
    click.echo(f"wrote {p}")


@scenario.command("check")
@click.argument("file", type=click.Path(exists=True, dir_okay=False))
def scenario_check(file):
    """Validate FILE and print the resolved scenario as JSON."""
    sc = _load(file)
    click.echo(json.dumps(sc.to_dict(), indent=1))



@click.group("study")
def study():
    """Studies made of several runs."""


@study.command("paper")
@click.option("--out", "out_dir", default="turnout-wear-study", show_default=True, type=click.Path(file_okay=False))
@click.option("--scenario", "scenario_path", default=None, type=click.Path(dir_okay=False),
              help="Base scenario (default: the built-in one).")
@click.option("--tonnage-Mt", "tonnage", type=float, default=None, help="Override run.tonnage_Mt.")
@click.option("--routes", default="straight,diverging", show_default=True,
              help="Comma-separated routes to run.")
@click.option("--seeds", type=click.IntRange(1, 50), default=3, show_default=True,
              help="Irregularity seeds (dynamics.seed = 0..N-1) per case: the table gives mean and spread.")
@click.option("--traction-scales", default="", help="Extra traction factors for the traction model, e.g. '0,4' "
              "(vehicle.traction_scale; 1 is always run).")
@click.option("--force", is_flag=True, help="Overwrite existing run directories.")
def study_paper(out_dir, scenario_path, tonnage, routes, seeds, traction_scales, force):
    """The paper's study: both routes with the traction and the traditional model, each over several
    irregularity seeds, with traction/traditional and its uncertainty (writes study.csv, study.md)."""
    from turnout_wear.simulation.study import run_study, study_markdown

    base = _load(scenario_path)
    if tonnage is not None:
        base = base.with_overrides({"run.tonnage_Mt": tonnage})
    route_list = [r.strip() for r in routes.split(",") if r.strip()]
    bad = [r for r in route_list if r not in ("straight", "diverging")]
    if bad or not route_list:
        raise click.BadParameter(f"unknown route(s) {bad}; use straight and/or diverging", param_hint="--routes")
    try:
        scales = [float(v) for v in traction_scales.split(",") if v.strip()]
    except ValueError:
        raise click.BadParameter(f"not a list of numbers: {traction_scales!r}", param_hint="--traction-scales") from None
    rows = run_study(out_dir, base, force=force, routes=tuple(route_list), seeds=tuple(range(seeds)),
                     traction_scales=tuple(scales))
    click.echo(study_markdown(rows))
    click.echo(f"wrote {Path(out_dir) / 'study.csv'}")


def _calibration_progress():
    """A ``progress`` callback for :func:`fit_coefficient_scale` that writes a line when each run starts
    and ends (the case, its coefficient scale, depth and the elapsed time) and a tonnage bar while it
    runs, all on stderr; and a function closing the bar."""
    from tqdm.auto import tqdm

    state = {"bar": None}

    def close() -> None:
        if state["bar"] is not None:
            state["bar"].close()
            state["bar"] = None

    def update(p) -> None:
        if p.event == "start":
            close()
            what = ("sensitivity run, 10 % above the fit" if p.case == "run_sensitivity"
                    else f"run {p.run + 1} of at most {p.max_runs}")
            tqdm.write(f"calibrate {p.case} ({what}): coefficient scale {p.factor:.4f}, target "
                       f"{p.target_mm:.4f} mm [{p.elapsed_s:.1f} s elapsed]", file=sys.stderr)
        elif p.event == "update":
            total = p.tonnage_target_Mt or 1.0
            if state["bar"] is None:
                state["bar"] = tqdm(total=round(total, 6), desc=f"  {p.case}", unit="Mt", leave=False,
                                    file=sys.stderr, bar_format="{desc}: {percentage:3.0f}%|{bar}| "
                                    "{n:.2f}/{total:.2f} Mt [{elapsed}<{remaining}]{postfix}")
            bar = state["bar"]
            if p.message:
                bar.set_postfix_str(p.message)
            else:
                bar.n = round(min(p.tonnage_Mt or 0.0, total), 6)
                bar.set_postfix_str(f"{p.n_updates} updates")
            bar.refresh()
        elif p.event == "done":
            close()
            tqdm.write(f"calibrate {p.case}: max depth {p.depth_mm:.4f} mm at coefficient scale {p.factor:.4f} "
                       f"({p.depth_mm / p.target_mm:.1%} of the target); run {p.run_elapsed_s:.1f} s, "
                       f"{p.elapsed_s:.1f} s elapsed", file=sys.stderr)

    return update, close


@click.command("calibrate")
@click.argument("scenario_path", metavar="SCENARIO", type=click.Path(exists=True, dir_okay=False))
@click.argument("measured", type=_MEASURED)
@click.option("--section", required=True,
              help="Reported section the measurement belongs to (a section name, e.g. straight_4821; the rail "
                   "measured is --component).")
@click.option("--component", default=None,
              help="Rail component measured (e.g. 'stock rail'); default the machined rail of the section.")
@click.option("--tonnage-Mt", "tonnage", type=float, default=None,
              help="Tonnage of the measurement (default: the scenario's run.tonnage_Mt).")
@click.option("--out", "out_dir", default="turnout-wear-calibration", show_default=True,
              type=click.Path(file_okay=False))
@click.option("--aligned", is_flag=True,
              help="MEASURED is already on the design baseline (no rigid alignment fit).")
@click.option("--json", "as_json", is_flag=True, help="Print the result as JSON.")
@click.option("--rtol", type=click.FloatRange(1e-4, 0.5), default=0.01, show_default=True,
              help="Relative tolerance on the maximum depth (short runs scatter by a few per cent: 0.03-0.05).")
@click.option("--max-runs", type=click.IntRange(1, 50), default=5, show_default=True,
              help="Most runs of the secant iteration (one more measures the sensitivity if the first fits).")
@click.option("--quiet", is_flag=True, help="No progress (per-run lines and tonnage bar on stderr).")
def calibrate(scenario_path, measured, section, component, tonnage, out_dir, aligned, as_json, rtol, max_runs,
              quiet):
    """Fit wear.coefficient_scale so the predicted maximum depth matches the MEASURED profile's.

    Each evaluated case is a full run (in OUT/run_0, run_1, ...); progress goes to stderr. MEASURED may
    be example:straight_4821, the shipped SYNTHETIC example profile (not a measurement)."""
    from turnout_wear.simulation.calibrate import fit_coefficient_scale
    from turnout_wear.simulation.sections import new_section_profile
    from turnout_wear.validation.align import measured_wear_depth, normal_depth, surface_indices

    sc = _load(scenario_path)
    new = new_section_profile(sc, section, component)
    from turnout_wear.profiles import read_profile

    try:
        prof = read_profile(measured, kind="rail")
        if aligned:
            d = normal_depth(new, prof)[surface_indices(new)]
            target = float(np.nanmax(d)) if np.any(np.isfinite(d)) else float("nan")
        else:
            target = measured_wear_depth(new, prof)
    except ValueError as exc:
        raise ScenarioError("MEASURED", f"{measured}: {exc}") from None
    if prof.meta.get("synthetic"):
        click.echo(f"note: {measured} is a SYNTHETIC example profile, not a measurement: the fitted factor "
                   "says nothing about real wear", err=True)
    if not target > 0:
        raise ScenarioError("MEASURED", f"{measured}: no wear measured against the new {section} profile")
    update, close = (None, None) if quiet else _calibration_progress()
    try:
        # the prediction compared is that of the rail measured, not the section's maximum over its rails
        entry = section if component is None else f"{section}/{component}"
        res = fit_coefficient_scale(sc, target * 1e3, entry, out_dir, tonnage_Mt=tonnage, rtol=rtol,
                                    max_runs=max_runs, progress=update)
    finally:
        if close is not None:
            close()
    out = {"factor": res.factor, "sensitivity_dlnD_dlnf": res.sensitivity, "predicted_mm": res.predicted_mm,
           "measured_mm": res.target_mm, "runs": res.runs, "scenario": res.scenario_path}
    if as_json:
        click.echo(json.dumps(out))
    else:
        click.echo(f"coefficient scale {res.factor:.4f} (d ln D / d ln f = {res.sensitivity:.3f}); "
                   f"predicted {res.predicted_mm:.4f} mm vs measured {res.target_mm:.4f} mm; "
                   f"rerun with: turnout-wear run {res.scenario_path} --out DIR")


COMMANDS = [run, scenario, study, calibrate]
