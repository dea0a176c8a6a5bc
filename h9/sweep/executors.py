"""Run sweep points: in this process, in local worker processes (``jobs``), or on a dask cluster.

Points already in the cache are not recomputed; every point that finishes is written to the cache at
once (by this process, so a remote cluster needs no shared disk), so an interrupted sweep loses at most
the points that were running. Progress goes to stderr: a tqdm bar on a terminal, otherwise (a log file)
plain lines such as ``campbell: 20/81 points (25 %), 12 s elapsed, ~36 s left`` (:class:`LineProgress`).
"""

from __future__ import annotations

import sys
import time
from collections.abc import Iterator, Sequence
from concurrent.futures import FIRST_COMPLETED, ProcessPoolExecutor, wait
from dataclasses import dataclass
from typing import TextIO

from tqdm import tqdm

from h9.sweep.cache import Cache
from h9.sweep.points import PointResult, PointTask, compute_point, polynomial


@dataclass
class RunStats:
    """How many points were computed and how many came from the cache."""

    computed: int = 0
    cached: int = 0
    shortcut: int = 0


class LineProgress:
    """Progress as plain lines for a log file: one whenever another 10 % of the points are done or
    ``every_s`` seconds have passed since the last line, with the elapsed time and an estimate of the rest
    (from the points computed in this run; cached ones take no time). Nothing in the first ``after_s``
    seconds: a short sweep prints no lines."""

    def __init__(self, total: int, initial: int = 0, desc: str = "campbell", every_s: float = 30.0,
                 after_s: float = 5.0, file: TextIO | None = None):
        self.total, self.done, self.desc, self.every_s, self.after_s = total, initial, desc, every_s, after_s
        self.file = file if file is not None else sys.stderr
        self.computed = 0
        self.start = self.last = time.perf_counter()
        self.decile = 10 * initial // max(total, 1)

    def update(self, n: int = 1) -> None:
        """``n`` more points done; print a line if one is due."""
        self.done += n
        self.computed += n
        now = time.perf_counter()
        decile = 10 * self.done // max(self.total, 1)
        if now - self.start >= self.after_s and (decile > self.decile or now - self.last >= self.every_s):
            self.decile, self.last = decile, now
            elapsed = now - self.start
            left = elapsed / self.computed * (self.total - self.done)
            print(f"{self.desc}: {self.done}/{self.total} points ({100 * self.done // max(self.total, 1)} %), "
                  f"{elapsed:.0f} s elapsed, ~{left:.0f} s left", file=self.file, flush=True)

    def close(self) -> None:
        """Nothing to clean up (tqdm's interface)."""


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
    initial = len(tasks) - len(todo)
    bar: tqdm | LineProgress
    if progress and todo and not sys.stderr.isatty():
        bar = LineProgress(len(tasks), initial)
    else:
        bar = tqdm(total=len(tasks), initial=initial, unit="pt", disable=not progress, desc="campbell", leave=False)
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
