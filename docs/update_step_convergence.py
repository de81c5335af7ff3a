"""Convergence of the wear loop in the update step: the study's traction cases at two steps.

    python docs/update_step_convergence.py --out DIR [--routes straight,diverging] [--steps 0.05,0.025]
        [--first-step-seeds 0] [--seeds 0,1,2] [--workers 1] [--only ROUTE:STEP:SEED]
        [--set run.update_scheme=heun ...]

Runs the ``study paper`` traction case of each route (the section the paper measured, 30 Mt) once per
update step (``run.update_step_mm``) and irregularity seed, and prints, per route, the maximum depth
on the named switch rail at every 5 Mt snapshot and at 30 Mt, and per step the mean and sd over the
seeds, for comparison with the ensemble spread of ``study paper`` (issue 14, item 1;
``docs/decisions/wear-loop.md``).
Finished runs in DIR are reused, interrupted ones resumed, so the script can be stopped and rerun.
``--set KEY=VALUE`` changes a scenario key in every case (e.g. the update scheme); the run directories
then carry the values in their names, so cases of different settings can share DIR.
``--set run.tonnage_Mt=10`` runs the cases to 10 Mt; ``--set dynamics.irregularity=none`` makes every
passage the same (no draw: the step dependence that remains is the loop's alone); ``--set
run.max_overshoot=1`` holds every interval to one step.
The figures of ``wear-loop.md`` are printed by this script, not typed.
"""

from __future__ import annotations

import argparse
import json
import statistics
from pathlib import Path

from turnout_wear.simulation.api import run_scenario
from turnout_wear.simulation.scenario import default_scenario
from turnout_wear.simulation.study import PAPER_VALUES, _run_or_reuse, study_cases

#: Traffic of the study's cases (Mt); ``--set run.tonnage_Mt=T`` runs them to T instead.
TONNAGE_MT = 30.0


def _case(route: str, step_mm: float, seed: int, overrides: dict | None = None):
    """The study's traction case of ``route`` with update step ``step_mm``, seed ``seed`` and the
    scenario keys ``overrides``."""
    base = default_scenario().with_overrides({**(overrides or {}), "run.update_step_mm": step_mm})
    for _route, model, scale, _seed, sc in study_cases(base, routes=(route,), seeds=(seed,)):
        if model == "traction" and scale == 1.0:
            return sc
    raise AssertionError("study_cases gave no traction case")


def _named_depths(summary: dict, route: str) -> tuple[float, list[float], int, float]:
    """Maximum depth (mm) on the section's named rail at the end, at every snapshot, the updates, and
    the tonnage reached (Mt; below the target when the run stopped, e.g. on a contact loss)."""
    sec = summary["sections"][PAPER_VALUES[route]["section"]]
    end = sec.get("max_depth_named_rail_mm", sec["max_depth_mm"])
    snaps = sec.get("max_depth_named_rail_at_snapshots_mm") or sec.get("max_depth_at_snapshots_mm") or []
    return float(end), [float(v) for v in snaps], int(summary["n_updates"]), float(summary["tonnage_Mt"])


