"""Results of a wear prediction: xarray Dataset -> NetCDF, ``summary.json``, CSV.

The NetCDF layout (read back by :mod:`turnout_wear.validation`):

* dims ``section`` (one entry per rail component of every worn section: ``"<section>"`` for the
  component the section is named after, ``"<section>/<component>"`` for the others), ``tonnage_Mt``
  (snapshot tonnages, starting at 0), ``point`` (profile points, NaN-padded), ``update``;
* ``y_mm, z_new_mm (section, point)``: the new profile; ``depth_mm (section, tonnage_Mt, point)``: wear
  depth along the inward normal at those points; ``y_worn_mm, z_worn_mm (section, tonnage_Mt, point)``;
* ``max_depth_mm (section, tonnage_Mt)``, ``x_m (section)``, ``side (section)``, ``reported (section)``;
* per update: ``update_tonnage_start_Mt``, ``update_tonnage_end_Mt``, ``update_passages``,
  ``update_max_depth_per_passage_mm``, ``update_max_section``, ``update_draw``;
* attributes: ``route``, ``model``, models used and their references, the scenario TOML.
"""

from __future__ import annotations

import datetime
import json
import re
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import xarray as xr

from turnout_wear import __version__
from turnout_wear.errors import ScenarioError
from turnout_wear.profiles import Profile
from turnout_wear.simulation.loop import LoopResult

#: Depth above which a point counts as worn, for wear ranges (m).
WEAR_THRESHOLD = 1e-5


def wear_range(y: np.ndarray, depth: np.ndarray, threshold: float = WEAR_THRESHOLD) -> list[float]:
    """First and last lateral position where ``depth > threshold`` (same unit as ``y``); NaNs if none."""
    mask = np.isfinite(depth) & (depth > threshold)
    if not mask.any():
        return [float("nan"), float("nan")]
    yy = y[mask]
    return [float(yy.min()), float(yy.max())]


def wear_rates(tonnage: list[float], max_depth: list[float]) -> list[float]:
    """Growth of the maximum depth per tonnage interval between snapshots (depth unit per Mt)."""
    t = np.asarray(tonnage, float)
    d = np.asarray(max_depth, float)
    return list(np.diff(d) / np.diff(t)) if t.size > 1 else []


@dataclass(frozen=True)
class Entry:
    """One results entry: a component of a worn section."""

    label: str
    section: str
    component: int


def file_safe_label(label: str) -> str:
    """``label`` with every run of characters other than letters, digits, ``_ . -`` replaced by ``_``
    (``"straight_4821/stock rail"`` -> ``"straight_4821_stock_rail"``): the entry's name in file names
    and the ``section_id`` variable of ``results.nc``."""
    return re.sub(r"[^A-Za-z0-9_.-]+", "_", str(label))


def resolve_entry(labels: list[str], ids: list[str], entry: str) -> str | None:
    """The readable results label for ``entry`` given either as that label or as its ``section_id``."""
    if entry in labels:
        return entry
    if entry in ids:
        return labels[ids.index(entry)]
    return None


def entries(result: LoopResult, primary: dict[str, int]) -> list[Entry]:
    """Results entries, the section's primary component first under the section's own name."""
    out = []
    for s in result.sections:
        p = primary.get(s.name, 0)
        for j, c in enumerate(s.components):
            label = s.name if j == p else f"{s.name}/{c.label or j}"
            out.append(Entry(label, s.name, j))
    return out


