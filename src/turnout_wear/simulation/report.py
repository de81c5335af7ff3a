"""Figures and the HTML report of a run directory.

Figures (PNG, millimetre axes) per reported section: worn against new profile, wear depth distribution
at every snapshot, maximum depth against tonnage, wear rate per interval; and wear maps along the
turnout (final depth over position and lateral position, per rail side and component,
:mod:`turnout_wear.plotting.report_maps`). ``report.html`` is rendered from the jinja2 template
``templates/report.html.j2``: headline numbers, warnings, the comparison with the paper (where the run
reports the paper's section), the sections, the wear maps, the scenario, the models and their
references, and links to the run's data files. Figures are files in ``figures/`` linked relatively, so
the report is viewed inside its run directory.
"""

from __future__ import annotations

import math
import re
import tomllib
from pathlib import Path
from urllib.parse import quote

import jinja2
import numpy as np
import xarray as xr

from turnout_wear.plotting import subplots
from turnout_wear.plotting.report_maps import plot_wear_maps
from turnout_wear.simulation.results import WEAR_THRESHOLD, section_entries
from turnout_wear.simulation.scenario import default_scenario

#: Source of :data:`turnout_wear.simulation.study.PAPER_VALUES`, the paper's maximum depths at 30 Mt
#: (field measurement with MiniProf, traction and traditional model) that the report compares with.
PAPER_CITATION = (
    "The reference study this program reimplements (rail wear in a high-speed No. 18 turnout under "
    "traction and running resistance, CRH380A, 30 Mt between grindings), section 'Validation of turnout "
    "simulation program based on field measurements', Fig. 12 and Tables 4-5; see CITATION.cff"
)

#: The paper's running conditions that are not scenario keys of the default scenario.
PAPER_TONNAGE_MT = 30.0
PAPER_SPEED_KMH = {"straight": 350.0, "diverging": 80.0}

#: Scenario keys that set numerics, bookkeeping or the case, not the physical conditions; a run that
#: differs from the paper's (default) scenario only in them still runs under the paper's conditions.
CONDITION_EXEMPT_KEYS = {
    "run.tonnage_Mt", "run.update_step_mm", "run.rate_window", "run.update_scheme", "run.max_overshoot", "run.update_control", "run.min_interval_Mt", "run.max_interval_Mt",
    "run.snapshot_every_Mt", "run.max_updates", "turnout.route", "turnout.report_sections",
    "turnout.section_spacing_mm", "vehicle.model", "vehicle.speed_kmh", "dynamics.seed",
    "dynamics.realisations", "dynamics.time_step_s",
}

#: What the data files of a run directory hold (by name; ``section_*.csv`` by pattern).
FILE_DESCRIPTIONS = {
    "scenario.toml": "the scenario of the run (rerun it with turnout-wear run)",
    "results.nc": "all results: profiles, wear depths at every snapshot, profile updates (NetCDF, CF-1.10)",
    "summary.json": "the summary numbers per reported section and the run's metadata (JSON)",
    "run.json": "run status",
}


def magnification(max_depth_mm: float) -> float:
    """Factor on the wear depth that makes ``max_depth_mm`` about 3 mm on a profile plot (1, 2, 5 x 10^k)."""
    if not (np.isfinite(max_depth_mm) and max_depth_mm > 0):
        return 1.0
    raw = 3.0 / max_depth_mm
    k = np.floor(np.log10(raw))
    return float(max(v * 10**k for v in (1.0, 2.0, 5.0, 10.0) if v * 10**k <= raw))


def section_magnification(ds: xr.Dataset, entries: list[str]) -> float:
    """The wear magnification of the profile figure of a section (its components ``entries``)."""
    md = [np.nanmax(np.where(np.isfinite(v), v, 0.0)) for v in
          (ds.sel(section=e)["max_depth_mm"].values for e in entries)]
    return magnification(float(max(md))) if md else 1.0


