"""Convergence of the wear loop in the update step: the study's traction cases at two steps.

    python docs/update_step_convergence.py --out DIR [--routes straight,diverging] [--seeds 0]
        [--steps 0.05,0.025] [--workers 1] [--spread-seeds 0,1,2]

Runs the ``study paper`` traction case of each route (the section the paper measured, 30 Mt) once per
update step (``run.update_step_mm``) and irregularity seed, and prints, per route, the maximum depth
on the named switch rail at 30 Mt and at every 5 Mt snapshot, the change from the first step to the
others, and the ensemble spread (sd over ``--spread-seeds`` at the first step, the seeds the study
uses) that the change is to be compared with (issue 14, item 1; ``docs/decisions/wear-loop.md``).
Finished runs in DIR are reused, interrupted ones resumed, so the script can be stopped and rerun.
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


def _case(route: str, step_mm: float, seed: int):
    """The study's traction case of ``route`` with update step ``step_mm`` and seed ``seed``."""
    base = default_scenario().with_overrides({"run.update_step_mm": step_mm})
    for _route, model, scale, _seed, sc in study_cases(base, routes=(route,), seeds=(seed,)):
        if model == "traction" and scale == 1.0:
            return sc
    raise AssertionError("study_cases gave no traction case")


def _named_depths(summary: dict, route: str) -> tuple[float, list[float], int]:
    """Maximum depth (mm) on the section's named rail at the end, at every snapshot, and the updates."""
    sec = summary["sections"][PAPER_VALUES[route]["section"]]
    end = sec.get("max_depth_named_rail_mm", sec["max_depth_mm"])
    snaps = sec.get("max_depth_named_rail_at_snapshots_mm") or sec.get("max_depth_at_snapshots_mm") or []
    return float(end), [float(v) for v in snaps], int(summary["n_updates"])


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--out", required=True, type=Path)
    ap.add_argument("--routes", default="straight,diverging")
    ap.add_argument("--steps", default="0.05,0.025", help="update steps (mm); the first is the reference")
    ap.add_argument("--seeds", default="0", help="seeds run at every step")
    ap.add_argument("--spread-seeds", default="0,1,2", help="seeds at the first step for the spread")
    ap.add_argument("--workers", type=int, default=1)
    ap.add_argument("--only", default=None, help="run only ROUTE:STEP:SEED (for running cases side by side)")
    args = ap.parse_args()
    steps = [float(s) for s in args.steps.split(",")]
    seeds = [int(s) for s in args.seeds.split(",")]
    spread = [int(s) for s in args.spread_seeds.split(",")] if args.spread_seeds else []

    def runner(sc, run_dir, force=False, resume=False, progress=None):
        return run_scenario(sc, run_dir, force=force, resume=resume, workers=args.workers)

    jobs = []
    for route in args.routes.split(","):
        jobs += [(route, step, seed) for step in steps for seed in seeds]
        jobs += [(route, steps[0], seed) for seed in spread if seed not in seeds]
    if args.only:
        r, st, se = args.only.split(":")
        jobs = [(r, float(st), int(se))]
    results = {}
    for route, step, seed in jobs:
        d = args.out / f"{route}_step{step:g}_s{seed}"
        summ = _run_or_reuse(runner, _case(route, step, seed), d, False, None)
        results[(route, step, seed)] = _named_depths(summ, route)
    if args.only:
        print(json.dumps({args.only: results[jobs[0]]}))
        return

    for route in args.routes.split(","):
        sec = PAPER_VALUES[route]["section"]
        ref = [results[(route, steps[0], s)][0] for s in spread]
        sd = statistics.stdev(ref) if len(ref) > 1 else float("nan")
        print(f"\n{route} route, `{sec}`, traction model, maximum depth on the switch rail at 30 Mt")
        print(f"spread: sd over seeds {','.join(map(str, spread))} at {steps[0]:g} mm = {sd:.4f} mm "
              f"(mean {statistics.fmean(ref):.4f} mm)" if ref else "spread: not run")
        print("\n| update step (mm) | seed | updates | depth at 5, 10, ... Mt (mm) | 30 Mt (mm) | "
              "change vs first step (mm) | change / sd |")
        print("|---:|---:|---:|---|---:|---:|---:|")
        for seed in seeds:
            first = results[(route, steps[0], seed)][0]
            for step in steps:
                end, snaps, n = results[(route, step, seed)]
                ch = end - first
                print(f"| {step:g} | {seed} | {n} | {', '.join(f'{v:.3f}' for v in snaps)} | {end:.4f} | "
                      f"{ch:+.4f} | {ch / sd:+.2f} |")


if __name__ == "__main__":
    main()
