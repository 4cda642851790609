"""One run of a sweep, as a worker does it: scenario data in, one row of figures out.

A worker receives nothing but the scenario (its fields as JSON text: all of them, or
those that differ from the defaults), builds its own diagram and returns the figures
below. Everything a row holds depends only on the
scenario (and so on its seed), never on the worker, except ``wall_s``.

Stability is judged by :func:`vs_drake.simulated_stability.assess_stability`: the
run and a twin whose robot starts 1 mm away, so a row costs two simulations. One
run cannot tell a growing free response from the forced response: a large start
transient hides a slow growth (Fig. 6b, Corke: unstable, never diverges in 30 s) and
a pole on the unit circle (Fig. 5d) looks like a steady oscillation. The twin's
difference is the free response alone — noise with the same seed cancels in it — so
a sweep's verdicts are those of ``vs-drake reproduce``.

A run that raises is a row too: ``verdict`` is ``error`` and ``error`` says why.
"""

from __future__ import annotations

import json
import math
import time

import numpy as np

import vs_drake
from vs_drake.scenario import scenario_from_mapping
from vs_drake.simulate import SimulationResult, simulate
from vs_drake.simulated_stability import assess_stability

__all__ = [
    "METRIC_COLUMNS",
    "run_point",
    "failed_run",
    "saturated_fraction",
    "STEADY_STATE_WINDOW_S",
]

STEADY_STATE_WINDOW_S = 5.0  # max |error| and RMS error are taken over the last 5 s
MAX_MESSAGE_CHARS = 500

METRIC_COLUMNS = (
    "stable",  # True when verdict == stable
    "verdict",  # stable | marginal | unstable (assess_stability) | error
    "growth_ratio",  # free response, max late / max early (inf if a run diverged)
    "max_abs_error_last_5s",  # m, max |Δx − Δx_Ref| over the last 5 s (nan if diverged)
    "rms_error_last_5s",  # m, RMS of Δx − Δx_Ref over the last 5 s (nan if diverged)
    "saturated_fraction",  # of the T_h intervals with |ẋ_rCont| at the limit (0 if none)
    "diverged_at",  # s, when the run left ±1e6 m; empty if it did not
    "wall_s",  # s, the worker's time for the row (both simulations included)
    "vs_drake_version",  # of the worker that ran it
    "error",  # why the run raised; empty if it did not
)


def run_point(scenario_json: str) -> dict:
    """Simulates one scenario (scenario fields as JSON) and returns its figures."""
    start = time.perf_counter()
    try:
        scenario = scenario_from_mapping(json.loads(scenario_json))
        result = simulate(scenario)
        stability = assess_stability(scenario, result)
    except Exception as error:  # a row that says why, not a dead sweep
        return failed_run(f"{type(error).__name__}: {error}", time.perf_counter() - start)
    return {
        "stable": stability.verdict == "stable",
        "verdict": stability.verdict,
        "growth_ratio": stability.growth_ratio,
        "max_abs_error_last_5s": result.max_abs_error(STEADY_STATE_WINDOW_S),
        "rms_error_last_5s": result.rms_error(STEADY_STATE_WINDOW_S),
        "saturated_fraction": saturated_fraction(result),
        "diverged_at": result.diverged_at if result.diverged else "",
        "wall_s": time.perf_counter() - start,
        "vs_drake_version": vs_drake.__version__,
        "error": "",
    }


def failed_run(message: str, wall_s: float = math.nan) -> dict:
    """The row of a run that raised (or killed its worker): its message, one line."""
    line = " ".join(str(message).split())[:MAX_MESSAGE_CHARS]
    return {
        "stable": "",
        "verdict": "error",
        "growth_ratio": math.nan,
        "max_abs_error_last_5s": math.nan,
        "rms_error_last_5s": math.nan,
        "saturated_fraction": math.nan,
        "diverged_at": "",
        "wall_s": wall_s,
        "vs_drake_version": vs_drake.__version__,
        "error": line or "error",
    }


def saturated_fraction(result: SimulationResult) -> float:
    """Fraction of the intervals [t_k, t_{k+1}) of the run whose command is at ±limit.

    ẋ_rCont(k) is held over [t_k, t_{k+1}), so this is the fraction of the simulated
    time (to t_final, or to the divergence) the robot is driven at the limit, all axes
    pooled. The controller clips to exactly ±saturation, so the comparison is exact.
    """
    limit = result.scenario.saturation
    held = result.u[:-1]  # the last sample's command acts after the run
    if limit is None or not held.size:
        return 0.0
    return float(np.mean(np.abs(held) >= limit))
