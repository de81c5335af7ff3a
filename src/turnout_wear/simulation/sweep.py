"""Scenario sweeps: many wear predictions over a grid or a list of cases, run on Dask distributed.

A **sweep file** (TOML) holds a base scenario and what to vary::

    [sweep]
    name = "speed and friction"          # optional
    base = "my_scenario.toml"            # optional scenario file, relative to the sweep file

    [base.run]                           # optional inline scenario tables, applied on top of `base`
    tonnage_Mt = 10.0

    [grid]                               # a full grid: every combination of the values
    "vehicle.speed_kmh" = [300.0, 350.0]
    "contact.friction" = [0.3, 0.4]

or, instead of ``[grid]``, an explicit list of cases::

    [[cases]]
    id = "slow-traditional"              # optional; made from the values when absent
    "vehicle.speed_kmh" = 250.0
    "vehicle.model" = "traditional"

Any scenario key (:data:`turnout_wear.simulation.scenario.SCHEMA`) may be varied, as a quoted dotted
name or as a TOML dotted key (``vehicle.speed_kmh = [...]``). Every case's scenario is built and
validated by :func:`load_sweep` before anything runs; a bad key or value raises
:class:`~turnout_wear.errors.ScenarioError` naming the key.

:func:`run_sweep` runs every case with :func:`turnout_wear.simulation.api.run_scenario` on a Dask
distributed cluster (a local one by default), each case into ``OUT/cases/<case-id>/`` (the layout of
``turnout-wear run``). Finished cases are skipped when the sweep is run again, interrupted ones resume
from their checkpoint, a failing case leaves ``error.txt`` and does not stop the others. The combined
results are an xarray Dataset over the sweep axes (``sweep.nc``, ``sweep.csv``); the figures of each
output against each key come from :func:`turnout_wear.plotting.sweep.plot_sweep` (the CLI draws them).
"""

from __future__ import annotations

import copy
import csv
import difflib
import hashlib
import importlib
import json
import logging
import math
import os
import re
import threading
import tomllib
import traceback
from collections.abc import Callable
from contextlib import ExitStack
from dataclasses import dataclass, field
from itertools import product
from pathlib import Path
from typing import Any

import numpy as np
import xarray as xr
from distributed import Client, LocalCluster, as_completed
from distributed.diagnostics.plugin import WorkerPlugin

from turnout_wear import __version__
from turnout_wear.errors import RunExistsError, ScenarioError
from turnout_wear.simulation.api import CHECKPOINT, run_scenario
from turnout_wear.simulation.loop import has_checkpoint
from turnout_wear.simulation.scenario import SCHEMA, Scenario, load_scenario, parse_scenario_dict

log = logging.getLogger(__name__)

#: Module that provides the real engine (``build_run`` and optionally ``warm_up``).
DEFAULT_ENGINE_MODULE = "turnout_wear.simulation.engine"
#: Case ids: what a directory name may safely hold.
_ID_RE = re.compile(r"^[A-Za-z0-9][A-Za-z0-9._+-]*$")
_MAX_ID = 80
_TOP_KEYS = ("sweep", "base", "grid", "cases")
_SWEEP_KEYS = ("name", "base", "description")


# ------------------------------------------------------------------------------------------ the sweep
@dataclass(frozen=True)
class Case:
    """One case of a sweep.

    Attributes
    ----------
    id : str
        Directory name of the case under ``OUT/cases/``.
    overrides : dict
        Dotted scenario key -> value applied to the base scenario.
    scenario : Scenario
        The validated scenario of the case.
    index : tuple of int
        Position in the grid (one index per axis); ``(i,)`` for a list of cases.
    """

    id: str
    overrides: dict[str, Any]
    scenario: Scenario
    index: tuple[int, ...]


@dataclass(frozen=True)
class Sweep:
    """A validated sweep: base scenario, the varied keys and every case.

    ``mode`` is ``"grid"`` (``axes`` holds the values of every key, the cases are their product in
    row-major order) or ``"cases"`` (an explicit list; ``axes`` is empty).
    """

    name: str
    base: Scenario
    mode: str
    keys: list[str]
    axes: dict[str, list[Any]]
    cases: list[Case]
    path: str | None = None
    text: str = ""


