"""Wear maps along the turnout for the run report: final wear depth over (position along the turnout,
lateral position on the rail head), one map per rail side and rail component.

The sections of a run lie at positions ``x_m`` along the route, and each section's profile has its own
lateral points ``y_mm`` (route frame). A map puts every section of one side and component on a common
lateral grid (the depth binned to the grid, each bin holding the largest depth of the profile points
in it, bins without a point inside the profile's lateral extent filled by linear interpolation, NaN
outside it: there is no rail) and draws each section as a column around its position, neighbouring
columns meeting half-way between their sections. No column reaches further than half the typical
section spacing from its section, so a stretch without sections (e.g. between the switch panel and the
frog) stays blank instead of being painted with the colour of its ends.
"""

from __future__ import annotations

import re
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import xarray as xr

from turnout_wear.plotting import subplots

#: Lateral step of the common grid of a wear map (mm).
GRID_STEP_MM = 0.25


@dataclass(frozen=True)
class WearMap:
    """One wear map written to disk."""

    side: str
    component: str
    path: Path
    max_depth_mm: float  # largest final depth on the map (0 if unworn)
    n_sections: int
    x_min_m: float
    x_max_m: float
    tonnage_Mt: float


def depth_on_grid(y_mm: np.ndarray, depth_mm: np.ndarray, grid_mm: np.ndarray) -> np.ndarray:
    """The depth of one profile on a lateral grid (bin centres ``grid_mm``, evenly spaced).

    Each bin holds the largest depth of the profile points in it (the profile can fold back in ``y``,
    on the gauge face, so several points may share a bin); bins without a point that lie inside the
    profile's lateral extent are filled by linear interpolation between the filled bins; bins outside
    it are NaN (no rail there). NaN depths (no profile point) are ignored, a point with a NaN depth but
    a finite ``y`` counts as unworn.
    """
    y = np.asarray(y_mm, float)
    d = np.asarray(depth_mm, float)
    ok = np.isfinite(y)
    out = np.full(grid_mm.size, np.nan)
    if not ok.any() or grid_mm.size == 0:
        return out
    y, d = y[ok], np.nan_to_num(d[ok], nan=0.0)
    step = grid_mm[1] - grid_mm[0] if grid_mm.size > 1 else 1.0
    idx = np.clip(np.rint((y - grid_mm[0]) / step).astype(int), 0, grid_mm.size - 1)
    filled = np.full(grid_mm.size, -np.inf)
    np.maximum.at(filled, idx, d)
    have = np.isfinite(filled)
    inside = (grid_mm >= y.min() - 0.5 * step) & (grid_mm <= y.max() + 0.5 * step)
    out[inside] = np.interp(grid_mm[inside], grid_mm[have], filled[have])
    return out


def column_edges(x: np.ndarray) -> list[tuple[float, float]]:
    """Left and right edge of the column of every position ``x`` (sorted, distinct, m).

    Neighbouring columns meet half-way between their sections, but no edge lies further from its section
    than half the typical (median) spacing, so that wide gaps between groups of sections stay empty. A
    single section gets a column 0.5 m wide.
    """
    x = np.asarray(x, float)
    if x.size == 1:
        return [(float(x[0]) - 0.25, float(x[0]) + 0.25)]
    gaps = np.diff(x)
    typical = float(np.median(gaps))
    left = 0.5 * np.minimum(np.concatenate([[typical], gaps]), typical)
    right = 0.5 * np.minimum(np.concatenate([gaps, [typical]]), typical)
    return [(float(a - lo), float(a + hi)) for a, lo, hi in zip(x, left, right)]


