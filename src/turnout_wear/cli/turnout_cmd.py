"""``turnout-wear turnout``: inspect and draw turnout designs (built-in name or TOML design file)."""

from __future__ import annotations

import json
import math

import click
import numpy as np

from turnout_wear.errors import TurnoutWearError

# The stage modules (turnout, contact.geometry, profiles, plotting) are imported inside the commands, not
# here: each costs 0.5-2 s to import (numba-compiled kernels, scipy, matplotlib), which every `turnout-wear
# --help` would pay.


class _TypedError(click.ClickException):
    """A typed turnout-wear error as a one-line CLI message with exit code 2."""

    exit_code = 2

    def show(self, file=None) -> None:
        click.echo(f"error: {self.message}", err=True)


class _TurnoutGroup(click.Group):
    def invoke(self, ctx: click.Context):
        try:
            return super().invoke(ctx)
        except (TurnoutWearError, FileNotFoundError, IsADirectoryError, PermissionError) as exc:
            raise _TypedError(str(exc)) from None


def _load(spec: str):
    from turnout_wear.turnout import load_turnout

    return load_turnout(spec)


def turnout_info(t) -> dict:
    """The ``turnout info --json`` record (lengths in mm)."""
    lay = t.layout
    lc = lay.lead_curve
    out = {
        "name": t.design.name,
        "description": t.design.description,
        "illustrative": t.design.illustrative,
        "source": t.design.path,
        "hand": lay.hand,
        "layout": {
            "gauge_mm": lay.gauge * 1e3,
            "rail_cant": None if lay.cant == 0 else round(1.0 / math.tan(lay.cant), 6),
            "route_start_mm": lay.route_start * 1e3,
            "route_end_mm": lay.route_end * 1e3,
            "switch_heel_mm": lay.switch_heel * 1e3,
            "frog_number": lay.frog_number,
            "frog_angle_deg": math.degrees(lay.frog_angle),
            "frog_point_tip_mm": lay.frog_point_tip * 1e3,
            "frog_wing_end_mm": lay.frog_wing_end * 1e3,
            "lead_curve": {
                "radius_m": lc.radius,
                "start_mm": lc.start * 1e3,
                "transition_mm": lc.transition * 1e3,
                "length_mm": lc.length * 1e3,
                "cant": 0.0,
            },
        },
        "routes": {},
        "named_sections": {},
    }
    for route in ("straight", "diverging"):
        out["routes"][route] = {
            "length_mm": t.route_length(route) * 1e3,
            "guided_side": t.guided_side(route),
            "key_sections": [
                {
                    "rail": r["rail"],
                    "x_mm": r["x"] * 1e3,
                    "x_from_tip_mm": r["x_from_tip"] * 1e3,
                    "top_width_mm": r["top_width"] * 1e3,
                    "lowering_mm": r["lowering"] * 1e3,
                    "measured_top_width_mm": r["measured_top_width"] * 1e3,
                    "measured_lowering_mm": r["measured_lowering"] * 1e3,
                }
                for r in t.key_sections(route)
            ],
        }
    for name in t.design.named_sections:
        s = t.named_section(name)
        out["named_sections"][name] = {
            "route": s.route,
            "side": s.side,
            "x_mm": s.x * 1e3,
            "top_width_mm": None if s.top_width is None else s.top_width * 1e3,
            "lowering_mm": None if s.lowering is None else s.lowering * 1e3,
        }
    return out


@click.group("turnout", cls=_TurnoutGroup)
def turnout() -> None:
    """Turnout geometry: layout, key sections, combined sections (built-in CN18 or a design file)."""