def _flatten(table: dict, prefix: str = "") -> dict[str, Any]:
    """``{"vehicle": {"speed_kmh": 1}}`` and ``{"vehicle.speed_kmh": 1}`` both -> ``{"vehicle.speed_kmh": 1}``."""
    out: dict[str, Any] = {}
    for k, v in table.items():
        name = f"{prefix}{k}"
        if isinstance(v, dict):
            out.update(_flatten(v, f"{name}."))
        else:
            out[name] = v
    return out


def _check_key(dotted: str, where: str, path: str | None) -> None:
    section, _, key = dotted.partition(".")
    valid = [f"{s}.{k}" for s, keys in SCHEMA.items() for k in keys]
    if section in SCHEMA and key in SCHEMA[section]:
        return
    close = difflib.get_close_matches(dotted, valid, n=1)
    hint = f"; did you mean {close[0]}?" if close else ""
    raise ScenarioError(dotted, f"unknown scenario key in {where}{hint}", path)


def _slug(value: Any) -> str:
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, int | float):
        return f"{value:g}"
    if isinstance(value, list):
        return "+".join(_slug(v) for v in value) or "none"
    return re.sub(r"[^A-Za-z0-9._+-]+", "_", str(value)).strip("_") or "x"


def _short_names(keys: list[str]) -> dict[str, str]:
    last = [k.rpartition(".")[2] for k in keys]
    return {k: (s if last.count(s) == 1 else k.replace(".", "-")) for k, s in zip(keys, last)}


def make_case_id(overrides: dict[str, Any], short: dict[str, str], position: int) -> str:
    """A readable, filesystem-safe id from the varied values (hashed when too long)."""
    if not overrides:
        return "base"
    cid = "__".join(f"{short.get(k, k)}-{_slug(v)}" for k, v in overrides.items())
    if len(cid) > _MAX_ID or not _ID_RE.match(cid):
        digest = hashlib.sha1(json.dumps(overrides, sort_keys=True).encode()).hexdigest()[:10]
        cid = f"case{position:03d}-{digest}"
    return cid


def _scenario_for(base: Scenario, overrides: dict[str, Any], where: str, path: str | None) -> Scenario:
    try:
        return base.with_overrides(overrides)
    except ScenarioError as exc:
        raise ScenarioError(exc.field, f"{exc.message} ({where})", path) from None


def _load_base(data: dict, sweep_dir: Path | None, path: str | None) -> Scenario:
    meta = data.get("sweep", {})
    start: dict = {}
    base_path: str | None = None
    if "base" in meta:
        if not isinstance(meta["base"], str):
            raise ScenarioError("sweep.base", "must be the path of a scenario file", path)
        p = Path(meta["base"])
        if not p.is_absolute() and sweep_dir is not None:
            p = sweep_dir / p
        base = load_scenario(p)
        start, base_path = base.to_dict(), base.path
    inline = data.get("base", {})
    if not isinstance(inline, dict):
        raise ScenarioError("base", "must be a table of scenario sections ([base.run], ...)", path)
    merged = copy.deepcopy(start)
    for section, table in inline.items():
        if not isinstance(table, dict):
            raise ScenarioError(f"base.{section}", "must be a table ([base.<section>])", path)
        merged.setdefault(section, {}).update(table)
    try:
        return parse_scenario_dict(merged, base_path or path)
    except ScenarioError as exc:
        raise ScenarioError(exc.field, f"{exc.message} (base scenario)", path) from None


def _grid_cases(base: Scenario, grid: dict, path: str | None) -> tuple[list[str], dict, list[Case]]:
    axes = _flatten(grid)
    if not axes:
        raise ScenarioError("grid", "a grid needs at least one key with a list of values", path)
    for key, values in axes.items():
        _check_key(key, "[grid]", path)
        if not isinstance(values, list) or not values:
            raise ScenarioError(key, "a grid axis is a non-empty list of values", path)
        if len({json.dumps(v, sort_keys=True) for v in values}) != len(values):
            raise ScenarioError(key, f"repeated values in the grid axis {values!r}", path)
    keys = list(axes)
    short = _short_names(keys)
    cases = []
    for n, idx in enumerate(product(*(range(len(axes[k])) for k in keys))):
        ov = {k: axes[k][i] for k, i in zip(keys, idx)}
        cid = make_case_id(ov, short, n)
        sc = _scenario_for(base, ov, f"grid case {cid}", path)
        cases.append(Case(cid, ov, sc, tuple(idx)))
    return keys, axes, cases


