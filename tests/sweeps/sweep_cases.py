"""Shared pieces of the sweep tests (importable by worker processes too)."""

import os

from vs_drake.sweeps.grid import parse_grid
from vs_drake.sweeps.plan import plan_sweep
from vs_drake.sweeps.run_point import run_point

# Fig. 5's discrete kinematic framework, 3 s runs: stable, marginal and diverging points
# (Corke is stable for K·T_h < 0.618, the proposed scheme for K·T_h < 2; T_h = 0.04 s).
SOURCE, OVERRIDES, GRIDS, SEEDS = "fig5a", ["t_final=3"], ["K=10:50:3", "scheme=proposed,corke"], 2
CLI_ARGS = [SOURCE, *(a for o in OVERRIDES for a in ("--set", o))]
CLI_ARGS += [a for g in GRIDS for a in ("--grid", g)] + ["--seeds", str(SEEDS)]
KILLER = '"K":[30.0]'  # in the scenario of the runs that kill their worker below
KILLER_SCHEME = '"scheme":"corke"'


def small_plan():
    return plan_sweep(SOURCE, OVERRIDES, [parse_grid(g) for g in GRIDS], seeds=SEEDS)


def as_written(figures: dict) -> dict:
    """A run's figures as the CSV shows them, but its wall time (the one that varies)."""
    return {
        k: repr(v) if isinstance(v, float) else str(v) for k, v in figures.items() if k != "wall_s"
    }


def run_or_die(scenario_json: str) -> dict:
    """run_point, except that the K = 30 Corke runs kill their worker process."""
    if KILLER in scenario_json and KILLER_SCHEME in scenario_json:
        os._exit(7)
    return run_point(scenario_json)


def failing_initializer() -> None:
    raise RuntimeError("this worker cannot start")
