"""Figures and the HTML report of a run directory.

Figures (PNG, millimetre axes) per reported section: worn against new profile, wear depth distribution
at every snapshot, maximum depth against tonnage, wear rate per interval. ``report.html`` puts them
together with the summary table and the run metadata; it is self-contained (images embedded).
"""

from __future__ import annotations

import base64
import html
import json
import re
from pathlib import Path

import numpy as np
import xarray as xr

from turnout_wear.plotting import subplots


def magnification(max_depth_mm: float) -> float:
    """Factor on the wear depth that makes ``max_depth_mm`` about 3 mm on a profile plot (1, 2, 5 x 10^k)."""
    if not (np.isfinite(max_depth_mm) and max_depth_mm > 0):
        return 1.0
    raw = 3.0 / max_depth_mm
    k = np.floor(np.log10(raw))
    return float(max(v * 10**k for v in (1.0, 2.0, 5.0, 10.0) if v * 10**k <= raw))


def plot_section(ds: xr.Dataset, entries: list[str], label: str, directory: Path) -> list[Path]:
    """Write the four figures of one section with all its rail components (``entries``): new and worn
    profile with the wear magnified (factor in the title), wear depth across the head at every snapshot,
    maximum depth against tonnage, wear rate per interval. Returns their paths."""
    t = ds["tonnage_Mt"].values
    safe = re.sub(r"[^A-Za-z0-9_.-]+", "_", str(label))
    comps = []
    for e in entries:
        sel = ds.sel(section=e)
        ok = np.isfinite(sel["y_mm"].values)
        comps.append((str(sel["component"].values), sel, ok))
    md_all = np.nanmax([np.nanmax(np.where(np.isfinite(c[1]["max_depth_mm"].values), c[1]["max_depth_mm"].values, 0.0))
                        for c in comps]) if comps else 0.0
    mag = magnification(float(md_all))
    colours = ["C3", "C0", "C2", "C1"]
    paths = []

    fig, ax = subplots(figsize=(7.5, 4))
    for (name, sel, ok), col in zip(comps, colours):
        y, z = sel["y_mm"].values[ok], sel["z_new_mm"].values[ok]
        d = np.nan_to_num(sel["depth_mm"].isel(tonnage_Mt=-1).values[ok])
        # the worn profile drawn as the new one moved by mag x depth along its inward normal
        yw = sel["y_worn_mm"].isel(tonnage_Mt=-1).values[ok]
        zw = sel["z_worn_mm"].isel(tonnage_Mt=-1).values[ok]
        with np.errstate(invalid="ignore", divide="ignore"):
            ny = np.where(d > 0, (y - yw) / d, 0.0)
            nz = np.where(d > 0, (z - zw) / d, 0.0)
        ax.plot(y, z, "-", color="0.3", lw=1.0)
        ax.plot(y - mag * d * ny, z - mag * d * nz, "-", color=col, lw=1.2, label=f"{name}, worn x{mag:g}")
    ax.set_aspect("equal")
    ax.set_xlabel("lateral position y (mm, route frame)")
    ax.set_ylabel("z (mm)")
    ax.set_title(f"{label}: new (grey) and worn at {t[-1]:g} Mt, wear magnified {mag:g}x", fontsize=10)
    ax.legend(fontsize=8)
    ax.grid(alpha=0.3)
    paths.append(_save(fig, directory / f"{safe}_profiles.png"))

    fig, ax = subplots(figsize=(7.5, 4))
    for (name, sel, ok), col in zip(comps, colours):
        y = sel["y_mm"].values[ok]
        for k in range(1, len(t)):
            ax.plot(y, sel["depth_mm"].values[k][ok], lw=1.0, color=col, alpha=0.3 + 0.7 * k / (len(t) - 1),
                    label=f"{name}, {t[k]:g} Mt" if k in (1, len(t) - 1) else None)
    ax.set_xlabel("lateral position y (mm, route frame)")
    ax.set_ylabel("wear depth (mm)")
    ax.set_title(f"{label}: wear depth across the head", fontsize=10)
    ax.legend(fontsize=8)
    ax.grid(alpha=0.3)
    paths.append(_save(fig, directory / f"{safe}_depth.png"))

    fig, ax = subplots(figsize=(6, 4))
    for (name, sel, _), col in zip(comps, colours):
        ax.plot(t, sel["max_depth_mm"].values, "o-", color=col, label=name)
    ax.set_xlabel("tonnage (Mt)")
    ax.set_ylabel("maximum wear depth (mm)")
    ax.set_title(f"{label}: depth against tonnage", fontsize=10)
    ax.legend(fontsize=8)
    ax.grid(alpha=0.3)
    paths.append(_save(fig, directory / f"{safe}_depth_vs_tonnage.png"))

    fig, ax = subplots(figsize=(6, 4))
    if len(t) > 1:
        width = 0.8 / max(len(comps), 1)
        for c, ((name, sel, _), col) in enumerate(zip(comps, colours)):
            md = np.nan_to_num(sel["max_depth_mm"].values)
            rates = np.diff(md) / np.diff(t)
            ax.bar(np.arange(len(rates)) + c * width, rates * 1e3, width, color=col, label=name)
        ax.set_xticks(np.arange(len(t) - 1) + 0.4 - 0.5 * width, [f"{a:g}-{b:g}" for a, b in zip(t[:-1], t[1:])])
    ax.set_xlabel("tonnage interval (Mt)")
    ax.set_ylabel("wear rate (µm/Mt)")
    ax.set_title(f"{label}: wear rate per interval", fontsize=10)
    ax.legend(fontsize=8)
    ax.grid(alpha=0.3, axis="y")
    paths.append(_save(fig, directory / f"{safe}_wear_rate.png"))
    return paths


