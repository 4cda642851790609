"""Step a predictor sample by sample as Drake's Simulator does (shared by the predictor tests)."""

import numpy as np

from vs_drake.systems.alpha_beta_predictors import AlphaBetaGammaPredictor, AlphaBetaPredictor
from vs_drake.systems.extrapolation_predictor import ExtrapolationPredictor
from vs_drake.systems.fuzzy_predictor import FuzzyPredictor
from vs_drake.systems.kalman_predictors import (
    KalmanCAPredictor,
    KalmanCVPredictor,
    KalmanJerkPredictor,
)

PERIOD = 0.04
RECURSIVE_PREDICTORS = {
    "extrapolation": ExtrapolationPredictor,
    "alpha_beta": AlphaBetaPredictor,
    "alpha_beta_gamma": AlphaBetaGammaPredictor,
    "kalman_cv": KalmanCVPredictor,
    "kalman_ca": KalmanCAPredictor,
    "kalman_jerk": KalmanJerkPredictor,
    "fuzzy": FuzzyPredictor,
}
OUTPUTS = ("predicted_target_position", "predicted_target_velocity", "prediction_variance")


def step_through(predictor, measurements, valid=None, context=None):
    """Outputs at every t_k (read before that instant's update), then the update.

    ``measurements``: (N,) or (N, m) values of x_t(k−d); ``valid``: (N,) flags (all 1).
    Returns a dict of (N, m) arrays keyed by output port name, and the final context.
    """
    measurements = np.asarray(measurements, dtype=float)
    if measurements.ndim == 1:
        measurements = measurements[:, None]
    valid = np.ones(len(measurements)) if valid is None else np.asarray(valid, dtype=float)
    context = predictor.CreateDefaultContext() if context is None else context
    z_port = predictor.GetInputPort("delayed_target_position")
    valid_port = predictor.GetInputPort("measurement_valid")
    logs = {name: [] for name in OUTPUTS}
    for k, (z, flag) in enumerate(zip(measurements, valid, strict=True)):
        context.SetTime(k * predictor.period_s)
        z_port.FixValue(context, z)
        valid_port.FixValue(context, [flag])
        for name in OUTPUTS:
            logs[name].append(predictor.GetOutputPort(name).Eval(context).copy())
        context.SetDiscreteState(predictor.EvalUniquePeriodicDiscreteUpdate(context))
    return {name: np.array(values) for name, values in logs.items()}, context