def _legend(ax) -> None:
    if ax.get_legend_handles_labels()[0]:
        ax.legend(fontsize=8)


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
    mag = section_magnification(ds, entries)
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
    _legend(ax)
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
    _legend(ax)
    ax.grid(alpha=0.3)
    paths.append(_save(fig, directory / f"{safe}_depth.png"))

    fig, ax = subplots(figsize=(6, 4))
    for (name, sel, _), col in zip(comps, colours):
        ax.plot(t, sel["max_depth_mm"].values, "o-", color=col, label=name)
    ax.set_xlabel("tonnage (Mt)")
    ax.set_ylabel("maximum wear depth (mm)")
    ax.set_title(f"{label}: depth against tonnage", fontsize=10)
    _legend(ax)
    ax.grid(alpha=0.3)
    paths.append(_save(fig, directory / f"{safe}_depth_vs_tonnage.png"))

    fig, ax = subplots(figsize=(6, 4))
    if len(t) > 1:
        width = 0.8 / max(len(comps), 1)
        for c, ((name, sel, _), col) in enumerate(zip(comps, colours)):
            md = np.nan_to_num(sel["max_depth_mm"].values)
            with np.errstate(invalid="ignore", divide="ignore"):
                rates = np.diff(md) / np.diff(t)
            ax.bar(np.arange(len(rates)) + c * width, np.nan_to_num(rates) * 1e3, width, color=col, label=name)
        ax.set_xticks(np.arange(len(t) - 1) + 0.4 - 0.5 * width, [f"{a:g}-{b:g}" for a, b in zip(t[:-1], t[1:])])
    ax.set_xlabel("tonnage interval (Mt)")
    ax.set_ylabel("wear rate (µm/Mt)")
    ax.set_title(f"{label}: wear rate per interval", fontsize=10)
    _legend(ax)
    ax.grid(alpha=0.3, axis="y")
    paths.append(_save(fig, directory / f"{safe}_wear_rate.png"))
    return paths


def _save(fig, path: Path) -> Path:
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    return path


# --- formatting -------------------------------------------------------------------------------------


def _finite(v) -> bool:
    return isinstance(v, int | float | np.floating | np.integer) and not isinstance(v, bool) and math.isfinite(v)


def fmt(v, spec: str = ".3f", unit: str = "") -> str:
    """``v`` formatted with ``spec`` and the unit; an en dash for a missing or non-finite value."""
    if not _finite(v):
        return "–"
    return f"{v:{spec}}" + (f" {unit}" if unit else "")


def fmt_band(rng, unit: str = "mm") -> str:
    """A wear band ``[first, last]`` as "a to b mm", or a sentence when nothing is worn."""
    if not rng or not all(_finite(v) for v in rng):
        return "none (no point worn)"
    return f"{rng[0]:.2f} to {rng[1]:.2f} {unit}"


def fmt_minutes(seconds) -> str:
    """A run time in minutes (two decimals below 10 min), with the seconds below one minute."""
    if not _finite(seconds):
        return "–"
    m = seconds / 60.0
    if m < 1:
        return f"{m:.2f} min ({seconds:.1f} s)"
    return f"{m:.2f} min" if m < 10 else f"{m:.1f} min"


def fmt_seconds(seconds) -> str:
    """A duration in seconds below two minutes, else in minutes."""
    if not _finite(seconds):
        return "–"
    return f"{seconds:.1f} s" if seconds < 120 else f"{seconds / 60:.1f} min"


def fmt_value(v, quote: bool = False) -> str:
    """A scenario value as written in TOML; a string bare unless ``quote`` (inside a list or table)."""
    if isinstance(v, bool):
        return "true" if v else "false"
    if isinstance(v, str):
        return f'"{v}"' if quote else v
    if isinstance(v, list):
        return "[" + ", ".join(fmt_value(x, True) for x in v) + "]"
    if isinstance(v, dict):
        return "{" + ", ".join(f"{k} = {fmt_value(x, True)}" for k, x in v.items()) + "}"
    return str(v)


# --- content ----------------------------------------------------------------------------------------


def read_scenario(run_dir: Path, ds: xr.Dataset) -> dict | None:
    """The run's scenario as a dict (``ds.attrs["scenario_toml"]``, else ``run_dir/scenario.toml``);
    None if neither is there or parses."""
    text = ds.attrs.get("scenario_toml")
    if not text and (Path(run_dir) / "scenario.toml").is_file():
        text = (Path(run_dir) / "scenario.toml").read_text(encoding="utf-8")
    if not text:
        return None
    try:
        return tomllib.loads(text)
    except tomllib.TOMLDecodeError:
        return None


def _default_values() -> dict:
    return default_scenario().to_dict()


def scenario_rows(scenario: dict | None, defaults: dict) -> list[dict]:
    """Rows (section, key, value, default where the value differs) of the scenario table."""
    rows = []
    for section, keys in (scenario or {}).items():
        if not isinstance(keys, dict):
            rows.append({"section": "", "key": section, "value": fmt_value(keys), "default": ""})
            continue
        for key, value in keys.items():
            d = defaults.get(section, {}).get(key, value)
            rows.append({"section": section, "key": key, "value": fmt_value(value),
                         "default": "" if d == value else fmt_value(d)})
    return rows


