"""``turnout-wear contact``: rigid wheel-rail contact geometry, equivalent conicity, turnout tables.

Units at this boundary: mm and degrees. Positions ``y_wheel_mm`` / ``y_rail_mm`` are in each profile's
own frame (:mod:`turnout_wear.conventions`): right-side style frame of that wheel or rail component,
``y`` positive toward the field side, origin at the wheel's taping line / the rail profile's origin
(before any cant the program applies), the same for the left and the right side (mirror images).
"""

from __future__ import annotations

import json
import math
import sys
from pathlib import Path

import click
import numpy as np

from turnout_wear.cli import contact_mech_cmd
from turnout_wear.conventions import GAUGE, RAIL_CANT_1_40

# The stage modules (profiles, contact.geometry, turnout, plotting) are imported inside the commands, not
# here: each costs 0.5-2 s to import (numba-compiled kernels, scipy, matplotlib), which every `turnout-wear
# --help` would pay.

_FRAME_HELP = (
    "y_wheel_mm / y_rail_mm are in each profile's own frame (conventions.py): y positive toward the "
    "field side, wheel origin at the taping line, rail origin the profile's own origin before any cant "
    "applied by the program; the same frame for both sides (left is the mirror image). The shift y is "
    "positive to the left (track frame); delta_r = r_left - r_right."
)


def _load(source: str, kind: str):
    from turnout_wear.profiles import BUILTIN_NAMES, builtin_profile, read_profile

    if source.upper() in BUILTIN_NAMES and not Path(source).exists():
        p = builtin_profile(source)
    else:
        path = Path(source)
        if not path.is_file():
            raise click.BadParameter(f"{source!r} is neither a built-in profile ({', '.join(BUILTIN_NAMES)}) "
                                     "nor an existing file")
        p = read_profile(path, kind=kind)
    if p.kind != kind:
        raise click.BadParameter(f"{source!r} is a {p.kind} profile, a {kind} profile is needed")
    return p


def _parse_range(text: str) -> np.ndarray:
    """``start:stop:step`` in mm (inclusive) or a comma list; returns metres."""
    try:
        if ":" in text:
            a, b, s = (float(v) for v in text.split(":"))
            if s <= 0 or b < a:
                raise ValueError
            n = int(math.floor((b - a) / s + 1e-9)) + 1
            vals = a + s * np.arange(n)
        else:
            vals = np.array([float(v) for v in text.split(",")])
    except ValueError:
        raise click.BadParameter(f"expected START:STOP:STEP or a comma list in mm, got {text!r}") from None
    vals = np.unique(np.round(vals, 9))
    if np.max(np.abs(vals)) > 50:
        raise click.BadParameter("shifts must stay within +-50 mm")
    return vals * 1e-3


def _parse_cant(text: str | None):
    if text is None:
        return "default"
    t = text.strip().lower()
    if t in ("none", "0", "no"):
        return None
    try:
        if ":" in t:
            a, b = (float(v) for v in t.split(":"))
            return math.atan(a / b)
        return float(t)
    except (ValueError, ZeroDivisionError):
        raise click.BadParameter(f"--cant must be like 1:40, an angle in rad, or none; got {text!r}") from None


def _setup(wheel, rail, gauge_mm, flange_back_mm, r0_mm, cant):
    from turnout_wear.contact.geometry import TrackSection, WheelsetGeometry

    w = _load(wheel, "wheel")
    r = _load(rail, "rail")
    c = _parse_cant(cant)
    cant_val = RAIL_CANT_1_40 if c == "default" else c
    try:
        ws = WheelsetGeometry(w, flange_back=None if flange_back_mm is None else flange_back_mm * 1e-3,
                              r0=None if r0_mm is None else r0_mm * 1e-3)
        sec = TrackSection((r,), gauge=GAUGE if gauge_mm is None else gauge_mm * 1e-3, cant=cant_val)
    except (ValueError, TypeError) as exc:
        raise click.BadParameter(str(exc)) from None
    return ws, sec


def _common(f):
    f = click.option("--shift-ref", type=click.Choice(["axle", "rail"]), default=None,
                     help="Point whose lateral shift is y: the axle centre (geometry default) or the point "
                          "at rail level below it (conicity default, as the EN 15302 reference functions).")(f)
    f = click.option("--cant", default=None,
                     help="Rail inclination applied to the rail profile: 1:40 (default), 1:20, an angle in rad, "
                          "or none. Rails flagged as already inclined (e.g. UIC60 of the Manchester benchmark) "
                          "are never canted again.")(f)
    f = click.option("--r0-mm", type=float, default=None,
                     help="Nominal rolling radius (default from the wheel: LMA 430, S1002 460).")(f)
    f = click.option("--flange-back-mm", type=float, default=None,
                     help="Flange-back (back-to-back) distance (default from the wheel: LMA 1353, S1002 1360).")(f)
    f = click.option("--gauge-mm", type=float, default=None, help="Track gauge at the gauge points (default 1435).")(f)
    return f


