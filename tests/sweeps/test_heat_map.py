"""heat_map and plot-sweep: the map of a sweep over two fields, with the analytic limit."""

import json
import sys
import types

import numpy as np
import pytest

from vs_drake.cli import main
from vs_drake.figures.sweep_heat_map import plot_heat_map
from vs_drake.scenario import ScenarioError
from vs_drake.sweeps.heat_map import heat_map
from vs_drake.sweeps.results_file import ResultsFile
from vs_drake.sweeps.run_point import run_point

TH = 0.04  # s, Fig. 5's T_h


@pytest.fixture(scope="module")
def results(plan, tmp_path_factory):
    """The small sweep's results file (K = 10, 30, 50 x proposed, corke x 2 seeds)."""
    out = tmp_path_factory.mktemp("heat_map") / "results.csv"
    figures = {}
    with ResultsFile(out, plan) as file:
        for point in plan.points:
            key = point.scenario_json  # the seeds share a scenario: one simulation is enough
            figures[key] = figures.get(key) or run_point(point.scenario_json)
            file.append(point, figures[key])
    return out


@pytest.fixture
def stand_in_analysis(monkeypatch):
    """A stand-in vs_drake.analysis until the real one is on main: the paper's d = 2 limits
    of the discrete kinematic framework (K·T_h = 2 proposed, 0.618 Corke), and the calls."""
    calls = []

    def k_max(scheme, *, Th, d, n=1, robot="integrator", numerator, denominator, Kd, kv):
        calls.append(dict(scheme=scheme, Th=Th, d=d, n=n, robot=robot, numerator=numerator,
                          denominator=denominator, Kd=Kd, kv=kv))  # fmt: skip
        return {"proposed": 2.0, "corke": 0.618}[scheme] / Th

    module = types.ModuleType("vs_drake.analysis")
    module.k_max = k_max
    monkeypatch.setitem(sys.modules, "vs_drake.analysis", module)
    return calls


@pytest.fixture
def no_analysis(monkeypatch):
    monkeypatch.setitem(sys.modules, "vs_drake.analysis", None)  # import raises ImportError


def test_cells_gather_the_seeds_of_each_point(results, in_process_figures, plan, no_analysis):
    data = heat_map(results, x="K", y="scheme")
    assert data.x_values == (10.0, 30.0, 50.0) and data.y_values == ("proposed", "corke")
    assert np.all(data.runs == 2)
    for point in plan.points:
        values = dict(point.parameters)
        cell = (data.y_values.index(values["scheme"]), data.x_values.index(float(values["K"])))
        expected = float(in_process_figures[point.key]["max_abs_error_last_5s"])
        assert np.isnan(expected) or data.error_m[cell] == expected
        assert data.gain[cell] == float(values["K"])
    # Eq. (32) and Fig. 5c/d: proposed stable for K·T_h < 2 (marginal at 2), Corke for < 0.618.
    np.testing.assert_array_equal(data.stable, [[1, 1, 0], [1, 0, 0]])
    np.testing.assert_array_equal(data.marginal, [[0, 0, 1], [0, 0, 0]])
    assert data.diverged[1, 2] == 1 and np.isnan(data.error_m[1, 2])  # Corke, K·T_h = 2
    assert not data.failed.any() and not data.saturated
    assert data.analytic_k_max is None and "not available" in data.analytic_note


def test_other_swept_fields_must_be_fixed_by_where(results, no_analysis):
    with pytest.raises(ScenarioError, match="the rows vary scheme too .* --where scheme=VALUE"):
        heat_map(results, x="K", y="seed")
    data = heat_map(results, x="K", y="seed", where=["scheme=corke"])
    assert data.y_values == (0.0, 1.0) and np.all(data.runs == 1)
    with pytest.raises(ScenarioError, match="no rows to plot"):
        heat_map(results, x="K", y="seed", where=["scheme=pd"])
    with pytest.raises(ScenarioError, match="--x: 'Th' is not swept here"):
        heat_map(results, x="Th", y="K")