def _list_cases(base: Scenario, items: Any, path: str | None) -> tuple[list[str], list[Case]]:
    if not isinstance(items, list) or not items or not all(isinstance(c, dict) for c in items):
        raise ScenarioError("cases", "an explicit sweep is a non-empty array of tables ([[cases]])", path)
    keys: list[str] = []
    flat = []
    for i, item in enumerate(items):
        item = dict(item)
        given_id = item.pop("id", None)
        ov = _flatten(item)
        for k in ov:
            _check_key(k, f"[[cases]] number {i + 1}", path)
            if k not in keys:
                keys.append(k)
        flat.append((given_id, ov))
    short = _short_names(keys)
    cases, seen = [], {}
    for i, (given_id, ov) in enumerate(flat):
        if given_id is not None and (not isinstance(given_id, str) or not _ID_RE.match(given_id)
                                     or len(given_id) > _MAX_ID):
            raise ScenarioError(f"cases[{i}].id", f"{given_id!r} is not a valid case id "
                                "(letters, digits, . _ + -; at most 80 characters)", path)
        cid = given_id or make_case_id(ov, short, i)
        if cid in seen:
            raise ScenarioError(f"cases[{i}].id", f"duplicate case id {cid!r} (also case {seen[cid] + 1})", path)
        seen[cid] = i
        cases.append(Case(cid, ov, _scenario_for(base, ov, f"case {cid}", path), (i,)))
    return keys, cases


def parse_sweep(text: str, path: str | None = None) -> Sweep:
    """Parse and validate sweep TOML text; every case's scenario is built and checked."""
    try:
        data = tomllib.loads(text)
    except tomllib.TOMLDecodeError as exc:
        raise ScenarioError("<toml>", f"not valid TOML: {exc}", path) from None
    for k in data:
        if k not in _TOP_KEYS:
            raise ScenarioError(k, f"unknown sweep table (valid: {', '.join(_TOP_KEYS)})", path)
    meta = data.get("sweep", {})
    if not isinstance(meta, dict):
        raise ScenarioError("sweep", "must be a table", path)
    for k in meta:
        if k not in _SWEEP_KEYS:
            raise ScenarioError(f"sweep.{k}", f"unknown key (valid: {', '.join(_SWEEP_KEYS)})", path)
    sweep_dir = Path(path).parent if path else None
    base = _load_base(data, sweep_dir, path)
    if ("grid" in data) == ("cases" in data):
        raise ScenarioError("grid", "give either a [grid] table or a [[cases]] list (exactly one)", path)
    if "grid" in data:
        if not isinstance(data["grid"], dict):
            raise ScenarioError("grid", "must be a table of key = [values]", path)
        keys, axes, cases = _grid_cases(base, data["grid"], path)
        mode = "grid"
    else:
        keys, cases = _list_cases(base, data["cases"], path)
        axes, mode = {}, "cases"
    name = meta.get("name", Path(path).stem if path else "sweep")
    return Sweep(str(name), base, mode, keys, axes, cases, path, text)


def load_sweep(path: str | Path) -> Sweep:
    """Read and validate a sweep file."""
    p = Path(path)
    try:
        text = p.read_text(encoding="utf-8")
    except OSError as exc:
        raise ScenarioError("<file>", f"cannot read sweep file: {exc.strerror}", str(p)) from None
    return parse_sweep(text, str(p))


# ------------------------------------------------------------------------------ work on the workers
_CASE_LOCK = threading.Lock()
_WARMED: dict[str, str] = {}


