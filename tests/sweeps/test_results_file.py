"""The results CSV: appended row by row, resumed, checked against the sweep, locked."""

import csv

import pytest
from sweep_cases import small_plan

from vs_drake.scenario import ScenarioError
from vs_drake.sweeps.grid import parse_grid
from vs_drake.sweeps.plan import plan_sweep
from vs_drake.sweeps.results_file import ResultsFile, read_results
from vs_drake.sweeps.run_point import failed_run


def figures(label="x"):
    return failed_run(label, wall_s=0.5)  # any figures do: the file does not judge them


def rows_of(path):
    with open(path, newline="") as stream:
        return list(csv.reader(stream))


def test_a_new_file_has_the_header_and_gains_one_flushed_row_per_append(tmp_path):
    plan, out = small_plan(), tmp_path / "r.csv"
    with ResultsFile(out, plan) as results:
        assert rows_of(out) == [list(plan.columns)]
        for count, point in enumerate(plan.points[:3], start=1):
            results.append(point, figures())
            assert len(rows_of(out)) == 1 + count  # on disk before the next run
    header, *rows = rows_of(out)
    first = dict(zip(header, rows[0], strict=True))
    assert first["K"] == "10.0" and first["scheme"] == "proposed" and first["seed"] == "0"
    assert first["scenario"] == plan.points[0].scenario_json and first["error"] == "x"


def test_resume_skips_the_runs_in_the_file(tmp_path):
    plan, out = small_plan(), tmp_path / "r.csv"
    done = [plan.points[i] for i in (0, 3, 4)]
    with ResultsFile(out, plan) as results:
        for point in done:
            results.append(point, figures())
    with ResultsFile(out, plan) as results:
        assert results.rows_before == 3
        assert results.pending() == [p for p in plan.points if p not in done]


def test_a_torn_last_line_is_dropped_on_resume(tmp_path):
    plan, out = small_plan(), tmp_path / "r.csv"
    with ResultsFile(out, plan) as results:
        results.append(plan.points[0], figures("kept"))
    complete = out.read_bytes()
    out.write_bytes(complete + b"10.0,proposed,1,,err")  # killed in the middle of a write
    with ResultsFile(out, plan) as results:
        assert [p.key for p in results.pending()] == [p.key for p in plan.points[1:]]
        assert out.read_bytes() == complete
        results.append(plan.points[1], figures("after"))
    assert [row[plan.columns.index("error")] for row in rows_of(out)[1:]] == ["kept", "after"]


def test_finish_rewrites_in_plan_order_once_everything_is_done(tmp_path):
    plan, out = small_plan(), tmp_path / "r.csv"
    with ResultsFile(out, plan) as results:
        for point in reversed(plan.points[1:]):
            results.append(point, figures())
        assert results.finish() is False  # one run missing: the file stays as it is
        results.append(plan.points[0], figures())
        assert results.finish() is True
    scenario, seed = plan.columns.index("scenario"), plan.columns.index("seed")
    keys = [(row[scenario], row[seed]) for row in rows_of(out)[1:]]
    assert keys == [p.key for p in plan.points]


def test_another_sweeps_file_is_refused_and_left_alone(tmp_path):
    out = tmp_path / "r.csv"
    out.write_text("t,x_t,x_r\n0.0,1.0,2.0\n")
    with pytest.raises(ScenarioError, match="holds something else than this sweep"):
        ResultsFile(out, small_plan()).__enter__()
    assert out.read_text() == "t,x_t,x_r\n0.0,1.0,2.0\n"


def test_same_parameters_from_another_scenario_are_refused(tmp_path):
    plan, out = small_plan(), tmp_path / "r.csv"
    with ResultsFile(out, plan) as results:
        results.append(plan.points[0], figures())
    other = plan_sweep(
        "fig5a", ["t_final=4"], [parse_grid("K=10:50:3"), parse_grid("scheme=proposed,corke")]
    )
    with pytest.raises(ScenarioError, match="K=10.0 scheme=proposed seed=0 was run with another"):
        ResultsFile(out, other).__enter__()


def test_two_sweeps_cannot_write_one_file(tmp_path):
    plan, out = small_plan(), tmp_path / "r.csv"
    with ResultsFile(out, plan), pytest.raises(ScenarioError, match="another sweep is writing"):
        ResultsFile(out, plan).__enter__()


def test_read_results_gives_the_swept_fields_and_rows(tmp_path):
    plan, out = small_plan(), tmp_path / "r.csv"
    with ResultsFile(out, plan) as results:
        results.append(plan.points[4], figures())  # K = 30, proposed, seed 0
    fields, rows = read_results(out)
    assert fields == ("K", "scheme") and len(rows) == 1 and rows[0]["K"] == "30.0"
    (tmp_path / "bad.csv").write_text("a,b\n1,2\n")
    with pytest.raises(ScenarioError, match="not a sweep results file"):
        read_results(tmp_path / "bad.csv")
