"""Plots of the rigid contact geometry: contact point pairs against the lateral shift (paper Fig. 8).

Figures are :class:`matplotlib.figure.Figure` objects from :func:`turnout_wear.plotting.subplots`: no
backend is selected and no pyplot state is kept.
"""

from __future__ import annotations

from pathlib import Path

import matplotlib
import numpy as np

from turnout_wear.contact.geometry.kernels import F_ACTIVE, F_GAP, F_UR, F_YW, F_ZR
from turnout_wear.plotting import subplots


def plot_contact_pairs(table, wheelset, section, path, side: str = "right", title: str = "",
                       wheel_lift_mm: float = 12.0, step: int = 1) -> Path:
    """Contact point pairs of one side: rail components, wheel profile and a line per shift.

    The rail components are drawn canted, in the side's profile frame (mm, ``y`` toward the field side);
    the wheel profile is drawn ``wheel_lift_mm`` above at its centred position. For every ``step``-th
    shift a line joins each contact point on the wheel (at the wheel profile's own lateral coordinate,
    lifted) to its partner on the rail, coloured by the shift, as in the paper's Fig. 8. A second panel
    gives the rolling radius difference and the contact angles against the shift.

    Parameters
    ----------
    table : ContactTable
    wheelset : WheelsetGeometry
    section : TrackSection
    path : path-like
        Output image file.
    side : {"left", "right"}
    """
    k = 0 if side == "left" else 1
    comps = section.canted(side)
    wheel = wheelset.left if side == "left" else wheelset.wheel
    fig, (ax, ax2) = subplots(1, 2, figsize=(13, 5.5), gridspec_kw={"width_ratios": [1.4, 1]})
    for i, c in enumerate(comps):
        ax.plot(c.y * 1e3, c.z * 1e3, lw=1.5, label=f"rail component {i}" + (f" ({c.name})" if c.name else ""))
    # the wheel at its centred position, taping line above the side frame origin offset
    off = section.offset(side)
    dw = wheelset.flange_back / 2 + wheelset.taping(side)
    u_shift = dw - off
    ax.plot((wheel.y + u_shift) * 1e3, wheel.z * 1e3 + wheel_lift_mm, "k", lw=1.2, label=f"wheel {wheel.name}")
    cmap = matplotlib.colormaps["coolwarm"]
    ys = table.y
    norm = (ys - ys.min()) / max(np.ptp(ys), 1e-12)
    f = table.fields[:, k]
    for j in range(0, ys.size, step):
        for m in range(f.shape[1]):
            if f[j, m, F_ACTIVE] <= 0 or f[j, m, F_GAP] > 1e-6:
                continue
            uw = (f[j, m, F_YW] + u_shift) * 1e3
            zw = float(np.interp(f[j, m, F_YW], wheel.y, wheel.z)) * 1e3 + wheel_lift_mm
            ax.plot([uw, f[j, m, F_UR] * 1e3], [zw, f[j, m, F_ZR] * 1e3], color=cmap(norm[j]), lw=0.6)
            ax.plot(f[j, m, F_UR] * 1e3, f[j, m, F_ZR] * 1e3, ".", color=cmap(norm[j]), ms=3)
    ax.set_xlabel(f"lateral position, {side} side profile frame (mm, + toward field side)")
    ax.set_ylabel("z (mm)")
    ax.set_aspect("equal")
    ax.set_ylim(-25, wheel_lift_mm + 10)
    ax.legend(fontsize=7, loc="lower right")
    ax.set_title(title or f"contact point pairs, {side} wheel (colour: shift y)")
    sm = matplotlib.cm.ScalarMappable(cmap=cmap, norm=matplotlib.colors.Normalize(ys.min() * 1e3, ys.max() * 1e3))
    fig.colorbar(sm, ax=ax, label="wheelset shift y (mm)", shrink=0.7)
    ax2.plot(ys * 1e3, table.delta_r * 1e3, "k", label="delta r (mm)")
    ax2.set_xlabel("wheelset lateral shift y (mm, + to the left)")
    ax2.set_ylabel("rolling radius difference r_left - r_right (mm)")
    ax3 = ax2.twinx()
    ang = np.degrees(table.angle)
    ax3.plot(ys * 1e3, ang[:, 0], "b--", lw=0.8, label="angle left")
    ax3.plot(ys * 1e3, ang[:, 1], "r--", lw=0.8, label="angle right")
    ax3.set_ylabel("contact angle (deg)")
    npts = table.n_points[:, k]
    multi = npts >= 2
    if np.any(multi):
        ax2.plot(ys[multi] * 1e3, np.zeros(multi.sum()), "g|", ms=8, label=f"{side}: 2+ points")
    ax2.legend(loc="upper left", fontsize=7)
    ax3.legend(loc="lower right", fontsize=7)
    ax2.grid(alpha=0.3)
    return _save(fig, path)


def plot_geometry_curves(table, path, title: str = "") -> Path:
    """Rolling radius difference, contact angles and contact positions against the shift (mm, deg)."""
    ys = table.y * 1e3
    fig, axs = subplots(2, 2, figsize=(11, 7), sharex=True)
    axs[0, 0].plot(ys, table.delta_r * 1e3, "k")
    axs[0, 0].set_ylabel("delta r = r_left - r_right (mm)")
    ang = np.degrees(table.angle)
    axs[0, 1].plot(ys, ang[:, 0], "b", label="left")
    axs[0, 1].plot(ys, ang[:, 1], "r", label="right")
    axs[0, 1].set_ylabel("contact angle (deg)")
    axs[0, 1].legend()
    axs[1, 0].plot(ys, table.y_wheel[:, 0] * 1e3, "b", label="left")
    axs[1, 0].plot(ys, table.y_wheel[:, 1] * 1e3, "r", label="right")
    axs[1, 0].set_ylabel("contact on wheel, profile frame (mm)")
    axs[1, 1].plot(ys, table.y_rail[:, 0] * 1e3, "b", label="left")
    axs[1, 1].plot(ys, table.y_rail[:, 1] * 1e3, "r", label="right")
    axs[1, 1].set_ylabel("contact on rail, profile frame (mm)")
    for a in axs.flat:
        a.grid(alpha=0.3)
    for a in axs[1]:
        a.set_xlabel("wheelset lateral shift y (mm, + to the left)")
    if title:
        fig.suptitle(title)
    return _save(fig, path)


def _save(fig, path) -> Path:
    """Lay out, write (creating the folder) and close a figure; returns the path."""
    fig.tight_layout()
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(path, dpi=130)
    return path