def _engine_module(engine_factory) -> str:
    if engine_factory is None:
        return DEFAULT_ENGINE_MODULE
    if isinstance(engine_factory, str):
        return engine_factory.partition(":")[0]
    return getattr(engine_factory, "__module__", None) or type(engine_factory).__module__


def resolve_engine_factory(engine_factory):
    """``None`` (the real engine), a callable, or ``"module:attribute"`` -> a callable or None."""
    if engine_factory is None or callable(engine_factory):
        return engine_factory
    mod, _, attr = str(engine_factory).partition(":")
    if not mod or not attr:
        raise ScenarioError("--engine", f"{engine_factory!r}: expected 'module:attribute'")
    try:
        return getattr(importlib.import_module(mod), attr)
    except (ImportError, AttributeError) as exc:
        raise ScenarioError("--engine", f"cannot load {engine_factory!r}: {exc}") from None


def warm_up_worker(engine_factory=None) -> str:
    """Warm the numba caches of the engine in this process, once per process and engine module.

    Calls ``warm_up()`` of the engine's module (:data:`DEFAULT_ENGINE_MODULE` for the real engine) when
    it has one; a module without ``warm_up()`` is a documented no-op (the first case then compiles or
    loads the numba caches itself). Returns what was done.

    Raises
    ------
    ScenarioError
        A ``"module:attribute"`` engine given by name (``--engine``) cannot be loaded in this process.
    """
    module = _engine_module(engine_factory)
    if module in _WARMED:
        return _WARMED[module]
    if isinstance(engine_factory, str):
        resolve_engine_factory(engine_factory)  # a name the user gave that does not load: ScenarioError
    mod = importlib.import_module(module)
    fn = getattr(mod, "warm_up", None)
    if callable(fn):
        try:
            fn()
            result = f"{module}.warm_up() called"
        except Exception as exc:  # a failed warm-up must not take the worker down
            log.warning("warm-up of %s failed: %s", module, exc)
            result = f"{module}.warm_up() failed: {exc}"
    else:
        result = f"no-op: {module} has no warm_up()"
    _WARMED[module] = result
    return result


def warm_up_count() -> dict[str, str]:
    """The warm-ups done in this process (module -> result); used to check 'once per worker'."""
    return dict(_WARMED)


class WarmUpPlugin(WorkerPlugin):
    """Dask worker plugin: :func:`warm_up_worker` once when a worker starts (or joins later)."""

    name = "turnout-wear-warm-up"

    def __init__(self, engine_factory=None):
        self.engine_factory = engine_factory

    def setup(self, worker):
        try:
            warm_up_worker(self.engine_factory)
        except ScenarioError as exc:  # the engine does not load here: every case on this worker says so
            log.warning("warm-up: %s", exc)


def run_case(case_id: str, scenario: Scenario, case_dir: str, action: str, engine_factory=None) -> dict:
    """Run one case into ``case_dir`` (on a worker); never raises for a failure of the case itself.

    ``action`` is ``"run"`` (fresh, overwriting partial leftovers) or ``"resume"`` (continue from the
    checkpoint). Returns ``{"id", "status": "complete" | "failed", "summary" | "error"}``; a failure
    also writes ``error.txt`` (the traceback) and ``run.json`` with status ``failed``.
    """
    d = Path(case_dir)
    # one case at a time per process: workers with several threads stay safe (pyplot is not thread-safe);
    # one process per case too (workers=1): the sweep's workers already share the cores
    with _CASE_LOCK:
        try:
            factory = resolve_engine_factory(engine_factory)
            warm_up_worker(engine_factory)
            if action == "resume":
                summary = run_scenario(None, d, resume=True, engine_factory=factory, workers=1)
            else:
                summary = run_scenario(scenario, d, force=True, engine_factory=factory, workers=1)
            (d / "error.txt").unlink(missing_ok=True)
            return {"id": case_id, "status": "complete", "summary": summary}
        except Exception as exc:
            d.mkdir(parents=True, exist_ok=True)
            (d / "error.txt").write_text(traceback.format_exc(), encoding="utf-8")
            (d / "run.json").write_text(json.dumps({"status": "failed", "error": f"{type(exc).__name__}: {exc}"}))
            return {"id": case_id, "status": "failed", "error": f"{type(exc).__name__}: {exc}"}


