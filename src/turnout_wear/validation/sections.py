"""What a run holds: its metadata and the labels of its results entries (``turnout-wear run-info``).

Every worn section of a run has one results entry per rail component (see
:mod:`turnout_wear.simulation.results`): ``"<section>"`` for the component the section is named after
(the machined switch or point rail where there is one) and ``"<section>/<component>"`` for the others,
e.g. ``straight_4821`` (the straight switch rail) and ``straight_4821/stock rail``. These labels are
what ``turnout-wear validate --section`` takes; :func:`read_run_info` lists them, the reported sections
(the scenario's ``turnout.report_sections``) first.

Results files of the validation contract that lack the per-entry variables ``x_m``, ``side``,
``component``, ``reported`` or ``max_depth_mm`` are read too (those columns are then empty).
"""

from __future__ import annotations

import difflib
import json
import shlex
from dataclasses import asdict, dataclass
from pathlib import Path

import numpy as np
import xarray as xr

#: Most labels an unknown-section message spells out in full; beyond it, the reported entries, the
#: nearest labels and the way to list them all.
MAX_LISTED = 40


@dataclass(frozen=True)
class SectionEntry:
    """One results entry (a rail component of a worn section).

    Attributes
    ----------
    label : str
        What ``validate --section`` takes.
    section : str
        The section's name (the label without ``/<component>``).
    x_m : float or None
        Position along the route from the switch tip (m).
    side : str
        ``"left"`` / ``"right"`` ("" if not recorded).
    component : str
        Rail component ("switch rail", "stock rail", ...; "" if not recorded).
    reported : bool
        Named in the scenario's report list.
    max_depth_mm : float or None
        Largest predicted depth at the last snapshot (mm).
    """

    label: str
    section: str
    x_m: float | None
    side: str
    component: str
    reported: bool
    max_depth_mm: float | None

    @property
    def section_arg(self) -> str:
        """``--section <label>`` as typed in a shell."""
        return f"--section {shell_quote(self.label)}"


@dataclass(frozen=True)
class RunInfo:
    """Metadata of a run and its results entries (reported first, then by position and side)."""

    results: Path
    run_dir: Path | None
    route: str
    model: str
    speed_kmh: float | None
    tonnage_Mt: float
    tonnage_target_Mt: float | None
    snapshots_Mt: tuple[float, ...]
    stopped_reason: str
    models: dict
    entries: tuple[SectionEntry, ...]

    @property
    def reported(self) -> tuple[SectionEntry, ...]:
        return tuple(e for e in self.entries if e.reported)

    @property
    def labels(self) -> list[str]:
        return [e.label for e in self.entries]

    def to_dict(self) -> dict:
        """JSON-ready (NaN depths as None)."""
        out = asdict(self)
        out["results"] = str(self.results)
        out["run_dir"] = None if self.run_dir is None else str(self.run_dir)
        out["snapshots_Mt"] = list(self.snapshots_Mt)
        out["entries"] = [dict(asdict(e), section_arg=e.section_arg) for e in self.entries]
        return out


def shell_quote(label: str) -> str:
    """``label`` quoted for a POSIX shell: as it is when safe, in double quotes when it only has
    spaces to protect (``"straight_4821/stock rail"``), else :func:`shlex.quote`."""
    quoted = shlex.quote(label)
    if quoted == label:
        return label
    if not any(c in label for c in '"$`\\!'):
        return f'"{label}"'
    return quoted


def results_path(run: str | Path) -> Path:
    """The ``results.nc`` of a run directory, or ``run`` itself if it is a file.

    Raises
    ------
    FileNotFoundError
        If there is no such file or directory, or the directory holds no ``results.nc`` (a run that is
        still going, failed, or was never made: its ``run.json`` status is named).
    """
    p = Path(run)
    if p.is_file():
        return p
    if p.is_dir():
        nc = p / "results.nc"
        if nc.is_file():
            return nc
        status = ""
        try:
            status = json.loads((p / "run.json").read_text()).get("status", "")
        except (OSError, ValueError, AttributeError):
            pass
        why = f" (run.json: status {status!r})" if status else " (not a turnout-wear run directory?)"
        raise FileNotFoundError(f"{p} holds no results.nc{why}")
    raise FileNotFoundError(f"no such run directory or results file: {p}")


def _str_values(ds, name: str, n: int) -> list[str]:
    if name not in ds.variables:
        return [""] * n
    return [str(v) for v in np.asarray(ds[name].values).reshape(-1)]


def _attr_float(ds, name: str) -> float | None:
    v = ds.attrs.get(name)
    try:
        return None if v is None else float(v)
    except (TypeError, ValueError):
        return None


