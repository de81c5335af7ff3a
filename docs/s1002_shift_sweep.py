"""S1002 wheel on UIC60 rail (1:40): semi-Hertz patches over the wheelset shift, before/after issue 18.

Run::

    python docs/s1002_shift_sweep.py                 # 0-10 mm in 0.5 mm, Markdown table
    python docs/s1002_shift_sweep.py --fine          # + neighbour jumps, 8.5-10 mm in 0.05 mm
    python docs/s1002_shift_sweep.py --forces        # + creep forces against kalker_exact

The benchmark profiles of CONTACT's Manchester examples (``MBench_S1002_v3.prw``, ``MBench_UIC60_v3.prr``,
built in as ``S1002`` and ``UIC60``), gauge 1435 mm, flange-back distance 1360 mm, roll solved, the
wheelset shifted toward the right rail by ``y`` (track ``y = -shift``), 10 kN on the right wheel split
over its contact points (:func:`~turnout_wear.contact.normal.split_load`). Per shift and model: the
total area (mm^2) and the largest peak pressure (MPa) of the right wheel's patches, through the
engine's pipeline (:func:`~turnout_wear.contact.mechanics.normal_patch`): "(H)" marks a patch where the
model failed and Hertz's was used instead.

"exact" (when the ``kalker_exact`` model is installed) is Kalker's exact half-space theory on the same
gap functions (:mod:`turnout_wear.contact.exact`), the reference the semi-Hertz models approximate.

"before" is the code before issue 18, reproduced here: the profiles sampled on the chords between their
file points (``Profile.point_at``) instead of on their splines, a +-12 mm gap function, and the
virtual-penetration extent (``extent="virtual"``). "after" is the current default (spline sampling,
+-20 mm gap function, elastic extent). ``docs/decisions/semi-hertz-smooth-gap.md`` discusses the numbers.
"""

from __future__ import annotations

import argparse
import contextlib
import math

import numpy as np

from turnout_wear.contact.geometry import TrackSection, WheelsetGeometry, contact_points
from turnout_wear.contact.geometry import search as _search
from turnout_wear.contact.mechanics import normal_patch
from turnout_wear.contact.normal import NORMAL_MODELS, split_load
from turnout_wear.profiles import builtin_profile
from turnout_wear.profiles.model import Profile

N_WHEEL = 1.0e4

#: label -> (model name, parameters, geometry "before"/"after")
COLUMNS = {
    "Hertz": ("hertz", {}, "after"),
    "KP before": ("kik_piotrowski", {"extent": "virtual"}, "before"),
    "KP after": ("kik_piotrowski", {}, "after"),
    "STRIPES before": ("stripes", {"extent": "virtual"}, "before"),
    "STRIPES after": ("stripes", {}, "after"),
}
if "kalker_exact" in NORMAL_MODELS.names():
    # Kalker's exact half-space theory on the same gap function (:mod:`turnout_wear.contact.exact`)
    COLUMNS["exact"] = ("kalker_exact", {}, "after")


@contextlib.contextmanager
def chord_geometry():
    """The geometry before issue 18: profiles sampled on their chords, +-12 mm gap function."""
    saved = (Profile.smooth_point_at, Profile.smooth_polyline, _search.PATCH_HALF_WIDTH)

    def polyline(self, step):
        return np.asarray(self.s, float), np.asarray(self.y, float), np.asarray(self.z, float)

    Profile.smooth_point_at = Profile.point_at
    Profile.smooth_polyline = polyline
    _search.PATCH_HALF_WIDTH = 12.0e-3
    _search.patch_grid.cache_clear()
    try:
        yield
    finally:
        Profile.smooth_point_at, Profile.smooth_polyline, _search.PATCH_HALF_WIDTH = saved
        _search.patch_grid.cache_clear()


def points(shifts_mm, geometry: str) -> list:
    """Right-wheel contact points and their loads at each shift (mm), with the given geometry."""
    ctx = chord_geometry() if geometry == "before" else contextlib.nullcontext()
    with ctx:
        # new objects: the search caches its preparation per (wheelset, section) object pair
        wheel, rail = builtin_profile("S1002"), builtin_profile("UIC60")
        ws, ts = WheelsetGeometry(wheel), TrackSection(right=(rail,))
        out = []
        for s in shifts_mm:
            pts = contact_points(ws, ts, -s * 1e-3).side("right")
            out.append([(cp, float(n)) for cp, n in zip(pts, split_load(pts, N_WHEEL)) if n > 0])
    return out


def sweep(shifts_mm) -> list[dict]:
    """Rows ``{shift_mm, angle_deg, <label>: (area_mm2, pmax_MPa)}`` for :data:`COLUMNS`."""
    geo = {g: points(shifts_mm, g) for g in ("before", "after")}
    rows = []
    for k, s in enumerate(shifts_mm):
        main = max(geo["after"][k], key=lambda t: t[1])[0]
        row = {"shift_mm": float(s), "angle_deg": math.degrees(main.angle)}
        for label, (name, params, g) in COLUMNS.items():
            model = NORMAL_MODELS.get(name)(**params)
            sols = [normal_patch(model, cp, n) for cp, n in geo[g][k]]
            patches = [p for p, _ in sols]
            row[label] = (sum(p.area for p in patches) * 1e6, max(p.pmax for p in patches) / 1e6,
                          any(fb for _, fb in sols))
        rows.append(row)
    return rows


def markdown(rows: list[dict]) -> str:
    head = "| shift (mm) | angle (deg) | " + " | ".join(f"{c} area / pmax" for c in COLUMNS) + " |"
    lines = [head, "|" + "---:|" * (2 + len(COLUMNS))]
    for r in rows:
        cells = " | ".join(f"{r[c][0]:.1f} / {r[c][1]:.0f}{' (H)' if r[c][2] else ''}" for c in COLUMNS)
        lines.append(f"| {r['shift_mm']:.2f} | {r['angle_deg']:.1f} | {cells} |")
    return "\n".join(lines)