def _parse_setting(text: str) -> tuple[str, object]:
    """``KEY=VALUE`` -> (key, value), the value a number where it reads as one."""
    key, sep, value = text.partition("=")
    if not sep or not key:
        raise SystemExit(f"--set needs KEY=VALUE, got {text!r}")
    for conv in (int, float):
        try:
            return key, conv(value)
        except ValueError:
            pass
    return key, value


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--out", required=True, type=Path)
    ap.add_argument("--routes", default="straight,diverging")
    ap.add_argument("--steps", default="0.05,0.025", help="update steps (mm); the first is the reference")
    ap.add_argument("--seeds", default="0,1,2", help="seeds run at every step but the first")
    ap.add_argument("--first-step-seeds", default="0", help="seeds run at the first step")
    ap.add_argument("--workers", type=int, default=1)
    ap.add_argument("--only", default=None, help="run only ROUTE:STEP:SEED (for running cases side by side)")
    ap.add_argument("--set", action="append", default=[], metavar="KEY=VALUE",
                    help="scenario key for every case (repeatable), e.g. run.update_scheme=heun")
    args = ap.parse_args()
    overrides = dict(_parse_setting(s) for s in args.set)
    tag = "".join(f"_{k.split('.')[-1]}-{v}" for k, v in sorted(overrides.items()))
    steps = [float(s) for s in args.steps.split(",")]
    seeds = {st: [int(s) for s in (args.first_step_seeds if i == 0 else args.seeds).split(",")]
             for i, st in enumerate(steps)}

    def runner(sc, run_dir, force=False, resume=False, progress=None):
        return run_scenario(sc, run_dir, force=force, resume=resume, workers=args.workers)

    jobs = [(route, st, seed) for route in args.routes.split(",") for st in steps for seed in seeds[st]]
    if args.only:
        r, st, se = args.only.split(":")
        jobs = [(r, float(st), int(se))]
    target = float(overrides.get("run.tonnage_Mt", TONNAGE_MT))
    results, summaries, jobs_order = {}, {}, []
    for route, step, seed in jobs:
        d = args.out / f"{route}_step{step:g}{tag}_s{seed}"
        summ = _run_or_reuse(runner, _case(route, step, seed, overrides), d, False, None)
        results[(route, step, seed)] = _named_depths(summ, route)
        summaries[(route, step, seed)] = summ
        jobs_order.append((route, step, seed))
    if args.only:
        print(json.dumps({args.only: results[jobs[0]]}))
        return

    for route in args.routes.split(","):
        sec = PAPER_VALUES[route]["section"]
        setting = f" ({', '.join(f'{k} = {v}' for k, v in sorted(overrides.items()))})" if overrides else ""
        print(f"\n{route} route, `{sec}`, traction model{setting}: maximum depth on the switch rail (mm)")
        # the snapshot tonnages of the route's first run that reached the target (all runs share them;
        # a run that stopped early has its final state as the last snapshot, so its inner ones are these)
        runs = [summaries[k] for k in jobs_order if k[0] == route]
        full_runs = [r for r in runs if r["tonnage_Mt"] >= target - 1e-6] or runs
        inner_t = (full_runs[0]["sections"][sec].get("snapshot_tonnage_Mt") or [])[1:-1] if full_runs else []
        snaps_at = ", ".join(f"{t:g}" for t in inner_t) or "-"
        print(f"\n| update step (mm) | seed | updates | {snaps_at} Mt | {target:g} Mt |")
        print("|---:|---:|---:|---|---:|")
        for step in steps:
            for seed in seeds[step]:
                end, snaps, n, reached = results[(route, step, seed)]
                full = reached >= target - 1e-6
                # a run that stopped early has its final state as the last snapshot
                inner = snaps[1:-1]
                last = f"{end:.3f}" if full else f"stopped at {reached:.2f} Mt: {end:.3f} there"
                print(f"| {step:g} | {seed} | {n} | {', '.join(f'{v:.3f}' for v in inner)} | {last} |")
        for step in steps:
            done = [s for s in seeds[step] if results[(route, step, s)][3] >= target - 1e-6]
            ends = [results[(route, step, s)][0] for s in done]
            stopped = [s for s in seeds[step] if s not in done]
            sd = f" ± {statistics.stdev(ends):.3f} (sd)" if len(ends) > 1 else ""
            mean = f"{statistics.fmean(ends):.3f}{sd} mm over seeds {', '.join(map(str, done))}" if ends else "no run"
            note = f"; seed(s) {', '.join(map(str, stopped))} stopped before {target:g} Mt" if stopped else ""
            print(f"- step {step:g} mm: {mean} (the runs that reached {target:g} Mt){note}")


if __name__ == "__main__":
    main()
