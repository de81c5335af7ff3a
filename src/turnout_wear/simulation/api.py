"""Python API of a wear prediction run: ``run_scenario(scenario, out_dir)``.

A run directory holds ``scenario.toml`` (exactly what ran), ``checkpoint/`` (loop state after every
profile update), ``results.nc``, ``summary.json``, ``section_*.csv``, ``figures/`` and ``report.html``.
A directory that already holds a run is never overwritten without ``force``; ``resume`` continues an
interrupted run from its checkpoint with the scenario stored in the directory.
"""

from __future__ import annotations

import json
import shutil
import time
from collections.abc import Callable
from pathlib import Path

from turnout_wear import __version__
from turnout_wear.errors import (
    RunExistsError,
    RunLockedError,
    RunOutputError,
    ScenarioError,
    TurnoutWearError,
)
from turnout_wear.simulation.engine import build_run
from turnout_wear.simulation.loop import has_checkpoint, run_loop
from turnout_wear.simulation.report import write_report
from turnout_wear.simulation.results import to_dataset, write_netcdf, write_sections_csv, write_summary
from turnout_wear.simulation.scenario import Scenario, load_scenario, write_scenario
from turnout_wear.simulation.workers import check_workers

CHECKPOINT = "checkpoint"


#: Lock file of a run directory, held (flock) while a process writes the directory.
LOCK = ".lock"


def _lock_dir(out: Path):
    """Take the run directory's lock (an exclusive, non-blocking ``flock`` on ``out/.lock``).

    Returns the open file (the lock lasts while it is open). The lock file survives ``--force``,
    which clears the directory's other contents, so a second writer always sees it.

    Raises
    ------
    RunLockedError
        If another process holds the lock.
    """
    import fcntl

    out.mkdir(parents=True, exist_ok=True)
    fh = open(out / LOCK, "a+")
    try:
        fcntl.flock(fh.fileno(), fcntl.LOCK_EX | fcntl.LOCK_NB)
    except OSError:
        fh.close()
        raise RunLockedError(f"{out} is being written by another turnout-wear process; wait for it or "
                             "use another --out") from None
    return fh


def _contents(out: Path) -> list[Path]:
    """What the run directory holds besides its lock file."""
    return [p for p in out.iterdir() if p.name != LOCK] if out.exists() else []


def _check_dir(out: Path, force: bool, resume: bool) -> None:
    """Refuse, before anything is written (not even the lock), a resume without an interrupted run or
    a new run into a directory that holds results without ``force``."""
    if resume:
        if not has_checkpoint(out / CHECKPOINT) or not (out / "scenario.toml").exists():
            raise ScenarioError("--resume", f"{out} holds no interrupted run to resume")
    elif _contents(out) and not force:
        raise RunExistsError(f"{out} already holds results; use --force to overwrite or --resume to continue")


def _prepare_dir(out: Path, force: bool, resume: bool) -> None:
    """With the lock held: check again (another writer may have finished meanwhile), then clear the
    directory of a forced new run."""
    _check_dir(out, force, resume)
    if not resume:
        for p in _contents(out):
            shutil.rmtree(p) if p.is_dir() else p.unlink()