def _mesh(x: np.ndarray, columns: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """x edges and the value array for ``pcolormesh``: the columns, with NaN columns in the gaps."""
    edges = column_edges(x)
    xe = [edges[0][0]]
    vals = []
    for k, (a, b) in enumerate(edges):
        if a > xe[-1] + 1e-9:  # a gap: an empty column
            xe.append(a)
            vals.append(np.full(columns.shape[1], np.nan))
        xe.append(b)
        vals.append(columns[k])
    return np.asarray(xe), np.asarray(vals).T


def wear_map_groups(ds: xr.Dataset) -> dict[tuple[str, str], list[str]]:
    """Results entries by (side, component), ordered by side, then by the position of their first
    section along the turnout."""
    groups: dict[tuple[str, str], list[str]] = {}
    first: dict[tuple[str, str], float] = {}
    for lab, side, comp, x in zip(ds["section"].values, ds["side"].values, ds["component"].values,
                                  ds["x_m"].values):
        key = (str(side), str(comp))
        groups.setdefault(key, []).append(str(lab))
        first[key] = min(first.get(key, np.inf), float(x))
    return {k: groups[k] for k in sorted(groups, key=lambda k: (k[0], first[k], k[1]))}


def plot_wear_maps(ds: xr.Dataset, directory: Path, reported_x_m: dict[str, float] | None = None) -> list[WearMap]:
    """Write one wear map (PNG) per rail side and component into ``directory`` and return them.

    ``reported_x_m``: positions (m) of the reported sections by name, marked on the maps of their side.
    """
    directory = Path(directory)
    t_final = float(ds["tonnage_Mt"].values[-1])
    out = []
    for (side, comp), labels in wear_map_groups(ds).items():
        sub = ds.sel(section=labels)
        y = sub["y_mm"].values
        depth = sub["depth_mm"].isel(tonnage_Mt=-1).values
        xs = sub["x_m"].values.astype(float)
        if not np.isfinite(y).any():
            continue
        lo, hi = np.nanmin(y), np.nanmax(y)
        grid = np.arange(np.floor(lo / GRID_STEP_MM) * GRID_STEP_MM, hi + GRID_STEP_MM, GRID_STEP_MM)
        # entries of one side and component at the same position are merged (largest depth)
        ux = np.unique(xs)
        cols = np.full((ux.size, grid.size), np.nan)
        for i in range(len(labels)):
            col = depth_on_grid(y[i], depth[i], grid)
            k = int(np.searchsorted(ux, xs[i]))
            cols[k] = np.fmax(cols[k], col)
        xe, vals = _mesh(ux, cols)
        ye = np.concatenate([grid - 0.5 * GRID_STEP_MM, [grid[-1] + 0.5 * GRID_STEP_MM]])
        vmax = float(np.nanmax(vals)) if np.isfinite(vals).any() else 0.0
        fig, ax = subplots(figsize=(7.5, 3.4))
        ax.set_facecolor("0.88")
        mesh = ax.pcolormesh(xe, ye, np.ma.masked_invalid(vals), cmap="viridis", vmin=0.0,
                             vmax=vmax if vmax > 0 else 1e-3, shading="flat")
        cb = fig.colorbar(mesh, ax=ax, pad=0.02)
        cb.set_label(f"wear depth at {t_final:g} Mt (mm)")
        for name, xr_m in (reported_x_m or {}).items():
            if any(str(lab) == name or str(lab).startswith(name + "/") for lab in labels):
                ax.axvline(xr_m, color="C3", lw=1.0, ls="--")
                ax.annotate(name, (xr_m, 1.0), xycoords=("data", "axes fraction"), xytext=(2, -10),
                            textcoords="offset points", color="C3", fontsize=7)
        ax.set_xlim(xe[0], xe[-1])
        ax.set_xlabel("position along the turnout x (m, from the switch tip)")
        ax.set_ylabel("lateral position y (mm)")
        ax.set_title(f"{side} side, {comp}: final wear depth (max {vmax:.3f} mm)", fontsize=10)
        fig.tight_layout()
        safe = re.sub(r"[^A-Za-z0-9_.-]+", "_", f"wear_map_{side}_{comp}")
        path = directory / f"{safe}.png"
        fig.savefig(path, dpi=110)
        out.append(WearMap(side, comp, path, vmax, int(ux.size), float(ux.min()), float(ux.max()), t_final))
    return out
