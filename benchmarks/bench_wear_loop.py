"""Time per stage of a wear prediction, per route, against the one-process engine in the same run.

For each route, the default scenario (or ``--passage quasi_static``) runs to a short tonnage twice:
with one process (the previous engine: everything in the calling process) and with ``--workers``
processes sharing every engine call's sections and contact tables (0: the available CPUs). Printed per
route: the wall time of each stage per update, the time of the first update (which builds the route's
contact tables) and of the later ones, their ratios, and the 30 Mt total projected as the first update
plus the later ones' mean times the updates of a full run (``--updates-30Mt``, default from the
route's last measured full run). The results of both runs are compared bit for bit.

    python benchmarks/bench_wear_loop.py --tonnage-Mt 1 [--routes straight,diverging] [--workers 0]
"""

from __future__ import annotations

import argparse
import json
import tempfile
import time

import numpy as np
import xarray as xr

from turnout_wear.simulation.api import run_scenario
from turnout_wear.simulation.engine import warm_up
from turnout_wear.simulation.scenario import default_scenario
from turnout_wear.simulation.workers import check_workers

#: Updates of a default 30 Mt run per route (README.md's timing runs of 2026-12-25; override with --updates-30Mt).
UPDATES_30MT = {"straight": 90, "diverging": 53}


def _run(sc, workers: int, d: str) -> tuple[dict, float, float, np.ndarray]:
    """Summary, time of the first update (it builds the route's contact tables), mean time of the
    later ones (s), and the depth array of the run."""
    marks = []

    def progress(tonnage, n):
        if not isinstance(n, str):
            marks.append(time.perf_counter())

    t0 = time.perf_counter()
    s = run_scenario(sc, d, workers=workers, progress=progress)
    with xr.open_dataset(f"{d}/results.nc") as ds:
        depth = ds["depth_mm"].values.copy()
    first = marks[0] - t0
    later = (marks[-1] - marks[0]) / (len(marks) - 1) if len(marks) > 1 else first
    return s, first, later, depth


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--tonnage-Mt", type=float, default=1.0)
    ap.add_argument("--routes", default="straight,diverging")
    ap.add_argument("--workers", type=int, default=0, help="processes of the compared engine (0: automatic)")
    ap.add_argument("--passage", default=None, help="dynamics.model override (multibody | quasi_static)")
    ap.add_argument("--updates-30Mt", default=None, help="JSON {route: updates} of full runs")
    args = ap.parse_args()
    updates = dict(UPDATES_30MT, **(json.loads(args.updates_30Mt) if args.updates_30Mt else {}))
    n_workers = check_workers(args.workers)
    warm_up()
    for route in args.routes.split(","):
        over = {"run.tonnage_Mt": args.tonnage_Mt, "turnout.route": route}
        if args.passage:
            over["dynamics.model"] = args.passage
        sc = default_scenario().with_overrides(over)
        with tempfile.TemporaryDirectory() as d:
            run_scenario(sc.with_overrides({"run.tonnage_Mt": 0.01}), d + "/warm", workers=1)  # numba caches
            base, f_base, t_base, d_base = _run(sc, 1, d + "/one")
            new, f_new, t_new, d_new = _run(sc, n_workers, d + "/many")
        same = np.array_equal(d_base, d_new, equal_nan=True)
        print(f"\n{route} route, {sc['dynamics.model']} passages, {args.tonnage_Mt:g} Mt, "
              f"{base['n_updates']} updates; results bit-identical: {same}")
        print(f"  {'stage':10s} {'1 process':>12s} {f'{n_workers} processes':>14s}   (s per update)")
        nb, nn = max(base["n_updates"], 1), max(new["n_updates"], 1)
        for k in sorted(base["stage_time_s"], key=lambda k: -base["stage_time_s"][k]):
            print(f"  {k:10s} {base['stage_time_s'][k] / nb:12.2f} {new['stage_time_s'].get(k, 0.0) / nn:14.2f}")
        print(f"  {'first':10s} {f_base:12.2f} {f_new:14.2f}   ratio {f_base / f_new:.2f}x  (builds the tables)")
        print(f"  {'later':10s} {t_base:12.2f} {t_new:14.2f}   ratio {t_base / t_new:.2f}x")
        u = updates.get(route)
        if u:
            pb, pn = f_base + (u - 1) * t_base, f_new + (u - 1) * t_new
            print(f"  projected 30 Mt ({u} updates): {pb / 60:.1f} min with 1 process, "
                  f"{pn / 60:.1f} min with {n_workers}")


if __name__ == "__main__":
    main()
