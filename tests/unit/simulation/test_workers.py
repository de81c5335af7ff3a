"""Both cores: the pieces of an engine call shared among forked workers give bit-identical results."""

from __future__ import annotations

import multiprocessing

import numpy as np
import pytest

from turnout_wear.simulation.engine import build_run
from turnout_wear.simulation.scenario import default_scenario
from turnout_wear.simulation.workers import check_workers, chunks, default_workers, fork_map

pytestmark = pytest.mark.skipif("fork" not in multiprocessing.get_all_start_methods(),
                                reason="the fork start method is POSIX-only; workers run serially elsewhere")


def _square_plus_pid(x):
    import os

    return x * x, os.getpid()


def test_chunks_cover_the_items_in_order():
    for n in range(0, 12):
        for k in range(1, 6):
            parts = chunks(n, k)
            assert [i for r in parts for i in r] == list(range(n))
            if n:
                assert max(len(r) for r in parts) - min(len(r) for r in parts) <= 1


def test_fork_map_keeps_order_and_uses_other_processes():
    import os

    out = fork_map(_square_plus_pid, range(10), 2)
    assert [v for v, _ in out] == [i * i for i in range(10)]
    pids = {p for _, p in out}
    assert os.getpid() in pids and len(pids) == 2


def test_fork_map_takes_closures_and_raises_worker_errors():
    offset = 7
    assert fork_map(lambda x: x + offset, [1, 2, 3], 3) == [8, 9, 10]

    def boom(x):
        if x == 3:
            raise ValueError("bad item 3")
        return x

    with pytest.raises(ValueError, match="bad item 3"):
        fork_map(boom, [0, 1, 2, 3], 2)


def test_fork_map_reports_the_items_done_in_the_calling_process():
    for workers in (1, 2, 3):
        seen: list[tuple[int, int]] = []
        out = fork_map(lambda x: 2 * x, range(7), workers, on_done=lambda k, n, seen=seen: seen.append((k, n)))
        assert out == [2 * x for x in range(7)]
        ks = [k for k, _ in seen]
        assert ks == sorted(ks) and ks[-1] == 7 and {n for _, n in seen} == {7}
        parts = chunks(7, workers)
        assert len(seen) == len(parts[0]) + len(parts) - 1  # each own item, then each worker's chunk


def test_worker_counts_are_checked():
    assert check_workers(0) == default_workers() >= 1
    assert check_workers(None) == default_workers()
    assert check_workers(3) == 3
    for bad in (-1, 1.5, True, 1000):
        with pytest.raises(ValueError, match="workers"):
            check_workers(bad)


@pytest.mark.slow
def test_engine_call_is_bit_identical_with_two_workers(monkeypatch):
    """One multibody engine call (the dynamics with its worn-section tables, then the wear of every
    section) with one and with two workers: the same depth arrays bit for bit, and the same counts."""
    monkeypatch.setenv("TURNOUT_WEAR_NO_TABLE_CACHE", "1")  # the route's tables are built by both
    sc = default_scenario().with_overrides({"turnout.route": "straight", "turnout.section_spacing_mm": 3000.0})
    setup = build_run(sc)
    eng = setup.engine
    # some wear first, so that the worn-section tables differ from the new ones
    eng.workers = 1
    first = eng.wear_per_passage(setup.sections, update_index=0)
    for s in setup.sections:
        for c, d in zip(s.components, first.depth[s.name], strict=True):
            c.add(d * 2000.0)
    serial = eng.wear_per_passage(setup.sections, update_index=1)
    eng.workers = 2
    eng.inputs.route_tables.plain = None  # the new-profile tables are built again, by two processes
    parallel = eng.wear_per_passage(setup.sections, update_index=1)
    assert serial.depth.keys() == parallel.depth.keys()
    worn = 0
    for name in serial.depth:
        for a, b in zip(serial.depth[name], parallel.depth[name], strict=True):
            np.testing.assert_array_equal(a, b)
            worn += int(np.any(a > 0))
    assert worn > 3
    assert serial.info == parallel.info




@pytest.mark.slow
def test_realisations_run_in_parallel_bit_identical():
    """Two irregularity realisations per update, one per process: the same records (positions, loads,
    creepages, weights) and seeds as the serial loop, bit for bit, and each realisation is its own
    passage (the two differ)."""
    sc = default_scenario().with_overrides({"turnout.route": "straight", "turnout.section_spacing_mm": 3000.0,
                                            "dynamics.realisations": 2})
    setup = build_run(sc)
    eng = setup.engine
    psecs = eng.passage_sections(setup.sections)[1]
    runs = {}
    said = []
    for w in (1, 2):
        eng.workers = w
        # progress texts in the parallel run only: they must not change a record
        eng.status = said.append if w == 2 else None
        recs = eng.passage.passes(eng.inputs, psecs, update_index=3, map_fn=eng.map)
        runs[w] = (recs.wheels, list(recs.seeds))
    assert runs[1][1] == runs[2][1] and len(runs[1][1]) == 2 and runs[1][1][0] != runs[1][1][1]
    assert [t for t in said if t.startswith("passages")] == ["passages 1 of 2 done", "passages 2 of 2 done"]

    def flat(recs):
        return [(wp.wheel, wp.y, wp.psi, wp.V, wp.weight, tuple((c.N, c.xi, c.eta, c.phi) for c in wp.contacts))
                for sec in recs for pair in sec for wp in pair]

    a, b = flat(runs[1][0]), flat(runs[2][0])
    assert a == b and len(a) > 0
    half = len(a) // 2
    assert all(r[4] == 0.5 for r in a)
    assert a[:half] != a[half:]
