"""``turnout-wear validate``: compare a run's predicted wear with a measured worn profile."""

from __future__ import annotations

import json
from pathlib import Path

import click

from turnout_wear.cli.info_cmd import echo_sections, load_info

# The stage modules (validation, profiles, plotting) are imported inside the commands, not here: each costs
# 0.5-2 s to import (numba-compiled kernels, scipy, matplotlib, xarray), which every `turnout-wear --help`
# would pay.


def _parse_region(text: str) -> tuple[float, float, float, float]:
    """``"YMIN,YMAX,ZMIN,ZMAX"`` in mm -> a box in m."""
    try:
        vals = [float(v) for v in text.split(",")]
    except ValueError:
        vals = []
    if len(vals) != 4:
        raise click.BadParameter(f"{text!r}: expected YMIN,YMAX,ZMIN,ZMAX in mm", param_hint="--ref-region")
    return tuple(v * 1e-3 for v in vals)


class MeasuredProfile(click.ParamType):
    """A measured profile file, or ``example:NAME`` for a shipped SYNTHETIC example profile."""

    name = "measured_profile"

    def convert(self, value, param, ctx):
        from turnout_wear.validation.examples import EXAMPLES, PREFIX, resolve_profile_arg

        try:
            path = resolve_profile_arg(str(value))
        except ValueError as exc:
            self.fail(str(exc), param, ctx)
        if not path.is_file():
            hint = f" (or {PREFIX}NAME for a shipped example: {', '.join(sorted(EXAMPLES))})"
            self.fail(f"{str(value)!r}: no such file{hint}", param, ctx)
        return str(path)


MEASURED = MeasuredProfile()


@click.command("validate")
@click.argument("results", type=click.Path(exists=True))
@click.argument("measured_profile", required=False, type=MEASURED)
@click.option("--section", default=None,
              help='Results entry to compare: a section name for the rail it is named after, e.g. straight_4821 '
                   '(its straight switch rail), or "<section>/<component>" for another rail component, e.g. '
                   '"straight_4821/stock rail" (quote the space). `turnout-wear run-info RUN` or '
                   '`validate --list RESULTS` lists them.')
@click.option("--list", "list_only", is_flag=True,
              help="List the run's results entries (the --section labels) and exit; MEASURED_PROFILE is then "
                   "not needed.")
@click.option("--tonnage-Mt", "tonnage", type=float, default=None,
              help="Snapshot tonnage to compare (default: the run's last).")
@click.option("--out", "out_dir", default=None, type=click.Path(file_okay=False),
              help="Directory for the figure (validation_<section>.png), validation.json and validation.md.")
@click.option("--json", "as_json", is_flag=True, help="Print the result as JSON (depths and ranges in mm).")
@click.option("--ref-region", "regions", multiple=True, metavar="YMIN,YMAX,ZMIN,ZMAX",
              help="Unworn reference region for the alignment, mm, in the new profile's frame "
                   "(repeatable; default: the new profile deeper than --ref-depth-mm below its top).")
@click.option("--ref-depth-mm", type=float, default=20.0, show_default=True,
              help="Depth below the top of the automatic reference regions (mm).")
@click.option("--threshold-mm", type=float, default=0.01, show_default=True,
              help="Depth above which a position counts as worn (mm).")
@click.option("--unit", type=click.Choice(["mm", "m", "um", "auto"]), default=None,
              help="Unit of the measured profile file (default mm).")
@click.option("--along", type=click.Choice(["y", "s"]), default="y", show_default=True,
              help="Compare depth against lateral position y, or against the new profile's arc length s "
                   "(for side wear on a vertical gauge face).")