@click.group("contact")
def contact() -> None:
    """Wheel-rail contact: rigid geometry, conicity, tables (and normal/tangential models)."""


@contact.command("geometry", epilog=_FRAME_HELP)
@click.argument("wheel")
@click.argument("rail")
@click.option("--y", "y_range", default="-10:10:0.5", show_default=True,
              help="Lateral shifts in mm: START:STOP:STEP (inclusive) or a comma list.")
@click.option("--psi", "psi_mrad", type=float, default=0.0, show_default=True, help="Yaw angle (mrad).")
@click.option("--max-gap-mm", type=float, default=0.0, show_default=True,
              help="Also list near points with a gap up to this (0: only the points in contact).")
@_common
@click.option("--csv", "csv_path", type=click.Path(dir_okay=False), default=None, help="Write a CSV table.")
@click.option("--plot", "plot_path", type=click.Path(dir_okay=False), default=None, help="Write a PNG plot.")
@click.option("--json", "as_json", is_flag=True, help="Print JSON (a list, one object per shift).")
def geometry(wheel, rail, y_range, psi_mrad, max_gap_mm, gauge_mm, flange_back_mm, r0_mm, cant, shift_ref,
             csv_path, plot_path, as_json) -> None:
    """Contact points of WHEEL on RAIL (built-in names or profile files) over lateral shifts.

    The roll is solved at every shift so that both wheels touch the rigid rails. JSON: a list of
    {y_mm, roll_rad, delta_r_mm, contacts: [{side, y_rail_mm, y_wheel_mm, angle_deg, rolling_radius_mm}]}.
    """
    from turnout_wear.contact.geometry import contact_table

    ws, sec = _setup(wheel, rail, gauge_mm, flange_back_mm, r0_mm, cant)
    ys = _parse_range(y_range)
    single = ys.size == 1
    if single:  # a table needs two shifts; the padding one is dropped again below
        ys = np.array([ys[0], ys[0] + 1e-6])
    thr = max(max_gap_mm * 1e-3, 1e-6)
    tab = contact_table(ws, sec, ys, psi=psi_mrad * 1e-3, max_gap=max(thr, 1e-4),
                        shift_ref=shift_ref or "axle")
    if single:
        tab = _first(tab)
    for msg in tab.messages():
        click.echo(f"warning: {msg}", err=True)
    rows = _rows(tab, thr)
    if csv_path:
        _write_csv(tab, csv_path)
    if plot_path:
        from turnout_wear.plotting.contact import plot_geometry_curves

        plot_geometry_curves(tab, plot_path, title=f"{ws.wheel.name} on {sec.right[0].name}")
    if as_json:
        click.echo(json.dumps(rows))
    elif not csv_path and not plot_path:
        click.echo(f"{'y_mm':>7} {'delta_r_mm':>10} {'roll_mrad':>9}  contacts (side: y_wheel/y_rail mm, angle deg)")
        for r in rows:
            txt = "; ".join(f"{c['side'][0]}: {c['y_wheel_mm']:.2f}/{c['y_rail_mm']:.2f}, {c['angle_deg']:.2f}"
                            for c in r["contacts"])
            click.echo(f"{r['y_mm']:7.2f} {_fmt(r['delta_r_mm']):>10} {r['roll_rad'] * 1e3:9.4f}  {txt}")


def _first(tab):
    from turnout_wear.contact.geometry.tables import ContactTable

    return ContactTable(tab.y[:1], tab.roll[:1], tab.dz[:1], tab.fields[:1], tab.n_points[:1], tab.status[:1])


def _fmt(v):
    return "nan" if v is None else f"{v:.4f}"


def _num(v: float):
    return None if not np.isfinite(v) else float(v)


def _rows(tab, thr: float) -> list[dict]:
    from turnout_wear.contact.geometry import kernels as kn

    rows = []
    dr = tab.delta_r
    for j in range(tab.y.size):
        contacts = []
        for k, side in enumerate(("left", "right")):
            for m in range(kn.K_SLOTS):
                f = tab.fields[j, k, m]
                if f[kn.F_ACTIVE] <= 0 or f[kn.F_GAP] > thr:
                    continue
                contacts.append({
                    "side": side,
                    "y_rail_mm": float(f[kn.F_YR] * 1e3),
                    "y_wheel_mm": float(f[kn.F_YW] * 1e3),
                    "angle_deg": float(math.degrees(f[kn.F_ANGLE])),
                    "rolling_radius_mm": float(f[kn.F_RR] * 1e3),
                })
        rows.append({"y_mm": float(round(tab.y[j] * 1e3, 9)), "roll_rad": float(tab.roll[j]),
                     "delta_r_mm": _num(dr[j] * 1e3), "contacts": contacts})
    return rows


