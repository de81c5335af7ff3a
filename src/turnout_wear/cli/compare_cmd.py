"""``turnout-wear compare``: the paper's comparisons, reproduced (wear models, smoothing methods).

Each subcommand runs a study of :mod:`turnout_wear.studies` (``compare wear-models``:
:mod:`~turnout_wear.studies.wear_models`, ``compare smoothing``: :mod:`~turnout_wear.studies.smoothing_methods`).
Other command modules attach their own subcommands to the :data:`compare` group (``compare contact``,
:mod:`~turnout_wear.studies.contact_models`, from :mod:`turnout_wear.cli.contact_mech_cmd`).
Units at this boundary: mm, km/h, N, m for positions along the route.
"""

from __future__ import annotations

import math
import time
from pathlib import Path

import click

from turnout_wear.cli.contact_mech_cmd import COMPARE_COMMANDS
from turnout_wear.conventions import KMH, MM

# The stage modules (studies, simulation, turnout) are imported inside the commands, not here: each costs
# 0.5-2 s to import (numba-compiled kernels, scipy, matplotlib), which every `turnout-wear --help` would
# pay.


@click.group("compare")
def compare() -> None:
    """Reproduce the paper's comparisons; each writes CSV, PNG and a Markdown table to --out."""


def _removed_shift_option(ctx, param, value):
    if value is not None:
        raise click.UsageError(
            f"--{param.name.replace('_', '-')} was removed: the multi-shift sweep is not what the paper "
            "computes (docs/decisions/paper-comparisons.md); compare wear-models computes the paper's single "
            "patch (--yw-mm), compare smoothing the raw wear of a multibody passage.", ctx=ctx)
    return value


def _removed_shift_options(f):
    for name in ("--shift-step-mm", "--shift-max-mm", "--shift-min-mm"):
        f = click.option(name, type=float, default=None, hidden=True, expose_value=False, is_eager=True,
                         callback=_removed_shift_option)(f)
    return f


def _parse_creepages(ctx, param, value):
    if value is None:
        return None
    from turnout_wear.studies.wear_models import PaperCaseError, check_creepages

    parts = [p for p in value.replace(" ", "").split(",")]
    if len(parts) != 3:
        raise click.BadParameter(f"need three numbers xi,eta,phi (phi in 1/m), got {value!r}", ctx, param)
    try:
        return check_creepages([float(p) for p in parts])
    except (ValueError, PaperCaseError) as exc:
        raise click.BadParameter(str(exc), ctx, param) from None


_CASE_OPTIONS = {"top_width": "--top-width-mm", "yw": "--yw-mm", "speed": "--speed-kmh",
                 "creepages": "--creepages", "repeats": "--repeats"}


@compare.command("wear-models")
@click.option("--out", "out", type=click.Path(file_okay=False, path_type=Path), required=True,
              help="Output directory.")
@click.option("--top-width-mm", type=float, default=30.0, show_default=True,
              help="Top width of the straight switch rail at the section (the paper's 30 mm).")
@click.option("--yw-mm", type=float, default=0.0, show_default=True,
              help="Lateral wheelset shift toward the switch rail (the design puts the tread on the switch "
                   "rail at 0 and 3 mm).")
@click.option("--speed-kmh", type=float, default=350.0, show_default=True, help="Rolling speed.")
@click.option("--creepages", default=None, callback=_parse_creepages, metavar="XI,ETA,PHI",
              help="Creepages of the patch (phi in 1/m); default: from a one-car dynamics run at the section.")
