"""The vs-drake command line, run as a user would (a subprocess) and in-process."""

import csv
import subprocess
import sys

import numpy as np
import pytest

from vs_drake.cli import main
from vs_drake.scenario import load_scenario
from vs_drake.simulate import CSV_COLUMNS, simulate


def run_cli(*args, cwd=None):
    return subprocess.run(
        [sys.executable, "-m", "vs_drake.cli", *args],
        capture_output=True,
        text=True,
        cwd=cwd,
        timeout=300,
    )


def test_help_lists_the_commands():
    completed = run_cli("--help")
    assert completed.returncode == 0
    for command in ("simulate", "reproduce", "diagram", "scenarios", "sweep", "plot-sweep"):
        assert command in completed.stdout


def test_simulate_writes_one_row_per_sample(tmp_path):
    out = tmp_path / "run.csv"
    completed = run_cli("simulate", "fig6c", "--set", "scheme=corke", "--csv", str(out))
    assert completed.returncode == 0, completed.stderr
    with out.open() as stream:
        rows = list(csv.reader(stream))
    assert tuple(rows[0]) == CSV_COLUMNS
    data = np.array(rows[1:], dtype=float)
    assert data.shape == (751, 6)  # 0 … 30 s inclusive at T_h = 0.04 s
    reference = simulate(load_scenario("fig6c", ["scheme=corke"]))
    np.testing.assert_array_equal(data[:, 0], reference.t)
    np.testing.assert_array_equal(data[:, 2], reference.x_r)  # repr() round-trips floats
    np.testing.assert_array_equal(data[:, 3], data[:, 1] - data[:, 2])
    np.testing.assert_array_equal(data[:, 5], reference.u)


def test_simulate_reports_divergence_and_keeps_the_rows(tmp_path):
    out = tmp_path / "diverged.csv"
    completed = run_cli("simulate", "fig5d", "--set", "scheme=corke", "--csv", str(out))
    assert completed.returncode == 0
    assert "diverged at t=" in completed.stderr
    rows = list(csv.reader(out.open()))
    assert 2 < len(rows) < 501
    assert abs(float(rows[-1][2])) > 1e5  # the last kept row is on its way out


@pytest.mark.parametrize(
    "args,message",
    [
        (["simulate", "--set", "scheme=nope"], "scheme: must be one of"),
        (["simulate", "--set", "d=-1"], "d: must be an integer in [0, 10000], got -1"),
        (["simulate", "--set", "d=0.5"], "d: expected an integer, got 0.5"),
        (["simulate", "--set", "n=0"], "n: must be an integer in [1, 10000], got 0"),
        (["simulate", "--set", "Th=0"], "Th: must be > 0"),
        (["simulate", "--set", "K=nan"], "K: must be finite"),
        (["simulate", "--set", "colour=red"], "--set: unknown field 'colour'"),
        (["simulate", "--set", "target=exec('1')"], "target: unknown name 'exec'"),
        (["simulate", "--set", "target=2*(t"], "target: missing ')'"),
        (["simulate", "missing.yaml"], "no such file or packaged scenario 'missing.yaml'"),
        (["reproduce", "fig99"], "figure: unknown 'fig99'"),
        (["diagram", "fig6c"], "give --dot FILE"),
    ],
)
def test_bad_input_is_one_line_exit_2_and_no_output(tmp_path, args, message):
    out = tmp_path / "out.csv"
    extra = ["--csv", str(out)] if args[0] == "simulate" else []
    extra += ["--out", str(tmp_path / "figs")] if args[0] == "reproduce" else []
    completed = run_cli(*args, *extra)
    assert completed.returncode == 2
    lines = completed.stderr.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith("vs-drake: error: "), completed.stderr
    assert message in lines[0]
    assert list(tmp_path.iterdir()) == []


def test_bad_input_in_process_returns_2(capsys):
    assert main(["simulate", "--set", "kv=0"]) == 2
    assert "kv: must be non-zero" in capsys.readouterr().err


def test_diagram_writes_dot(tmp_path):
    out = tmp_path / "loop.dot"
    assert main(["diagram", "fig6c", "--set", "scheme=corke", "--dot", str(out)]) == 0
    text = out.read_text()
    assert text.startswith("digraph")
    for name in (
        "camera_delay",
        "controller",
        "command_hold",
        "low_level",
        "target_reconstruction",
    ):
        assert f"name={name}" in text


def test_reproduce_quick_writes_figures_and_summary(tmp_path):
    completed = run_cli("reproduce", "fig6", "--quick", "--out", str(tmp_path))
    assert completed.returncode == 0, completed.stderr
    assert (tmp_path / "fig6.png").stat().st_size > 10_000
    rows = list(csv.DictReader((tmp_path / "summary.csv").open()))
    assert [(r["panel"], r["scheme"]) for r in rows] == [
        (p, s) for p in "abcd" for s in ("proposed", "corke")
    ]
    assert {r["verdict"] for r in rows} <= {"stable", "marginal", "unstable"}


def test_scenarios_lists_the_packaged_ones():
    completed = run_cli("scenarios")
    assert completed.returncode == 0
    assert "fig6c" in completed.stdout and "Fig. 6c" in completed.stdout