def _write_csv(tab, path) -> None:
    cols = ["y_mm", "roll_rad", "delta_r_mm"]
    for s in ("left", "right"):
        cols += [f"{s}_y_wheel_mm", f"{s}_y_rail_mm", f"{s}_angle_deg", f"{s}_rolling_radius_mm", f"{s}_n_points"]
    cols += ["status"]
    yw, yr, ang = tab.y_wheel, tab.y_rail, tab.angle
    rr = tab._main("rolling_radius")
    lines = [",".join(cols)]
    for j in range(tab.y.size):
        vals = [tab.y[j] * 1e3, tab.roll[j], tab.delta_r[j] * 1e3]
        for k in range(2):
            vals += [yw[j, k] * 1e3, yr[j, k] * 1e3, math.degrees(ang[j, k]), rr[j, k] * 1e3, tab.n_points[j, k]]
        vals.append(tab.status[j])
        lines.append(",".join(f"{v:.6g}" if isinstance(v, float) else str(int(v)) for v in
                              [float(v) if not isinstance(v, (int, np.integer)) else v for v in vals]))
    Path(path).parent.mkdir(parents=True, exist_ok=True)
    Path(path).write_text("\n".join(lines) + "\n")


@contact.command("conicity", epilog=_FRAME_HELP)
@click.argument("wheel")
@click.argument("rail")
@_common
@click.option("--amplitudes", default="1:7.5:0.1", show_default=True, help="Amplitudes in mm (START:STOP:STEP).")
@click.option("--method", type=click.Choice(["wavelength", "harmonic"]), default="wavelength", show_default=True,
              help="EN 15302 wavelength of the nonlinear kinematic motion, or harmonic linearisation.")
@click.option("--json", "as_json", is_flag=True, help="Print JSON {amplitude_mm: [...], conicity: [...]}.")
def conicity(wheel, rail, gauge_mm, flange_back_mm, r0_mm, cant, shift_ref, amplitudes, method, as_json) -> None:
    """Equivalent conicity of WHEEL on RAIL against the amplitude (EN 15302:2021).

    The rolling radius difference is computed from -15 to +15 mm in 0.05 mm steps (roll solved).
    """
    from turnout_wear.contact.geometry import contact_table, equivalent_conicity

    ws, sec = _setup(wheel, rail, gauge_mm, flange_back_mm, r0_mm, cant)
    amps = _parse_range(amplitudes)
    if np.any(amps <= 0):
        raise click.BadParameter("amplitudes must be positive")
    ys = np.round(np.arange(-300, 301) * 0.05, 9) * 1e-3
    tab = contact_table(ws, sec, ys, shift_ref=shift_ref or "rail")
    ok = np.isfinite(tab.delta_r) & ((tab.status & 1) == 0)
    try:
        tg = equivalent_conicity(ys[ok], tab.delta_r[ok], amps, method=method)
    except ValueError as exc:
        raise click.ClickException(str(exc)) from None
    if as_json:
        click.echo(json.dumps({"amplitude_mm": [float(round(a * 1e3, 9)) for a in amps],
                               "conicity": [_num(v) for v in tg]}))
    else:
        click.echo(f"{'amplitude_mm':>12} {'conicity':>9}")
        for a, v in zip(amps, tg):
            click.echo(f"{a * 1e3:12.2f} {v:9.4f}")


@contact.command("table")
@click.option("--turnout", "turnout_name", default="CN18", show_default=True,
              help="Built-in turnout name or design file.")
@click.option("--route", type=click.Choice(["straight", "diverging"]), default="straight", show_default=True)
@click.option("--wheel", default="LMA", show_default=True, help="Wheel profile (built-in name or file).")
@click.option("--flange-back-mm", type=float, default=None, help="Flange-back distance (default from the wheel).")
@click.option("--r0-mm", type=float, default=None, help="Nominal rolling radius (default from the wheel).")
@click.option("--y", "y_range", default="-15:15:0.1", show_default=True, help="Lateral shifts in mm.")
@click.option("--out", "out_dir", type=click.Path(file_okay=False), required=True, help="Output directory.")
@click.option("--no-cache", is_flag=True, help="Do not read or write the table cache.")
@click.option("--plot/--no-plot", default=True, show_default=True,
              help="Plot contact point pairs (Fig. 8 style) of the guided side for the multi-point sections.")
