"""Entry point of the ``turnout-wear`` command.

Each stage's commands live in their own module of this package and are attached here. Typed errors
(:class:`turnout_wear.errors.TurnoutWearError`) become a one-line message and exit code 2.
"""

from __future__ import annotations

import sys

import click

from turnout_wear import __version__
from turnout_wear.cli import (
    compare_cmd,
    contact_cmd,
    dynamics_cmd,
    info_cmd,
    profile_cmd,
    run_cmd,
    sweep_cmd,
    turnout_cmd,
    validate_cmd,
)
from turnout_wear.errors import TurnoutWearError


class _Group(click.Group):
    """Click group that turns typed errors into a one-line message and exit code 2."""

    def invoke(self, ctx: click.Context):
        try:
            return super().invoke(ctx)
        except TurnoutWearError as exc:
            click.echo(f"error: {exc}", err=True)
            ctx.exit(2)
        except OSError as exc:
            # not found, permission, read-only file system, disk full: one line naming the file
            where = f"{exc.filename}: " if getattr(exc, "filename", None) else ""
            what = f"{exc.strerror} (errno {exc.errno})" if exc.strerror else str(exc)
            click.echo(f"error: {where}{what}", err=True)
            ctx.exit(2)


@click.group(cls=_Group)
@click.version_option(__version__, prog_name="turnout-wear")
def cli() -> None:
    """turnout-wear: predict how the rails of a railway turnout wear under traffic."""


def _attach() -> None:
    # One add_command per stage module (cli/<stage>_cmd.py), in pipeline order. The command modules are
    # light: each imports its stage only inside its commands, so that `turnout-wear --help` stays fast.
    cli.add_command(profile_cmd.profile)
    cli.add_command(turnout_cmd.turnout)
    cli.add_command(contact_cmd.contact)
    cli.add_command(dynamics_cmd.dynamics)
    for command in run_cmd.COMMANDS:
        cli.add_command(command)
    for command in info_cmd.COMMANDS:
        cli.add_command(command)
    cli.add_command(validate_cmd.validate_cmd)
    cli.add_command(sweep_cmd.sweep); cli.add_command(sweep_cmd.forecast)  # noqa: E702
    cli.add_command(compare_cmd.compare)


_attach()


def main(argv: list[str] | None = None) -> int:
    """Run the CLI; returns the exit code."""
    try:
        rv = cli.main(args=argv, prog_name="turnout-wear", standalone_mode=False)
    except click.exceptions.Exit as exc:
        return int(exc.exit_code or 0)
    except click.ClickException as exc:
        exc.show()
        return exc.exit_code
    except click.exceptions.Abort:
        click.echo("aborted", err=True)
        return 1
    except TurnoutWearError as exc:
        click.echo(f"error: {exc}", err=True)
        return 2
    # without standalone mode click returns ctx.exit's code instead of raising it
    return rv if isinstance(rv, int) else 0


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())
