"""Speed-up of a sweep with the number of Dask workers: the same 4-case sweep with 1 and 2 workers.

Usage::

    python benchmarks/bench_sweep.py [--delay-s 1.0] [--analytic]

The cases are real runs of the physics engine at a small tonnage (quasi-static passages); with
``--analytic`` the synthetic analytic engine with a CPU-bound delay per passage computation
(:mod:`turnout_wear.simulation._analytic`) instead. The script says which. For each worker
count it starts a fresh ``LocalCluster`` (processes, one thread each) and times the sweep on it, cold
workers included (their imports and warm-up are part of a real sweep), and separately the cluster
start. Goal: a speed-up of at least 1.7x with 2 workers on 2 cores.
"""

from __future__ import annotations

import argparse
import logging
import os
import tempfile
import time
from pathlib import Path

import numpy as np

from turnout_wear.simulation.sweep import parse_sweep, run_sweep

# cases long enough (about 10 s each) that the workers' start-up does not dominate the timing
REAL_SWEEP = """
[base.run]
tonnage_Mt = 1.5
snapshot_every_Mt = 0.5
[base.turnout]
section_spacing_mm = 2000.0
[base.dynamics]
model = "quasi_static"
[grid]
"vehicle.model" = ["traction", "traditional"]
"contact.friction" = [0.3, 0.4]
"""

ANALYTIC_SWEEP = """
[base.run]
tonnage_Mt = 10.0
update_step_mm = 0.05
[grid]
"vehicle.model" = ["traction", "traditional"]
"contact.friction" = [0.3, 0.4]
"""


def time_sweep(sweep, n_workers: int, engine_factory) -> tuple[float, float, list[str], float]:
    """(cluster start s, sweep s, failed cases, summed loop time of the cases s) on a fresh local
    cluster of ``n_workers``."""
    from distributed import Client, LocalCluster

    t0 = time.perf_counter()
    with LocalCluster(n_workers=n_workers, threads_per_worker=1, processes=True, host="127.0.0.1",
                      dashboard_address="127.0.0.1:0", silence_logs=logging.ERROR) as cluster, Client(cluster) as client:
        t1 = time.perf_counter()
        with tempfile.TemporaryDirectory() as tmp:
            outcome = run_sweep(sweep, Path(tmp) / "out", client=client, engine_factory=engine_factory)
        t2 = time.perf_counter()
    case_time = float(np.nansum(outcome.dataset["run_time_s"].values))
    return t1 - t0, t2 - t1, outcome.failed, case_time


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--delay-s", type=float, default=1.0, help="analytic engine: CPU seconds per passage call")
    ap.add_argument("--analytic", action="store_true", help="the synthetic analytic engine instead of the physics")
    args = ap.parse_args()
    if not args.analytic:
        sweep, factory = parse_sweep(REAL_SWEEP), None
        print("engine: the physics engine (turnout_wear.simulation.engine), quasi_static passages, 1.5 Mt per case")
    else:
        from turnout_wear.simulation._analytic import AnalyticFactory

        sweep, factory = parse_sweep(ANALYTIC_SWEEP), AnalyticFactory(delay_s=args.delay_s)
        print(f"engine: synthetic analytic engine with {args.delay_s:g} s CPU per passage call")
    print(f"cases: {len(sweep.cases)}; CPUs available: {len(os.sched_getaffinity(0))}; "
          f"load average: {os.getloadavg()[0]:.2f}")
    results = {}
    for n in (1, 2):
        start, elapsed, failed, case_time = time_sweep(sweep, n, factory)
        results[n] = elapsed
        # concurrency: summed wear-loop time of the cases over the wall time (how many ran at once)
        print(f"{n} worker(s): sweep {elapsed:7.2f} s  (cluster start {start:.2f} s; summed case loop time "
              f"{case_time:.2f} s, concurrency {case_time / elapsed:.2f})" + (f"  FAILED: {failed}" if failed else ""))
    speedup = results[1] / results[2]
    verdict = "meets" if speedup >= 1.7 else "misses"
    print(f"speed-up 2 vs 1 workers: {speedup:.2f}x ({verdict} the 1.7x goal); load average now "
          f"{os.getloadavg()[0]:.2f} (other processes on the machine take cores from the workers)")


if __name__ == "__main__":
    main()
