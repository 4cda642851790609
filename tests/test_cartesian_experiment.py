"""The Section 6 experiment diagram: integration accuracy, Figs. 10–12, CSV and replay."""

import csv

import numpy as np
import pytest
from cli_runner import run_cli

from vs_drake.cartesian_experiment import simulate_velocity_step
from vs_drake.figures import fig11, fig12
from vs_drake.figures.turntable_panels import TRACKING_RMS_M, turntable_metrics
from vs_drake.scenario import load_scenario
from vs_drake.simulate import simulate


@pytest.mark.parametrize("encoder", ["7.67e-6", "0"])
def test_fixed_step_rk2_matches_a_tight_tolerance_reference(encoder):
    """One RK2 step per 1 ms PI period against error-controlled RK3 at accuracy 1e-12."""
    base = ["t_final=2", f"cartesian.encoder_resolution_m={encoder}"]
    default = simulate(load_scenario("fig11", base))
    reference = simulate(
        load_scenario(
            "fig11",
            base
            + ["cartesian.integration_scheme=runge_kutta3", "cartesian.integration_accuracy=1e-12"],
        )
    )
    difference = np.max(np.abs(default.x_r - reference.x_r))
    # Below one encoder count (7.67 µm): integration error does not show in what the
    # controllers read.
    assert difference < 7.67e-6
    assert np.ptp(default.x_r[:, 1]) > 0.1  # the robot moved


def test_runs_are_reproducible():
    first = simulate(load_scenario("fig12", ["scheme=corke", "t_final=2"]))
    second = simulate(load_scenario("fig12", ["scheme=corke", "t_final=2"]))
    np.testing.assert_array_equal(first.x_r, second.x_r)
    np.testing.assert_array_equal(first.u, second.u)


@pytest.mark.parametrize("axis,paper_s", [(0, 0.33), (1, 0.25)])
def test_fig10_velocity_step_settles_like_the_paper(axis, paper_s):
    step = simulate_velocity_step(load_scenario("fig11"), axis=axis, speed_mps=0.7)
    assert step.settling_time() == pytest.approx(paper_s, rel=0.1)  # Section 6.2, Fig. 10
    assert step.velocity[-1] == pytest.approx(0.7, rel=1e-3)
    # The measured velocity is noisy (quantised encoder) but follows the true one.
    assert 0 < np.std(step.estimated_velocity[-200:] - step.velocity[-200:]) < 0.01


def test_fig11_both_schemes_track():
    for scheme in ("proposed", "corke"):
        metrics = turntable_metrics(simulate(load_scenario("fig11", [f"scheme={scheme}"])))
        assert not metrics.diverged
        assert np.all(metrics.rms_error < TRACKING_RMS_M), (scheme, metrics.rms_error)
        assert np.all(metrics.saturated_fraction == 0.0)


def test_fig12_proposed_tracks_corke_switches_between_the_limits():
    proposed = turntable_metrics(simulate(load_scenario("fig12", ["scheme=proposed"])))
    corke_result = simulate(load_scenario("fig12", ["scheme=corke"]))
    corke = turntable_metrics(corke_result)
    assert np.all(proposed.rms_error < TRACKING_RMS_M)
    assert np.all(proposed.saturated_fraction == 0.0)
    assert np.all(corke.rms_error > TRACKING_RMS_M)  # "permanently significant" error
    assert np.all(corke.saturated_fraction > 0.25)
    last = corke_result.t >= corke_result.t[-1] - 2.5
    command = corke_result.u[last]
    assert command.max() == pytest.approx(1.5) and command.min() == pytest.approx(-1.5)


def test_figure_modules_write_their_pngs(tmp_path):
    for module in (fig11, fig12):
        rows = module.run(tmp_path, quick=True)
        assert {row["panel"] for row in rows} == {"x", "y"}
    assert (tmp_path / "fig11.png").stat().st_size > 10_000
    assert (tmp_path / "fig12.png").stat().st_size > 10_000


def test_cli_writes_per_axis_csv_and_a_meshcat_replay(tmp_path):
    out, html = tmp_path / "run.csv", tmp_path / "replay.html"
    completed = run_cli(
        "simulate", "fig11", "--set", "t_final=1", "--csv", str(out), "--meshcat-html", str(html)
    )
    assert completed.returncode == 0, completed.stderr
    rows = list(csv.reader(out.open()))
    per_axis = ["x_t", "x_r", "dx", "dx_ref", "u", "xt_hat", "xt_hat_error"]
    assert rows[0] == ["t"] + [f"{name}_{axis}" for axis in "xy" for name in per_axis]
    assert len(rows) == 1 + 26
    data = np.array(rows[1:], dtype=float)
    np.testing.assert_allclose(np.hypot(data[:, 1], data[:, 8]), 0.177, atol=1e-9)  # the marker
    # The perfect predictor: x̂_t = x_t, so the prediction error columns are 0.
    np.testing.assert_array_equal(data[:, [7, 14]], 0.0)
    text = html.read_text()
    assert text.lstrip().lower().startswith("<!doctype html") or "<html" in text[:2000].lower()
    assert len(text) > 100_000  # meshcat's viewer and the recorded animation are inline


def test_meshcat_replay_needs_geometry(tmp_path):
    completed = run_cli("simulate", "fig6c", "--meshcat-html", str(tmp_path / "x.html"))
    assert completed.returncode == 2
    assert "--meshcat-html: robot 'transfer_function' has no geometry" in completed.stderr
    assert list(tmp_path.iterdir()) == []
