"""The closed loop with real predictors equals hand-written difference equations (issue 5).

Each linear predictor is written again here from its equations — the α-β filter as
the transfer function derived in AlphaBetaPredictor's docstring, the others as
scalar recursions — and run inside tests/reference_loops.py's loop. Drake's
trajectories must agree to 1e-9 m: a predictor that used z(k−1) instead of the
newest z(k), or an extra sample of delay anywhere, would miss by far more.
"""

import math

import numpy as np
import pytest
from reference_loops import reference_loop

from vs_drake.estimation.steady_state_gains import (
    alpha_beta_from_tracking_index,
    alpha_beta_gamma_from_tracking_index,
)
from vs_drake.scenario import PREDICTORS, load_scenario
from vs_drake.simulate import simulate

TH = 0.04
SIGMA_Z = 1e-3  # the predictors' default measurement std
SIGMA_A = 1.0  # default CV process noise (m/s²)
SIGMA_DA = 0.2  # default CA process noise (m/s² per period)
SIGMA_V0 = 2.0  # default prior velocity std (m/s)


class AlphaBetaTransferFunction:
    """x̂_t/Z = ((α+dβ) + (β−α−dβ) z⁻¹)/D and ẋ̂_t/Z = (β/T)(1 − z⁻¹)/D,

    D = 1 + (α+β−2) z⁻¹ + (1−α) z⁻², at rest before k = 0.
    """

    def __init__(self, alpha, beta, d):
        self.a1, self.a2 = alpha + beta - 2, 1 - alpha
        self.b0, self.b1 = alpha + d * beta, beta - alpha - d * beta
        self.c = beta / TH
        self.history = None
        self.log = []

    def step(self, z):
        if self.history is None:  # at rest: z(k<0) = z(0), x̂_t(k<0) = z(0), ẋ̂_t(k<0) = 0
            self.history = dict(z=z, y1=z, y2=z, v1=0.0, v2=0.0)
        h = self.history
        y = -self.a1 * h["y1"] - self.a2 * h["y2"] + self.b0 * z + self.b1 * h["z"]
        v = -self.a1 * h["v1"] - self.a2 * h["v2"] + self.c * (z - h["z"])
        self.history = dict(z=z, y1=y, y2=h["y1"], v1=v, v2=h["v1"])
        self.log.append(y)
        return y, v


class TwoPointExtrapolation:
    """x̂_t(k) = z(k) + d (z(k) − z(k−1)), z(−1) = z(0)."""

    def __init__(self, d):
        self.d, self.previous, self.log = d, None, []

    def step(self, z):
        previous = z if self.previous is None else self.previous
        self.previous = z
        self.log.append(z + self.d * (z - previous))
        return self.log[-1], (z - previous) / TH


class ScalarKalmanCV:
    """The CV Kalman filter with 2×2 algebra written out, DWNA noise, then d steps ahead."""

    def __init__(self, d):
        self.d, self.state, self.log = d, None, []
        q = SIGMA_A**2
        self.q11, self.q12, self.q22 = q * TH**4 / 4, q * TH**3 / 2, q * TH**2

    def step(self, z):
        if self.state is None:
            p, v, P11, P12, P22 = z, 0.0, SIGMA_Z**2, 0.0, SIGMA_V0**2
        else:
            p, v, P11, P12, P22 = self.state
            p, P11, P12, P22 = (
                p + TH * v,
                P11 + 2 * TH * P12 + TH * TH * P22 + self.q11,
                P12 + TH * P22 + self.q12,
                P22 + self.q22,
            )
            S = P11 + SIGMA_Z**2
            K1, K2 = P11 / S, P12 / S
            innovation = z - p
            p, v = p + K1 * innovation, v + K2 * innovation
            P11, P12, P22 = (1 - K1) * P11, (1 - K1) * P12, P22 - K2 * P12
        self.state = (p, v, P11, P12, P22)
        self.log.append(p + self.d * TH * v)
        return self.log[-1], v