def test_analytic_limit_per_cell_from_k_max(results, plan, stand_in_analysis):
    data = heat_map(results, x="K", y="scheme")
    np.testing.assert_allclose(data.analytic_k_max, [[2 / TH] * 3, [0.618 / TH] * 3])
    assert data.analytic_note == "analytic K_max from vs_drake.analysis.k_max"
    scenario = json.loads(plan.points[0].scenario_json)
    assert stand_in_analysis == [  # once per distinct loop, the scenario's own fields
        dict(
            scheme=s,
            Th=TH,
            d=2,
            n=1,
            robot="integrator",
            Kd=0.0,
            kv=1.0,
            numerator=tuple(scenario["low_level_numerator"]),
            denominator=tuple(scenario["low_level_denominator"]),
        )  # fmt: skip
        for s in ("proposed", "corke")
    ]


def test_plot_draws_the_limit_where_there_is_one(results, tmp_path, stand_in_analysis):
    notes = plot_heat_map(heat_map(results, x="K", y="scheme"), tmp_path / "k.png")
    assert notes == ["analytic K_max: analytic K_max from vs_drake.analysis.k_max"]
    borders = heat_map(results, x="seed", y="scheme", where=["K=30"])  # K is no axis
    notes = plot_heat_map(borders, tmp_path / "cells.svg")
    assert notes[0].startswith("analytic limit K < K_max (cell borders)")
    assert (tmp_path / "k.png").stat().st_size > 10_000
    assert (tmp_path / "cells.svg").read_text().lstrip().startswith("<?xml")


def test_plot_without_the_analysis_says_so(results, tmp_path, no_analysis):
    notes = plot_heat_map(heat_map(results, x="K", y="scheme"), tmp_path / "map.png")
    assert notes == ["no analytic limit: vs_drake.analysis (k_max) is not available"]
    assert (tmp_path / "map.png").stat().st_size > 10_000


def test_simulated_map_agrees_with_the_real_analysis(results):
    try:
        from vs_drake.analysis import k_max  # noqa: F401  (on main with the analysis issue)
    except ImportError:
        pytest.skip("vs_drake.analysis.k_max is not available yet")
    data = heat_map(results, x="K", y="scheme")
    clear = np.abs(data.gain / data.analytic_k_max - 1) > 0.02  # away from the limit itself
    assert clear.sum() >= 4
    np.testing.assert_array_equal(
        (data.stable == 1)[clear], (data.gain < data.analytic_k_max)[clear]
    )


def test_plot_sweep_command(results, tmp_path, capsys, no_analysis):
    out = tmp_path / "map.png"
    assert main(["plot-sweep", str(results), "--x", "K", "--y", "scheme", "--out", str(out)]) == 0
    assert out.stat().st_size > 10_000
    assert "no analytic limit" in capsys.readouterr().err


@pytest.mark.parametrize(
    "args,message",
    [
        (["--x", "nope"], "--x: 'nope' is not swept here"),
        (["--where", "Th"], "--where: expected FIELD=VALUE with a swept field"),
        (["--out", "{tmp}/map.jpgx"], "--out: unknown image type '.jpgx'"),
    ],
)
def test_bad_plot_sweep_is_one_line_exit_2_and_no_output(results, tmp_path, capsys, args, message):
    args = [a.replace("{tmp}", str(tmp_path)) for a in args]
    out = [] if "--out" in args else ["--out", str(tmp_path / "map.png")]
    assert main(["plot-sweep", str(results), *args, *out]) == 2
    lines = capsys.readouterr().err.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith("vs-drake: error: ") and message in lines[0]
    assert list(tmp_path.iterdir()) == []


def test_a_missing_results_file_is_one_line_exit_2(tmp_path, capsys):
    assert main(["plot-sweep", str(tmp_path / "missing.csv")]) == 2
    assert "missing.csv': cannot read" in capsys.readouterr().err
    assert list(tmp_path.iterdir()) == []
