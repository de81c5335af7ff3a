"""Validation of a simulated wear result against a measured worn profile (the paper's Tables 4 and 5).

:func:`validate` reads one section of a results file written by the wear loop
(:mod:`turnout_wear.simulation`), aligns the measured profile to that section's new profile
(:mod:`turnout_wear.validation.align`), takes the measured depth along the new profile's inward normal
at the new profile's points, and compares it with the predicted depth at the same points on a common
lateral grid over the union of the two wear ranges (:func:`turnout_wear.validation.metrics.compare_depths`).

Results file contract (NetCDF, opened with ``xarray.open_dataset(path, engine="h5netcdf")``): dims
``section`` (str labels), ``tonnage_Mt`` (snapshot tonnages including 0), ``point``; variables
``y_mm(section, point)``, ``z_new_mm(section, point)`` (new profile, NaN-padded),
``depth_mm(section, tonnage_Mt, point)`` (predicted depth along the inward normal at the new profile's
points), ``y_worn_mm``, ``z_worn_mm(section, tonnage_Mt, point)``; attributes ``route`` and ``model``.

Depth as a function of ``y``: only the part of the new profile visible from above (on its upper
envelope) and running monotonically toward the field side is used (the longest such run of points),
so that the curve is single-valued in ``y``; the head underside, which wheels never touch, is left out.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import xarray as xr

from turnout_wear.profiles import Profile
from turnout_wear.validation.align import REFERENCE_DEPTH, Alignment, Box, measured_wear, surface_indices
from turnout_wear.validation.metrics import GRID_STEP, WEAR_THRESHOLD, compare_depths, wear_rates
from turnout_wear.validation.sections import unknown_section_message

#: Variables a results file must hold.
REQUIRED_VARIABLES = ("y_mm", "z_new_mm", "depth_mm", "y_worn_mm", "z_worn_mm")
#: Relative tolerance when matching a requested tonnage to a snapshot.
_TONNAGE_RTOL = 1e-6


@dataclass(frozen=True, eq=False)
class SectionResult:
    """One section of a results file, in SI units.

    Attributes
    ----------
    section : str
    route, model : str
        Attributes of the run.
    tonnage_Mt : float
        The snapshot chosen (Mt).
    tonnages_Mt : ndarray
        All snapshot tonnages (Mt).
    new : Profile
        New rail profile of the section.
    depth : ndarray
        Predicted depth (m) at the new profile's points, at ``tonnage_Mt``.
    depth_history : ndarray, shape (n_snapshots, n_points)
        Predicted depth (m) at every snapshot.
    worn : Profile or None
        Predicted worn profile at ``tonnage_Mt`` (for plotting), None if absent or not a valid
        polyline.
    """

    section: str
    route: str
    model: str
    tonnage_Mt: float
    tonnages_Mt: np.ndarray
    new: Profile
    depth: np.ndarray
    depth_history: np.ndarray
    worn: Profile | None


def _select_tonnage(tonnages: np.ndarray, tonnage_Mt: float | None) -> int:
    if tonnage_Mt is None:
        return int(np.argmax(tonnages))
    hit = np.flatnonzero(np.isclose(tonnages, tonnage_Mt, rtol=_TONNAGE_RTOL, atol=1e-9))
    if hit.size == 0:
        raise ValueError(
            f"tonnage_Mt: {tonnage_Mt:g} Mt is not a snapshot of the results; "
            f"available: {', '.join(f'{t:g}' for t in tonnages)}"
        )
    return int(hit[0])


def load_section(results_path: str | Path, section: str, tonnage_Mt: float | None = None) -> SectionResult:
    """Read one section of a results file (see the module docstring for the contract).

    Parameters
    ----------
    results_path : path
        The NetCDF results file.
    section : str
        Results entry label: a section name for the rail the section is named after, e.g.
        ``"straight_4821"`` (its straight switch rail), or ``"<section>/<component>"`` for its other
        rail components, e.g. ``"straight_4821/stock rail"`` (listed by
        :func:`turnout_wear.validation.sections.read_run_info`, CLI ``turnout-wear run-info``).
    tonnage_Mt : float, optional
        Snapshot tonnage (Mt); default the largest.

    Raises
    ------
    FileNotFoundError
        If the file does not exist.
    ValueError
        If the file lacks a variable of the contract, the section or the tonnage is not in it, or the
        new profile has too few points.
    """
    path = Path(results_path)
    if not path.is_file():
        raise FileNotFoundError(f"results file not found: {path}")
    with xr.open_dataset(path, engine="h5netcdf") as ds:
        missing = [v for v in REQUIRED_VARIABLES if v not in ds.variables]
        if missing or "section" not in ds.dims or "tonnage_Mt" not in ds.dims:
            raise ValueError(f"results: {path} is not a turnout-wear results file (missing {missing or 'dims'})")
        labels = [str(s) for s in ds["section"].values]
        if section not in labels and "section_id" in ds.variables:
            # the file-safe form of the label (the run's CSV names) is accepted too
            ids = [str(s) for s in ds["section_id"].values]
            section = labels[ids.index(section)] if section in ids else section
        if section not in labels:
            rep = np.asarray(ds["reported"].values, bool) if "reported" in ds.variables else np.zeros(len(labels), bool)
            raise ValueError(
                unknown_section_message(section, labels, [lab for lab, r in zip(labels, rep) if r], path)
            )
        sec = ds.sel(section=section)
        tonnages = np.asarray(ds["tonnage_Mt"].values, dtype=float)
        k = _select_tonnage(tonnages, tonnage_Mt)
        y = np.asarray(sec["y_mm"].values, float)
        z = np.asarray(sec["z_new_mm"].values, float)
        hist = np.asarray(sec["depth_mm"].transpose("tonnage_Mt", "point").values, float)
        yw = np.asarray(sec["y_worn_mm"].isel(tonnage_Mt=k).values, float)
        zw = np.asarray(sec["z_worn_mm"].isel(tonnage_Mt=k).values, float)
        route = str(ds.attrs.get("route", ""))
        model = str(ds.attrs.get("model", ""))
    ok = np.isfinite(y) & np.isfinite(z)
    if np.count_nonzero(ok) < 4:
        raise ValueError(f"results: section {section!r} has fewer than 4 finite new-profile points")
    new = Profile(y[ok] * 1e-3, z[ok] * 1e-3, "rail", name=f"{section} new", source=str(path))
    hist = hist[:, ok] * 1e-3
    worn = None
    okw = np.isfinite(yw) & np.isfinite(zw)
    if np.count_nonzero(okw) >= 4:
        try:
            worn = Profile(yw[okw] * 1e-3, zw[okw] * 1e-3, "rail", name=f"{section} predicted worn")
        except ValueError:
            worn = None  # only drawn, never measured against
    return SectionResult(
        section=section,
        route=route,
        model=model,
        tonnage_Mt=float(tonnages[k]),
        tonnages_Mt=tonnages,
        new=new,
        depth=hist[k],
        depth_history=hist,
        worn=worn,
    )


@dataclass(frozen=True, eq=False)
class ValidationReport:
    """Agreement of a predicted wear distribution with a measured one (SI units, depths in m).

    Attributes
    ----------
    section, route, model : str
    tonnage_Mt : float
        Snapshot compared (Mt).
    mae, rmse : float
        Mean absolute and root mean square error on the common grid (m).
    r2 : float
        Coefficient of determination (measured as the reference).
    depth_ratio : float
        Maximum predicted / maximum measured depth.
    max_depth_predicted, max_depth_measured : float
        (m), over the contact surface of the new profile.
    range_predicted, range_measured : (float, float) or None
        Wear ranges (m) at ``threshold``, in the abscissa.
    threshold : float
        Wear threshold (m).
    abscissa : {"y", "s"}
        Whether ranges and grid are lateral positions or arc lengths of the new profile.
    grid, depth_predicted_grid, depth_measured_grid : ndarray
        The common grid (m, in the abscissa) and both curves on it (m).
    y, s, depth_predicted, depth_measured : ndarray
        Both depths (m) at the new profile's points compared (the contact surface for abscissa "y",
        all points for "s"), with their ``y`` and arc length.
    new, measured_aligned : Profile
    predicted_worn : Profile or None
    alignment : Alignment
    tonnages_Mt : ndarray
        Snapshot tonnages of the run (Mt).
    max_depth_history : ndarray
        Predicted maximum depth at each snapshot (m).
    wear_rate_per_Mt : ndarray
        Predicted rate of the maximum depth per snapshot interval (m/Mt); empty for one snapshot.
    """

    section: str
    route: str
    model: str
    tonnage_Mt: float
    mae: float
    rmse: float
    r2: float
    depth_ratio: float
    max_depth_predicted: float
    max_depth_measured: float
    range_predicted: tuple[float, float] | None
    range_measured: tuple[float, float] | None
    threshold: float
    abscissa: str
    grid: np.ndarray
    depth_predicted_grid: np.ndarray
    depth_measured_grid: np.ndarray
    y: np.ndarray
    s: np.ndarray
    depth_predicted: np.ndarray
    depth_measured: np.ndarray
    new: Profile
    measured_aligned: Profile
    predicted_worn: Profile | None
    alignment: Alignment
    tonnages_Mt: np.ndarray
    max_depth_history: np.ndarray
    wear_rate_per_Mt: np.ndarray

    def to_dict(self) -> dict:
        """JSON-ready summary in millimetres (keys with ``_mm``)."""

        def mm_range(r):
            return None if r is None else [round(r[0] * 1e3, 4), round(r[1] * 1e3, 4)]

        return {
            "section": self.section,
            "route": self.route,
            "model": self.model,
            "tonnage_Mt": self.tonnage_Mt,
            "mae_mm": self.mae * 1e3,
            "rmse_mm": self.rmse * 1e3,
            "r2": self.r2,
            "depth_ratio": self.depth_ratio,
            "max_depth_predicted_mm": self.max_depth_predicted * 1e3,
            "max_depth_measured_mm": self.max_depth_measured * 1e3,
            "range_predicted_mm": mm_range(self.range_predicted),
            "range_measured_mm": mm_range(self.range_measured),
            "threshold_mm": self.threshold * 1e3,
            "abscissa": self.abscissa,
            "alignment": {
                "angle_rad": self.alignment.angle,
                "dy_mm": self.alignment.dy * 1e3,
                "dz_mm": self.alignment.dz * 1e3,
                "n_reference_points": self.alignment.n_reference,
                "rms_residual_mm": self.alignment.rms_residual * 1e3,
                "sigma_angle_rad": self.alignment.sigma[0],
                "sigma_dy_mm": self.alignment.sigma[1] * 1e3,
                "sigma_dz_mm": self.alignment.sigma[2] * 1e3,
                "regions_mm": [[round(v * 1e3, 4) for v in b] for b in self.alignment.regions],
            },
            "wear_rate_predicted_mm_per_Mt": [float(v) * 1e3 for v in self.wear_rate_per_Mt],
        }


def validate(
    results_path: str | Path,
    measured: Profile,
    section: str,
    tonnage_Mt: float | None = None,
    *,
    regions: Sequence[Box] | None = None,
    reference_depth: float = REFERENCE_DEPTH,
    threshold: float = WEAR_THRESHOLD,
    grid_step: float = GRID_STEP,
    abscissa: str = "y",
) -> ValidationReport:
    """Validate one section of a run against a measured worn profile.

    Parameters
    ----------
    results_path : path
        NetCDF results of a run (contract in the module docstring).
    measured : Profile
        Measured worn rail profile in the right-side profile frame (m); it may be misaligned, the
        alignment is found here.
    section : str
        Section label in the results.
    tonnage_Mt : float, optional
        Snapshot to compare (Mt); default the largest tonnage of the run (the measurement is then
        assumed to be taken at that tonnage).
    regions : sequence of (y_min, y_max, z_min, z_max), optional
        Unworn reference regions for the alignment (m, new-profile frame); default automatic
        (:func:`turnout_wear.validation.align.automatic_regions`).
    reference_depth : float
        Depth below the top (m) of the automatic regions.
    threshold : float
        Wear threshold (m) for the ranges.
    grid_step : float
        Step of the common grid (m).
    abscissa : {"y", "s"}
        Compare as functions of the lateral position ``y`` over the contact surface (the paper's way,
        default), or of the new profile's arc length ``s`` over the whole profile, which suits side
        wear on a vertical or undercut gauge face, where depth is not a function of ``y``. Ranges and
        the grid are then in ``s``.

    Raises
    ------
    ValueError
        Bad section or tonnage, no wear in either curve, alignment impossible (see
        :func:`~turnout_wear.validation.align.align_profile`), or, for ``abscissa="y"``, predicted
        wear where depth is not a function of ``y`` (use ``abscissa="s"``).
    """
    if abscissa not in ("y", "s"):
        raise ValueError(f"abscissa must be 'y' or 's', got {abscissa!r}")
    res = load_section(results_path, section, tonnage_Mt)
    if abscissa == "y":
        idx = surface_indices(res.new)
        if idx.size < 2:
            raise ValueError(f"results: the new profile of {section!r} has no contact surface")
        off = np.ones(res.new.n_points, dtype=bool)
        off[idx] = False
        worn_off = off & np.isfinite(res.depth) & (res.depth > threshold)
        if np.any(worn_off):
            k = int(np.flatnonzero(worn_off)[0])
            raise ValueError(
                f"abscissa: predicted wear at y = {res.new.y[k] * 1e3:.2f} mm, z = {res.new.z[k] * 1e3:.2f} mm "
                "lies where depth is not a function of y (a vertical or hidden face); compare along the "
                "arc length instead (abscissa='s', CLI --along s)"
            )
    else:
        idx = np.arange(res.new.n_points)
    mw = measured_wear(measured, res.new, regions, reference_depth=reference_depth)
    y = np.asarray(res.new.y)[idx]
    s = np.asarray(res.new.s)[idx]
    x = y if abscissa == "y" else s
    dp = res.depth[idx]
    dm = mw.depth[idx]
    cmp = compare_depths(x, dp, x, dm, threshold=threshold, grid_step=grid_step)
    hist = res.depth_history[:, idx]
    max_hist = np.nanmax(np.where(np.isfinite(hist), hist, -np.inf), axis=1)
    order = np.argsort(res.tonnages_Mt)
    rates = (
        wear_rates(res.tonnages_Mt[order], max_hist[order]) if res.tonnages_Mt.size >= 2 else np.zeros(0)
    )
    return ValidationReport(
        section=section,
        route=res.route,
        model=res.model,
        tonnage_Mt=res.tonnage_Mt,
        mae=cmp.mae,
        rmse=cmp.rmse,
        r2=cmp.r2,
        depth_ratio=cmp.depth_ratio,
        max_depth_predicted=cmp.max_depth_predicted,
        max_depth_measured=cmp.max_depth_measured,
        range_predicted=cmp.range_predicted,
        range_measured=cmp.range_measured,
        threshold=threshold,
        abscissa=abscissa,
        grid=cmp.y,
        depth_predicted_grid=cmp.predicted,
        depth_measured_grid=cmp.measured,
        y=y,
        s=s,
        depth_predicted=dp,
        depth_measured=dm,
        new=res.new,
        measured_aligned=mw.aligned,
        predicted_worn=res.worn,
        alignment=mw.alignment,
        tonnages_Mt=res.tonnages_Mt[order],
        max_depth_history=max_hist[order],
        wear_rate_per_Mt=rates,
    )


def measured_wear_rates(
    new: Profile,
    measured: Sequence[Profile],
    tonnages_Mt: Sequence[float],
    *,
    regions: Sequence[Box] | None = None,
    reference_depth: float = REFERENCE_DEPTH,
) -> tuple[np.ndarray, np.ndarray]:
    """Measured maximum depth at several tonnages and its rate per interval (the paper's Table 6).

    Each measured profile is aligned to ``new`` on its own (:func:`measured_wear`); the maximum depth
    is taken over the contact surface (:func:`surface_indices`). The new profile counts as the
    measurement at 0 Mt when 0 is not among ``tonnages_Mt``.

    Parameters
    ----------
    new : Profile
        New rail profile of the section.
    measured : sequence of Profile
        Worn profiles, one per tonnage.
    tonnages_Mt : sequence of float
        Tonnage of each measurement (Mt), strictly increasing, all > 0 or the first = 0.

    Returns
    -------
    max_depth : ndarray
        Maximum depth (m) at ``[0] + tonnages_Mt`` (or at ``tonnages_Mt`` if it starts at 0).
    rates : ndarray
        Rate of the maximum depth per interval (m/Mt).
    """
    t = np.asarray(tonnages_Mt, dtype=float)
    if t.ndim != 1 or t.size != len(measured) or t.size == 0:
        raise ValueError("tonnages_Mt: one tonnage per measured profile is needed")
    idx = surface_indices(new)
    depths = []
    for prof in measured:
        d = measured_wear(prof, new, regions, reference_depth=reference_depth).depth[idx]
        if not np.any(np.isfinite(d)):
            raise ValueError("measured: a profile does not cover the contact surface of the new profile")
        depths.append(float(np.nanmax(d)))
    if t[0] != 0.0:
        t = np.concatenate([[0.0], t])
        depths = [0.0, *depths]
    d = np.asarray(depths)
    return d, wear_rates(t, d)


_ABSCISSA = {"y": "lateral position", "s": "arc length of the new profile"}


def _fmt_range(r) -> str:
    return "none" if r is None else f"{r[0] * 1e3:.2f} to {r[1] * 1e3:.2f}"


def report_markdown(reports: ValidationReport | Sequence[ValidationReport]) -> str:
    """A Markdown table like the paper's Tables 4 and 5: one row per model, then the measurement.

    Columns: maximum depth (mm), wear range (mm), ratio of maximum depths (%), MAE, RMSE (mm), R^2.
    Several reports (e.g. the traditional and the traction model) must share the measurement.
    """
    reps = [reports] if isinstance(reports, ValidationReport) else list(reports)
    if not reps:
        raise ValueError("reports: at least one report is needed")
    head = reps[0]
    lines = [
        f"Section {head.section}, {head.tonnage_Mt:g} Mt" + (f", route {head.route}" if head.route else ""),
        "",
        "| source | max depth (mm) | wear range (mm) | depth ratio (%) | MAE (mm) | RMSE (mm) | R^2 |",
        "|---|---|---|---|---|---|---|",
    ]
    for r in reps:
        lines.append(
            f"| {r.model or 'predicted'} | {r.max_depth_predicted * 1e3:.4f} | {_fmt_range(r.range_predicted)} "
            f"| {r.depth_ratio * 100:.2f} | {r.mae * 1e3:.3f} | {r.rmse * 1e3:.3f} | {r.r2:.2f} |"
        )
    lines.append(
        f"| measured | {head.max_depth_measured * 1e3:.4f} | {_fmt_range(head.range_measured)} | 100.00 | - | - | - |"
    )
    lines += [
        "",
        f"Wear range: first and last {_ABSCISSA[head.abscissa]} with depth > {head.threshold * 1e3:g} mm. "
        f"Errors on a common grid of the {_ABSCISSA[head.abscissa]} over the union of the wear ranges.",
    ]
    return "\n".join(lines) + "\n"