# ------------------------------------------------------------------------------------ the client side
def case_is_complete(case_dir: Path) -> bool:
    """A finished case: ``run.json`` says complete and ``summary.json`` is readable with sections."""
    try:
        status = json.loads((case_dir / "run.json").read_text()).get("status")
        summary = json.loads((case_dir / "summary.json").read_text())
    except (OSError, ValueError):
        return False
    return status == "complete" and isinstance(summary.get("sections"), dict)


def _same_scenario(case_dir: Path, scenario: Scenario) -> bool:
    try:
        stored = load_scenario(case_dir / "scenario.toml")
    except ScenarioError:
        return False
    return stored.values == scenario.values


def plan_cases(sweep: Sweep, out: Path, force: bool = False) -> dict[str, str]:
    """What to do with every case: ``skip`` (finished), ``resume``, or ``run``.

    Raises
    ------
    RunExistsError
        A case directory holds a finished or interrupted run of another scenario and ``force`` is off.
    """
    plan, conflicts = {}, []
    for case in sweep.cases:
        d = out / "cases" / case.id
        if force or not d.exists():
            plan[case.id] = "run"
            continue
        same = _same_scenario(d, case.scenario)
        if case_is_complete(d):
            if same:
                plan[case.id] = "skip"
            else:
                conflicts.append(case.id)
        elif has_checkpoint(d / CHECKPOINT) and same:
            plan[case.id] = "resume"
        elif has_checkpoint(d / CHECKPOINT):
            conflicts.append(case.id)
        else:
            plan[case.id] = "run"
    if conflicts:
        raise RunExistsError(
            f"{out}: case directories hold runs of a different scenario: {', '.join(conflicts)}; "
            "use --force to rerun every case or choose another --out")
    return plan


def default_n_workers() -> int:
    """Worker processes of the default local cluster: the CPUs this process may use."""
    try:
        return max(1, len(os.sched_getaffinity(0)))
    except AttributeError:  # pragma: no cover - not Linux
        return max(1, os.cpu_count() or 1)


@dataclass
class SweepOutcome:
    """What :func:`run_sweep` did: per case ``status`` (complete/failed), ``action`` and ``error``."""

    out_dir: Path
    records: dict[str, dict]
    dataset: Any = None
    files: list[Path] = field(default_factory=list)

    @property
    def failed(self) -> list[str]:
        return [k for k, r in self.records.items() if r["status"] != "complete"]

    @property
    def skipped(self) -> list[str]:
        return [k for k, r in self.records.items() if r.get("action") == "skip"]


def _write_manifest(sweep: Sweep, out: Path) -> None:
    if sweep.text:
        (out / "sweep.toml").write_text(sweep.text, encoding="utf-8")
    manifest = {
        "name": sweep.name, "mode": sweep.mode, "keys": sweep.keys,
        "axes": sweep.axes, "version": __version__,
        "cases": [{"id": c.id, "overrides": c.overrides, "index": list(c.index)} for c in sweep.cases],
    }
    (out / "sweep.json").write_text(json.dumps(manifest, indent=1), encoding="utf-8")


def _open_client(scheduler: str | None, n_workers: int | None, n_cases: int, stack):
    if scheduler:
        try:
            return stack.enter_context(Client(scheduler, timeout="30s"))
        except (OSError, TimeoutError, ValueError) as exc:
            raise ScenarioError("--scheduler", f"cannot connect to the Dask scheduler {scheduler}: {exc}") from None
    n = n_workers or min(default_n_workers(), max(1, n_cases))
    # loopback only; the scheduler's HTTP server (dashboard if bokeh is installed) on a free port, so a
    # second cluster on the machine does not clash over 8787
    cluster = stack.enter_context(LocalCluster(
        n_workers=n, threads_per_worker=1, processes=True, host="127.0.0.1",
        dashboard_address="127.0.0.1:0", silence_logs=logging.ERROR))
    return stack.enter_context(Client(cluster))


