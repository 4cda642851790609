"""Many turntable runs for the predictor figures, measured in worker processes.

Each run is a packaged scenario plus overrides; each worker loads, simulates and
measures it (:func:`measure_turntable_run`) and sends back a few numbers, so results
depend only on the run, never on the worker that did it or the order.
"""

from __future__ import annotations

import math
import multiprocessing
import os
import sys
from collections.abc import Sequence
from concurrent.futures import ProcessPoolExecutor
from dataclasses import dataclass

from vs_drake.figures.turntable_panels import turntable_metrics
from vs_drake.scenario import load_scenario
from vs_drake.simulate import simulate

__all__ = ["TurntableRun", "measure_turntable_run", "run_turntable_runs"]


@dataclass(frozen=True)
class TurntableRun:
    """What a predictor figure needs of one run, over the last turntable revolution."""

    overrides: tuple[str, ...]
    tracking_rms_m: float  # X and Y pooled; inf if the run diverged
    prediction_rms_m: float  # x̂_t − x_t, X and Y pooled; inf if the run diverged
    saturated_fraction: float  # the larger of X's and Y's
    rms_per_axis_m: tuple[float, float]
    virtually_unstable: bool  # either axis (Fig. 12's criterion), or diverged
    diverged_at: float | None


def measure_turntable_run(job: tuple[str, tuple[str, ...]]) -> TurntableRun:
    scenario_name, overrides = job
    result = simulate(load_scenario(scenario_name, list(overrides)))
    metrics = turntable_metrics(result)
    revolution = 2 * math.pi / abs(result.scenario.cartesian.turntable_speed_radps)
    return TurntableRun(
        overrides=tuple(overrides),
        tracking_rms_m=math.inf if result.diverged else result.rms_error(revolution),
        prediction_rms_m=math.inf if result.diverged else result.rms_prediction_error(revolution),
        saturated_fraction=float(max(metrics.saturated_fraction)),
        rms_per_axis_m=tuple(float(v) for v in metrics.rms_error),
        virtually_unstable=any(metrics.virtually_unstable(a) for a in range(2)),
        diverged_at=result.diverged_at,
    )


def run_turntable_runs(
    scenario_name: str, overrides: Sequence[Sequence[str]], *, label: str = ""
) -> list[TurntableRun]:
    """Measures every run, on one process per core; results in the order given."""
    jobs = [(scenario_name, tuple(o)) for o in overrides]
    workers = min(len(jobs), os.cpu_count() or 1)
    print(f"  {label}: {len(jobs)} turntable runs on {workers} processes ...", file=sys.stderr)
    if workers <= 1:
        return [measure_turntable_run(job) for job in jobs]
    # forkserver: workers start from a clean process, not a fork of one holding threads.
    context = multiprocessing.get_context("forkserver")
    with ProcessPoolExecutor(max_workers=workers, mp_context=context) as pool:
        return list(pool.map(measure_turntable_run, jobs, chunksize=1))