def table(turnout_name, route, wheel, flange_back_mm, r0_mm, y_range, out_dir, no_cache, plot) -> None:
    """Contact tables of a wheelset along a turnout route, one per section position.

    Writes DIR/contact_tables_<route>.npz (StackedTables arrays, SI units), DIR/contact_tables_<route>.csv
    (closest point per wheel: x, y, delta r, angles, positions, number of points) and plots. Cached on
    disk by input content ($TURNOUT_WEAR_CACHE or ~/.cache/turnout-wear).
    """
    from turnout_wear.contact.geometry import WheelsetGeometry, turnout_section, turnout_tables
    from turnout_wear.contact.geometry.tables import ContactTable
    from turnout_wear.turnout import load_turnout

    t = load_turnout(turnout_name)
    w = _load(wheel, "wheel")
    ws = WheelsetGeometry(w, flange_back=None if flange_back_mm is None else flange_back_mm * 1e-3,
                          r0=None if r0_mm is None else r0_mm * 1e-3)
    ys = _parse_range(y_range)
    tt = turnout_tables(t, route, ws, y=ys, use_cache=not no_cache)
    st = tt.stack()
    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    np.savez(out / f"contact_tables_{route}.npz", **st._asdict())
    lines = ["x_m,y_mm,roll_rad,delta_r_mm,left_angle_deg,right_angle_deg,left_y_rail_mm,right_y_rail_mm,"
             "left_rail_index,right_rail_index,left_n_points,right_n_points,status"]
    guided = t.guided_side(route) if hasattr(t, "guided_side") else "right"
    multi_x = []
    for i, x in enumerate(st.x):
        ct = ContactTable(st.y, st.roll[i], st.dz[i], _fields_from(st, i), st.active[i].sum(axis=-1).astype(int),
                          st.status[i].astype(int))
        dr, ang, yr = ct.delta_r, ct.angle, ct.y_rail
        ri = ct._main("rail_index")
        for j in range(st.y.size):
            lines.append(",".join(f"{v:.6g}" for v in (
                x, st.y[j] * 1e3, st.roll[i, j], dr[j] * 1e3, math.degrees(ang[j, 0]), math.degrees(ang[j, 1]),
                yr[j, 0] * 1e3, yr[j, 1] * 1e3, ri[j, 0], ri[j, 1], ct.n_points[j, 0], ct.n_points[j, 1],
                st.status[i, j])))
        if np.any(ct.n_points[:, 0 if guided == "left" else 1] >= 2):
            multi_x.append((i, x, ct))
    (out / f"contact_tables_{route}.csv").write_text("\n".join(lines) + "\n")
    n_plot = 0
    if plot and multi_x:
        from turnout_wear.contact.geometry import contact_table
        from turnout_wear.plotting.contact import plot_contact_pairs

        for _i, x, _ct in multi_x[:: max(1, len(multi_x) // 4)]:
            sec = turnout_section(t, x, route)
            ct = contact_table(ws, sec, ys)  # full kernel output (canted-frame points) for the plot
            plot_contact_pairs(ct, ws, sec, out / f"contact_pairs_{route}_x{x:07.3f}.png", side=guided,
                               title=f"{turnout_name} {route}, x = {x:.3f} m, {guided} wheel", step=5)
            n_plot += 1
    n_lost = int(np.sum((st.status.astype(int) & 1) > 0))
    n_climb = int(np.sum((st.status.astype(int) & 2) > 0))
    click.echo(f"{st.x.size} sections x {st.y.size} shifts -> {out}; multi-point contact at "
               f"{len(multi_x)} sections; {n_plot} plot(s)")
    if n_lost or n_climb:
        click.echo(f"warning: contact lost at {n_lost} and flange climb at {n_climb} (section, shift) pairs; "
                   "see the status column", err=True)


def _fields_from(st, i):
    from turnout_wear.contact.geometry import kernels as kn

    ny = st.y.size
    f = np.zeros((ny, 2, kn.K_SLOTS, kn.N_FIELDS))
    names = {"active": kn.F_ACTIVE, "y_wheel": kn.F_YW, "y_rail": kn.F_YR, "z_rail": kn.F_ZR, "angle": kn.F_ANGLE,
             "rolling_radius": kn.F_RR, "gap": kn.F_GAP, "A": kn.F_A, "B": kn.F_B, "rail_index": kn.F_RAIL}
    for n, idx in names.items():
        f[..., idx] = getattr(st, n)[i]
    return f


# the mechanics helper's commands (hertz, creep, solve) join this group
for _c in contact_mech_cmd.COMMANDS:
    contact.add_command(_c)

if __name__ == "__main__":  # pragma: no cover
    sys.exit(contact())