def _execute(sweep, out, plan, client, scheduler, n_workers, engine_factory, progress, records) -> None:
    todo = [c for c in sweep.cases if plan[c.id] != "skip"]
    if not todo:
        return
    with ExitStack() as stack:
        if client is None:
            client = _open_client(scheduler, n_workers, len(todo), stack)
        client.register_plugin(WarmUpPlugin(engine_factory))
        futures = {}
        for c in todo:
            # absolute: a remote worker's working directory is not ours
            fut = client.submit(run_case, c.id, c.scenario, str((out / "cases" / c.id).resolve()), plan[c.id],
                                engine_factory, key=f"turnout-wear-case-{c.id}-{os.urandom(4).hex()}",
                                pure=False, retries=0)
            futures[fut] = c.id
        for fut in as_completed(futures):
            cid = futures[fut]
            try:
                res = fut.result()
            except Exception as exc:  # the worker died or the task could not run at all
                res = {"id": cid, "status": "failed", "error": f"{type(exc).__name__}: {exc}"}
                d = out / "cases" / cid
                d.mkdir(parents=True, exist_ok=True)
                (d / "error.txt").write_text(res["error"] + "\n", encoding="utf-8")
            records[cid].update(status=res["status"], error=res.get("error", ""))
            if progress is not None:
                progress(cid, res["status"])


def run_sweep(
    sweep: Sweep,
    out_dir: str | Path,
    *,
    scheduler: str | None = None,
    n_workers: int | None = None,
    client=None,
    force: bool = False,
    engine_factory=None,
    progress: Callable[[str, str], None] | None = None,
) -> SweepOutcome:
    """Run every case of ``sweep`` on Dask and write the combined results into ``out_dir``.

    Parameters
    ----------
    sweep : Sweep
        From :func:`load_sweep` (already validated).
    out_dir : path
        Sweep directory: ``cases/<id>/`` (one run directory per case), ``sweep.toml``, ``sweep.json``,
        ``sweep.nc``, ``sweep.csv``, ``figures/``. On a cluster it must be on a file system every worker
        sees at the same path, since the workers write the case directories.
    scheduler : str, optional
        Address of a running Dask scheduler (``tcp://host:8786``); default: a ``LocalCluster`` on
        127.0.0.1 with ``n_workers`` processes of one thread each.
    n_workers : int, optional
        Local cluster size; default the CPUs available (at most one per case to run).
    client : distributed.Client, optional
        Use this client (and its cluster) instead; ``scheduler`` and ``n_workers`` are then ignored.
    force : bool
        Rerun every case, finished or not.
    engine_factory : callable or str, optional
        ``scenario -> RunSetup`` or ``"module:attribute"``; default the real engine. Must be importable
        on the workers.
    progress : callable, optional
        ``progress(case_id, status)`` after every case that ran (skipped cases are not reported).
    """
    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    plan = plan_cases(sweep, out, force)
    _write_manifest(sweep, out)
    records = {c.id: {"status": "complete" if plan[c.id] == "skip" else "pending", "action": plan[c.id],
                      "error": ""} for c in sweep.cases}
    _execute(sweep, out, plan, client, scheduler, n_workers, engine_factory, progress, records)
    summaries = {}
    for c in sweep.cases:
        d = out / "cases" / c.id
        if records[c.id]["status"] == "complete" and case_is_complete(d):
            summaries[c.id] = json.loads((d / "summary.json").read_text())
        elif records[c.id]["status"] == "complete":
            records[c.id].update(status="failed", error=f"{d} holds no complete summary.json")
    ds = combine(sweep, summaries, records)
    files = write_combined(ds, out)
    return SweepOutcome(out, records, ds, files)


# ------------------------------------------------------------------------------------ combined results
def _coord_values(values: list[Any]) -> np.ndarray:
    if all(isinstance(v, bool) for v in values):
        return np.array(values, dtype=bool)
    if all(isinstance(v, int | float) and not isinstance(v, bool) for v in values):
        return np.array(values, dtype=float)
    return np.array([v if isinstance(v, str) else json.dumps(v) for v in values], dtype=str)


def _sections(summaries: dict[str, dict]) -> list[str]:
    out: list[str] = []
    for s in summaries.values():
        for lab in s["sections"]:
            if lab not in out:
                out.append(lab)
    return out


