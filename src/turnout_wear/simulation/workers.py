"""Both cores: independent pieces of one engine call computed in forked worker processes.

The wear of the sections of one passage, and the contact tables of the worn sections, are independent
of each other, and each is a deterministic function of data the engine already holds. They are split
into contiguous chunks, one per worker; the calling process computes the first chunk itself while
forked workers (:class:`concurrent.futures.ProcessPoolExecutor` with the ``fork`` start method)
compute the others, and the results come back in the order of the items. Every item is computed by the
same code on the same inputs as in a serial run, so the result is bit-identical (tested); only the
wall time changes.

Why ``fork``: a worker then starts with the engine's state (profiles, tables, the passages just
simulated, the compiled numba kernels) without pickling it; only the results travel back. Where
``fork`` is not available, or with one worker, everything runs in the calling process.
"""

from __future__ import annotations

import gc
import multiprocessing
import os
from collections.abc import Callable, Sequence
from concurrent.futures import ProcessPoolExecutor, as_completed
from typing import Any

#: Largest number of workers chosen automatically (the machines this runs on have 2-8 cores; beyond
#: a few workers the per-call fork and result transfer outweigh the work of one engine call).
AUTO_MAX = 4

#: The task of the current :func:`fork_map` call, inherited by the forked workers.
_TASK: tuple[Callable[[Any], Any], Sequence[Any]] | None = None


def available_cpus() -> int:
    """CPUs this process may run on (its affinity mask where the OS has one)."""
    try:
        return max(1, len(os.sched_getaffinity(0)))
    except AttributeError:  # pragma: no cover - not Linux
        return max(1, os.cpu_count() or 1)


def default_workers() -> int:
    """Workers used when none are asked for: the available CPUs, at most :data:`AUTO_MAX`."""
    return min(available_cpus(), AUTO_MAX)


def can_fork() -> bool:
    """Whether this process may fork workers: the ``fork`` start method exists (Linux and other POSIX
    systems) and the process is not a daemon (daemonic processes, e.g. pool workers, may not have
    children)."""
    return "fork" in multiprocessing.get_all_start_methods() and not multiprocessing.current_process().daemon


def check_workers(workers: Any) -> int:
    """Validate a worker count (an integer >= 1; 0 or None means :func:`default_workers`)."""
    if workers is None or workers == 0:
        return default_workers()
    if isinstance(workers, bool) or int(workers) != workers or workers < 1 or workers > 256:
        raise ValueError(f"workers must be an integer from 1 to 256 (0: automatic), got {workers!r}")
    return int(workers)


def chunks(n: int, k: int) -> list[range]:
    """``k`` contiguous, nearly equal ranges covering ``0..n-1`` (fewer if ``n < k``)."""
    k = max(1, min(k, n))
    bounds = [round(i * n / k) for i in range(k + 1)]
    return [range(a, b) for a, b in zip(bounds[:-1], bounds[1:], strict=True) if b > a]


def _run_chunk(index: int) -> list:
    fn, parts = _TASK  # type: ignore[misc]
    return [fn(item) for item in parts[index]]


def fork_map(fn: Callable[[Any], Any], items: Sequence[Any], workers: int,
             on_done: Callable[[int, int], None] | None = None) -> list:
    """``[fn(item) for item in items]``, with the items shared among ``workers`` processes.

    Parameters
    ----------
    fn : callable
        Any callable (closures included: the workers inherit it by ``fork``); its results must pickle.
    items : sequence
        The inputs, in order.
    workers : int
        Number of processes, the caller included (1: serial).
    on_done : callable, optional
        ``on_done(k, n)`` in the calling process whenever items have finished: after each of its own
        items, and when a worker's chunk comes back (``k`` items of ``n`` done; for progress).

    Returns
    -------
    list
        The results in the order of ``items``. An exception in a worker is raised here.
    """
    global _TASK
    items = list(items)
    n = len(items)
    done = [0]  # items finished so far, for on_done

    def own(part: list) -> list:
        out = []
        for item in part:
            out.append(fn(item))
            if on_done is not None:
                done[0] += 1
                on_done(done[0], n)
        return out

    if workers <= 1 or n < 2 or not can_fork():
        return own(items)
    parts = [[items[i] for i in r] for r in chunks(n, workers)]
    _TASK = (fn, parts)
    # objects alive now are never collected in the workers: the collector would otherwise write to
    # every object header and copy the parent's memory page by page (copy-on-write)
    gc.freeze()
    try:
        ctx = multiprocessing.get_context("fork")
        with ProcessPoolExecutor(max_workers=len(parts) - 1, mp_context=ctx) as pool:
            futures = [pool.submit(_run_chunk, i) for i in range(1, len(parts))]
            first = own(parts[0])
            if on_done is not None:
                for f in as_completed(futures):
                    done[0] += len(f.result())
                    on_done(done[0], n)
            rest = [f.result() for f in futures]
    finally:
        _TASK = None
        gc.unfreeze()
    out = first
    for r in rest:
        out.extend(r)
    return out
