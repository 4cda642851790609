"""FuzzyPredictor: the fuzzy combination of five filters (the paper's Ref. [20], reconstructed)."""

from __future__ import annotations

import math

import numpy as np

from vs_drake.estimation.fuzzy_mixing import COMPONENTS, FuzzyMixer
from vs_drake.systems.alpha_beta_predictors import (
    alpha_beta_component,
    alpha_beta_gamma_component,
)
from vs_drake.systems.kalman_predictors import (
    DEFAULT_ACCELERATION_INCREMENT_STD_MPS2,
    DEFAULT_ACCELERATION_STD_MPS2,
    DEFAULT_JERK_CORRELATION_TIME_S,
    DEFAULT_JERK_STD_MPS3,
    kalman_ca_component,
    kalman_cv_component,
    kalman_jerk_component,
)
from vs_drake.systems.state_space_predictor import StateSpacePredictor

__all__ = [
    "FuzzyPredictor",
    "DEFAULT_FUZZY_ACCELERATION_SCALE_MPS2",
    "DEFAULT_FUZZY_JERK_SCALE_MPS3",
    "DEFAULT_FUZZY_WIDTH",
    "DEFAULT_FUZZY_VISIBILITY_MEMORY",
]

# Hand-chosen (Ref. [20]'s tuned values are not available; FKF-NOTES §3, §5):
DEFAULT_FUZZY_ACCELERATION_SCALE_MPS2 = 2.0  # |â| that counts as fully accelerating
DEFAULT_FUZZY_JERK_SCALE_MPS3 = 5.0  # |ĵ| that counts as fully jerky
DEFAULT_FUZZY_WIDTH = 0.5  # width of every Gaussian membership function
DEFAULT_FUZZY_VISIBILITY_MEMORY = 0.8  # λ_v: "not seen" fades over ~1/(1 − λ_v) = 5 samples