def combine(sweep: Sweep, summaries: dict[str, dict], records: dict[str, dict]):
    """One xarray Dataset over the sweep axes from the cases' ``summary.json`` contents.

    Grid sweeps have one dimension per varied key (named by the dotted key, coordinates its values);
    case lists have a ``case`` dimension with the effective value of every varied key as a coordinate.
    Variables (NaN for failed cases): ``max_depth_mm``, ``wear_range_first_mm``, ``wear_range_last_mm``
    over ``(..., section)``; ``wear_rate_mm_per_Mt`` over ``(..., section, interval)`` with
    ``interval_start_Mt`` and ``interval_end_Mt``; ``tonnage_Mt``, ``n_updates``, ``run_time_s``,
    ``case_id``, ``status``, ``error`` per case.
    """
    if sweep.mode == "grid":
        dims = list(sweep.keys)
        shape = tuple(len(sweep.axes[k]) for k in dims)
        coords: dict[str, Any] = {k: _coord_values(sweep.axes[k]) for k in dims}
    else:
        dims = ["case"]
        shape = (len(sweep.cases),)
        coords = {"case": np.array([c.id for c in sweep.cases], dtype=str)}
        for k in sweep.keys:
            coords[k] = ("case", _coord_values([c.scenario[k] for c in sweep.cases]))
    sections = _sections(summaries)
    n_int = max((len(s["wear_rate_mm_per_Mt"]) for sm in summaries.values() for s in sm["sections"].values()),
                default=0)
    ns = len(sections)
    md = np.full(shape + (ns,), np.nan)
    r0 = np.full(shape + (ns,), np.nan)
    r1 = np.full(shape + (ns,), np.nan)
    rate = np.full(shape + (ns, n_int), np.nan)
    t0 = np.full(shape + (n_int,), np.nan)
    t1 = np.full(shape + (n_int,), np.nan)
    ton = np.full(shape, np.nan)
    nup = np.full(shape, -1, dtype=np.int64)
    rt = np.full(shape, np.nan)
    cid = np.empty(shape, dtype=object)
    status = np.empty(shape, dtype=object)
    error = np.empty(shape, dtype=object)
    for case in sweep.cases:
        idx = case.index
        cid[idx], status[idx], error[idx] = case.id, records[case.id]["status"], records[case.id]["error"]
        sm = summaries.get(case.id)
        if sm is None:
            continue
        ton[idx] = sm.get("tonnage_Mt", np.nan)
        nup[idx] = sm.get("n_updates", -1)
        rt[idx] = sm.get("run_time_s", np.nan)
        for j, lab in enumerate(sections):
            s = sm["sections"].get(lab)
            if s is None:
                continue
            md[idx + (j,)] = s["max_depth_mm"]
            r0[idx + (j,)], r1[idx + (j,)] = s["wear_range_mm"] or (np.nan, np.nan)
            rates = s["wear_rate_mm_per_Mt"]
            rate[idx + (j, slice(0, len(rates)))] = rates
            snaps = s["snapshot_tonnage_Mt"]
            t0[idx + (slice(0, len(snaps) - 1),)] = snaps[:-1]
            t1[idx + (slice(0, len(snaps) - 1),)] = snaps[1:]
    coords["section"] = np.array(sections, dtype=str)
    coords["interval"] = np.arange(n_int)
    d_sec = tuple(dims) + ("section",)
    ds = xr.Dataset(
        {
            "max_depth_mm": (d_sec, md, {"long_name": "maximum wear depth at the final tonnage", "units": "mm"}),
            "wear_range_first_mm": (d_sec, r0, {"long_name": "first lateral position with wear", "units": "mm"}),
            "wear_range_last_mm": (d_sec, r1, {"long_name": "last lateral position with wear", "units": "mm"}),
            "wear_rate_mm_per_Mt": (d_sec + ("interval",), rate, {
                "long_name": "growth of the maximum depth over each snapshot interval (run.snapshot_every_Mt, "
                             "5 Mt by default) divided by its length", "units": "mm/Mt"}),
            "interval_start_Mt": (tuple(dims) + ("interval",), t0, {"units": "Mt"}),
            "interval_end_Mt": (tuple(dims) + ("interval",), t1, {"units": "Mt"}),
            "tonnage_Mt": (tuple(dims), ton, {"long_name": "tonnage reached", "units": "Mt"}),
            "n_updates": (tuple(dims), nup, {"long_name": "profile updates (-1: case failed)"}),
            "run_time_s": (tuple(dims), rt, {"units": "s"}),
            "case_id": (tuple(dims), cid.astype(str)),
            "status": (tuple(dims), status.astype(str)),
            "error": (tuple(dims), error.astype(str)),
        },
        coords=coords,
        attrs={"sweep_name": sweep.name, "mode": sweep.mode, "keys": json.dumps(sweep.keys),
               "base_scenario": json.dumps(sweep.base.to_dict())},
    )
    return ds