def jumps(rows: list[dict]) -> str:
    """Largest relative change of area and pmax between neighbouring shifts, and pmax / Hertz."""
    lines = ["| model | max jump area | max jump pmax | pmax / Hertz |", "|---|---:|---:|---:|"]
    hz = np.array([r["Hertz"][1] for r in rows])
    for c in COLUMNS:
        v = np.array([r[c][:2] for r in rows])
        ja = np.max(np.abs(np.diff(v[:, 0])) / v[:-1, 0])
        jp = np.max(np.abs(np.diff(v[:, 1])) / v[:-1, 1])
        ratio = v[:, 1] / hz
        lines.append(f"| {c} | {ja:.1%} | {jp:.1%} | {ratio.min():.3f}-{ratio.max():.3f} |")
    return "\n".join(lines)


#: Creepages of the force table: xi, eta (-) and the geometric spin ``sin(delta) / R0`` (rad/m) of a
#: yaw-free wheelset of rolling radius ``R0``; friction coefficient.
XI, ETA, R0, MU = 1.0e-3, 1.0e-3, 0.46, 0.3

#: label -> (normal model, tangential model, its parameters) of the force table. FASTSIM's default is
#: Kalker's (1982) single weighted flexibility, which for combined creepages is larger than either
#: ``L1`` or ``L2`` (``(|xi| L1 + |eta| L2) / sqrt(xi^2 + eta^2)``, up to sqrt(2) times), so its forces
#: fall below the exact ones there; ``flexibility="three"`` keeps ``L1, L2, L3`` apart.
FORCE_COLUMNS = {
    "Hertz + FASTSIM": ("hertz", "fastsim", {}),
    "KP + FASTSIM": ("kik_piotrowski", "fastsim", {}),
    "KP + FASTSIM (three L)": ("kik_piotrowski", "fastsim", {"flexibility": "three"}),
    "exact": ("kalker_exact", "kalker_exact", {}),
}


def forces(shifts_mm) -> list[dict]:
    """Rows ``{shift_mm, angle_deg, <label>: (area_mm2, pmax_MPa, Fx/muN, Fy/muN)}``: the right wheel's
    patches (current geometry) and their creep forces under :data:`XI`, :data:`ETA` and the geometric
    spin of each contact point, summed over the points."""
    from turnout_wear.contact.tangential import TANGENTIAL_MODELS

    rows = []
    for s, pts in zip(shifts_mm, points(shifts_mm, "after")):
        main = max(pts, key=lambda t: t[1])[0]
        row = {"shift_mm": float(s), "angle_deg": math.degrees(main.angle)}
        for label, (nname, tname, tparams) in FORCE_COLUMNS.items():
            nm, tm = NORMAL_MODELS.get(nname)(), TANGENTIAL_MODELS.get(tname)(**tparams)
            area = pmax = fx = fy = 0.0
            for cp, n in pts:
                patch, _ = normal_patch(nm, cp, n)
                res = tm.solve(patch, XI, ETA, math.sin(cp.angle) / R0, MU)
                area += patch.area
                pmax = max(pmax, patch.pmax)
                fx += res.Fx
                fy += res.Fy
            row[label] = (area * 1e6, pmax / 1e6, fx / (MU * N_WHEEL), fy / (MU * N_WHEEL))
        rows.append(row)
    return rows


def force_markdown(rows: list[dict]) -> str:
    head = "| shift (mm) | angle (deg) | " + " | ".join(
        f"{c} area / pmax / Fx / Fy" for c in FORCE_COLUMNS) + " |"
    lines = [head, "|" + "---:|" * (2 + len(FORCE_COLUMNS))]
    for r in rows:
        cells = " | ".join(f"{r[c][0]:.1f} / {r[c][1]:.0f} / {r[c][2]:+.3f} / {r[c][3]:+.3f}"
                           for c in FORCE_COLUMNS)
        lines.append(f"| {r['shift_mm']:.2f} | {r['angle_deg']:.1f} | {cells} |")
    return "\n".join(lines)


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--start", type=float, default=0.0, help="first shift (mm)")
    ap.add_argument("--stop", type=float, default=10.0, help="last shift (mm)")
    ap.add_argument("--step", type=float, default=0.5, help="shift step (mm)")
    ap.add_argument("--fine", action="store_true", help="also the flange range 8.5-10 mm in 0.05 mm steps")
    ap.add_argument("--forces", action="store_true",
                    help="only the creep-force table against kalker_exact (xi = eta = 1e-3, geometric spin)")
    args = ap.parse_args()
    shifts = np.round(np.arange(args.start, args.stop + 0.5 * args.step, args.step), 6)
    if args.forces:
        print(f"S1002 / UIC60 (1:40), {N_WHEEL / 1e3:.0f} kN on the right wheel, xi = {XI:g}, eta = {ETA:g}, "
              f"phi = sin(delta) / {R0} m, mu = {MU}; area (mm^2) / pmax (MPa) / Fx / Fy (in mu N)\n")
        print(force_markdown(forces(shifts)))
        return
    print(f"S1002 / UIC60 (1:40), {N_WHEEL / 1e3:.0f} kN on the right wheel; area (mm^2) / pmax (MPa)\n")
    print(markdown(sweep(shifts)))
    if args.fine:
        fine = sweep(np.round(np.arange(8.5, 10.0 + 0.025, 0.05), 6))
        print("\nFlange contact, shifts 8.5-10 mm in 0.05 mm steps:\n")
        print(jumps(fine))


if __name__ == "__main__":
    main()
