"""StateSpacePredictor, the Kalman-bank base class, against a Kalman filter written here."""

import numpy as np
import pytest
from predictor_stepping import step_through

from vs_drake.estimation.filter_bank import FilterComponent
from vs_drake.estimation.motion_models import MotionModel
from vs_drake.systems.state_space_predictor import StateSpacePredictor

T, SIGMA_Z, Q_SCALE, D = 0.04, 0.01, 0.3, 3
F = np.array([[1.0, T], [0.0, 1.0]])
Q = Q_SCALE * np.array([[T**3 / 3, T**2 / 2], [T**2 / 2, T]])  # continuous white noise


class _ContinuousWhiteNoiseCV(StateSpacePredictor):
    """A model the library does not ship: the base class must run it as given."""

    @staticmethod
    def _components(*, period_s, measurement_std_m):
        return [FilterComponent(MotionModel("cwna", period_s, F.copy(), Q.copy()))]


def _by_hand(measurements, initial_velocity_std):
    """x̄ = F x, P̄ = F P Fᵀ + Q; K = P̄ Hᵀ (H P̄ Hᵀ + R)⁻¹; then F^D for the output."""
    H, R = np.array([[1.0, 0.0]]), SIGMA_Z**2
    FD = np.linalg.matrix_power(F, D)
    QD = sum(np.linalg.matrix_power(F, i) @ Q @ np.linalg.matrix_power(F, i).T for i in range(D))
    x = P = None
    outputs = []
    for z in measurements:
        if x is None:  # start at rest on the first sample
            x, P = np.array([z, 0.0]), np.diag([SIGMA_Z**2, initial_velocity_std**2])
        else:
            x, P = F @ x, F @ P @ F.T + Q
            K = P @ H.T / (H @ P @ H.T + R)
            x = x + (K * (z - H @ x)).ravel()
            P = (np.eye(2) - K @ H) @ P
        ahead = FD @ x
        outputs.append((ahead[0], ahead[1], (FD @ P @ FD.T + QD)[0, 0]))
    return np.array(outputs)


def test_structure():
    predictor = _ContinuousWhiteNoiseCV(period_s=T, delay_steps=D, measurement_std_m=SIGMA_Z)
    assert predictor.GetInputPort("delayed_target_position").size() == 1
    assert predictor.bank.state_shape[-1] == 2
    assert predictor.CreateDefaultContext().num_discrete_state_groups() >= 2


def test_outputs_are_the_kalman_filter_predicted_d_samples_ahead():
    rng = np.random.default_rng(5)
    t = np.arange(60) * T
    measurements = 0.3 * np.sin(2 * t) + rng.normal(0, SIGMA_Z, t.size)
    predictor = _ContinuousWhiteNoiseCV(
        period_s=T, delay_steps=D, measurement_std_m=SIGMA_Z, initial_velocity_std_mps=1.5
    )
    logs, _ = step_through(predictor, measurements)
    expected = _by_hand(measurements, initial_velocity_std=1.5)
    np.testing.assert_allclose(logs["predicted_target_position"][:, 0], expected[:, 0], atol=1e-12)
    np.testing.assert_allclose(logs["predicted_target_velocity"][:, 0], expected[:, 1], atol=1e-10)
    np.testing.assert_allclose(logs["prediction_variance"][:, 0], expected[:, 2], rtol=1e-10)


def test_bad_arguments():
    with pytest.raises(ValueError, match="initial_velocity_std_mps"):
        _ContinuousWhiteNoiseCV(period_s=T, delay_steps=D, initial_velocity_std_mps=0.0)
    with pytest.raises(NotImplementedError):
        StateSpacePredictor(period_s=T, delay_steps=D)