class ScalarAlphaBetaGamma:
    """x̄ = [p + Tv + T²a/2, v + Ta, a], ν = z − p̄, gains [α, β/T, γ/(2T²)], then d ahead."""

    def __init__(self, alpha, beta, gamma, d):
        self.gains = (alpha, beta / TH, gamma / (2 * TH * TH))
        self.d, self.state, self.log = d, None, []

    def step(self, z):
        if self.state is None:
            p, v, a = z, 0.0, 0.0
        else:
            p, v, a = self.state
            p, v = p + TH * v + TH * TH * a / 2, v + TH * a
            innovation = z - p
            p += self.gains[0] * innovation
            v += self.gains[1] * innovation
            a += self.gains[2] * innovation
        self.state = (p, v, a)
        h = self.d * TH
        self.log.append(p + h * v + h * h * a / 2)
        return self.log[-1], v + h * a


def _oracle(name, d):
    if name == "alpha_beta":
        return AlphaBetaTransferFunction(
            *alpha_beta_from_tracking_index(SIGMA_A * TH**2 / SIGMA_Z), d
        )
    if name == "alpha_beta_gamma":
        gains = alpha_beta_gamma_from_tracking_index(SIGMA_DA * TH**2 / SIGMA_Z)
        return ScalarAlphaBetaGamma(*gains, d)
    if name == "extrapolation":
        return TwoPointExtrapolation(d)
    return ScalarKalmanCV(d)


TARGETS = {"ramp": "2*t", "sine": "2*sin(pi/2*t)", "cosine": "2*cos(pi/2*t)"}


@pytest.mark.parametrize(
    "predictor,scheme,d,target",
    [
        ("alpha_beta", "proposed", 2, "sine"),
        ("alpha_beta", "proposed", 4, "ramp"),
        ("alpha_beta", "corke_predictive", 3, "cosine"),
        ("extrapolation", "proposed", 2, "sine"),
        ("extrapolation", "corke_predictive", 5, "sine"),
        ("kalman_cv", "proposed", 2, "cosine"),
        ("kalman_cv", "pd", 1, "sine"),
        ("alpha_beta_gamma", "proposed", 3, "sine"),
    ],
)
def test_loop_with_a_linear_predictor_equals_the_difference_equations(predictor, scheme, d, target):
    K = 5.0
    overrides = [
        f"predictor={predictor}",
        f"scheme={scheme}",
        "robot=integrator",
        f"K={K}",
        f"d={d}",
        f"target={TARGETS[target]}",
        "t_final=8",
        "Kd=0.3",
    ]
    scenario = load_scenario(None, overrides)
    result = simulate(scenario)
    oracle = _oracle(predictor, d)
    t, x_t, x_r, u = reference_loop(
        scheme,
        K=K,
        Th=TH,
        d=d,
        target=scenario.target_expression(),
        t_final=8.0,
        Kd=0.3,
        predictor=oracle,
    )
    assert not result.diverged and result.t.size == t.size == 201
    np.testing.assert_allclose(result.predicted_target, oracle.log, rtol=0, atol=1e-9)
    np.testing.assert_allclose(result.x_r, x_r, rtol=0, atol=1e-9)
    np.testing.assert_allclose(result.u, u, rtol=0, atol=1e-9 / TH)
    assert np.ptp(result.x_r) > 1.0


@pytest.mark.parametrize("predictor", [p for p in PREDICTORS if p != "perfect"])
def test_proposed_scheme_tracks_a_ramp_with_every_predictor(predictor):
    """Prop. 2: zero steady-state error on a ramp once the prediction is exact (d = 2, Eq. 35)."""
    scenario = load_scenario("fig6c", [f"predictor={predictor}", "t_final=10"])
    result = simulate(scenario)
    assert not result.diverged
    last = result.t >= 8.0
    np.testing.assert_allclose(result.prediction_error[last], 0.0, atol=1e-9)
    np.testing.assert_allclose(result.error[last], 0.0, atol=1e-9)