def run_scenario(
    scenario: Scenario | None,
    out_dir: str | Path,
    *,
    force: bool = False,
    resume: bool = False,
    progress: Callable[[float, int], None] | None = None,
    engine_factory=None,
    workers: int | None = None,
    keep_checkpoint: bool = False,
) -> dict:
    """Run a wear prediction and write its run directory; returns the summary (``summary.json``).

    Parameters
    ----------
    scenario : Scenario or None
        What to run; None with ``resume`` reads the directory's ``scenario.toml``.
    out_dir : path
        The run directory.
    force, resume : bool
        Overwrite an existing run / continue an interrupted one.
    progress : callable, optional
        ``progress(tonnage_Mt, n_updates)`` after every profile update; ``progress(tonnage_Mt, text)``
        (``text`` a string) says what the run is doing now: preparing, then within each update the
        passages, contact tables and positions done (``tonnage_Mt`` the tonnage reached so far).
    engine_factory : callable, optional
        ``engine_factory(scenario, workers=n) -> RunSetup``; default
        :func:`turnout_wear.simulation.engine.build_run`.
    workers : int, optional
        Processes sharing each engine call (sections and contact tables); None or 0: the available
        CPUs, at most 4 (:func:`turnout_wear.simulation.workers.default_workers`). The results do not
        depend on it (bit-identical), so it is not part of the scenario.
    keep_checkpoint : bool
        Keep the wear loop's checkpoint (``checkpoint/``, 10-40 MB) after the run has finished; by
        default it is removed once the results are written, since a finished run has nothing to resume.
    """

    n_workers = check_workers(workers)
    out = Path(out_dir)
    _check_dir(out, force, resume)
    try:
        lock = _lock_dir(out)
    except OSError as exc:
        if isinstance(exc, TurnoutWearError):
            raise
        raise output_error(out, exc) from None
    try:
        try:
            _prepare_dir(out, force, resume)
        except OSError as exc:
            if isinstance(exc, TurnoutWearError):
                raise
            raise output_error(out, exc) from None
        try:
            return _run_locked(scenario, out, resume, progress, engine_factory, n_workers, keep_checkpoint)
        except Exception as exc:
            # an OSError (read-only directory, disk full) becomes a typed error naming the file; whatever
            # the failure, no half-written file stays behind and run.json does not go on saying "running"
            err = exc
            if isinstance(exc, OSError) and not isinstance(exc, TurnoutWearError):
                err = output_error(out, exc)
            _record_failure(out, err)
            if err is exc:
                raise
            raise err from None
    finally:
        lock.close()


#: Temporary files a run writes before renaming them into place (results, checkpoint files).
_TMP_PATTERNS = ("*.tmp.nc", "*.tmp", CHECKPOINT + "/*.tmp")


def output_error(out: Path, exc: OSError) -> RunOutputError:
    """The typed error of an :class:`OSError` met writing run directory ``out``: names the file (or the
    directory), the system's reason and its errno, and what to do."""
    import errno as _errno

    path = exc.filename if getattr(exc, "filename", None) else out
    code = exc.errno
    text = exc.strerror or str(exc) or type(exc).__name__
    reason = f"{text} (errno {code})" if code is not None else text
    if code == _errno.ENOSPC or code == getattr(_errno, "EDQUOT", -1):
        try:
            resumable = has_checkpoint(out / CHECKPOINT)
        except OSError:
            resumable = False
        again = f"continue the run with --resume {out}" if resumable else "run again"
        hint = f"free space (or raise the quota) and {again}, or use another --out"
    elif code in (_errno.EROFS, _errno.EACCES, _errno.EPERM):
        hint = "choose a writable --out directory"
    else:
        hint = "check the --out directory"
    return RunOutputError(path, reason, code, hint)


def _record_failure(out: Path, err: BaseException) -> None:
    """Best effort after a failed run: remove temporary files and, if the run had started (run.json
    exists), mark it failed with the reason. Never raises: the directory may be unwritable."""
    for pattern in _TMP_PATTERNS:
        try:
            for p in out.glob(pattern):
                p.unlink(missing_ok=True)
        except OSError:
            pass
    status = out / "run.json"
    try:
        if status.exists():
            status.write_text(json.dumps({"status": "failed", "version": __version__,
                                          "error": type(err).__name__, "reason": str(err)}))
    except OSError:
        # a full or read-only disk may refuse even this; then take "running" away at least
        try:
            status.unlink(missing_ok=True)
        except OSError:
            pass


