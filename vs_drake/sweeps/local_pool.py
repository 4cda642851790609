"""Runs a sweep's points on a pool of worker processes on this machine.

Workers are forked from a clean server process (``forkserver``; ``spawn`` where
there is none) that has imported vs_drake once, so a worker starts in milliseconds
and inherits nothing of the parent's threads. Each builds its own diagrams from the
scenario text it receives. A worker ignores Ctrl-C (the parent decides what stops)
and exits when the parent dies, so a killed sweep leaves no processes behind.

A worker that dies (a crash in native code, the OOM killer) breaks the whole pool
(``BrokenProcessPool``) and fails every run in flight. The pool is then rebuilt and
the runs that were in flight are run again one at a time: a run that kills its
worker on its own becomes an error row; the others complete as usual.
"""

from __future__ import annotations

import multiprocessing
import os
import signal
import threading
from collections import deque
from collections.abc import Iterable, Iterator
from concurrent.futures import FIRST_COMPLETED, Future, ProcessPoolExecutor, wait
from concurrent.futures.process import BrokenProcessPool

from vs_drake.sweeps.plan import SweepPoint
from vs_drake.sweeps.run_point import failed_run, run_point

__all__ = ["LocalPool", "PoolError", "default_workers"]

RUNS_AHEAD_PER_WORKER = 2  # queued runs per worker: no idle gap, little lost on a crash
_WORKER_MODULE = "vs_drake.sweeps.run_point"


class PoolError(RuntimeError):
    """The worker processes cannot start, so no run can say anything."""


def default_workers() -> int:
    """One worker per core this process may use."""
    if hasattr(os, "sched_getaffinity"):
        return max(1, len(os.sched_getaffinity(0)))
    return max(1, os.cpu_count() or 1)


class LocalPool:
    """``with LocalPool(workers=2) as pool: for point, figures in pool.run(points): ...``"""

    def __init__(self, *, workers: int | None = None):
        if workers is not None and (
            isinstance(workers, bool) or not isinstance(workers, int) or workers < 1
        ):
            raise ValueError(f"workers must be an integer >= 1, got {workers!r}")
        self.workers = workers if workers is not None else default_workers()
        self._executor: ProcessPoolExecutor | None = None

    def describe(self) -> str:
        return f"{self.workers} local worker process{'es' if self.workers > 1 else ''}"

    def worker_versions(self) -> dict[str, str]:
        """Nothing to report: local workers run this interpreter's vs_drake."""
        return {}

    def __enter__(self) -> LocalPool:
        self._executor = self._new_executor()
        return self

    def __exit__(self, error_type, error, traceback) -> None:
        self._close(kill=error_type is not None)

    def run(self, points: Iterable[SweepPoint]) -> Iterator[tuple[SweepPoint, dict]]:
        """Yields (point, figures) as runs finish, in any order."""
        queue = deque(points)
        while queue:
            suspects = yield from self._run_parallel(queue)
            if suspects:
                self._restart()
                yield from self._run_alone(suspects)

    # -- internals -------------------------------------------------------------------
    def _run_parallel(self, queue: deque) -> Iterator[tuple[SweepPoint, dict]]:
        """Runs the queue; returns the runs in flight if the pool broke (else [])."""
        in_flight: dict[Future, SweepPoint] = {}
        broken = False
        while (queue or in_flight) and not broken:
            while queue and len(in_flight) < RUNS_AHEAD_PER_WORKER * self.workers:
                try:
                    future = self._executor.submit(run_point, queue[0].task_json)
                except BrokenProcessPool:
                    broken = True
                    break
                in_flight[future] = queue.popleft()
            done, _ = wait(in_flight, return_when=FIRST_COMPLETED)
            broken = broken or any(_pool_broke(f) for f in done)
            yield from ((in_flight.pop(f), f.result()) for f in done if not _pool_broke(f))
        # Runs that finished as the pool broke keep their results; the rest are suspects.
        finished = [f for f in in_flight if f.done() and not _pool_broke(f)]
        yield from ((in_flight.pop(f), f.result()) for f in finished)
        return list(in_flight.values())

    def _run_alone(self, suspects: list[SweepPoint]) -> Iterator[tuple[SweepPoint, dict]]:
        for point in suspects:
            try:
                figures = self._executor.submit(run_point, point.task_json).result()
            except BrokenProcessPool:
                self._restart()
                figures = failed_run("the worker process died running this point")
            yield point, figures

    def _new_executor(self) -> ProcessPoolExecutor:
        """A started pool, checked with a trivial task: a pool that cannot start would
        otherwise turn every run into a "worker died" row."""
        methods = multiprocessing.get_all_start_methods()
        context = multiprocessing.get_context("forkserver" if "forkserver" in methods else "spawn")
        if context.get_start_method() == "forkserver":
            context.set_forkserver_preload([_WORKER_MODULE])
        executor = ProcessPoolExecutor(
            max_workers=self.workers, mp_context=context, initializer=_start_worker
        )
        try:
            executor.submit(os.getpid).result()
        except BrokenProcessPool:
            executor.shutdown(wait=True)
            raise PoolError(
                f"the local worker processes ({context.get_start_method()}) cannot start;"
                " see the messages above"
            ) from None
        return executor

    def _restart(self) -> None:
        self._close(kill=True)
        self._executor = self._new_executor()

    def _close(self, *, kill: bool) -> None:
        executor, self._executor = self._executor, None
        if executor is None:
            return
        if kill:  # Ctrl-C or a broken pool: do not wait for the runs in flight
            # ProcessPoolExecutor has no public way to stop its workers before 3.14.
            processes = list((getattr(executor, "_processes", None) or {}).values())
            executor.shutdown(wait=False, cancel_futures=True)
            for process in processes:
                process.terminate()
        executor.shutdown(wait=True)


def _pool_broke(future: Future) -> bool:
    return future.cancelled() or isinstance(future.exception(), BrokenProcessPool)


def _start_worker() -> None:
    signal.signal(signal.SIGINT, signal.SIG_IGN)
    parent = multiprocessing.parent_process()
    if parent is not None:
        threading.Thread(target=_exit_with, args=(parent,), daemon=True).start()


def _exit_with(parent) -> None:
    parent.join()  # returns when the sweep's process has gone, killed or not
    os._exit(1)