@click.option("--repeats", type=int, default=7, show_default=True, help="Timing repeats (best is kept).")
@_removed_shift_options
def wear_models(out: Path, top_width_mm: float, yw_mm: float, speed_kmh: float, creepages, repeats: int) -> None:
    """Archard, wear index, wear work and Zobory on the paper's one patch (its Table 2).

    The LMA tread on the straight switch rail at the 30 mm top-width section, N = 62.64 kN, f = 0.35,
    creepages from the dynamics (or --creepages): 2-D maximum depth, wear range above one shared
    threshold, computation time; Archard / model beside the paper's ratios.
    """
    from turnout_wear.studies.wear_models import PaperCase, PaperCaseError, compare_wear_models

    t0 = time.perf_counter()
    try:
        case = PaperCase(top_width=top_width_mm * MM, yw=yw_mm * MM, speed=speed_kmh * KMH, creepages=creepages,
                         repeats=repeats)
        t = compare_wear_models(out, case)
    except PaperCaseError as exc:
        hint = _CASE_OPTIONS.get(exc.option)
        if hint is None:
            raise click.ClickException(str(exc)) from None
        raise click.BadParameter(str(exc), param_hint=hint) from None
    cr = t.creepages
    click.echo(f"section x = {t.section.x:.3f} m ({t.section.top_width / MM:.1f} mm top width, {t.section.side}), "
               f"yw = {yw_mm:g} mm, patch on the {t.section.labels[t.point.switch_index]} at y = "
               f"{t.point.point.y_rail / MM:.2f} mm, N = {t.case.N:.0f} N, f = {t.case.mu:g}")
    click.echo(f"creepages xi = {cr.xi:.4e}, eta = {cr.eta:.4e}, phi = {cr.phi:.4e} 1/m ({cr.source})")
    click.echo(f"shared wear-range threshold {t.threshold:.3e} m ({t.case.threshold_rel:.0%} of the largest 2-D max)")
    click.echo(f"{'model':11s} {'max (m)':>10s} {'area mm2':>9s} {'width mm':>9s} {'time us':>8s}   Archard/model: "
               f"{'max (paper)':>14s} {'range (paper)':>14s} {'width':>6s} {'time (paper)':>13s}")
    for r in t.rows:
        click.echo(f"{r['model']:11s} {r['max_depth_m']:10.3e} {r['range_area_mm2']:9.2f} {r['range_width_mm']:9.2f} "
                   f"{r['time_s'] * 1e6:8.1f}   {'':14s} "
                   f"{r['archard_max_over_model']:6.2f} ({r['paper_max']:5.2f}) "
                   f"{r['archard_range_over_model']:6.2f} ({r['paper_range']:5.2f}) "
                   f"{r['archard_width_over_model']:6.2f} {r['archard_time_over_model']:6.2f} ({r['paper_time']:4.1f})")
    click.echo("differs from the paper: see wear_models.md (derived wear-work and provisional Zobory "
               "coefficients, our dynamics' creepages, implementation-dependent times)")
    click.echo(f"wrote {out}/wear_models.csv, wear_models_strips.csv, wear_models_case.json, wear_models.md, "
               f"wear_models.png ({time.perf_counter() - t0:.1f} s)")


@compare.command("smoothing")
@click.option("--out", "out", type=click.Path(file_okay=False, path_type=Path), required=True,
              help="Output directory.")
@click.option("--scenario", "scenario_path", type=click.Path(dir_okay=False, exists=True), default=None,
              help="Scenario of the passage (default: the default scenario); its smoothing is set to none.")
@click.option("--window-mm", type=float, default=1.0, show_default=True,
              help="Physical window width W of every filter.")
@click.option("--x-min-m", type=float, default=0.0, show_default=True,
              help="First section position along the route (m).")
@click.option("--x-max-m", type=float, default=None,
              help="Last section position (m); default: the end of the switch rail.")
@click.option("--max-sections", type=int, default=None,
              help="Use at most this many section positions of the range, evenly spread.")
@click.option("--side", type=click.Choice(["both", "guided"]), default="both", show_default=True,
              help="Sections of both track sides, or only the side with the switch rail.")
