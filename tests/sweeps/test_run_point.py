"""run_point: one run's figures, checked against the hand-written difference equations."""

import dataclasses
import json
import math

import numpy as np
import pytest
from reference_loops import reference_loop

import vs_drake
from vs_drake.scenario import load_scenario
from vs_drake.sweeps import run_point as run_point_module
from vs_drake.sweeps.grid import parse_grid
from vs_drake.sweeps.plan import plan_sweep
from vs_drake.sweeps.run_point import METRIC_COLUMNS, run_point


def scenario_json(name, *overrides):
    return json.dumps(dataclasses.asdict(load_scenario(name, list(overrides))))


def test_error_figures_equal_the_difference_equations():
    # Fig. 5a's loop (integrator, d = 2, x_t = 2cos(πt/2)) with K = 10, for 8 s.
    figures = run_point(scenario_json("fig5a", "scheme=corke", "K=10", "t_final=8"))
    t, x_t, x_r, _ = reference_loop(
        "corke", K=10, Th=0.04, d=2, target=lambda t: 2 * np.cos(np.pi / 2 * t), t_final=8
    )
    error = x_t - x_r  # Δx − Δx_Ref with Δx_Ref = 0
    last_5s = t >= 3 - 1e-9
    assert figures["max_abs_error_last_5s"] == pytest.approx(np.abs(error[last_5s]).max(), 1e-9)
    assert figures["rms_error_last_5s"] == pytest.approx(
        np.sqrt(np.mean(error[last_5s] ** 2)), rel=1e-9
    )
    assert figures["saturated_fraction"] == 0.0
    assert (figures["stable"], figures["verdict"], figures["diverged_at"]) == (True, "stable", "")
    assert figures["error"] == "" and figures["vs_drake_version"] == vs_drake.__version__
    assert 0 < figures["wall_s"] < 60
    assert tuple(figures) == METRIC_COLUMNS


def test_saturated_fraction_counts_the_intervals_at_the_limit():
    # x_t = 2t outruns a robot limited to 1.5 m/s: the command sits at the limit from
    # k = 1 on; at k = 0 it is 0 (at rest before t = 0, Δx(0) = 0).
    figures = run_point(scenario_json("fig5a", "target=2*t", "saturation=1.5", "K=5", "t_final=4"))
    t, _, _, u = reference_loop(
        "proposed", K=5, Th=0.04, d=2, target=lambda t: 2 * t, t_final=4, saturation=1.5
    )
    held = u[:-1]  # u(k) acts over [t_k, t_{k+1}); the last one after t_final
    assert u[0] == 0 and np.all(np.abs(held[1:]) == 1.5)
    assert figures["saturated_fraction"] == pytest.approx(np.mean(np.abs(held) >= 1.5), abs=0)
    assert figures["saturated_fraction"] == pytest.approx((t.size - 2) / (t.size - 1), abs=1e-15)


@pytest.mark.parametrize(
    "scheme,verdict",
    [("proposed", "marginal"), ("corke", "unstable")],  # Fig. 5d: K·T_h = 2
)
def test_verdicts_at_fig5d(scheme, verdict):
    figures = run_point(scenario_json("fig5d", f"scheme={scheme}"))
    assert figures["verdict"] == verdict and figures["stable"] is False
    if scheme == "corke":  # diverges: no steady state to measure
        assert 0 < figures["diverged_at"] < 20 and math.isinf(figures["growth_ratio"])
        assert math.isnan(figures["max_abs_error_last_5s"])
        assert math.isnan(figures["rms_error_last_5s"])


def test_a_run_that_raises_is_an_error_row(monkeypatch):
    def broken_simulate(scenario):
        raise RuntimeError("solver exploded\n  at step 12")

    monkeypatch.setattr(run_point_module, "simulate", broken_simulate)
    figures = run_point(scenario_json("fig5a"))
    assert figures["verdict"] == "error" and figures["stable"] == ""
    assert figures["error"] == "RuntimeError: solver exploded at step 12"
    numbers = ("growth_ratio", "rms_error_last_5s", "saturated_fraction")
    assert all(math.isnan(figures[k]) for k in numbers)
    assert figures["wall_s"] >= 0 and tuple(figures) == METRIC_COLUMNS


def test_a_scenario_that_fails_validation_on_the_worker_is_an_error_row():
    data = json.loads(scenario_json("fig5a"))
    data["K"] = [-1.0]  # never made by plan_sweep; a hand-edited or foreign task
    figures = run_point(json.dumps(data))
    assert figures["verdict"] == "error"
    assert figures["error"] == "ScenarioError: K: must be >= 0, got [-1.0]"


def test_a_row_depends_on_its_seed_and_on_nothing_else():
    # Corke's scheme feeds the noisy camera back (the proposed one with the perfect
    # predictor does not read it): seeded noise makes seeds differ, each reproducibly.
    plan = plan_sweep(
        "fig5a",
        ["scheme=corke", "camera_noise_std=0.002", "t_final=2"],
        [parse_grid("K=5")],
        seeds=2,
    )
    first, second = (run_point(p.scenario_json) for p in plan.points)
    assert first["rms_error_last_5s"] != second["rms_error_last_5s"]
    again = run_point(plan.points[0].scenario_json)
    assert {k: v for k, v in again.items() if k != "wall_s"} == {
        k: v for k, v in first.items() if k != "wall_s"
    }