def paper_comparison(summary: dict, scenario: dict | None, defaults: dict) -> dict | None:
    """The comparison with the paper when the run reports the paper's section of its route on the
    paper's turnout (CN18); None otherwise. Lists the run's departures from the paper's conditions."""
    # Imported here: an import cycle, study -> api -> report (study runs scenarios with
    # api.run_scenario, which writes this report).
    from turnout_wear.simulation.study import PAPER_VALUES

    route = summary.get("route")
    if route not in PAPER_VALUES or scenario is None:
        return None
    if scenario.get("turnout", {}).get("name", "CN18") != "CN18":
        return None
    paper = PAPER_VALUES[route]
    sec = summary.get("sections", {}).get(paper["section"])
    if sec is None:
        return None
    model = summary.get("model", "")
    # the paper measured the rail the section is named after (its switch rail)
    named = sec.get("named_rail")
    ours = sec.get("max_depth_named_rail_mm", sec.get("max_depth_mm"))
    band = (sec.get("wear_range_by_component_mm") or {}).get(named) if named else sec.get("wear_range_mm")
    differences = []
    reached = summary.get("tonnage_Mt")
    if not (_finite(reached) and abs(reached - PAPER_TONNAGE_MT) < 1e-6):
        differences.append(f"tonnage {fmt(reached, 'g')} Mt (paper: {PAPER_TONNAGE_MT:g} Mt)")
    speed = summary.get("speed_kmh")
    if not (_finite(speed) and abs(speed - PAPER_SPEED_KMH[route]) < 1e-6):
        differences.append(f"speed {fmt(speed, 'g')} km/h (paper: {PAPER_SPEED_KMH[route]:g} km/h)")
    for section, keys in scenario.items():
        for key, value in (keys.items() if isinstance(keys, dict) else ()):
            dotted = f"{section}.{key}"
            d = defaults.get(section, {}).get(key, value)
            if dotted not in CONDITION_EXEMPT_KEYS and d != value:
                differences.append(f"{dotted} = {fmt_value(value)} (paper: {fmt_value(d)})")
    rows = [{"source": f"this run ({model} model, at {fmt(reached, 'g')} Mt)", "depth": fmt(ours),
             "ratio": fmt(ours / paper["measured_mm"] * 100, ".1f", "%") if _finite(ours) else "–",
             "width": _band_width(band)}]
    for m in ("traction", "traditional"):
        rows.append({"source": f"paper, {m} model" + (" (same model as this run)" if m == model else ""),
                     "depth": fmt(paper[f"{m}_mm"]), "ratio": fmt(paper[f"{m}_mm"] / paper["measured_mm"] * 100,
                                                               ".1f", "%"),
                     "width": _band_width(paper.get(f"range_{m}_mm"))})
    rows.append({"source": "field measurement (MiniProf)", "depth": fmt(paper["measured_mm"]), "ratio": "100.0 %",
                 "width": _band_width(paper.get("range_measured_mm"))})
    rail = f"{paper['section']}/{named}" if named else sec.get("max_depth_rail", paper["section"])
    return {"section": paper["section"], "rail": rail, "route": route,
            "rows": rows, "differences": differences, "citation": PAPER_CITATION,
            "tonnage": f"{PAPER_TONNAGE_MT:g} Mt"}


def _band_width(rng) -> str:
    if not rng or not all(_finite(v) for v in rng):
        return "–"
    return f"{rng[1] - rng[0]:.2f}"


def run_warnings(summary: dict, ds: xr.Dataset) -> list[str]:
    """What the reader must know before trusting the numbers: an early stop, model coefficients that are
    derived or placeholders rather than published, values that are not finite numbers."""
    out = []
    reason = summary.get("stopped_reason") or ds.attrs.get("stopped_reason") or "tonnage reached"
    if reason != "tonnage reached":
        target = ds.attrs.get("tonnage_target_Mt")
        out.append(f"The run stopped early ({reason}) at {fmt(summary.get('tonnage_Mt'), 'g')} Mt"
                   + (f" of the {fmt(target, 'g')} Mt asked" if _finite(target) else "")
                   + ": the results are those of the traffic reached.")
    for family, refs in (summary.get("references") or {}).items():
        for r in refs if isinstance(refs, list) else [refs]:
            s = str(r)
            if s.startswith("DERIVED") or "placeholder" in s.lower() or "provisional" in s.lower():
                out.append(f"{family} model: coefficient not taken from a publication — {s}")
    nulls = summary.get("null_values") or {}
    if nulls:
        out.append(f"{len(nulls)} value(s) of summary.json are not finite numbers and are written as null: "
                   + ", ".join(f"{k} ({v})" for k, v in list(nulls.items())[:8]) + (", ..." if len(nulls) > 8 else ""))
    return out