class FuzzyPredictor(StateSpacePredictor):
    r"""A fuzzy mix of Kalman CV, CA, jerk, α-β and α-β-γ predictions d samples ahead.

    The paper's experiments use the Fuzzy Kalman Filter of Ref. [20], which combines
    five filters; its equations are not available, so this is the reconstruction of
    FKF-NOTES §3–4 (a documented choice, not the paper's exact filter):

    - the five filters of FKF-NOTES §2, in the order of
      :data:`~vs_drake.estimation.fuzzy_mixing.COMPONENTS`: time-varying Kalman filters
      on the CV, CA and Singer-jerk models, and the steady-state α-β and α-β-γ filters
      of the CV and CA models with the same noise (gains from the tracking index);
      all are updated with every measurement and each predicts d samples ahead by its
      model (FKF-NOTES §4);
    - the combination of :class:`~vs_drake.estimation.fuzzy_mixing.FuzzyMixer`: rules
      Inside/Outside × Velocity/Acceleration/Jerk, with "Outside" read from the
      smoothed invalid flag υ(k) = λ_v υ(k−1) + (1 − λ_v)(1 − valid(k)) (υ = 0 before
      t = 0) and the regime from the jerk filter's posterior â, ĵ per axis;
      x̂_t(k) = Σ w_l x̂_l(k) / Σ w_l, the same weights for ẋ̂_t(k), and the mixture's
      variance;
    - coasting and restarts as in every
      :class:`~vs_drake.systems.recursive_predictor.RecursivePredictor`; while the
      target is unseen υ rises towards 1, so the steady-state filters take over, and
      they keep the lead for a few samples after it reappears (the
      switch-to-steady-state idea of Chroust and Vincze, made soft).

    Not reconstructed: the adaptation of the jerk model's parameters "by KFs" and the
    off-line optimisation of the fuzzy sets (FKF-NOTES §0, §3).

    Ports: the :class:`~vs_drake.systems.predictor_interface.TargetPredictor` interface.

    Args:
        acceleration_std_mps2: σ_a of the CV model (Kalman CV and α-β).
        acceleration_increment_std_mps2: σ_Δa of the CA model (Kalman CA and α-β-γ).
        jerk_std_mps3, jerk_correlation_time_s: σ_j and τ_j of the jerk model.
        fuzzy_acceleration_scale_mps2, fuzzy_jerk_scale_mps3, fuzzy_width: the
            :class:`~vs_drake.estimation.fuzzy_mixing.FuzzyMixer`'s a_ref, j_ref, w.
        fuzzy_visibility_memory: λ_v in [0, 1).
        (the common arguments of StateSpacePredictor)
    """

    def __init__(
        self,
        *,
        fuzzy_acceleration_scale_mps2: float = DEFAULT_FUZZY_ACCELERATION_SCALE_MPS2,
        fuzzy_jerk_scale_mps3: float = DEFAULT_FUZZY_JERK_SCALE_MPS3,
        fuzzy_width: float = DEFAULT_FUZZY_WIDTH,
        fuzzy_visibility_memory: float = DEFAULT_FUZZY_VISIBILITY_MEMORY,
        **options,
    ):
        super().__init__(**options)
        self._mixer = FuzzyMixer(
            acceleration_scale_mps2=fuzzy_acceleration_scale_mps2,
            jerk_scale_mps3=fuzzy_jerk_scale_mps3,
            width=fuzzy_width,
        )
        memory = fuzzy_visibility_memory
        if not (isinstance(memory, int | float) and math.isfinite(memory) and 0 <= memory < 1):
            raise ValueError(f"fuzzy_visibility_memory must be in [0, 1), got {memory!r}")
        self._visibility_memory = float(memory)
        (self._invisibility,) = self._declare_memory(1)
        self._jerk_filter = COMPONENTS.index("kalman_jerk")

    @staticmethod
    def _components(
        *,
        period_s: float,
        measurement_std_m: float,
        acceleration_std_mps2: float = DEFAULT_ACCELERATION_STD_MPS2,
        acceleration_increment_std_mps2: float = DEFAULT_ACCELERATION_INCREMENT_STD_MPS2,
        jerk_std_mps3: float = DEFAULT_JERK_STD_MPS3,
        jerk_correlation_time_s: float = DEFAULT_JERK_CORRELATION_TIME_S,
    ):
        return [  # in the order of COMPONENTS
            kalman_cv_component(period_s, acceleration_std_mps2),
            kalman_ca_component(period_s, acceleration_increment_std_mps2),
            kalman_jerk_component(period_s, jerk_std_mps3, jerk_correlation_time_s),
            alpha_beta_component(period_s, acceleration_std_mps2, measurement_std_m),
            alpha_beta_gamma_component(
                period_s, acceleration_increment_std_mps2, measurement_std_m
            ),
        ]

    @property
    def mixer(self) -> FuzzyMixer:
        return self._mixer

    def weights(self, memory: tuple) -> np.ndarray:
        """The rules' weights w_l, shape (5, m), for a memory (as :meth:`step` stores it)."""
        jerk_filter = self.posterior(memory)[0][self._jerk_filter]
        return self._mixer.weights(memory[1][0], jerk_filter[:, 2], jerk_filter[:, 3])

    def _start(self, memory, measurement):
        return (*super()._start(memory, measurement), self._faded(memory, seen=True))

    def _advance(self, memory, measurement):
        return (*super()._advance(memory, measurement), self._faded(memory, seen=True))

    def _coast(self, memory):
        return (*super()._coast(memory), self._faded(memory, seen=False))

    def _combine(self, memory, estimate, prediction):
        jerk_filter = estimate[self._jerk_filter]
        return self._mixer.mix(
            memory[1][0],
            jerk_filter[:, 2],
            jerk_filter[:, 3],
            prediction.position,
            prediction.velocity,
            prediction.variance,
        )

    def _faded(self, memory, *, seen: bool) -> np.ndarray:
        unseen = 0.0 if seen else 1.0
        memory_factor = self._visibility_memory
        return np.array([memory_factor * memory[1][0] + (1.0 - memory_factor) * unseen])
