"""The runs of a sweep: every point of the grid product, once per seed, validated.

A sweep starts from one scenario (a file, a packaged name or the defaults, plus
``--set`` overrides), which must be valid on its own; each grid point overrides
some of its fields through the same ``key=value`` mechanism as ``--set``, so a bad
grid value fails with the message ``--set`` would give, before anything runs.

Seeds: run ``i`` of a point has seed ``i`` (0 … seeds − 1), which reaches the
scenario as the override ``seed=<i>`` (the scenario's ``seed`` seeds every random
effect: camera noise, pixel noise, dropped frames). Should a Scenario have no
``seed`` field, there is nothing random in it: the seed column is written all the
same and the runs of a point are one simulation, seed after seed
(:attr:`SweepPlan.seeded` is False then; ``vs-drake sweep`` says so).
"""

from __future__ import annotations

import dataclasses
import itertools
import json
from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path

from vs_drake.scenario import Scenario, ScenarioError, load_scenario
from vs_drake.sweeps.grid import GridAxis
from vs_drake.sweeps.run_point import METRIC_COLUMNS

__all__ = ["SweepPoint", "SweepPlan", "plan_sweep", "scenario_has_seed", "MAX_RUNS"]

MAX_RUNS = 1_000_000  # runs in one sweep (each point is held in memory; split larger ones)


@dataclass(frozen=True)
class SweepPoint:
    """One run: the grid values that make it, its seed, and the whole scenario."""

    parameters: tuple[tuple[str, str], ...]  # (field, value as written in the CSV)
    seed: int
    scenario_json: str  # dataclasses.asdict(scenario) as JSON: the row's ``scenario``
    task_json: str  # the fields that differ from the defaults: what a worker receives

    @property
    def key(self) -> tuple[str, str]:
        """Identifies the run in a results file: the scenario and the seed."""
        return (self.scenario_json, str(self.seed))

    def describe(self) -> str:
        return " ".join(f"{f}={v}" for f, v in (*self.parameters, ("seed", self.seed)))


@dataclass(frozen=True)
class SweepPlan:
    fields: tuple[str, ...]  # the swept fields, in --grid order
    seeds: int
    seeded: bool  # the Scenario has a seed field: each seed is its own simulation
    points: tuple[SweepPoint, ...]  # grid product (first axis slowest), seeds innermost

    @property
    def columns(self) -> tuple[str, ...]:
        return (*self.fields, "seed", *METRIC_COLUMNS, "scenario")

    @property
    def num_grid_points(self) -> int:
        return len(self.points) // self.seeds


def scenario_has_seed() -> bool:
    return "seed" in {f.name for f in dataclasses.fields(Scenario)}


def plan_sweep(
    source: str | Path | None,
    overrides: Sequence[str],
    grids: Sequence[GridAxis],
    *,
    seeds: int = 1,
) -> SweepPlan:
    """Every run of the sweep; raises :class:`ScenarioError` for anything invalid."""
    if isinstance(seeds, bool) or not isinstance(seeds, int) or seeds < 1:
        raise ScenarioError(f"--seeds: must be an integer >= 1, got {seeds!r}")
    seeded = scenario_has_seed()
    fields = [axis.field for axis in grids]
    repeated = next((f for i, f in enumerate(fields) if f in fields[:i]), None)
    if repeated:
        raise ScenarioError(f"--grid {repeated}: the field is given twice")
    set_fields = {item.split("=", 1)[0].strip() for item in overrides}
    both = next((f for f in fields if f in set_fields), None)
    if both:
        raise ScenarioError(f"--grid {both}: the field is also given by --set")
    if seeded and "seed" in {*fields, *set_fields}:
        raise ScenarioError("seed: a sweep sets each run's seed; use --seeds N (seeds 0 … N-1)")
    runs = seeds
    for axis in grids:
        runs *= len(axis.values)
    if runs > MAX_RUNS:
        raise ScenarioError(f"--grid: more than {MAX_RUNS} runs, got {runs}")

    load_scenario(source, overrides)  # the base must be valid before any grid point
    defaults = dataclasses.asdict(Scenario())
    points, seen = [], {}
    for combination in itertools.product(*(axis.overrides() for axis in grids)):
        where = " ".join(combination) or "(no grid)"
        for seed in range(seeds):
            if seed == 0 or seeded:  # without a seed field the seeds share one scenario
                seed_override = [f"seed={seed}"] if seeded else []
                try:
                    scenario = load_scenario(source, [*overrides, *combination, *seed_override])
                except ScenarioError as error:
                    raise ScenarioError(f"--grid {where}: {error}") from None
                fields_of_run = dataclasses.asdict(scenario)
                scenario_json = _json(fields_of_run)
                task_json = _json(_changed(fields_of_run, defaults))
                parameters = tuple((f, _cell(_field_value(scenario, f))) for f in fields)
            if seed == 0:
                if scenario_json in seen:
                    raise ScenarioError(
                        f"--grid: {seen[scenario_json]} and {where} are the same scenario"
                    )
                seen[scenario_json] = where
            points.append(SweepPoint(parameters, seed, scenario_json, task_json))
    return SweepPlan(tuple(fields), seeds, seeded, tuple(points))


def _json(data: dict) -> str:
    return json.dumps(data, sort_keys=True, separators=(",", ":"))


def _changed(data: dict, defaults: dict) -> dict:
    """The entries of ``data`` (nested mappings entry by entry) that differ from
    ``defaults``: the same scenario, but a worker checks a few fields, not every one
    (checking the whole of it costs as much as a tenth of a 20 s run)."""
    changed = {}
    for key, value in data.items():
        default = defaults.get(key)
        if isinstance(value, dict) and isinstance(default, dict):
            value = _changed(value, default)
            if value:
                changed[key] = value
        elif value != default or type(value) is not type(default):
            changed[key] = value
    return changed


def _field_value(scenario: Scenario, field: str):
    """The value of a field, nested ones named with dots (``predictor_options.alpha``)."""
    value = scenario
    for part in field.split("."):
        value = getattr(value, part)
    return value


def _cell(value) -> str:
    """A field's value as the results CSV shows it: one-axis lists as their number."""
    if isinstance(value, list) and len(value) == 1:
        value = value[0]
    if isinstance(value, float):
        return repr(value)
    if isinstance(value, str):
        return value
    return json.dumps(value)  # int, None (null), a list of numbers
