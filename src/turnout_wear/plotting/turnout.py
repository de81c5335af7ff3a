"""Figures of turnout cross-sections: one section, and the stacked sections of a switch panel."""

from __future__ import annotations

from pathlib import Path

import numpy as np

from turnout_wear.plotting import subplots

_COLOURS = {"switch rail": "C3", "point rail": "C3", "stock rail": "C0", "wing rail": "C0"}


def _draw(ax, section, dz: float = 0.0, label_components: bool = True):
    for comp, label in zip(section.components, section.labels):
        ax.plot(
            comp.y * 1e3,
            comp.z * 1e3 + dz,
            lw=1.2,
            color=_COLOURS.get(label, "0.3"),
            label=label if label_components else None,
        )


def plot_section(section, out=None, *, title: str | None = None):
    """Draw one :class:`~turnout_wear.turnout.model.RailSection` (mm, equal axes).

    Returns
    -------
    matplotlib.figure.Figure
    """
    fig, ax = subplots(figsize=(8, 4.2), constrained_layout=True)
    _draw(ax, section)
    text = f"{section.route} route, {section.side} side, x = {section.x * 1e3:.0f} mm"
    if section.top_width is not None:
        text += f"\ntop width {section.top_width * 1e3:.2f} mm, lowering {section.lowering * 1e3:.2f} mm"
    ax.set_title(title or text, fontsize=10)
    ax.set_aspect("equal")
    ax.set_xlabel("y (mm, toward the field side)")
    ax.set_ylabel("z (mm)")
    ax.axhline(0.0, color="0.8", lw=0.6, zorder=0)
    ax.legend(fontsize=8, loc="lower right")
    ax.grid(alpha=0.3)
    if out is not None:
        fig.savefig(Path(out), dpi=150)
    return fig


def plot_switch_panel(
    turnout, route: str = "straight", xs=None, out=None, *, step: float = 14.0, frog: bool = False
):
    """Stacked cross-sections along the switch panel (or the frog), like the paper's Fig. 3.

    Parameters
    ----------
    turnout : Turnout
    route : {"straight", "diverging"}
    xs : sequence of float, optional
        Positions (m); default: the key sections of the route's switch rail (or point rail) up to the
        full head, plus the named measured sections of that rail.
    step : float
        Vertical offset between consecutive sections in the drawing (mm).
    frog : bool
        Draw the movable-point frog instead of the switch.

    Returns
    -------
    matplotlib.figure.Figure
    """
    rail = turnout.rails(route)["point" if frog else "switch"]
    if xs is None:
        full = rail.top_width >= rail.top_width[-1] - 1e-9
        last = int(np.argmax(full))
        xs = list(rail.x[: last + 1])
        if not frog:
            wanted = "switch_rail.straight" if route == "straight" else "switch_rail.curved"
            xs += [rail.tip + ns.x for ns in turnout.design.named_sections.values() if ns.rail == wanted]
        xs = sorted(set(float(x) for x in xs))
    side = turnout.guided_side(route)
    fig, ax = subplots(figsize=(8, 1.2 + 0.62 * len(xs)), constrained_layout=True)
    for i, x in enumerate(xs):
        sec = turnout.section(x, route, side)
        dz = i * step
        _draw(ax, sec, dz, label_components=(i == 0))
        w = "" if sec.top_width is None else f"  w {sec.top_width * 1e3:.1f}, h {sec.lowering * 1e3:.1f}"
        ax.text(75.0, dz - 3.0, f"x {(x - rail.tip) * 1e3:.0f}{w}", fontsize=7, va="center")
    what = "movable point rail" if frog else rail.name
    ax.set_title(
        f"{turnout.design.name}: {what} sections, {route} route ({side} side); mm from the tip", fontsize=10
    )
    ax.set_aspect("equal")
    ax.set_xlim(-110, 140)
    ax.set_ylim(-45, step * (len(xs) - 1) + 10)
    ax.set_xlabel("y (mm, toward the field side; route frame)")
    ax.set_ylabel(f"z (mm), sections offset by {step:g} mm")
    ax.legend(fontsize=8, loc="upper left")
    if out is not None:
        fig.savefig(Path(out), dpi=150)
    return fig


def plot_carrying(maps: dict, out=None, *, marks: dict | None = None):
    """Which rail carries the guided wheel along the switch panel, per route (the paper's Fig. 6 and 8
    as one figure): position x (m from the switch tip) against wheelset shift yw toward the switch rail
    (mm), coloured by the switch rail's share of the wheel load; hatched where two points on the two
    rails share it (multi-point contact); the paper's yw = 0, 3, 6, 9 mm as dotted lines.

    Parameters
    ----------
    maps : dict
        Route -> :class:`~turnout_wear.contact.geometry.carrying.CarryingMap`.
    marks : dict, optional
        Route -> {label: x (m)} drawn as vertical lines (measured sections, key sections).
    """
    fig, axes = subplots(len(maps), 1, figsize=(9, 2.8 * len(maps) + 0.6), constrained_layout=True,
                             squeeze=False)
    im = None
    for ax, (route, m) in zip(axes[:, 0], maps.items()):
        X, Y = np.meshgrid(m.x, m.yw * 1e3, indexing="ij")
        im = ax.pcolormesh(X, Y, m.share[:, :, 0], cmap="RdBu_r", vmin=0.0, vmax=1.0, shading="nearest")
        multi = (m.n_loaded >= 2).astype(float)
        if multi.any():
            ax.contourf(X, Y, multi, levels=[0.5, 1.5], colors="none", hatches=["////"])
        for yw in (0, 3, 6, 9):
            ax.axhline(yw, color="0.2", lw=0.6, ls=":")
        for label, xm in (marks or {}).get(route, {}).items():
            ax.axvline(xm, color="k", lw=0.8)
            ax.text(xm, m.yw[-1] * 1e3, f" {label}", rotation=90, va="top", ha="right", fontsize=7)
        ax.set_title(f"{route} route: share of a {62.64:g} kN wheel load on the switch rail "
                     f"(red), stock rail (blue); hatched: two loaded points", fontsize=9)
        ax.set_ylabel("yw toward the\nswitch rail (mm)")
    axes[-1, 0].set_xlabel("x from the switch tip (m)")
    if im is not None:
        fig.colorbar(im, ax=axes[:, 0], label="switch-rail load share", shrink=0.8)
    if out is not None:
        fig.savefig(Path(out), dpi=150)
    return fig
