"""Calibration of the wear coefficient scale to a measured maximum depth.

The predicted maximum depth ``D(f)`` at the measured tonnage grows monotonically with the factor ``f``
on the wear model's coefficient (``wear.coefficient_scale``); it is nearly proportional to ``f`` but not
exactly, because the contact geometry evolves with the wear. The factor is found by a secant iteration
on ``ln D`` against ``ln f`` (exact in one step for a power law ``D = c f^k``), and the sensitivity
``k = d ln D / d ln f`` of the last two runs is reported with it.

Each evaluated case is a full run; ``progress`` (:class:`CalibrationProgress`) says when a run starts,
how far it has got (with the default runner) and what it predicted.
"""

from __future__ import annotations

import inspect
import math
import time
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path

from turnout_wear.errors import ConvergenceError, ScenarioError
from turnout_wear.simulation.api import run_scenario
from turnout_wear.simulation.scenario import Scenario, write_scenario

#: Range the sensitivity ``d ln D / d ln f`` is kept within for the secant step (not for the reported
#: sensitivity): wear depth is close to proportional to the coefficient.
STEP_SENSITIVITY = (0.5, 2.0)


@dataclass(frozen=True)
class CalibrationProgress:
    """What a calibration is doing, passed to the ``progress`` callback of :func:`fit_coefficient_scale`.

    Attributes
    ----------
    event : {"start", "update", "done"}
        A run starts (``depth_mm`` None), has made a profile update or says what it prepares
        (``tonnage_Mt``, ``message``; only with a runner that takes ``progress``, e.g. the default), or
        has finished (``depth_mm`` its predicted maximum depth).
    run : int
        0-based index of the run.
    case : str
        Its directory name under the calibration directory: ``run_0``, ``run_1``, ..., ``run_sensitivity``.
    factor : float
        The run's ``wear.coefficient_scale``.
    max_runs : int
        Most runs of the secant iteration (the sensitivity run comes on top).
    target_mm : float
        The measured maximum depth (mm).
    elapsed_s : float
        Time since the calibration started (s).
    run_elapsed_s : float
        Time since this run started (s).
    depth_mm : float or None
        The run's predicted maximum depth (mm), at ``"done"``.
    tonnage_Mt, tonnage_target_Mt : float or None
        Traffic simulated so far and the run's target (Mt), at ``"update"``.
    n_updates : int or None
        Profile updates made so far, at ``"update"``.
    message : str
        What the run is preparing (``"update"`` before its first profile update), else "".
    """

    event: str
    run: int
    case: str
    factor: float
    max_runs: int
    target_mm: float
    elapsed_s: float
    run_elapsed_s: float
    depth_mm: float | None = None
    tonnage_Mt: float | None = None
    tonnage_target_Mt: float | None = None
    n_updates: int | None = None
    message: str = ""


def _takes_progress(runner: Callable) -> bool:
    """Whether ``runner`` accepts a ``progress`` keyword (as :func:`run_scenario` does)."""
    try:
        params = inspect.signature(runner).parameters.values()
    except (TypeError, ValueError):
        return False
    return any(p.name == "progress" or p.kind is inspect.Parameter.VAR_KEYWORD for p in params)


@dataclass(frozen=True)
class CalibrationResult:
    """Fitted factor, its sensitivity and the runs made."""

    factor: float
    sensitivity: float
    predicted_mm: float
    target_mm: float
    runs: list[tuple[float, float]]
    scenario_path: str


def entry_depth(summary: dict, entry: str) -> float:
    """Predicted maximum depth (mm) of results entry ``entry`` in a run's ``summary.json`` contents.

    ``"straight_4821"`` is the rail the section is named after (its switch rail), where a measurement of
    that section is taken; ``"straight_4821/stock rail"`` another component. Not the section's maximum
    over all components: that may lie on a rail the measurement did not cover.

    Raises
    ------
    ScenarioError
        If the section or the component is not in the summary (naming the valid ones).
    """
    name, _, comp = entry.partition("/")
    if name not in summary["sections"]:
        raise ScenarioError("--section", f"section {name!r} not in the run's reported sections "
                            f"({', '.join(summary['sections'])})")
    sec = summary["sections"][name]
    if not comp:
        return float(sec["max_depth_named_rail_mm"])
    by = sec["max_depth_by_component_mm"]
    if comp not in by:
        raise ScenarioError("--section", f"section {name!r} has no component {comp!r} (components: {', '.join(by)})")
    return float(by[comp])


