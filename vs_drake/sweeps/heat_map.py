"""A sweep's results over two swept fields: the data of a stability / steady-state map.

Each cell gathers the runs with one (x, y) pair (its seeds): the median over them of
max |error| over the last 5 s (runs that diverged have none), and the fraction of
runs judged stable, marginal or unstable, that diverged, or that raised. Every other
swept field must take one value in the rows kept (``where`` picks a slice).

Where ``vs_drake.analysis`` provides ``k_max`` (the supremum of the stable gains of
the linear loop, Section 3), each cell also gets the analytic K_max of its scenario,
so a plot can draw the analytic stability limit over the simulated map. Without
that module the map is drawn alone and :attr:`HeatMap.analytic_note` says why.
"""

from __future__ import annotations

import json
import math
from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from vs_drake.scenario import ScenarioError
from vs_drake.sweeps.results_file import read_results

__all__ = ["HeatMap", "heat_map", "analytic_k_max"]


@dataclass(frozen=True)
class HeatMap:
    x_field: str
    y_field: str
    x_values: tuple  # floats, ascending, if every value is a number; else texts as found
    y_values: tuple
    runs: np.ndarray  # (len(y), len(x)) runs per cell
    error_m: np.ndarray  # median of max |error| over the last 5 s; nan where none
    stable: np.ndarray  # fraction of the cell's runs: verdict stable
    marginal: np.ndarray  # verdict marginal
    unstable: np.ndarray  # verdict unstable (diverged or not)
    diverged: np.ndarray  # diverged
    failed: np.ndarray  # raised (error rows)
    gain: np.ndarray  # K of the cell's scenario (1/s)
    analytic_k_max: np.ndarray | None  # K_max of the cell's scenario; None if unavailable
    analytic_note: str  # where the analytic limit comes from, or why there is none
    saturated: bool  # some scenario saturates: the analytic (linear) limit is indicative

    @property
    def numeric_x(self) -> bool:
        return all(isinstance(v, float) for v in self.x_values)

    @property
    def numeric_y(self) -> bool:
        return all(isinstance(v, float) for v in self.y_values)


def heat_map(
    path: str | Path, *, x: str | None = None, y: str | None = None, where: Sequence[str] = ()
) -> HeatMap:
    """Reads a results CSV into a map over ``x`` × ``y`` (default: the first two swept
    fields, or the first and ``seed``). Raises :class:`ScenarioError` on a bad choice."""
    fields, rows = read_results(path)
    axes = (*fields, "seed")
    if len(axes) < 2:
        raise ScenarioError(f"{str(path)!r}: sweeps only seed; a map needs two fields")
    x = x or next(a for a in axes if a != y)
    y = y or next(a for a in axes if a != x)
    for flag, name in (("--x", x), ("--y", y)):
        if name not in axes:
            raise ScenarioError(f"{flag}: {name!r} is not swept here (swept: {', '.join(axes)})")
    if x == y:
        raise ScenarioError(f"--x and --y: both are {x!r}")
    rows = _select(rows, fields, where)
    for name in fields:
        values = sorted({row[name] for row in rows})
        if name not in (x, y) and len(values) > 1:
            raise ScenarioError(
                f"the rows vary {name} too ({', '.join(values[:5])}"
                f"{' …' if len(values) > 5 else ''}), not only {x} and {y};"
                f" pick one with --where {name}=VALUE"
            )
    if not rows:
        raise ScenarioError(f"{str(path)!r}: no rows to plot")
    x_values, y_values = _axis([r[x] for r in rows]), _axis([r[y] for r in rows])
    shape = (len(y_values), len(x_values))
    cells: dict[tuple[int, int], list[dict]] = {}
    for row in rows:
        index = (y_values.index(_value(row[y])), x_values.index(_value(row[x])))
        cells.setdefault(index, []).append(row)

    runs, error = np.zeros(shape, int), np.full(shape, np.nan)
    fractions = {k: np.zeros(shape) for k in ("stable", "marginal", "unstable", "diverged")}
    failed, gain = np.zeros(shape), np.full(shape, np.nan)
    scenarios: dict[tuple[int, int], dict] = {}
    for index, cell in cells.items():
        runs[index] = len(cell)
        errors = [float(r["max_abs_error_last_5s"]) for r in cell if r["verdict"] != "error"]
        finite = [e for e in errors if math.isfinite(e)]
        error[index] = float(np.median(finite)) if finite else np.nan
        for verdict in ("stable", "marginal", "unstable"):
            fractions[verdict][index] = np.mean([r["verdict"] == verdict for r in cell])
        fractions["diverged"][index] = np.mean([r["diverged_at"] != "" for r in cell])
        failed[index] = np.mean([r["verdict"] == "error" for r in cell])
        scenarios[index] = json.loads(cell[0]["scenario"])
        gain[index] = _gain(scenarios[index])
    limit, note = analytic_k_max(scenarios, shape)
    return HeatMap(
        x_field=x,
        y_field=y,
        x_values=tuple(x_values),
        y_values=tuple(y_values),
        runs=runs,
        error_m=error,
        failed=failed,
        gain=gain,
        analytic_k_max=limit,
        analytic_note=note,
        saturated=any(s.get("saturation") is not None for s in scenarios.values()),
        **fractions,
    )