def read_run_info(run: str | Path) -> RunInfo:
    """Read a run directory (or its ``results.nc``): metadata and every results entry.

    Raises
    ------
    FileNotFoundError
        See :func:`results_path`.
    ValueError
        If the file is not a turnout-wear results file.
    """
    path = results_path(run)
    try:
        ds = xr.open_dataset(path, engine="h5netcdf")
    except (OSError, ValueError) as exc:
        raise ValueError(f"results: {path} is not a turnout-wear results file ({exc})") from None
    with ds:
        if "section" not in ds.dims or "tonnage_Mt" not in ds.dims:
            raise ValueError(f"results: {path} is not a turnout-wear results file (no section/tonnage_Mt dims)")
        labels = [str(s) for s in ds["section"].values]
        n = len(labels)
        tonnages = np.asarray(ds["tonnage_Mt"].values, float)
        k = int(np.argmax(tonnages)) if tonnages.size else 0
        x = (np.asarray(ds["x_m"].values, float) if "x_m" in ds.variables else np.full(n, np.nan))
        side = _str_values(ds, "side", n)
        comp = _str_values(ds, "component", n)
        rep = (np.asarray(ds["reported"].values, bool) if "reported" in ds.variables else np.zeros(n, bool))
        if "max_depth_mm" in ds.variables:
            md = np.asarray(ds["max_depth_mm"].transpose("section", "tonnage_Mt").values, float)[:, k]
        elif "depth_mm" in ds.variables:
            d = np.asarray(ds["depth_mm"].transpose("section", "tonnage_Mt", ...).values, float)[:, k]
            md = np.array([np.nanmax(r) if np.any(np.isfinite(r)) else np.nan for r in d.reshape(n, -1)])
        else:
            md = np.full(n, np.nan)
        try:
            models = json.loads(ds.attrs.get("models", "{}"))
        except (TypeError, ValueError):
            models = {}
        info = dict(
            route=str(ds.attrs.get("route", "")),
            model=str(ds.attrs.get("model", "")),
            speed_kmh=_attr_float(ds, "speed_kmh"),
            tonnage_target_Mt=_attr_float(ds, "tonnage_target_Mt"),
            stopped_reason=str(ds.attrs.get("stopped_reason", "")),
            models=models if isinstance(models, dict) else {},
        )
    entries = [
        SectionEntry(
            label=lab,
            section=lab.split("/", 1)[0],
            x_m=float(x[i]) if np.isfinite(x[i]) else None,
            side=side[i],
            component=comp[i],
            reported=bool(rep[i]),
            max_depth_mm=float(md[i]) if np.isfinite(md[i]) else None,
        )
        for i, lab in enumerate(labels)
    ]
    # reported first (in file order, the section before its other components), then the file's order
    # (by position along the route, left side before right)
    entries.sort(key=lambda e: not e.reported)
    return RunInfo(
        results=path,
        run_dir=path.parent if path.name == "results.nc" else None,
        tonnage_Mt=float(tonnages[k]) if tonnages.size else 0.0,
        snapshots_Mt=tuple(float(t) for t in np.sort(tonnages)),
        entries=tuple(entries),
        **info,
    )


def unknown_section_message(section: str, labels: list[str], reported: list[str], where: str | Path) -> str:
    """The error for a ``--section`` that is not a results entry: the valid labels (all of them up to
    :data:`MAX_LISTED`, else the reported ones and the nearest), as ``--section`` arguments."""
    near = difflib.get_close_matches(section, labels, n=3, cutoff=0.6)
    # a section name given with a component the run does not have, or a component spelt differently
    base = section.split("/", 1)[0]
    near += [lab for lab in labels if lab.split("/", 1)[0] == base and lab not in near]
    parts = [f"section: {section!r} is not a results entry of {where}"]
    if near:
        parts.append("did you mean " + " or ".join(f"--section {shell_quote(v)}" for v in near[:4]) + "?")
    rep = ", ".join(shell_quote(v) for v in reported) or "none"
    if len(labels) <= MAX_LISTED:
        # reported first, then the rest in the file's order
        ordered = [v for v in labels if v in reported] + [v for v in labels if v not in reported]
        parts.append(f"available ({len(labels)} entries; reported: {rep}): "
                     + ", ".join(shell_quote(v) for v in ordered))
    else:
        parts.append(f"available: {len(labels)} entries, reported: {rep}; list them all with "
                     f"'turnout-wear validate --list {shell_quote(str(where))}' or 'turnout-wear run-info'")
    parts.append("(a section's other rail components are '<section>/<component>', e.g. "
                 "\"straight_4821/stock rail\")")
    return "; ".join(parts)


def section_table(info: RunInfo, *, reported_only: bool = False, mark=None) -> list[str]:
    """Text table of the entries: marker (``*`` reported), label, x, side, component, max depth at the
    last snapshot, and the ``--section`` argument. ``mark(text)`` may highlight reported rows."""
    rows = [e for e in info.entries if e.reported or not reported_only]
    head = ("", "label", "x (m)", "side", "component", "reported", f"max depth at {info.tonnage_Mt:g} Mt (mm)",
            "validate with")
    cells = [
        (
            "*" if e.reported else "",
            e.label,
            "" if e.x_m is None else f"{e.x_m:.3f}",
            e.side,
            e.component,
            "yes" if e.reported else "no",
            "" if e.max_depth_mm is None else f"{e.max_depth_mm:.4f}",
            e.section_arg,
        )
        for e in rows
    ]
    widths = [max(len(r[i]) for r in [head, *cells]) for i in range(len(head))]
    right = {2, 6}

    def fmt(r):
        return "  ".join((c.rjust(w) if i in right else c.ljust(w)) for i, (c, w) in enumerate(zip(r, widths))).rstrip()

    lines = [fmt(head)]
    for e, r in zip(rows, cells):
        line = fmt(r)
        lines.append(mark(line) if (mark is not None and e.reported) else line)
    return lines