def _save(fig, path: Path) -> Path:
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    return path


def write_report(run_dir: Path, ds: xr.Dataset, summary: dict) -> Path:
    """Write the figures into ``run_dir/figures`` and a self-contained ``run_dir/report.html``."""
    run_dir = Path(run_dir)
    fig_dir = run_dir / "figures"
    fig_dir.mkdir(exist_ok=True)
    blocks = []
    from turnout_wear.simulation.results import section_entries

    for label, s in summary["sections"].items():
        paths = plot_section(ds, section_entries(ds, label), label, fig_dir)
        rows = "".join(
            f"<tr><td>{a:g}&ndash;{b:g}</td><td>{r * 1e3:.2f}</td></tr>"
            for a, b, r in zip(s["snapshot_tonnage_Mt"][:-1], s["snapshot_tonnage_Mt"][1:], s["wear_rate_mm_per_Mt"])
        )
        imgs = "".join(
            f'<img src="data:image/png;base64,{base64.b64encode(p.read_bytes()).decode()}" width="560">' for p in paths
        )
        rng = s["wear_range_mm"] or (float("nan"), float("nan"))
        blocks.append(
            f"<h2>{html.escape(label)}</h2>"
            f"<p>x = {s['x_m']:.3f} m, {html.escape(s['side'])} side. Maximum depth "
            f"<b>{s['max_depth_mm']:.4f} mm</b> on {html.escape(s.get('max_depth_rail', label))}; wear range {rng[0]:.2f} to {rng[1]:.2f} mm; "
            f"{s['n_updates']} profile updates.</p>"
            f"<table><tr><th>interval (Mt)</th><th>wear rate (µm/Mt)</th></tr>{rows}</table>{imgs}"
        )
    meta = {k: v for k, v in summary.items() if k != "sections"}
    page = (
        "<!doctype html><html><head><meta charset='utf-8'><title>turnout-wear report</title>"
        "<style>body{font-family:sans-serif;max-width:1200px;margin:auto}table{border-collapse:collapse}"
        "td,th{border:1px solid #aaa;padding:2px 8px}img{margin:4px}</style></head><body>"
        f"<h1>turnout-wear: rail wear prediction</h1><pre>{html.escape(json.dumps(meta, indent=1))}</pre>"
        + "".join(blocks)
        + "</body></html>"
    )
    out = run_dir / "report.html"
    out.write_text(page, encoding="utf-8")
    return out
