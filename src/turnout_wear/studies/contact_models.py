"""Reproduction of the paper's contact-model comparison (its Table 1 and Fig. 7).

LMA wheel on the default turnout's straight switch-rail section with a 30 mm top width (switch rail +
stock rail on the guided side, a plain CHN60 rail on the other side) at wheelset shifts ``yw`` toward the
switch-rail side (the flange approaching the switch rail), 62.64 kN: area and peak pressure of each normal
model (Table 1), creep force curves of each tangential model (Fig. 7) with computing times. Writes CSV,
Markdown and PNG files (:func:`compare_contact`).

The paper's CONTACT (non-Hertz) column is computed with our implementation of Kalker's exact theory
(``kalker_exact`` normal and tangential models, :mod:`turnout_wear.contact.exact`: half-space, 40 x 40
elements on 1.1 x the contact's bounding box), not with CONTACT itself.

Simplifications: the same creepage is applied to every patch of the wheel; the FEM column of the paper
is not computed (no such solver here).
"""

from __future__ import annotations

import math
import time
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from turnout_wear.contact.geometry import TrackSection, WheelsetGeometry, contact_points
from turnout_wear.contact.normal import NORMAL_MODELS, split_load
from turnout_wear.contact.tangential import TANGENTIAL_MODELS
from turnout_wear.conventions import E_STEEL, NU_STEEL
from turnout_wear.plotting import subplots
from turnout_wear.profiles import builtin_profile
from turnout_wear.tables import write_csv
from turnout_wear.turnout.builtin import builtin_turnout

#: Table 1 rows: label -> (normal model, its parameters). ``kik_piotrowski`` is the default
#: (Hertz-consistent) variant; the published constant ``epsilon = 0.55`` is an extra row.
NORMALS = {
    "hertz": ("hertz", {}),
    "kik_piotrowski": ("kik_piotrowski", {}),
    "kik_piotrowski eps=0.55": ("kik_piotrowski", {"epsilon": 0.55}),
    "stripes": ("stripes", {}),
    "kalker_exact": ("kalker_exact", {}),
}
#: label -> (normal model, tangential model)
TANGENTIALS = {
    "FH": ("hertz", "fastsim"),
    "FSH": ("kik_piotrowski", "fastsim"),
    "Polach": ("hertz", "polach"),
    "Shen-Hedrick-Elkins": ("hertz", "shen_hedrick_elkins"),
    "Kalker linear": ("hertz", "kalker_linear"),
    "Kalker exact": ("kalker_exact", "kalker_exact"),
}


@dataclass(frozen=True)
class CompareSetup:
    """Inputs of the comparison (SI)."""

    yws: tuple = (0.0, 3e-3, 6e-3, 9e-3)
    N: float = 62640.0
    mu: float = 0.3
    top_width: float = 30e-3
    turnout: str = "CN18"
    wheel: str = "LMA"
    other_rail: str = "CHN60"
    creepages: tuple = tuple(np.linspace(0.0, 0.01, 21))
    spins: tuple = tuple(np.linspace(0.0, 2.0, 41))
    E: float = E_STEEL
    nu: float = NU_STEEL


def _geometry(setup: CompareSetup):
    tu = builtin_turnout(setup.turnout)
    sec = tu.section_at_top_width(setup.top_width)
    wheel = builtin_profile(setup.wheel)
    ws = WheelsetGeometry(wheel, flange_back=wheel.meta.get("back_to_back"))
    plain = (builtin_profile(setup.other_rail),)
    comps = tuple(sec.components)
    ts = TrackSection(right=comps, left=plain) if sec.side == "right" else TrackSection(right=plain, left=comps)
    return ws, ts, sec


def _points(ws, ts, sec, yw: float):
    """Contact points of the wheel on the switch-rail side; positive ``yw`` moves the wheelset toward
    that side (track ``y = -yw`` for a right-side switch rail, since track ``y`` is positive to the left)."""
    y = -yw if sec.side == "right" else yw
    wc = contact_points(ws, ts, y)
    return wc.side(sec.side), wc.message


def normal_table(setup: CompareSetup, ws, ts, sec) -> list[dict]:
    """Area and peak pressure of each normal model at each ``yw`` (paper Table 1)."""
    rows = []
    for yw in setup.yws:
        pts, msg = _points(ws, ts, sec, yw)
        if not pts:
            rows.append({"yw_mm": yw * 1e3, "model": "-", "n_patches": 0, "note": msg})
            continue
        loads = split_load(pts, setup.N, setup.E, setup.nu)
        for name, (mname, params) in NORMALS.items():
            model = NORMAL_MODELS.build(mname, params)
            # one untimed call first, so that the time excludes loading the compiled (numba) kernels
            _ = [model.solve(cp, float(n), setup.E, setup.nu) for cp, n in zip(pts, loads) if n > 0]
            t0 = time.perf_counter()
            patches = [model.solve(cp, float(n), setup.E, setup.nu) for cp, n in zip(pts, loads) if n > 0]
            dt = time.perf_counter() - t0
            rows.append({
                "yw_mm": yw * 1e3, "model": name, "n_patches": len(patches),
                "rail_index": ";".join(str(cp.rail_index) for cp, n in zip(pts, loads) if n > 0),
                "area_mm2": sum(p.area for p in patches) * 1e6,
                "pmax_MPa": max(p.pmax for p in patches) / 1e6,
                "time_ms": dt * 1e3, "note": msg,
            })
    return rows