def to_dataset(result: LoopResult, primary: dict[str, int], reported: list[str], attrs: dict) -> xr.Dataset:
    """Assemble the results Dataset (see the module docstring)."""
    ents = entries(result, primary)
    by_name = {s.name: s for s in result.sections}
    npt = max(by_name[e.section].components[e.component].base.n_points for e in ents)
    nt = len(result.snapshot_tonnage)
    ne = len(ents)
    y = np.full((ne, npt), np.nan)
    z = np.full((ne, npt), np.nan)
    depth = np.full((ne, nt, npt), np.nan)
    yw = np.full((ne, nt, npt), np.nan)
    zw = np.full((ne, nt, npt), np.nan)
    for i, e in enumerate(ents):
        comp = by_name[e.section].components[e.component]
        n = comp.base.n_points
        y[i, :n], z[i, :n] = comp.base.y, comp.base.z
        normals = comp.base.normals()
        for k in range(nt):
            d = result.snapshot_depth[e.section][k][e.component]
            depth[i, k, :n] = d
            yw[i, k, :n] = comp.base.y - normals[:, 0] * d
            zw[i, k, :n] = comp.base.z - normals[:, 1] * d
    hist = result.history
    ds = xr.Dataset(
        {
            "y_mm": (("section", "point"), y * 1e3),
            "z_new_mm": (("section", "point"), z * 1e3),
            "depth_mm": (("section", "tonnage_Mt", "point"), depth * 1e3),
            "y_worn_mm": (("section", "tonnage_Mt", "point"), yw * 1e3),
            "z_worn_mm": (("section", "tonnage_Mt", "point"), zw * 1e3),
            "max_depth_mm": (("section", "tonnage_Mt"), np.nanmax(np.where(np.isnan(depth), -np.inf, depth), axis=2) * 1e3),
            "section_id": (("section",), np.array([file_safe_label(e.label) for e in ents])),
            "x_m": (("section",), np.array([by_name[e.section].x for e in ents])),
            "side": (("section",), np.array([by_name[e.section].side for e in ents])),
            "component": (("section",), np.array([by_name[e.section].components[e.component].label for e in ents])),
            "reported": (("section",), np.array([e.section in reported for e in ents])),
            "update_tonnage_start_Mt": (("update",), np.array([h.tonnage_start_Mt for h in hist])),
            "update_tonnage_end_Mt": (("update",), np.array([h.tonnage_end_Mt for h in hist])),
            "update_passages": (("update",), np.array([h.passages for h in hist])),
            "update_max_depth_per_passage_mm": (("update",), np.array([h.max_depth_per_passage_m * 1e3 for h in hist])),
            "update_max_section": (("update",), np.array([h.max_section for h in hist], dtype=str)),
            "update_draw": (("update",), np.array([h.draw for h in hist], dtype=np.int64)),
        },
        coords={
            "section": np.array([e.label for e in ents]),
            "tonnage_Mt": np.asarray(result.snapshot_tonnage, float),
            "update": np.arange(len(hist)),
        },
        attrs={k: (json.dumps(v) if isinstance(v, dict | list) else v) for k, v in attrs.items()},
    )
    return with_cf_attributes(ds)


#: CF metadata of every variable and coordinate: (long_name, units). Lateral positions are in the
#: route frame of the section (``turnout_wear.conventions``), depths along the new profile's inward
#: normal.
CF_ATTRS = {
    "y_mm": ("lateral position of the new profile point (route frame, toward the field side)", "mm"),
    "z_new_mm": ("height of the new profile point", "mm"),
    "depth_mm": ("wear depth along the inward normal of the new profile", "mm"),
    "y_worn_mm": ("lateral position of the worn profile point", "mm"),
    "z_worn_mm": ("height of the worn profile point", "mm"),
    "max_depth_mm": ("largest wear depth across the rail head", "mm"),
    "section_id": ("results entry as used in file names (the section label with every character other "
                   "than letters, digits, _ . - replaced by _)", "1"),
    "x_m": ("position of the section along the route from the switch tip", "m"),
    "side": ("rail side of the section (left or right in the direction of travel)", "1"),
    "component": ("rail component of the section (switch, stock, point, wing or plain rail)", "1"),
    "reported": ("section named in the scenario's report list", "1"),
    "update_tonnage_start_Mt": ("traffic at the start of the profile update interval", "Mt"),
    "update_tonnage_end_Mt": ("traffic at the end of the profile update interval", "Mt"),
    "update_passages": ("train passages in the profile update interval", "1"),
    "update_max_depth_per_passage_mm": ("largest wear depth of one passage on any section in the interval", "mm"),
    "update_max_section": ("section with the largest wear depth of one passage in the interval (it sets the "
                           "interval's traffic)", "1"),
    "update_draw": ("draw of the passage ensemble simulated in the update (its irregularity realisations' "
                    "seed index; with run.update_scheme = heun the predictor's, the corrector's is one more; "
                    "repeated by the sub-steps of one draw with run.update_control = substep; -1 if not "
                    "recorded)", "1"),
    "section": ("results entry: section name, or section/component for its other rail components", "1"),
    "tonnage_Mt": ("traffic at the snapshot (million tonnes)", "Mt"),
    "update": ("index of the profile update", "1"),
}


def with_cf_attributes(ds: xr.Dataset) -> xr.Dataset:
    """``ds`` with ``long_name`` and ``units`` on every variable and coordinate, and the global
    ``Conventions``, ``title``, ``source``, ``institution``, ``history`` attributes (CF 1.10)."""
    for name, (long_name, units) in CF_ATTRS.items():
        if name in ds.variables:
            ds[name].attrs.update({"long_name": long_name, "units": units})
    ds.attrs.update({
        "Conventions": "CF-1.10",
        "title": "turnout-wear: predicted rail wear of a railway turnout",
        "source": f"turnout-wear {__version__} (wear loop: vehicle-turnout dynamics, wheel-rail contact, wear model)",
        "institution": "turnout-wear developers",
        "history": f"{datetime.datetime.now(datetime.UTC).isoformat(timespec='seconds')} created by turnout-wear "
                   f"{__version__}",
    })
    return ds