@click.option("--speed-kmh", type=float, default=None, help="Running speed (default: the scenario's).")
@click.option("--repeats", type=int, default=5, show_default=True, help="Timing repeats (best is kept).")
@_removed_shift_options
def smoothing(out: Path, scenario_path, window_mm: float, x_min_m: float, x_max_m, max_sections, side: str,
              speed_kmh, repeats: int) -> None:
    """F, S and time of each smoothing method on the raw switch-panel wear of one passage (paper Table 3).

    One multibody passage of the wear engine with smoothing none gives the raw wear of every
    switch-panel section; every filter smooths it at the same window width W; S_median / S_method
    beside the paper's 103.73 (moving average), 239.65 (Gaussian), 297.32 (adaptive).
    """
    from turnout_wear.simulation.raw_wear import raw_switch_panel_wear
    from turnout_wear.simulation.scenario import load_scenario
    from turnout_wear.simulation.state import BASE_STEP
    from turnout_wear.studies.smoothing_methods import MIN_WINDOW_SAMPLES, compare_smoothing

    w_min = MIN_WINDOW_SAMPLES * BASE_STEP / MM
    if not (math.isfinite(window_mm) and window_mm >= w_min - 1e-9):
        raise click.BadParameter(f"must be at least {w_min:g} mm ({MIN_WINDOW_SAMPLES:g} samples of the "
                                 f"{BASE_STEP / MM:g} mm grid), got {window_mm!r}", param_hint="--window-mm")
    if max_sections is not None and max_sections < 1:
        raise click.BadParameter("must be >= 1", param_hint="--max-sections")
    if repeats < 1:
        raise click.BadParameter("must be >= 1", param_hint="--repeats")
    if speed_kmh is not None and not (0 < speed_kmh <= 500):
        raise click.BadParameter("must be in (0, 500] km/h", param_hint="--speed-kmh")
    if x_min_m < 0 or (x_max_m is not None and x_max_m < x_min_m):
        raise click.BadParameter("need 0 <= --x-min-m <= --x-max-m", param_hint="--x-min-m/--x-max-m")
    t0 = time.perf_counter()
    sc = load_scenario(scenario_path) if scenario_path else None
    if side == "guided":
        from turnout_wear.simulation.scenario import default_scenario
        from turnout_wear.turnout import load_turnout

        base = sc or default_scenario()
        sides = (load_turnout(base["turnout.name"]).guided_side(base["turnout.route"]),)
    else:
        sides = ("left", "right")
    try:
        raw = raw_switch_panel_wear(sc, x_min=x_min_m, x_max=x_max_m, max_positions=max_sections, sides=sides,
                                    speed_kmh=speed_kmh)
    except ValueError as exc:
        if "x_min" in str(exc) or "wear section between" in str(exc):
            raise click.BadParameter(str(exc), param_hint="--x-min-m/--x-max-m") from None
        raise
    res = compare_smoothing(raw.curves, out, window=window_mm * MM, repeats=repeats,
                            meta={"source": raw.describe(), "notes": raw.notes})
    click.echo(raw.describe())
    click.echo(f"window W = {window_mm:g} mm for every filter; F, S summed over the {len(raw.curves)} curves")
    click.echo(f"{'method':23s} {'parameters':28s} {'F sum (m^2)':>12s} {'S sum (m^2)':>12s} {'time us':>8s} "
               f"{'S_med/S':>9s} {'paper':>8s}")
    for r in res.rows:
        paper = r["paper_S_median_over_S_method"]
        click.echo(f"{r['method']:23s} {r['params']:28s} {r['F_sum_m2']:12.3e} {r['S_sum_m2']:12.3e} "
                   f"{r['time_mean_s'] * 1e6:8.1f} {r['S_median_over_S_method']:9.2f} "
                   f"{'-' if math.isnan(paper) else format(paper, '.2f'):>8s}")
    click.echo("differs from the paper: see smoothing.md (our raw wear, equal windows, adaptive windows)")
    click.echo(f"wrote {out}/smoothing.csv, smoothing_sections.csv, smoothing.md, smoothing.png "
               f"({time.perf_counter() - t0:.1f} s)")


def _attach_contact_comparison() -> None:
    # `compare contact` lives with the contact-mechanics commands
    for command in COMPARE_COMMANDS:
        compare.add_command(command)


_attach_contact_comparison()
