"""``turnout-wear profile``: inspect, draw and convert wheel and rail profiles."""

from __future__ import annotations

import json
import re
from pathlib import Path

import click

from turnout_wear.errors import ProfileFormatError, TurnoutWearError

# The stage modules (profiles, plotting, simulation.results) are imported inside the commands, not here:
# each costs 0.5-2 s to import (numba-compiled kernels, scipy, matplotlib, xarray), which every
# `turnout-wear --help` would pay.

_KIND = click.Choice(["wheel", "rail"])
_UNIT = click.Choice(["mm", "m", "um", "auto"])


def _load(source: str, kind, unit, mirror_y):
    """A profile from a file path or a built-in name (a file of that name wins)."""
    from turnout_wear.profiles import BUILTIN_NAMES, builtin_profile, read_profile

    path = Path(source)
    if path.exists():
        return read_profile(path, kind=kind, unit=unit, mirror_y=mirror_y or None)
    if source.upper() in BUILTIN_NAMES:
        return builtin_profile(source)
    raise ProfileFormatError(f"no such file, and not a built-in profile ({', '.join(BUILTIN_NAMES)})", source)


def _file_options(f):
    f = click.option("--mirror-y", is_flag=True, help="Mirror y -> -y after reading.")(f)
    f = click.option("--unit", type=_UNIT, default=None, help="Unit of text/MiniProf files (default mm).")(f)
    f = click.option("--kind", type=_KIND, default=None, help="wheel or rail (needed for bare text files).")(
        f
    )
    return f


def profile_summary(p) -> dict:
    """The ``profile info --json`` record of a profile (lengths in mm)."""
    return {
        "name": p.name,
        "kind": p.kind,
        "n_points": p.n_points,
        "y_min_mm": float(p.y.min() * 1e3),
        "y_max_mm": float(p.y.max() * 1e3),
        "z_min_mm": float(p.z.min() * 1e3),
        "z_max_mm": float(p.z.max() * 1e3),
        "kinks": [int(k) for k in p.kinks],
        "kinks_y_mm": [float(p.y[k] * 1e3) for k in p.kinks],
        "length_mm": float(p.length * 1e3),
        "source": p.source,
    }


class TypedError(click.ClickException):
    """A typed turnout-wear error as a one-line CLI message with exit code 2."""

    exit_code = 2

    def show(self, file=None) -> None:
        click.echo(f"error: {self.message}", err=True)


class _ProfileGroup(click.Group):
    """Turns typed errors into :class:`TypedError`.

    ``cli.main`` runs with ``standalone_mode=False``, where click *returns* the exit code of a
    ``ctx.exit(2)`` instead of raising it, and ``turnout_wear.cli.main.main`` drops that return value
    (exit status 0). A ``ClickException`` is re-raised by click and handled there with its exit code.
    """

    def invoke(self, ctx: click.Context):
        try:
            return super().invoke(ctx)
        except (TurnoutWearError, FileNotFoundError, IsADirectoryError, PermissionError) as exc:
            raise TypedError(str(exc)) from None


@click.group("profile", cls=_ProfileGroup)
def profile() -> None:
    """Wheel and rail profiles: info, show, convert (files or built-in names LMA, CHN60, S1002, UIC60)."""


@profile.command("info")
@click.argument("source")
@click.option("--json", "as_json", is_flag=True, help="Print a JSON record.")
@_file_options
def info(source, as_json, kind, unit, mirror_y):
    """Summary of a profile FILE or built-in NAME."""
    if Path(source).suffix.lower() in (".slcs", ".slcw") and Path(source).exists():
        from turnout_wear.profiles import read_slices

        s = read_slices(source, kind=kind, unit=unit or "auto")
        rec = {
            "path": s.path,
            "n_slices": len(s),
            "positions_m": s.positions.tolist(),
            "n_features": 0 if s.feature_points is None else int(s.feature_points.shape[1]),
            "slices": [profile_summary(p) for p in s.profiles],
        }
        if as_json:
            click.echo(json.dumps(rec, indent=2))
        else:
            click.echo(f"{s.path}: {len(s)} slices from {s.positions[0]:g} to {s.positions[-1]:g}")
        return
    rec = profile_summary(_load(source, kind, unit, mirror_y))
    if as_json:
        click.echo(json.dumps(rec, indent=2))
        return
    click.echo(f"{rec['name']} ({rec['kind']}), {rec['n_points']} points, length {rec['length_mm']:.2f} mm")
    click.echo(
        f"  y {rec['y_min_mm']:.3f} .. {rec['y_max_mm']:.3f} mm, z {rec['z_min_mm']:.3f} .. {rec['z_max_mm']:.3f} mm"
    )
    kinks = ", ".join(f"{y:.2f}" for y in rec["kinks_y_mm"])
    click.echo(f"  kinks at y = {kinks} mm" if kinks else "  no kinks")


@profile.command("show")
@click.argument("sources", nargs=-1, required=True)
@click.option(
    "--out", "out", type=click.Path(dir_okay=False), default=None, help="Figure file (default NAME.png)."
)
@_file_options
def show(sources, out, kind, unit, mirror_y):
    """Draw profile FILEs or built-in NAMEs, overlaid (mm axes, equal aspect)."""
    from turnout_wear.plotting.profiles import plot_profiles

    profiles = [_load(s, kind, unit, mirror_y) for s in sources]
    out = Path(out) if out else Path(f"{profiles[0].name or 'profile'}.png")
    plot_profiles(profiles, out)
    click.echo(str(out))


@profile.command("convert")
@click.argument("source")
@click.argument("dest", type=click.Path(dir_okay=False))
@_file_options
def convert(source, dest, kind, unit, mirror_y):
    """Convert a profile FILE or built-in NAME to DEST (.csv/.txt mm text, .prr/.prw SIMPACK)."""
    from turnout_wear.profiles import write_profile

    p = _load(source, kind, unit, mirror_y)
    click.echo(str(write_profile(p, dest)))


@profile.command("export")
@click.argument("run_dir", type=click.Path(exists=True, file_okay=False))
@click.option("--section", required=True,
              help="Results entry: a section (e.g. straight_4821) or section/component "
                   "(straight_4821/stock rail); 'turnout-wear profile export RUN --list' lists them.")
@click.option("--tonnage-Mt", "tonnage", type=float, default=None,
              help="Snapshot tonnage (default: the last one).")
@click.option("--format", "fmt", type=click.Choice(["csv", "prr", "ban"]), default="csv", show_default=True)
@click.option("--out", "out", type=click.Path(dir_okay=False), default=None,
              help="File to write (default: <section>_<tonnage>Mt.<format> in the current directory).")
def export(run_dir, section, tonnage, fmt, out):
    """Write the worn profile of a run's section at a snapshot (mm; the section's route frame: y toward
    the field side, z up, as in results.nc), for SIMPACK (.prr), MiniProf comparison (.ban) or CSV."""
    from turnout_wear.profiles import write_profile
    from turnout_wear.simulation.results import worn_profile

    prof, t = worn_profile(Path(run_dir) / "results.nc", section, tonnage)
    if out is None:
        safe = re.sub(r"[^A-Za-z0-9_.-]+", "_", section)
        out = f"{safe}_{t:g}Mt.{fmt}"
    click.echo(str(write_profile(prof, out)))