def fit_coefficient_scale(
    scenario: Scenario,
    target_depth_mm: float,
    section: str,
    out_dir: str | Path,
    *,
    tonnage_Mt: float | None = None,
    rtol: float = 0.01,
    max_runs: int = 5,
    runner: Callable | None = None,
    progress: Callable[[CalibrationProgress], None] | None = None,
) -> CalibrationResult:
    """Fit ``wear.coefficient_scale`` so the predicted maximum depth at ``tonnage_Mt`` equals the target.

    Parameters
    ----------
    scenario : Scenario
        The scenario to calibrate (its current ``wear.coefficient_scale`` is the first guess).
    target_depth_mm : float
        Measured maximum wear depth (mm).
    section : str
        Reported section the measurement belongs to.
    out_dir : path
        Directory for the calibration runs and the fitted scenario (``calibrated.toml``).
    tonnage_Mt : float, optional
        Tonnage of the measurement; default the scenario's ``run.tonnage_Mt``.
    rtol : float
        Relative tolerance on the depth.
    max_runs : int
        Most runs to make.
    runner : callable, optional
        ``runner(scenario, out_dir, force=True) -> summary``; default :func:`run_scenario`. A runner
        that also takes ``progress=`` is given a callback ``(tonnage_Mt, n_updates_or_text)`` as
        :func:`run_scenario` calls it.
    progress : callable, optional
        ``progress(CalibrationProgress)`` when each run starts, after each of its profile updates (see
        ``runner``) and when it has finished; e.g. ``progress=print``.
    """
    if not target_depth_mm > 0:
        raise ScenarioError("target_depth_mm", f"must be positive, got {target_depth_mm!r}")
    runner = runner or run_scenario
    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    sc = scenario if tonnage_Mt is None else scenario.with_overrides({"run.tonnage_Mt": tonnage_Mt})
    name = section.partition("/")[0]
    sc = sc.with_overrides({"turnout.report_sections": [name]})
    f = sc["wear.coefficient_scale"]
    total_Mt = sc["run.tonnage_Mt"]
    t0 = time.perf_counter()
    inner = progress is not None and _takes_progress(runner)

    def evaluate(i: int, case: str, factor: float) -> dict:
        """One run at ``factor``, reporting to ``progress``; its summary."""
        t_run = time.perf_counter()

        def report(event: str, **kw) -> None:
            now = time.perf_counter()
            progress(CalibrationProgress(event, i, case, factor, max_runs, target_depth_mm, now - t0,
                                         now - t_run, **kw))

        kwargs = {}
        if inner:
            def on_update(tonnage: float, n_updates) -> None:
                if isinstance(n_updates, str):
                    report("update", tonnage_Mt=float(tonnage), tonnage_target_Mt=total_Mt, message=n_updates)
                else:
                    report("update", tonnage_Mt=float(tonnage), tonnage_target_Mt=total_Mt, n_updates=int(n_updates))

            kwargs["progress"] = on_update
        if progress is not None:
            report("start")
        summary = runner(sc.with_overrides({"wear.coefficient_scale": factor}), out / case, force=True, **kwargs)
        depth = entry_depth(summary, section)
        if progress is not None:
            report("done", depth_mm=depth)
        return summary

    runs: list[tuple[float, float]] = []
    k = 1.0
    for i in range(max_runs):
        summary = evaluate(i, f"run_{i}", f)
        d = entry_depth(summary, section)
        if not d > 0:
            raise ConvergenceError(f"no wear predicted on {section} with coefficient scale {f:g}: cannot calibrate")
        runs.append((f, d))
        if len(runs) >= 2:
            (f0, d0), (f1, d1) = runs[-2], runs[-1]
            if f1 != f0 and d1 != d0:
                k = math.log(d1 / d0) / math.log(f1 / f0)
        if abs(d / target_depth_mm - 1.0) <= rtol:
            break
        # the step uses the sensitivity kept within STEP_SENSITIVITY: on short runs the predicted depth
        # scatters by a few per cent between nearby factors (the profile updates fall differently), and a
        # secant through two such runs can be flat or negative and throw the next factor far off
        lo, hi = STEP_SENSITIVITY
        f = f * (target_depth_mm / d) ** (1.0 / min(max(k, lo), hi))
    else:
        tried = ", ".join(f"{fi:.4g} -> {di:.4g} mm" for fi, di in runs)
        raise ConvergenceError(
            f"calibration did not reach {rtol:.1%} of {target_depth_mm:.4g} mm in {max_runs} runs ({tried}); "
            "the predicted depth scatters by a few per cent between nearby factors, more on short runs: "
            "loosen the tolerance (CLI --rtol) or allow more runs (--max-runs)"
        )
    best = runs[-1]
    if len(runs) == 1:
        # converged at the first guess: one more run, 10 % up, measures the sensitivity
        f1 = best[0] * 1.1
        d1 = entry_depth(evaluate(len(runs), "run_sensitivity", f1), section)
        runs.append((f1, d1))
        k = math.log(d1 / best[1]) / math.log(1.1)
    fitted = sc.with_overrides({"wear.coefficient_scale": best[0]})
    path = out / "calibrated.toml"
    write_scenario(fitted, path)
    return CalibrationResult(best[0], k, best[1], target_depth_mm, runs, str(path))