def write_netcdf(ds: xr.Dataset, path: Path) -> None:
    """Write the Dataset with the h5netcdf engine, float variables gzip-compressed (level 4, shuffle),
    atomically via a temporary file."""
    tmp = Path(path).with_suffix(".tmp.nc")
    enc = {k: {"compression": "gzip", "compression_opts": 4, "shuffle": True}
           for k, v in ds.data_vars.items() if v.dtype.kind == "f" and v.ndim >= 1}
    try:
        ds.to_netcdf(tmp, engine="h5netcdf", encoding=enc)
        tmp.replace(path)
    except BaseException:
        # a disk that fills up (or a directory made read-only) mid-write must not leave a half-written
        # file behind that looks like results
        try:
            tmp.unlink(missing_ok=True)
        except OSError:
            pass
        raise


def section_entries(ds: xr.Dataset, name: str) -> list[str]:
    """Results entries (components) of a section: ``name`` itself and ``name/<component>``."""
    return [str(s) for s in ds["section"].values if str(s) == name or str(s).startswith(name + "/")]


def _range_or_none(y_mm, depth_mm) -> list[float] | None:
    """The wear range (mm) above :data:`WEAR_THRESHOLD`, or None (JSON null) where nothing is worn."""
    rng = wear_range(y_mm, depth_mm, WEAR_THRESHOLD * 1e3)
    if rng is None or not all(np.isfinite(rng)):
        return None
    return [float(v) for v in rng]


def section_summary(ds: xr.Dataset, name: str) -> dict:
    """Summary numbers of one section, over all its rail components (the ``summary.json`` contract).

    The maximum depth is the largest over the components (a combined switch section wears on the
    switch rail, the stock rail or both); the wear range spans the worn points of all components in
    the side's lateral coordinate.
    """
    labels = section_entries(ds, name)
    t = ds["tonnage_Mt"].values
    md = np.zeros(t.size)
    ys, ds_last, per_comp, range_comp = [], [], {}, {}
    for lab in labels:
        sel = ds.sel(section=lab)
        m = sel["max_depth_mm"].values
        md = np.maximum(md, np.where(np.isfinite(m), m, 0.0))
        ys.append(sel["y_mm"].values)
        ds_last.append(sel["depth_mm"].isel(tonnage_Mt=-1).values)
        comp = str(sel["component"].values)
        per_comp[comp] = float(m[-1]) if np.isfinite(m[-1]) else 0.0
        range_comp[comp] = _range_or_none(ys[-1], ds_last[-1])
    rng = _range_or_none(np.concatenate(ys), np.concatenate(ds_last))
    first = ds.sel(section=labels[0])
    worn = max(per_comp, key=per_comp.get)
    named = ds.sel(section=name)["max_depth_mm"].values if name in labels else np.zeros(t.size)
    return {
        "max_depth_mm": float(md[-1]),
        # the rail component that holds the maximum, e.g. "straight_4821/straight switch rail"
        "max_depth_rail": f"{name}/{worn}",
        "wear_range_mm": rng,
        "wear_range_by_component_mm": range_comp,
        "wear_rate_mm_per_Mt": [float(r) for r in wear_rates(list(t), list(md))],
        "snapshot_tonnage_Mt": [float(v) for v in t],
        "max_depth_at_snapshots_mm": [float(v) for v in md],
        "max_depth_by_component_mm": per_comp,
        # the rail the section is named after (e.g. the switch rail of "straight_4821"), where a
        # measurement of that section was taken
        "max_depth_named_rail_mm": float(named[-1]) if np.isfinite(named[-1]) else 0.0,
        "named_rail": str(first["component"].values),
        "max_depth_named_rail_at_snapshots_mm": [float(v) if np.isfinite(v) else 0.0 for v in named],
        "wear_rate_named_rail_mm_per_Mt": [float(r) for r in wear_rates(list(t), [float(v) if np.isfinite(v) else 0.0
                                                                                  for v in named])],
        "x_m": float(first["x_m"].values),
        "side": str(first["side"].values),
        "n_updates": int(ds.sizes["update"]),
    }