def data_files(run_dir: Path) -> list[dict]:
    """The data files of the run directory (not the report itself), with a relative link and a description."""
    out = []
    for p in sorted(Path(run_dir).iterdir()):
        if not p.is_file() or p.name == "report.html" or p.name.startswith("."):
            continue
        desc = FILE_DESCRIPTIONS.get(p.name)
        if desc is None and p.name.startswith("section_") and p.suffix == ".csv":
            desc = f"new profile (y, z) and wear depth at every snapshot of {p.stem[len('section_'):]} (mm, CSV)"
        out.append({"href": _href(p.name), "name": p.name, "size": _size(p.stat().st_size), "desc": desc or ""})
    ck = Path(run_dir) / "checkpoint" / "state.json"
    if ck.is_file():
        out.append({"href": "checkpoint/state.json", "name": "checkpoint/state.json", "size": _size(ck.stat().st_size),
                    "desc": "checkpoint of the wear loop (for turnout-wear run --resume)"})
    return out


def _href(relative: str) -> str:
    return quote(relative)


def _size(n: int) -> str:
    for unit in ("B", "kB", "MB", "GB"):
        if n < 1000 or unit == "GB":
            return f"{n:.0f} {unit}" if unit == "B" else f"{n:.1f} {unit}"
        n /= 1000.0
    return f"{n} B"


def _img(path: Path, run_dir: Path, alt: str, caption: str = "") -> dict:
    return {"src": _href(path.relative_to(run_dir).as_posix()), "alt": alt, "caption": caption}


def _section_block(ds: xr.Dataset, label: str, s: dict, run_dir: Path, fig_dir: Path) -> dict:
    entries = section_entries(ds, label)
    paths = plot_section(ds, entries, label, fig_dir)
    mag = section_magnification(ds, entries)
    t = s.get("snapshot_tonnage_Mt") or []
    md = s.get("max_depth_at_snapshots_mm") or []
    rates = s.get("wear_rate_mm_per_Mt") or []
    rate_rows = [{"interval": f"{a:g}–{b:g}", "depth": fmt(md[k + 1] if k + 1 < len(md) else None),
                  "increment": fmt(md[k + 1] - md[k] if k + 1 < len(md) and _finite(md[k + 1]) and _finite(md[k])
                                   else None),
                  "rate": fmt(rates[k] if k < len(rates) else None, ".4f"),
                  "rate_um": fmt(rates[k] * 1e3 if k < len(rates) and _finite(rates[k]) else None, ".2f")}
                 for k, (a, b) in enumerate(zip(t[:-1], t[1:]))]
    by_comp = s.get("max_depth_by_component_mm") or {}
    bands = s.get("wear_range_by_component_mm") or {}
    components = [{"name": c, "depth": fmt(v, ".3f", "mm"), "band": fmt_band(bands.get(c))} for c, v in by_comp.items()]
    steps = sorted({round(b - a, 9) for a, b in zip(t[:-1], t[1:])})
    last = t[-1] if t else float("nan")
    figures = [
        _img(paths[0], run_dir, f"{label}: new and worn profile at {fmt(last, 'g')} Mt, wear magnified {mag:g} times",
             f"New profile (grey) and worn profile at {fmt(last, 'g')} Mt; the wear depth is exaggerated "
             f"{mag:g} times (drawn along the inward normal) to make it visible."),
        _img(paths[1], run_dir, f"{label}: wear depth across the rail head at every snapshot",
             "Wear depth across the rail head at every snapshot (darker: later)."),
        _img(paths[2], run_dir, f"{label}: maximum wear depth against tonnage", "Maximum wear depth against tonnage."),
        _img(paths[3], run_dir, f"{label}: wear rate per snapshot interval", "Wear rate per snapshot interval."),
    ]
    return {"label": label, "anchor": "section-" + re.sub(r"[^A-Za-z0-9_-]+", "-", label),
            "x_m": fmt(s.get("x_m"), ".3f", "m"), "side": s.get("side", ""), "rail": s.get("max_depth_rail", label),
            "max_depth": fmt(s.get("max_depth_mm"), ".3f", "mm"), "band": fmt_band(s.get("wear_range_mm")),
            "components": components, "rate_rows": rate_rows, "magnification": f"{mag:g}",
            "interval": " / ".join(f"{v:g}" for v in steps) + " Mt" if steps else "", "figures": figures}


