"""LocalPool: rows independent of the worker count; a dying worker loses no run."""

import os
import signal

import pytest
from sweep_cases import KILLER, KILLER_SCHEME, as_written, failing_initializer, run_or_die

from vs_drake.sweeps import local_pool
from vs_drake.sweeps.local_pool import LocalPool, PoolError


def run_all(plan, workers, on_first=None):
    rows = []
    with LocalPool(workers=workers) as pool:
        for point, figures in pool.run(plan.points):
            if on_first and not rows:
                on_first(pool)
            rows.append((point.key, as_written(figures)))
    assert sorted(k for k, _ in rows) == sorted(p.key for p in plan.points)  # each once
    return dict(rows)


@pytest.mark.parametrize("workers", [1, 2])
def test_rows_do_not_depend_on_the_worker_count(plan, in_process_figures, workers):
    assert run_all(plan, workers) == in_process_figures


def test_a_killed_worker_loses_no_run(plan, in_process_figures):
    rows, executors = {}, []
    with LocalPool(workers=2) as pool:
        for point, figures in pool.run(plan.points):
            if not rows:  # play the OOM killer (the pool's processes are private)
                os.kill(next(iter(pool._executor._processes)), signal.SIGKILL)
            executors.append(pool._executor)
            rows[point.key] = as_written(figures)
    assert len(set(map(id, executors))) == 2  # the pool broke and was rebuilt
    assert len(executors) == len(plan.points) and rows == in_process_figures


def test_a_run_that_kills_its_worker_becomes_an_error_row(plan, in_process_figures, monkeypatch):
    monkeypatch.setattr(local_pool, "run_point", run_or_die)  # workers import it by name
    rows = run_all(plan, 2)
    killers = {k for k in rows if KILLER in k[0] and KILLER_SCHEME in k[0]}
    assert len(killers) == 2  # K = 30, Corke, seeds 0 and 1
    for key in killers:
        assert rows[key]["verdict"] == "error"
        assert rows[key]["error"] == "the worker process died running this point"
    assert {k: v for k, v in rows.items() if k not in killers} == {
        k: v for k, v in in_process_figures.items() if k not in killers
    }


def test_workers_that_cannot_start_are_one_error_not_a_row_per_run(monkeypatch):
    monkeypatch.setattr(local_pool, "_start_worker", failing_initializer)
    with pytest.raises(PoolError, match="cannot start"), LocalPool(workers=1):
        pass


@pytest.mark.parametrize("workers", [0, -1, 1.5, True])
def test_bad_worker_counts_are_rejected(workers):
    with pytest.raises(ValueError, match="workers must be an integer >= 1"):
        LocalPool(workers=workers)