def _json_safe(value, where: str = "", replaced: dict | None = None):
    """``value`` with every non-finite float replaced by None, so the file is valid JSON (RFC 8259).

    ``replaced`` (if given) collects the dotted path of every replaced value -> what it was
    (``"sections.straight_4821.wear_rate_mm_per_Mt[2]" -> "nan"``).
    """
    if isinstance(value, dict):
        return {k: _json_safe(v, f"{where}.{k}" if where else str(k), replaced) for k, v in value.items()}
    if isinstance(value, (list, tuple)):
        return [_json_safe(v, f"{where}[{i}]", replaced) for i, v in enumerate(value)]
    if isinstance(value, float | np.floating) and not np.isfinite(value):
        if replaced is not None:
            replaced[where] = repr(float(value))
        return None
    if isinstance(value, np.floating):
        return float(value)
    if isinstance(value, np.integer):
        return int(value)
    if isinstance(value, np.bool_):
        return bool(value)
    return value


#: Why a number of ``summary.json`` can be null (JSON has no NaN or infinity).
NULL_REASON = ("null: the value is not a finite number (NaN or infinite), which JSON cannot hold; it "
               "arises where a quantity is undefined, e.g. a wear rate over a zero-tonnage interval or a "
               "depth of a section that has no points")


def write_summary(ds: xr.Dataset, path: Path, extra: dict) -> dict:
    """Write ``summary.json``: per reported section and the run's metadata.

    Every non-finite number is written as null (the file stays valid JSON), and the key ``null_values``
    lists where that happened and what the value was, with ``null_reason`` saying why.
    """
    reported = [str(s) for s, r in zip(ds["section"].values, ds["reported"].values, strict=True)
                if r and "/" not in str(s)]
    summary = {"sections": {lab: section_summary(ds, lab) for lab in reported}}
    summary.update(extra)
    replaced: dict[str, str] = {}
    summary = _json_safe(summary, "", replaced)
    if replaced:
        summary["null_values"] = replaced
        summary["null_reason"] = NULL_REASON
    Path(path).write_text(json.dumps(summary, indent=2, allow_nan=False))
    return summary


def write_sections_csv(ds: xr.Dataset, directory: Path) -> list[Path]:
    """One CSV per reported entry: y, z of the new profile and the depth at every snapshot (mm)."""
    out = []
    for lab, rep in zip(ds["section"].values, ds["reported"].values, strict=True):
        if not rep:
            continue
        sel = ds.sel(section=lab)
        ok = np.isfinite(sel["y_mm"].values)
        cols = [sel["y_mm"].values[ok], sel["z_new_mm"].values[ok]]
        header = ["y_mm", "z_new_mm"]
        for k, t in enumerate(ds["tonnage_Mt"].values):
            cols.append(sel["depth_mm"].values[k][ok])
            header.append(f"depth_mm_at_{t:g}Mt")
        p = Path(directory) / f"section_{file_safe_label(lab)}.csv"
        np.savetxt(p, np.column_stack(cols), delimiter=",", header=",".join(header), comments="", fmt="%.6f")
        out.append(p)
    return out


def worn_profile(results_nc: Path, entry: str, tonnage_Mt: float | None = None):
    """The worn profile of results entry ``entry`` at snapshot ``tonnage_Mt`` (default: the last):
    ``(Profile, tonnage)``, in the section's route frame (m).

    Raises
    ------
    ScenarioError
        If the entry or the snapshot does not exist (naming the valid ones).
    """
    with xr.open_dataset(results_nc, engine="h5netcdf") as ds:
        labels = [str(s) for s in ds["section"].values]
        ids = [str(s) for s in ds["section_id"].values] if "section_id" in ds.variables else []
        found = resolve_entry(labels, ids, entry)
        if found is None:
            raise ScenarioError("--section", f"no entry {entry!r} in {results_nc} (entries: {', '.join(labels[:12])}"
                                f"{', ...' if len(labels) > 12 else ''})")
        t = ds["tonnage_Mt"].values
        k = len(t) - 1 if tonnage_Mt is None else int(np.argmin(np.abs(t - tonnage_Mt)))
        if tonnage_Mt is not None and abs(t[k] - tonnage_Mt) > 1e-6:
            raise ScenarioError("--tonnage-Mt", f"no snapshot at {tonnage_Mt:g} Mt (snapshots: "
                                f"{', '.join(f'{v:g}' for v in t)})")
        entry = found
        sel = ds.sel(section=entry)
        ok = np.isfinite(sel["y_worn_mm"].values[k])
        y = sel["y_worn_mm"].values[k][ok] * 1e-3
        z = sel["z_worn_mm"].values[k][ok] * 1e-3
        comp = str(sel["component"].values)
    name = f"{entry} worn {t[k]:g} Mt".replace("/", " ")
    return Profile(y, z, "rail", name, source=f"{results_nc} ({comp}, {t[k]:g} Mt)"), float(t[k])
