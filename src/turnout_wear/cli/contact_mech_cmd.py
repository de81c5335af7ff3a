"""``turnout-wear contact hertz | creep | solve``: contact mechanics from the command line.

Plain click commands, attached to the ``contact`` group by :mod:`turnout_wear.cli.contact_cmd`
(``COMMANDS``); ``compare contact`` (the study :mod:`turnout_wear.studies.contact_models`) is in
``COMPARE_COMMANDS``. Units at this boundary: mm, MPa, GPa,
N, N m, rad/m; JSON keys carry the unit suffix.
"""

from __future__ import annotations

import json
import math

import click

# The stage modules (profiles, contact, studies) are imported inside the commands, not here: each costs
# 0.5-2 s to import (numba-compiled kernels, scipy, matplotlib), which every `turnout-wear --help` would
# pay.

E_DEFAULT_GPA = 206.0
NU_DEFAULT = 0.3


def _emit(data, as_json: bool) -> None:
    if as_json:
        click.echo(json.dumps(data, indent=2))
        return
    rows = data if isinstance(data, list) else [data]
    for row in rows:
        click.echo("  ".join(f"{k}={v:.6g}" if isinstance(v, float) else f"{k}={v}" for k, v in row.items()))


def _usage(exc: ValueError) -> click.UsageError:
    """Bad input (including typed errors, which are ValueErrors) -> usage error, exit code 2."""
    return click.UsageError(str(exc))


def _material_options(f):
    f = click.option("--nu", type=float, default=NU_DEFAULT, show_default=True, help="Poisson's ratio.")(f)
    f = click.option("--E-GPa", "E_GPa", type=float, default=E_DEFAULT_GPA, show_default=True,
                     help="Young's modulus of wheel and rail (GPa).")(f)
    return f


@click.command("hertz")
@click.option("--A-per-m", "A", type=float, required=True, help="Curvature sum along rolling, A (1/m).")
@click.option("--B-per-m", "B", type=float, required=True, help="Curvature sum across, B (1/m).")
@click.option("--N", "N", type=float, required=True, help="Normal load (N).")
@_material_options
@click.option("--json", "as_json", is_flag=True, help="Print JSON.")
def hertz(A: float, B: float, N: float, E_GPa: float, nu: float, as_json: bool) -> None:
    """Hertz contact ellipse: semi-axes a (rolling), b, peak pressure p0 and approach."""
    from turnout_wear.contact.normal.hertz import hertz as hertz_solve

    try:
        h = hertz_solve(A, B, N, E_GPa * 1e9, nu)
    except ValueError as exc:
        raise _usage(exc) from None
    _emit({"a_mm": h.a * 1e3, "b_mm": h.b * 1e3, "p0_MPa": h.p0 / 1e6, "approach_mm": h.approach * 1e3,
           "area_mm2": h.area * 1e6}, as_json)


@click.command("creep")
@click.option("--model", "model", default="fastsim", show_default=True,
              help="Tangential model: fastsim, kalker_linear, polach, shen_hedrick_elkins, none.")
@click.option("--a-mm", "a_mm", type=float, required=True, help="Semi-axis along rolling (mm).")
@click.option("--b-mm", "b_mm", type=float, required=True, help="Semi-axis across (mm).")
@click.option("--N", "N", type=float, required=True, help="Normal load (N).")
@click.option("--mu", type=float, default=0.3, show_default=True, help="Friction coefficient.")
@click.option("--xi", type=float, default=0.0, show_default=True, help="Longitudinal creepage (-).")
@click.option("--eta", type=float, default=0.0, show_default=True, help="Lateral creepage (-).")
@click.option("--phi-per-m", "phi", type=float, default=0.0, show_default=True, help="Spin creepage (rad/m).")
@click.option("--V-ms", "V", type=float, default=1.0, show_default=True, help="Rolling speed (m/s).")
@click.option("--ns", type=int, default=40, show_default=True, help="Strips across the ellipse.")
@click.option("--nx", type=int, default=40, show_default=True, help="Cells per strip.")
@_material_options
@click.option("--json", "as_json", is_flag=True, help="Print JSON.")
def creep(model, a_mm, b_mm, N, mu, xi, eta, phi, V, ns, nx, E_GPa, nu, as_json) -> None:
    """Creep forces on the wheel for an elliptic (Hertz) patch; positive creepage gives negative force."""
    from turnout_wear.contact.normal.hertz import elliptic_strip_patch
    from turnout_wear.contact.tangential import solve_tangential

    try:
        pt = elliptic_strip_patch(a_mm * 1e-3, b_mm * 1e-3, N, ns=ns, nx=nx)
        r = solve_tangential(model, pt, xi, eta, phi, mu, E_GPa * 1e9, nu, V)
    except ValueError as exc:
        raise _usage(exc) from None
    _emit({"model": model, "Fx_N": r.Fx, "Fy_N": r.Fy, "Mz_Nm": r.Mz}, as_json)