def report_context(run_dir: Path, ds: xr.Dataset, summary: dict) -> dict:
    """Everything the template shows (formatted strings); writes the figures into ``run_dir/figures``."""
    run_dir = Path(run_dir)
    fig_dir = run_dir / "figures"
    fig_dir.mkdir(exist_ok=True)
    sections = summary.get("sections") or {}
    blocks = [_section_block(ds, label, s, run_dir, fig_dir) for label, s in sections.items()]

    maps = plot_wear_maps(ds, fig_dir, {k: v["x_m"] for k, v in sections.items() if _finite(v.get("x_m"))})
    map_blocks = [_img(m.path, run_dir, f"wear map of the {m.component} on the {m.side} side: final wear depth "
                       f"over position along the turnout and lateral position on the head",
                       f"{m.side.capitalize()} side, {m.component}: {m.n_sections} section(s) from x = "
                       f"{m.x_min_m:.2f} to {m.x_max_m:.2f} m, largest depth {m.max_depth_mm:.3f} mm at "
                       f"{m.tonnage_Mt:g} Mt.") for m in maps]

    scenario = read_scenario(run_dir, ds)
    defaults = _default_values()
    target = ds.attrs.get("tonnage_target_Mt")
    if not _finite(target) and scenario:
        target = scenario.get("run", {}).get("tonnage_Mt")
    # the headline: the deepest reported section
    head = None
    if sections:
        label, s = max(sections.items(), key=lambda kv: kv[1].get("max_depth_mm") if _finite(kv[1].get("max_depth_mm"))
                       else -1.0)
        head = {"label": label, "max_depth": fmt(s.get("max_depth_mm"), ".3f", "mm"),
                "rail": s.get("max_depth_rail", label), "band": fmt_band(s.get("wear_range_mm")),
                "x_m": fmt(s.get("x_m"), ".3f", "m"), "side": s.get("side", "")}
    models = summary.get("models") or {}
    refs = summary.get("references") or {}
    model_rows = [{"role": k, "name": fmt_value(v), "refs": refs.get(k, []) if isinstance(refs.get(k), list)
                   else [refs[k]] if k in refs else []} for k, v in models.items()]
    # reference families without a model row of the same name (e.g. contact families)
    model_rows += [{"role": k, "name": "", "refs": v if isinstance(v, list) else [v]} for k, v in refs.items()
                   if k not in models]
    stage = summary.get("stage_time_s") or {}
    return {
        "title": f"turnout-wear report: {summary.get('route', '')} route, {summary.get('model', '')} model",
        "head": head,
        "route": summary.get("route", ""), "model": summary.get("model", ""),
        "passage": fmt_value(models.get("passage", "")),
        "speed": fmt(summary.get("speed_kmh"), "g", "km/h"),
        "tonnage": fmt(summary.get("tonnage_Mt"), "g", "Mt"), "target": fmt(target, "g", "Mt"),
        "n_updates": summary.get("n_updates", ds.sizes.get("update", 0)),
        "run_time": fmt_minutes(summary.get("run_time_s")),
        "stopped_reason": summary.get("stopped_reason") or ds.attrs.get("stopped_reason", ""),
        "stage_times": [{"stage": k, "time": fmt_seconds(v)} for k, v in stage.items()],
        "threshold_mm": f"{WEAR_THRESHOLD * 1e3:g}",
        "warnings": run_warnings(summary, ds),
        "comparison": paper_comparison(summary, scenario, defaults),
        "sections": blocks,
        "maps": map_blocks,
        "scenario_rows": scenario_rows(scenario, defaults),
        "models": model_rows,
        "notes": summary.get("notes") or [],
        "files": data_files(run_dir),
        "version": ds.attrs.get("turnout_wear_version", ""),
        "history": ds.attrs.get("history", ""),
    }


def render_report(context: dict) -> str:
    """The HTML of the report from the package's jinja2 template (autoescaped)."""
    env = jinja2.Environment(loader=jinja2.PackageLoader("turnout_wear.simulation", "templates"),
                             autoescape=True, undefined=jinja2.StrictUndefined, trim_blocks=True,
                             lstrip_blocks=True)
    return env.get_template("report.html.j2").render(**context)


def write_report(run_dir: Path, ds: xr.Dataset, summary: dict) -> Path:
    """Write the figures into ``run_dir/figures`` and ``run_dir/report.html`` (figures linked relatively)."""
    run_dir = Path(run_dir)
    page = render_report(report_context(run_dir, ds, summary))
    out = run_dir / "report.html"
    tmp = out.with_suffix(".html.tmp")
    tmp.write_text(page, encoding="utf-8")
    tmp.replace(out)
    return out