def creep_curves(setup: CompareSetup, ws, ts, sec) -> list[dict]:
    """Creep force curves (pure xi, pure eta, pure spin) of each tangential model (paper Fig. 7)."""
    rows = []
    for yw in setup.yws:
        pts, _ = _points(ws, ts, sec, yw)
        if not pts:
            continue
        loads = split_load(pts, setup.N, setup.E, setup.nu)
        for label, (nname, tname) in TANGENTIALS.items():
            nmodel = NORMAL_MODELS.build(nname)
            tmodel = TANGENTIAL_MODELS.build(tname)
            _ = [tmodel.solve(nmodel.solve(cp, float(n), setup.E, setup.nu), 1e-3, 1e-3, 0.1, setup.mu,
                              E=setup.E, nu=setup.nu) for cp, n in zip(pts, loads) if n > 0]  # untimed warm-up
            for kind, values in (("long", setup.creepages), ("lat", setup.creepages), ("spin", setup.spins)):
                for v in values:
                    cr = {"long": (v, 0.0, 0.0), "lat": (0.0, v, 0.0), "spin": (0.0, 0.0, v)}[kind]
                    t0 = time.perf_counter()
                    Fx = Fy = Mz = 0.0
                    for cp, n in zip(pts, loads):
                        if n <= 0:
                            continue
                        patch = nmodel.solve(cp, float(n), setup.E, setup.nu)
                        r = tmodel.solve(patch, *cr, setup.mu, E=setup.E, nu=setup.nu)
                        Fx, Fy, Mz = Fx + r.Fx, Fy + r.Fy, Mz + r.Mz
                    dt = time.perf_counter() - t0
                    rows.append({"yw_mm": yw * 1e3, "model": label, "kind": kind, "creepage": float(v),
                                 "Fx_N": Fx, "Fy_N": Fy, "Mz_Nm": Mz, "time_ms": dt * 1e3})
    return rows


def _markdown(table: list[dict], curves: list[dict], setup: CompareSetup) -> str:
    lines = ["# Contact model comparison (paper Table 1 and Fig. 7)", "",
             f"LMA wheel, {setup.turnout} straight switch-rail section with {setup.top_width * 1e3:.0f} mm top width, "
             f"N = {setup.N / 1e3:.2f} kN, mu = {setup.mu}.", "",
             "## Normal contact: area and peak pressure", "",
             "| yw (mm) | model | patches | rail component | area (mm^2) | pmax (MPa) | time (ms) |",
             "|---:|---|---:|---|---:|---:|---:|"]
    for r in table:
        if r["model"] == "-":
            lines.append(f"| {r['yw_mm']:.0f} | no contact | 0 | | | | |")
            continue
        lines.append(f"| {r['yw_mm']:.0f} | {r['model']} | {r['n_patches']} | {r['rail_index']} | "
                     f"{r['area_mm2']:.1f} | {r['pmax_MPa']:.0f} | {r['time_ms']:.2f} |")
    lines += ["", "## Tangential models: computing time per evaluation (normal + tangential, all patches)", "",
              "| model | mean time (ms) | Fx at xi = 0.002, yw = 0 (N) | Fy at phi = 1 /m, yw = 0 (N) |",
              "|---|---:|---:|---:|"]
    for label in TANGENTIALS:
        rs = [r for r in curves if r["model"] == label]
        if not rs:
            continue
        t = float(np.mean([r["time_ms"] for r in rs]))
        fx = [r["Fx_N"] for r in rs if r["yw_mm"] == 0 and r["kind"] == "long" and abs(r["creepage"] - 0.002) < 1e-9]
        fy = [r["Fy_N"] for r in rs if r["yw_mm"] == 0 and r["kind"] == "spin" and abs(r["creepage"] - 1.0) < 1e-9]
        lines.append(f"| {label} | {t:.3f} | {fx[0] if fx else math.nan:.0f} | {fy[0] if fy else math.nan:.0f} |")
    lines += ["", "Positive creepage gives negative force (forces on the wheel).", ""]
    return "\n".join(lines)


def _plot(curves: list[dict], path: Path, yw_mm: float) -> None:
    fig, axes = subplots(1, 3, figsize=(13, 4))
    for ax, kind, comp, xl in ((axes[0], "long", "Fx_N", "xi (-)"), (axes[1], "lat", "Fy_N", "eta (-)"),
                               (axes[2], "spin", "Fy_N", "phi (rad/m)")):
        for label in TANGENTIALS:
            rs = [r for r in curves if r["model"] == label and r["kind"] == kind and r["yw_mm"] == yw_mm]
            if rs:
                ax.plot([r["creepage"] for r in rs], [-r[comp] / 1e3 for r in rs], label=label)
        ax.set_xlabel(xl)
        ax.set_ylabel(f"-{comp[:2]} (kN)")
        ax.set_title(f"pure {kind}, yw = {yw_mm:.0f} mm")
        ax.grid(alpha=0.3)
    axes[0].legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(path, dpi=120)


def compare_contact(out_dir, setup: CompareSetup | None = None) -> dict[str, Path]:
    """Compute and write the comparison; returns the written files by role.

    Files: ``contact_normal.csv``, ``contact_creep.csv``, ``contact_compare.md``,
    ``creep_yw<N>mm.png`` (one per ``yw``).
    """
    setup = setup or CompareSetup()
    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    ws, ts, sec = _geometry(setup)
    table = normal_table(setup, ws, ts, sec)
    curves = creep_curves(setup, ws, ts, sec)
    files = {"normal_csv": out / "contact_normal.csv", "creep_csv": out / "contact_creep.csv",
             "markdown": out / "contact_compare.md"}
    write_csv(files["normal_csv"], table)
    write_csv(files["creep_csv"], curves)
    files["markdown"].write_text(_markdown(table, curves, setup))
    for yw in setup.yws:
        p = out / f"creep_yw{yw * 1e3:.0f}mm.png"
        _plot(curves, p, yw * 1e3)
        files[f"png_yw{yw * 1e3:.0f}"] = p
    return files