@pytest.mark.parametrize("predictor", [p for p in PREDICTORS if p != "perfect"])
def test_proposed_scheme_with_every_predictor_follows_a_sinusoid(predictor):
    """Fig. 6d's target: the error stays that of the perfect predictor plus the prediction's."""
    overrides = ["target=2*sin(pi/2*t)", "t_final=10"]
    perfect = simulate(load_scenario("fig6c", overrides))
    result = simulate(load_scenario("fig6c", [f"predictor={predictor}", *overrides]))
    assert not result.diverged
    last = result.t >= 8.0
    prediction = np.max(np.abs(result.prediction_error[last]))
    tracking = np.max(np.abs(result.error[last]))
    assert 0 < prediction < 0.05  # m, on a 2 m sinusoid
    assert tracking <= np.max(np.abs(perfect.error[last])) + 2 * prediction


def test_noisy_runs_are_reproducible_from_the_seed():
    overrides = ["predictor=kalman_cv", "camera_noise_std=0.002", "t_final=3"]
    first = simulate(load_scenario("fig6c", [*overrides, "seed=11"]))
    again = simulate(load_scenario("fig6c", [*overrides, "seed=11"]))
    other = simulate(load_scenario("fig6c", [*overrides, "seed=12"]))
    for name in ("x_r", "u", "predicted_target", "delayed_measurement"):
        np.testing.assert_array_equal(getattr(first, name), getattr(again, name))
        assert not np.array_equal(getattr(first, name), getattr(other, name))
    # Against the noise-free run, the measurements differ by at least the noise.
    clean = simulate(load_scenario("fig6c", ["predictor=kalman_cv", "t_final=3"]))
    difference = first.delayed_measurement - clean.delayed_measurement
    assert np.std(difference[10:]) > 0.5 * 0.002


def test_noise_enters_only_through_the_camera():
    noisy = simulate(load_scenario("fig6c", ["camera_noise_std=0.01", "t_final=2"]))
    # The perfect predictor reads the true target: x̂_t = x_t even with a noisy camera.
    np.testing.assert_array_equal(noisy.predicted_target, noisy.x_t)
    assert math.isfinite(noisy.max_abs_error(1.0))


def test_a_real_predictor_runs_on_both_turntable_axes_with_seeded_noise():
    overrides = ["predictor=alpha_beta", "t_final=1", "camera_noise_std=0.0005", "seed=5"]
    result = simulate(load_scenario("fig11", overrides))
    again = simulate(load_scenario("fig11", overrides))
    assert result.predicted_target.shape == result.x_t.shape == (26, 2)
    np.testing.assert_array_equal(result.predicted_target, again.predicted_target)
    # Each axis sees its own noise and follows its own coordinate of the marker.
    assert not np.array_equal(result.prediction_error[:, 0], result.prediction_error[:, 1])
    assert np.max(np.abs(result.prediction_error)) < 0.05  # m, on a 0.177 m circle


def test_rms_summaries_of_a_run():
    result = simulate(load_scenario("fig6c", ["predictor=alpha_beta", "target=2*sin(pi/2*t)"]))
    window = result.t >= result.t[-1] - 5.0 - 1e-9
    assert window.sum() == 126  # 25 … 30 s at 25 Hz
    expected = np.sqrt(np.mean(result.prediction_error[window] ** 2))
    assert result.rms_prediction_error(5.0) == pytest.approx(expected, rel=1e-12)
    assert result.rms_error(5.0) == pytest.approx(np.sqrt(np.mean(result.error[window] ** 2)))
    assert 0 < result.rms_error(5.0) <= result.max_abs_error(5.0)
    diverged = simulate(load_scenario("fig5d", ["scheme=corke", "predictor=kalman_cv"]))
    assert diverged.diverged and math.isnan(diverged.rms_prediction_error())


def test_predictors_coast_through_an_occlusion_of_the_synthetic_camera():
    """The camera loses the marker for 8 frames: the prediction coasts, then recovers."""
    overrides = ["t_final=5", "camera=synthetic", "vision.occlusions_s=[[2, 2.3]]"]
    result = simulate(load_scenario("fig11", ["predictor=kalman_ca", *overrides]))
    assert result.target_lost_intervals() == [(2.0, pytest.approx(2.28))]
    assert not result.diverged
    gap = (result.t >= 2.0) & (result.t <= 2.5)
    coasting = np.max(np.abs(result.prediction_error[gap]))
    assert 0.005 < coasting < 0.1  # m: off the circle while unseen, but not lost
    assert np.max(np.abs(result.prediction_error[result.t >= 4.0])) < 0.01
