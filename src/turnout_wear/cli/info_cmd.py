"""``turnout-wear run-info``: what a run holds, and the ``--section`` labels ``validate`` takes."""

from __future__ import annotations

import json

import click

# The stage modules (validation) are imported inside the commands, not here: each costs 0.5-2 s to import
# (numba-compiled kernels, scipy, xarray), which every `turnout-wear --help` would pay.

#: Models of ``results.nc``'s ``models`` attribute shown, in this order.
_MODEL_KEYS = ("passage", "vehicle", "normal", "tangential", "wear", "smoothing")


def _mark(line: str) -> str:
    return click.style(line, bold=True)


def echo_sections(info, *, reported_only: bool = False, example: bool = True) -> None:
    """The entries table and the ``validate`` command lines (shared with ``validate --list``)."""
    from turnout_wear.validation.examples import EXAMPLES, PREFIX
    from turnout_wear.validation.sections import section_table, shell_quote

    n_rep = len(info.reported)
    shown = n_rep if reported_only else len(info.entries)
    click.echo(f"results entries: {len(info.entries)} ({n_rep} reported, marked *)"
               + (f"; showing the {shown} reported (drop --reported for all)" if reported_only else ""))
    for line in section_table(info, reported_only=reported_only, mark=_mark):
        click.echo("  " + line)
    res = shell_quote(str(info.results))
    first = info.reported[0] if info.reported else (info.entries[0] if info.entries else None)
    if first is None:
        return
    click.echo("")
    click.echo("compare with a measured profile (MiniProf .ban or CSV, y z in mm):")
    click.echo(f"  turnout-wear validate {res} MEASURED {first.section_arg}")
    ex = [name for name in EXAMPLES if name in info.labels] if example else []
    for name in ex:
        click.echo(f"  turnout-wear validate {res} {PREFIX}{name} --section {shell_quote(name)}"
                   "   # the shipped SYNTHETIC example profile")
    click.echo("another rail component of a section: --section \"<section>/<component>\", e.g. "
               + next((shell_quote(e.label) for e in info.entries if "/" in e.label), '"straight_4821/stock rail"'))


def echo_run_info(info, *, reported_only: bool = False) -> None:
    """The run's metadata, then :func:`echo_sections`."""
    where = f"{info.run_dir} (results.nc)" if info.run_dir is not None else str(info.results)
    click.echo(f"run:       {where}")
    speed = f", {info.speed_kmh:g} km/h" if info.speed_kmh is not None else ""
    click.echo(f"route:     {info.route or '?'}, vehicle model {info.model or '?'}{speed}")
    target = f" of {info.tonnage_target_Mt:g} Mt" if info.tonnage_target_Mt is not None else ""
    why = f" ({info.stopped_reason})" if info.stopped_reason else ""
    click.echo(f"tonnage:   {info.tonnage_Mt:g} Mt{target}{why}")
    click.echo(f"snapshots: {', '.join(f'{t:g}' for t in info.snapshots_Mt)} Mt")
    models = [f"{k} {info.models[k]}" for k in _MODEL_KEYS if k in info.models]
    if models:
        click.echo(f"models:    {', '.join(models)}")
    click.echo("")
    echo_sections(info, reported_only=reported_only)


def load_info(run: str):
    """:func:`turnout_wear.validation.sections.read_run_info`, with its errors as usage errors."""
    from turnout_wear.validation.sections import read_run_info

    try:
        return read_run_info(run)
    except (FileNotFoundError, ValueError) as exc:
        raise click.UsageError(str(exc)) from None


@click.command("run-info")
@click.argument("run", metavar="RUN", type=click.Path(exists=True))
@click.option("--reported", "reported_only", is_flag=True, help="Only the reported sections' entries.")
@click.option("--json", "as_json", is_flag=True, help="Print everything as JSON.")
def run_info(run, reported_only, as_json):
    """What run directory RUN (or its results.nc) holds: route, model, tonnage, snapshots, and every
    results entry (label, x, side, rail component, reported, maximum depth at the last snapshot) with the
    exact --section argument that `turnout-wear validate` takes. Reported sections come first, marked *.

    An entry is a rail component of a worn section: "straight_4821" is the rail the section is named
    after (its straight switch rail), "straight_4821/stock rail" its stock rail."""
    info = load_info(run)
    if as_json:
        d = info.to_dict()
        if reported_only:
            d["entries"] = [e for e in d["entries"] if e["reported"]]
        click.echo(json.dumps(d))
        return
    echo_run_info(info, reported_only=reported_only)


COMMANDS = [run_info]
