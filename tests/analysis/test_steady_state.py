"""Steady-state errors: the final-value theorem (Props. 2–4) and sinusoids, against simulation."""

import dataclasses
import math

import numpy as np
import pytest

from vs_drake.analysis import (
    loop_spec_from_scenario,
    sinusoid_error_amplitude,
    sinusoid_error_amplitude_of,
    steady_state_errors,
    steady_state_errors_of,
)
from vs_drake.scenario import load_scenario
from vs_drake.simulate import SimulationResult, simulate

TH = 0.04


def test_proposed_prop_2_in_the_discrete_ideal_framework():
    """e/ẍ_rRef = 1/(Der² + N Der + K N) (Eq. 17) with N(1) = 1/T_h: T_h/K per m/s²."""
    errors = steady_state_errors("proposed", K=2.0, Th=TH, d=2)
    assert errors.target == {"position": 0.0, "velocity": 0.0, "acceleration": pytest.approx(0.02)}
    assert errors.dx_ref["velocity"] == 0.0
    assert errors.dx_ref["acceleration"] == pytest.approx(-0.02)  # e depends on x_t − Δx_Ref
    assert errors.zero_multiplicity == {"target": 2, "dx_ref": 2}


@pytest.mark.parametrize("d", [0, 2, 5])
def test_corke_prop_3_in_closed_form(d):
    """F2 = (z^(d+1) − 1)(z − 1)/(z^(d+1)(z − 1) + K T_h z): T_h (d + 1)/K per m/s² of ẍ_t;
    F1 − 1 has a single zero: (K T_h d − 1)/K per m/s of Δẋ_Ref."""
    K = 3.0
    errors = steady_state_errors("corke", K=K, Th=TH, d=d)
    assert errors.target["velocity"] == 0.0
    assert errors.target["acceleration"] == pytest.approx(TH * (d + 1) / K, rel=1e-9)
    assert errors.dx_ref["position"] == 0.0
    assert errors.dx_ref["velocity"] == pytest.approx((K * TH * d - 1) / K, rel=1e-9)
    assert errors.dx_ref["acceleration"] == math.inf


def test_pd_prop_4_velocity_error_is_one_over_k():
    errors = steady_state_errors("pd", K=4.0, Th=TH, d=2, Kd=0.3)
    assert errors.target["position"] == 0.0
    assert errors.target["velocity"] == pytest.approx(0.25, rel=1e-9)
    assert errors.target["acceleration"] == math.inf


def test_eq_35_with_integral_action_keeps_prop_2():
    """N(z)/D(z) has unit static gain, so R(z)·Der(z) -> 1 and the double zero stays."""
    errors = steady_state_errors("proposed", K=10.0, Th=TH, d=2, n=10, robot="transfer_function")
    assert errors.null("target", "velocity") and not errors.null("target", "acceleration")
    # A velocity response without unit gain loses it (Prop. 2 assumes integral action).
    lossy = steady_state_errors(
        "proposed", K=10.0, Th=TH, d=2, n=10, robot="transfer_function", numerator=(0.12, 0.1057)
    )
    assert not lossy.null("target", "velocity")


def test_unstable_loop_has_no_steady_state():
    errors = steady_state_errors("corke", K=20.0, Th=TH, d=2)
    assert not errors.stable
    assert all(math.isnan(v) for v in errors.target.values())
    assert not errors.null("target", "position")


@pytest.mark.parametrize(
    "panel,scheme",
    [("fig7a", "corke"), ("fig7a", "pd"), ("fig6c", "corke"), ("fig7a", "proposed")],
)
def test_final_value_theorem_matches_simulated_ramps(panel, scheme):
    """x_t = 2t and Δx_Ref = t (Fig. 7a) or 0 (Fig. 6c): e(∞) = 2 e_vel^x_t + e_vel^Δx_Ref."""
    scenario = load_scenario(panel, [f"scheme={scheme}"])
    errors = steady_state_errors_of(loop_spec_from_scenario(scenario), scenario.K[0])
    reference_slope = 1.0 if panel == "fig7a" else 0.0
    expected = 2.0 * errors.target["velocity"] + reference_slope * errors.dx_ref["velocity"]
    result = simulate(scenario)
    assert result.error[-1] == pytest.approx(expected, rel=1e-6, abs=1e-9)


@pytest.mark.parametrize("panel", ["fig5a", "fig6d"])
@pytest.mark.parametrize("scheme", ["proposed", "corke", "corke_predictive", "pd"])
def test_sinusoid_error_amplitude_matches_simulation_within_1_percent(panel, scheme):
    scenario = load_scenario(panel, [f"scheme={scheme}"])
    analytic = sinusoid_error_amplitude_of(
        loop_spec_from_scenario(scenario),
        scenario.K[0],
        omega_rad_s=math.pi / 2,
        target_amplitude_m=2.0,
    )
    simulated = simulate(scenario).error_amplitude(math.pi / 2, last_s=8.0)
    assert simulated == pytest.approx(analytic, rel=0.01)
    assert simulated > 0.01  # a real error (Der·Int = 1/z, not 1: Eq. 29 would say 0)


def test_reference_sinusoid_cancels_the_target_for_the_proposed_scheme():
    """x_rRef = x_t − Δx_Ref = 0 when both are the same sinusoid: e = F2 (x_t − Δx_Ref)."""
    amplitude = sinusoid_error_amplitude(
        "proposed",
        K=5.0,
        omega_rad_s=2.0,
        target_amplitude_m=1.0,
        dx_ref_amplitude_m=1.0,
        Th=TH,
        d=2,
    )
    assert amplitude == pytest.approx(0.0, abs=1e-12)
    assert math.isnan(sinusoid_error_amplitude("corke", K=20.0, omega_rad_s=1.0, Th=TH, d=2))


def test_error_amplitude_of_a_simulation_result_is_a_least_squares_fit():
    scenario = load_scenario("fig6d", ["t_final=12"])
    t = scenario.sample_times()
    error = 0.3 * np.sin(1.5 * t + 0.4) + np.exp(-5 * t)  # transient, then a sinusoid
    result = SimulationResult(
        scenario=scenario,
        t=t,
        x_t=error,
        x_r=np.zeros_like(t),
        dx_ref=np.zeros_like(t),
        u=np.zeros_like(t),
        delayed_measurement=np.zeros_like(t),
        predicted_target=np.zeros_like(t),
        diverged_at=None,
        wall_time_s=0.0,
    )
    assert result.error_amplitude(1.5, last_s=6.0) == pytest.approx(0.3, rel=1e-9)
    two_axes = dataclasses.replace(
        result, x_t=np.column_stack([error, 2 * error]), x_r=0 * t[:, None]
    )
    two_axes = dataclasses.replace(two_axes, dx_ref=0 * t[:, None])
    np.testing.assert_allclose(two_axes.error_amplitude(1.5, last_s=6.0), [0.3, 0.6], rtol=1e-9)


def test_bad_frequency_is_rejected():
    with pytest.raises(ValueError, match="omega_rad_s must be a finite number, got nan"):
        sinusoid_error_amplitude("corke", K=1.0, omega_rad_s=math.nan, Th=TH, d=2)