@turnout.command("info")
@click.argument("source", default="CN18")
@click.option("--json", "as_json", is_flag=True, help="Print a JSON record (lengths in mm).")
def info(source: str, as_json: bool) -> None:
    """Layout and key sections (design and measured top width and lowering) of SOURCE."""
    t = _load(source)
    rec = turnout_info(t)
    if as_json:
        click.echo(json.dumps(rec, indent=2))
        return
    lay = rec["layout"]
    click.echo(f"{rec['name']}: {rec['description']}")
    if rec["illustrative"]:
        click.echo("  (illustrative design values, not from the real drawing)")
    click.echo(
        f"  gauge {lay['gauge_mm']:.0f} mm, cant 1:{lay['rail_cant']:g}, frog 1:{lay['frog_number']:g}, "
        f"lead curve R {lay['lead_curve']['radius_m']:g} m, switch heel {lay['switch_heel_mm']:.0f} mm, "
        f"point tip {lay['frog_point_tip_mm']:.0f} mm"
    )
    for route, r in rec["routes"].items():
        click.echo(
            f"  {route} route ({r['length_mm']:.0f} mm), machined rails on the {r['guided_side']} side:"
        )
        for k in r["key_sections"]:
            click.echo(
                f"    {k['rail']:<22s} x {k['x_mm']:8.0f} mm (tip + {k['x_from_tip_mm']:6.0f})  "
                f"top width {k['top_width_mm']:6.2f} mm  lowering {k['lowering_mm']:5.2f} mm"
            )
    for name, s in rec["named_sections"].items():
        click.echo(f"  named section {name}: {s['route']} route, {s['side']} side, x {s['x_mm']:.0f} mm")


@turnout.command("show")
@click.argument("source", default="CN18")
@click.option("--route", type=click.Choice(["straight", "diverging"]), default="straight", show_default=True)
@click.option(
    "--side",
    type=click.Choice(["left", "right"]),
    default=None,
    help="Default: the side with the switch rail.",
)
@click.option(
    "--x", "x_mm", type=float, default=None, help="Draw the one section at x (mm from the switch tip)."
)
@click.option("--frog", is_flag=True, help="Stack the movable-point frog sections instead of the switch.")
@click.option("--carrying", is_flag=True,
              help="Draw, for both routes, which rail carries the LMA wheel along the switch panel at "
                   "shifts yw toward the switch rail (-3 to 12 mm; the paper's 0, 3, 6, 9 mm marked).")
@click.option("--out", type=click.Path(dir_okay=False), required=True, help="Figure file (.png, .pdf, ...).")
def show(source: str, route: str, side, x_mm, frog: bool, carrying: bool, out: str) -> None:
    """Draw the stacked sections along the switch panel of SOURCE, or one section with --x."""
    from turnout_wear.plotting.turnout import plot_carrying, plot_section, plot_switch_panel

    t = _load(source)
    if carrying:
        from turnout_wear.contact.geometry import WheelsetGeometry
        from turnout_wear.contact.geometry.carrying import carrying_map
        from turnout_wear.profiles import builtin_profile

        wheel = builtin_profile("LMA")
        ws = WheelsetGeometry(wheel, flange_back=wheel.meta.get("back_to_back"))
        maps, marks = {}, {}
        for r in ("straight", "diverging"):
            rail = t.switch_rail(r)
            xs = np.arange(0.5, float(rail.x[-2]) + 1.0, 0.1)
            maps[r] = carrying_map(t, r, xs, np.arange(-3e-3, 12.01e-3, 0.5e-3), ws, builtin_profile("CHN60"))
            marks[r] = {f"{w:g} mm": rail.x_at_width(w * 1e-3) for w in (30, 40)}
            for name, ns in t.design.named_sections.items():
                on = "diverging" if ns.rail == "switch_rail.curved" else "straight"
                if on == r and ns.rail != "point_rail":
                    marks[r][name] = rail.tip + ns.x
        plot_carrying(maps, out, marks=marks)
        click.echo(f"wrote {out}")
        return
    if x_mm is not None:
        sec = t.section(x_mm * 1e-3, route, side or t.guided_side(route))
        plot_section(sec, out)
    else:
        plot_switch_panel(t, route, out=out, frog=frog)
    click.echo(f"wrote {out}")