def _profile(spec: str, kind: str):
    from turnout_wear.profiles import BUILTIN_NAMES, builtin_profile, read_profile

    if spec.upper() in BUILTIN_NAMES:
        return builtin_profile(spec.upper())
    return read_profile(spec, kind)


@click.command("solve")
@click.argument("wheel")
@click.argument("rail")
@click.option("--y-mm", "y_mm", type=float, default=0.0, show_default=True,
              help="Lateral wheelset shift (mm, positive to the left).")
@click.option("--psi-mrad", "psi_mrad", type=float, default=0.0, show_default=True, help="Yaw angle (mrad).")
@click.option("--N", "N", type=float, required=True, help="Normal load of the wheel (N), split over its contacts.")
@click.option("--side", type=click.Choice(["left", "right"]), default="right", show_default=True)
@click.option("--xi", type=float, default=0.0, show_default=True, help="Longitudinal creepage (-).")
@click.option("--eta", type=float, default=0.0, show_default=True, help="Lateral creepage (-).")
@click.option("--phi-per-m", "phi", type=float, default=0.0, show_default=True, help="Spin creepage (rad/m).")
@click.option("--mu", type=float, default=0.3, show_default=True, help="Friction coefficient.")
@click.option("--normal", "normal", default="kik_piotrowski", show_default=True,
              help="Normal model: hertz, kik_piotrowski, stripes.")
@click.option("--tangential", "tangential", default="fastsim", show_default=True, help="Tangential model.")
@click.option("--gauge-mm", "gauge_mm", type=float, default=1435.0, show_default=True, help="Track gauge (mm).")
@click.option("--cant", "cant", type=float, default=40.0, show_default=True,
              help="Rail inclination 1:CANT (0 for none).")
@_material_options
@click.option("--json", "as_json", is_flag=True, help="Print JSON.")
def solve(wheel, rail, y_mm, psi_mrad, N, side, xi, eta, phi, mu, normal, tangential, gauge_mm, cant, E_GPa, nu,
          as_json) -> None:
    """Contact search, normal and tangential contact of one wheel: one line / JSON object per patch.

    WHEEL and RAIL are built-in profile names (LMA, S1002, CHN60, UIC60) or profile files.
    """
    from turnout_wear.contact.mechanics import solve_wheel

    try:
        w = _profile(wheel, "wheel")
        r = _profile(rail, "rail")
        res = solve_wheel(w, r, y_mm * 1e-3, N, side=side, xi=xi, eta=eta, phi=phi, mu=mu, normal=normal,
                          tangential=tangential, psi=psi_mrad * 1e-3, gauge=gauge_mm * 1e-3,
                          cant=math.atan(1.0 / cant) if cant else 0.0, E=E_GPa * 1e9, nu=nu)
    except ValueError as exc:
        raise _usage(exc) from None
    _emit([c.as_dict() for c in res], as_json)


@click.command("contact")
@click.option("--out", "out", type=click.Path(file_okay=False), required=True, help="Output directory.")
@click.option("--mu", type=float, default=0.3, show_default=True, help="Friction coefficient.")
@click.option("--N", "N", type=float, default=62640.0, show_default=True, help="Wheel normal load (N).")
@click.option("--yw-mm", "yw_mm", type=str, default="0,3,6,9", show_default=True,
              help="Wheelset shifts toward the switch-rail side (mm), comma separated.")
def compare_contact(out, mu, N, yw_mm) -> None:
    """Paper's contact-model comparison: Table 1 (area, pmax) and Fig. 7 (creep curves), CSV/PNG/Markdown."""
    from turnout_wear.studies.contact_models import CompareSetup
    from turnout_wear.studies.contact_models import compare_contact as run

    try:
        yws = tuple(float(v) * 1e-3 for v in yw_mm.split(",") if v.strip())
        files = run(out, CompareSetup(yws=yws, N=N, mu=mu))
    except ValueError as exc:
        raise _usage(exc) from None
    for role, path in files.items():
        click.echo(f"{role}: {path}")


COMMANDS = [hertz, creep, solve]
COMPARE_COMMANDS = [compare_contact]
