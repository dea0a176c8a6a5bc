"""Run sweep points: in this process, in local worker processes (``jobs``), or on a dask cluster.

Points already in the cache are not recomputed; every point that finishes is written to the cache at
once (by this process, so a remote cluster needs no shared disk), so an interrupted sweep loses at most
the points that were running. A tqdm progress bar counts finished points on stderr.
"""

from __future__ import annotations

from collections.abc import Iterator, Sequence
from concurrent.futures import FIRST_COMPLETED, ProcessPoolExecutor, wait
from dataclasses import dataclass

from tqdm import tqdm

from h9.sweep.cache import Cache
from h9.sweep.points import PointResult, PointTask, compute_point, polynomial


@dataclass
class RunStats:
    """How many points were computed and how many came from the cache."""

    computed: int = 0
    cached: int = 0
    shortcut: int = 0


def run_tasks(
    tasks: Sequence[PointTask],
    jobs: int = 1,
    scheduler: str | object | None = None,
    cache: Cache | None = None,
    progress: bool = True,
    stats: RunStats | None = None,
) -> list[PointResult]:
    """Results of ``tasks`` in their order.

    ``jobs`` > 1 uses that many local processes; ``scheduler`` (a dask.distributed address or Client)
    sends the points to a dask cluster instead.
    """
    stats = stats if stats is not None else RunStats()
    results: list[PointResult | None] = [None] * len(tasks)
    todo = []
    for i, task in enumerate(tasks):
        hit = cache.get(task.key()) if cache is not None else None
        if hit is not None:
            results[i] = hit
            stats.cached += 1
        else:
            todo.append(i)
    bar = tqdm(total=len(tasks), initial=len(tasks) - len(todo), unit="pt", disable=None if progress else True,
               desc="sweep", leave=False)  # None: shown on a terminal only
    try:
        for i, result in _execute([tasks[i] for i in todo], todo, jobs, scheduler):
            if cache is not None:
                cache.put(tasks[i].key(), result)
            results[i] = result
            stats.computed += 1
            stats.shortcut += result.shortcut
            bar.update(1)
    finally:
        bar.close()
    return results  # type: ignore[return-value]


def _execute(tasks: list[PointTask], ids: list[int], jobs: int,
             scheduler: str | object | None) -> Iterator[tuple[int, PointResult]]:
    """Yield (id, result) as points finish."""
    if not tasks:
        return
    if scheduler is not None:
        yield from _on_dask(tasks, ids, scheduler)
    elif jobs > 1 and len(tasks) > 1:
        for task in {t.case_key(): t for t in tasks}.values():
            polynomial(task)  # fit here once; the forked workers inherit it
        yield from _on_processes(tasks, ids, jobs)
    else:
        for i, task in zip(ids, tasks):
            yield i, compute_point(task)


def _on_processes(tasks: list[PointTask], ids: list[int], jobs: int) -> Iterator[tuple[int, PointResult]]:
    with ProcessPoolExecutor(max_workers=min(jobs, len(tasks))) as pool:
        pending = {pool.submit(compute_point, t): i for t, i in zip(tasks, ids)}
        try:
            while pending:
                done, _ = wait(pending, return_when=FIRST_COMPLETED)
                for fut in done:
                    yield pending.pop(fut), fut.result()
        finally:
            for fut in pending:
                fut.cancel()


def _on_dask(tasks: list[PointTask], ids: list[int], scheduler: str | object) -> Iterator[tuple[int, PointResult]]:
    from distributed import Client, as_completed

    client = Client(scheduler) if isinstance(scheduler, str) else scheduler
    try:
        futures = client.map(compute_point, tasks, pure=False)
        index = {f.key: i for f, i in zip(futures, ids)}
        for fut in as_completed(futures):
            yield index[fut.key], fut.result()
    finally:
        if isinstance(scheduler, str):
            client.close()