def analytic_k_max(scenarios: dict, shape: tuple[int, int]) -> tuple[np.ndarray | None, str]:
    """K_max from ``vs_drake.analysis.k_max`` for each cell's scenario, and a note."""
    try:
        from vs_drake.analysis import k_max
    except ImportError:
        return None, "no analytic limit: vs_drake.analysis (k_max) is not available"
    limit, cache, failures = np.full(shape, np.nan), {}, []
    for index, scenario in scenarios.items():
        try:
            scheme, keywords = _k_max_arguments(scenario)
            key = json.dumps([scheme, keywords], sort_keys=True)
            if key not in cache:
                cache[key] = float(k_max(scheme, **keywords))
            limit[index] = cache[key]
        except (ValueError, NotImplementedError, ArithmeticError) as error:
            failures.append(f"{type(error).__name__}: {error}")
    note = "analytic K_max from vs_drake.analysis.k_max"
    if failures:
        note += f" (none for {len(failures)} cell(s): {failures[0]})"
    if any(s.get("predictor", "perfect") != "perfect" for s in scenarios.values()):
        note += "; it assumes the perfect predictor (Assumption 1)"
    return limit, note


def _k_max_arguments(scenario: dict) -> tuple[str, dict]:
    """The scenario's fields as ``k_max(scheme, *, Th, d, n, robot, numerator, ...)`` takes
    them (as ``vs_drake.analysis.loop_spec_from_scenario`` reads a Scenario): n counts
    for the transfer_function robot only; one gain per axis is a ValueError."""
    for name in ("K", "Kd"):
        if len(scenario[name]) != 1:
            raise ValueError(f"{name} must be one number for the analysis, got {scenario[name]}")
    return scenario["scheme"], dict(
        Th=float(scenario["Th"]),
        d=int(scenario["d"]),
        n=int(scenario["n"]) if scenario["robot"] == "transfer_function" else 1,
        robot=scenario["robot"],
        numerator=tuple(scenario["low_level_numerator"]),
        denominator=tuple(scenario["low_level_denominator"]),
        Kd=float(scenario["Kd"][0]),
        kv=float(scenario["kv"]),
    )


def _gain(scenario: dict) -> float:
    """K of a single-gain scenario (1/s); nan for one gain per axis."""
    return float(scenario["K"][0]) if len(scenario["K"]) == 1 else math.nan


def _select(rows: list[dict], fields: Sequence[str], where: Sequence[str]) -> list[dict]:
    for item in where:
        name, _, text = item.partition("=")
        name = name.strip()
        if name not in (*fields, "seed") or not _:
            raise ScenarioError(
                f"--where: expected FIELD=VALUE with a swept field ({', '.join(fields)}),"
                f" got {item!r}"
            )
        wanted = _value(text.strip())
        rows = [row for row in rows if _value(row[name]) == wanted]
    return rows


def _value(text: str):
    """A cell as a number where it is one (so 10 and 10.0 match), else its text."""
    try:
        return float(text)
    except ValueError:
        return text


def _axis(cells: list[str]) -> list:
    values = list(dict.fromkeys(_value(c) for c in cells))
    if all(isinstance(v, float) for v in values):
        return sorted(values)
    return values