@click.option("--mirror", is_flag=True, help="Mirror the measured profile y -> -y (a left-rail measurement).")
def validate_cmd(results, measured_profile, section, list_only, tonnage, out_dir, as_json, regions, ref_depth_mm,
                 threshold_mm, unit, along, mirror):
    """Align MEASURED_PROFILE (MiniProf or CSV, y z in mm) to the new profile of SECTION in RESULTS and
    report MAE, RMSE, R^2, the ratio of maximum depths and the wear ranges.

    RESULTS is a run's results.nc (or its run directory). MEASURED_PROFILE may be example:straight_4821,
    the shipped SYNTHETIC example profile (a made-up worn straight switch rail, not a measurement):

    \b
        turnout-wear run-info RUN        # the --section labels of the run
        turnout-wear validate RUN/results.nc example:straight_4821 --section straight_4821
        turnout-wear validate RUN/results.nc measured.ban --section "straight_4821/stock rail"
    """
    from turnout_wear.profiles import read_profile
    from turnout_wear.validation.sections import results_path
    from turnout_wear.validation.validate import report_markdown, validate

    if list_only:
        info = load_info(results)
        if as_json:
            click.echo(json.dumps(info.to_dict()["entries"]))
        else:
            echo_sections(info)
        return
    try:
        results = str(results_path(results))
    except FileNotFoundError as exc:
        raise click.UsageError(str(exc)) from None
    if measured_profile is None:
        raise click.UsageError("missing MEASURED_PROFILE (a profile file, or example:straight_4821 for the shipped "
                               "synthetic example); --list shows the run's entries without one")
    if section is None:
        from turnout_wear.validation.sections import read_run_info

        try:
            rep = [e.section_arg for e in read_run_info(results).reported]
        except (OSError, ValueError):
            rep = []
        hint = f" (reported: {', '.join(rep)})" if rep else ""
        raise click.UsageError(f"missing --section{hint}; `turnout-wear validate --list {results}` lists every entry")
    boxes = [_parse_region(r) for r in regions] or None
    try:
        measured = read_profile(measured_profile, kind="rail", unit=unit)
    except ValueError as exc:  # ProfileFormatError and UnitError are ValueErrors too
        raise click.BadParameter(str(exc), param_hint="MEASURED_PROFILE") from exc
    if mirror:
        measured = measured.mirror()
    try:
        rep = validate(
            results,
            measured,
            section,
            tonnage,
            regions=boxes,
            reference_depth=ref_depth_mm * 1e-3,
            threshold=threshold_mm * 1e-3,
            abscissa=along,
        )
    except ValueError as exc:
        raise click.UsageError(str(exc)) from exc
    synthetic = bool(measured.meta.get("synthetic"))
    if synthetic:
        click.echo(f"note: {measured_profile} is a SYNTHETIC example profile, not a measurement: agreement "
                   "with it says nothing about the model", err=True)
    summary = rep.to_dict()
    summary["measured_profile"] = str(measured_profile)
    summary["measured_synthetic"] = synthetic
    if out_dir is not None:
        from turnout_wear.plotting.validation import plot_validation

        out = Path(out_dir)
        out.mkdir(parents=True, exist_ok=True)
        safe = section.replace("/", "_")
        fig = plot_validation(rep, out / f"validation_{safe}.png")
        (out / "validation.json").write_text(json.dumps(summary, indent=2) + "\n")
        (out / "validation.md").write_text(report_markdown(rep))
        summary["figure"] = str(fig)
    if as_json:
        click.echo(json.dumps(summary))
        return
    click.echo(report_markdown(rep), nl=False)
    al = rep.alignment
    click.echo(
        f"alignment: {al.angle * 1e3:.3f} mrad, dy {al.dy * 1e3:.3f} mm, dz {al.dz * 1e3:.3f} mm "
        f"({al.n_reference} reference points, rms {al.rms_residual * 1e6:.2f} um; "
        f"1-sigma: {al.sigma[0] * 1e3:.3f} mrad, {al.sigma[1] * 1e6:.2f} um, {al.sigma[2] * 1e6:.2f} um)"
    )
    if "figure" in summary:
        click.echo(f"wrote {summary['figure']}")


COMMANDS = [validate_cmd]