def _fmt(v: Any) -> str:
    if isinstance(v, float | np.floating):
        return "" if not math.isfinite(v) else repr(float(v))
    return str(v)


def write_csv(ds, sweep_keys: list[str], path: Path) -> Path:
    """``sweep.csv``: one row per case and section (one row with the error for a failed case)."""
    stacked = ds if "case" in ds.dims else ds.stack(case=sweep_keys)
    n_int = ds.sizes["interval"]
    labels: list[str] = []
    for k in range(stacked.sizes["case"]):
        a = stacked["interval_start_Mt"].isel(case=k).values
        b = stacked["interval_end_Mt"].isel(case=k).values
        for i in range(n_int):
            if np.isfinite(a[i]):
                lab = f"wear_rate_mm_per_Mt_{a[i]:g}-{b[i]:g}Mt"
                if lab not in labels:
                    labels.append(lab)
    header = (["case_id", "status"] + sweep_keys + ["section", "max_depth_mm", "wear_range_first_mm",
              "wear_range_last_mm", "tonnage_Mt", "n_updates", "run_time_s"] + labels + ["error"])
    with open(path, "w", newline="", encoding="utf-8") as fh:
        w = csv.writer(fh)
        w.writerow(header)
        for k in range(stacked.sizes["case"]):
            c = stacked.isel(case=k)
            keyvals = [_fmt(c[key].values.item()) for key in sweep_keys]
            head = [str(c["case_id"].values), str(c["status"].values)] + keyvals
            tail_case = [_fmt(c["tonnage_Mt"].values.item()), str(int(c["n_updates"].values)),
                         _fmt(c["run_time_s"].values.item())]
            if str(c["status"].values) != "complete":
                w.writerow(head + [""] * 7 + [""] * len(labels) + [str(c["error"].values)])
                continue
            a, b = c["interval_start_Mt"].values, c["interval_end_Mt"].values
            for sec in ds["section"].values:
                s = c.sel(section=sec)
                if not np.isfinite(s["max_depth_mm"].values):
                    continue
                rates = {f"wear_rate_mm_per_Mt_{a[i]:g}-{b[i]:g}Mt": s["wear_rate_mm_per_Mt"].values[i]
                         for i in range(n_int) if np.isfinite(a[i])}
                w.writerow(head + [str(sec), _fmt(s["max_depth_mm"].values.item()),
                                   _fmt(s["wear_range_first_mm"].values.item()),
                                   _fmt(s["wear_range_last_mm"].values.item())] + tail_case
                           + [_fmt(rates.get(lab, float("nan"))) for lab in labels] + [""])
    return path


def write_combined(ds, out: Path) -> list[Path]:
    """Write ``sweep.nc`` (h5netcdf engine) and ``sweep.csv``; figures are the plotting stage's job
    (:func:`turnout_wear.plotting.sweep.plot_sweep`, called by ``turnout-wear sweep``)."""
    keys = json.loads(ds.attrs["keys"])
    tmp = out / "sweep.tmp.nc"
    ds.to_netcdf(tmp, engine="h5netcdf")
    tmp.replace(out / "sweep.nc")
    return [out / "sweep.nc", write_csv(ds, keys, out / "sweep.csv")]
