"""The vs-drake command line, run as a user would (a subprocess) and in-process."""

import csv
import json

import numpy as np
import pytest
from cli_runner import run_cli

from vs_drake.analysis import k_max
from vs_drake.cli import main
from vs_drake.scenario import load_scenario
from vs_drake.simulate import CSV_COLUMNS, simulate


def test_help_lists_the_commands():
    completed = run_cli("--help")
    assert completed.returncode == 0
    commands = ("simulate", "analyze", "reproduce", "diagram", "scenarios", "sweep", "plot-sweep")
    for command in commands:
        assert command in completed.stdout


def test_simulate_writes_one_row_per_sample(tmp_path):
    out = tmp_path / "run.csv"
    completed = run_cli("simulate", "fig6c", "--set", "scheme=corke", "--csv", str(out))
    assert completed.returncode == 0, completed.stderr
    with out.open() as stream:
        rows = list(csv.reader(stream))
    assert tuple(rows[0]) == CSV_COLUMNS
    data = np.array(rows[1:], dtype=float)
    assert tuple(rows[0]) == ("t", "x_t", "x_r", "dx", "dx_ref", "u", "xt_hat", "xt_hat_error")
    assert data.shape == (751, 8)  # 0 … 30 s inclusive at T_h = 0.04 s
    reference = simulate(load_scenario("fig6c", ["scheme=corke"]))
    np.testing.assert_array_equal(data[:, 0], reference.t)
    np.testing.assert_array_equal(data[:, 2], reference.x_r)  # repr() round-trips floats
    np.testing.assert_array_equal(data[:, 3], data[:, 1] - data[:, 2])
    np.testing.assert_array_equal(data[:, 5], reference.u)
    np.testing.assert_array_equal(data[:, 6], reference.predicted_target)
    np.testing.assert_array_equal(data[:, 7], data[:, 6] - data[:, 1])


def test_simulate_csv_has_the_prediction_error_of_a_real_predictor(tmp_path):
    out = tmp_path / "run.csv"
    overrides = ["predictor=alpha_beta", "t_final=2", "target=2*sin(pi/2*t)"]
    args = [item for override in overrides for item in ("--set", override)]
    completed = run_cli("simulate", "fig6c", *args, "--csv", str(out))
    assert completed.returncode == 0, completed.stderr
    data = np.array(list(csv.reader(out.open()))[1:], dtype=float)
    truth = 2 * np.sin(np.pi / 2 * data[:, 0])
    np.testing.assert_allclose(data[:, 1], truth, rtol=0, atol=1e-12)
    np.testing.assert_array_equal(data[:, 7], data[:, 6] - data[:, 1])
    assert np.max(np.abs(data[:, 7])) > 1e-3  # an α-β filter is not an oracle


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
        (["analyze", "--set", "d=-1"], "d: must be an integer in [0, 10000], got -1"),
        (["analyze", "nope.yaml", "--json"], "no such file or packaged scenario 'nope.yaml'"),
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


def test_analyze_prints_poles_limit_and_error_classes(capsys):
    assert main(["analyze", "fig5c", "--set", "scheme=corke", "--set", "K=10"]) == 0
    text = capsys.readouterr().out
    assert "K_max: 15.4508 1/s (K_max·T_h = 0.618034)" in text  # Fig. 5c
    assert "spectral radius: " in text and "(stable)" in text
    assert text.count("|z| = ") == 3  # z³ − z² + K T_h: three poles
    lines = {line.split()[0]: line.split()[1:] for line in text.splitlines() if line.strip()}
    assert lines["x_t"] == ["0", "0", "0.012"]  # T_h (d + 1)/K per m/s² (Prop. 3)


def test_analyze_json_is_the_library_report():
    completed = run_cli("analyze", "fig6b", "--set", "scheme=corke", "--json")
    assert completed.returncode == 0, completed.stderr
    report = json.loads(completed.stdout)
    limit = k_max("corke", Th=0.04, d=2, n=2, robot="transfer_function")
    assert report["k_max"] == pytest.approx(limit, rel=1e-12)
    assert report["stable"] is False and report["spectral_radius"] > 1  # Fig. 6b: Corke unstable
    assert len(report["poles"]) == 5
    assert report["steady_state_error"]["target"]["velocity"] is None  # unstable: no e(∞)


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


def test_help_lists_every_figure():
    from vs_drake.cli import FIGURE_NAMES
    from vs_drake.figures import FIGURES

    assert tuple(FIGURES) == FIGURE_NAMES