def _progress_with_status(progress: Callable, engine) -> Callable:
    """``progress`` for the loop, with the engine's :attr:`~turnout_wear.simulation.engine.WearEngine.status`
    texts passed on at the tonnage reached (engines without a ``status`` say nothing within updates)."""
    reached = [0.0]

    def on_update(tonnage: float, n_updates) -> None:
        reached[0] = tonnage
        progress(tonnage, n_updates)

    if hasattr(engine, "status"):
        engine.status = lambda text: progress(reached[0], text)
    return on_update


def _run_locked(scenario, out: Path, resume: bool, progress, engine_factory, workers: int = 1,
                keep_checkpoint: bool = False) -> dict:
    """The run itself, with the lock held and the directory prepared (:func:`_prepare_dir`)."""
    if resume:
        scenario = load_scenario(out / "scenario.toml")
    elif scenario is None:
        raise ScenarioError("scenario", "no scenario given")
    else:
        write_scenario(scenario, out / "scenario.toml")
    if engine_factory is None:

        engine_factory = build_run
    t0 = time.perf_counter()
    if progress is not None:
        progress(0.0, "building the turnout sections")
    setup = engine_factory(scenario, workers=workers)
    if progress is not None:
        # the first passage compiles or loads the numba kernels and builds the route's contact tables
        progress(0.0, "first passage: compiling kernels (first run on a machine) and building contact tables")
        progress = _progress_with_status(progress, setup.engine)
    (out / "run.json").write_text(json.dumps({"status": "running", "version": __version__}))
    result = run_loop(
        setup.engine,
        setup.sections,
        tonnage_Mt=scenario.si.run.tonnage_Mt,
        # the loop counts traffic in t per passage (its Mt bookkeeping), as the scenario gives it
        train_mass_t=scenario["run.train_mass_t"],
        update_step=scenario.si.run.update_step_m,
        snapshot_every_Mt=scenario.si.run.snapshot_every_Mt,
        max_updates=scenario.si.run.max_updates,
        rate_window=scenario.si.run.rate_window,
        scheme=scenario.si.run.update_scheme,
        max_overshoot=scenario.si.run.max_overshoot,
        update_control=scenario.si.run.update_control,
        min_interval_Mt=scenario.si.run.min_interval_Mt,
        max_interval_Mt=scenario.si.run.max_interval_Mt,
        checkpoint_dir=out / CHECKPOINT,
        resume=resume,
        on_update=progress,
        fingerprint={"scenario": scenario.to_dict(), "version": __version__},
    )
    run_time = time.perf_counter() - t0
    attrs = {
        "route": scenario["turnout.route"],
        "model": scenario["vehicle.model"],
        "speed_kmh": scenario.speed_kmh,
        "tonnage_target_Mt": scenario["run.tonnage_Mt"],
        "models": setup.models,
        "references": setup.references,
        "scenario_toml": (out / "scenario.toml").read_text(),
        "turnout_wear_version": __version__,
        "stopped_reason": result.stopped_reason,
    }
    ds = to_dataset(result, setup.primary, setup.reported, attrs)
    write_netcdf(ds, out / "results.nc")
    extra = {
        "tonnage_Mt": result.tonnage_Mt,
        "route": scenario["turnout.route"],
        "model": scenario["vehicle.model"],
        "speed_kmh": scenario.speed_kmh,
        "run_time_s": run_time,
        "n_updates": result.n_updates,
        "models": setup.models,
        "references": setup.references,
        "stage_time_s": result.stage_time_s,
        "workers": workers,
        "stopped_reason": result.stopped_reason,
        "notes": setup.notes,
    }
    summary = write_summary(ds, out / "summary.json", extra)
    write_sections_csv(ds, out)
    if not keep_checkpoint:
        # the results are written: a finished run has nothing to resume (removed before the report,
        # which links the files that stay)
        shutil.rmtree(out / CHECKPOINT, ignore_errors=True)

    write_report(out, ds, summary)
    (out / "run.json").write_text(json.dumps({"status": "complete", "version": __version__}))
    return summary
