"""RecursivePredictor: the timing, coasting and restart rules shared by the real predictors."""

from __future__ import annotations

import math
from typing import NamedTuple

import numpy as np
from pydrake.common.value import Value
from pydrake.systems.framework import ValueProducer

from vs_drake.systems.predictor_interface import TargetPredictor
from vs_drake.validation import check_count, check_positive

__all__ = [
    "RecursivePredictor",
    "PredictorStep",
    "COMMON_OPTIONS",
    "DEFAULT_MEASUREMENT_STD_M",
    "DEFAULT_MAX_COAST_STEPS",
]

DEFAULT_MEASUREMENT_STD_M = 1e-3  # σ_z of the measurement model: 0.4 px at 400 px/m (Sec. 6)
DEFAULT_MAX_COAST_STEPS = 12  # longest gap bridged by the model: 0.48 s at T_h = 40 ms
# The constructor arguments of every recursive predictor (RecursivePredictor.__init__).
COMMON_OPTIONS = ("period_s", "delay_steps", "measurement_std_m", "max_coast_steps", "size")
_JUST_MEASURED = np.array([1.0, 0.0])  # status [started, missed] after a valid sample
_JUST_MEASURED.flags.writeable = False


class PredictorStep(NamedTuple):
    """Everything step k computes: the step-k outputs and the memory step k+1 starts from."""

    position: np.ndarray  # x̂_t(k), per axis
    velocity: np.ndarray  # ẋ̂_t(k), per axis
    variance: np.ndarray  # var x̂_t(k), per axis
    status: np.ndarray  # [started, missed]
    memory: tuple  # the subclass's state groups, in _memory_groups order


class RecursivePredictor(TargetPredictor):
    r"""Base class of the predictors that filter the delayed measurements recursively.

    **Timing (exact, no extra sample of delay).** The discrete state holds the
    predictor's memory *through the previous step*: a filter's posterior after the
    measurement of step k−1, i.e. x_t(k−1−d). At t_k one cached computation

    1. advances the memory with the newest measurement z(k) = x_t(k−d) (a filter's
       time update to measurement time k−d, then its measurement update), and
    2. propagates the result d samples with the model to x̂_t(k);

    the three outputs read (2) and the periodic update at t_k stores (1). So outputs
    evaluated at t_k before that instant's update are the step-k values, and the
    newest measurement is used for them, whatever d >= 0.

    **Valid flag, coasting and restarts.** ``measurement_valid`` > 0.5 counts as
    valid. The rule, with ``missed`` the number of invalid samples since the last
    valid one:

    - a valid sample (re)starts the predictor if it has never started or if
      ``missed > max_coast_steps``: the memory restarts from that sample alone
      (at rest before it, as at t = 0); otherwise it is a normal update, which after
      a short gap of a Kalman filter is large because its covariance has grown;
    - an invalid sample *coasts*: the model advances without a measurement, the
      prediction continues and its variance grows;
    - before the first valid sample the outputs are the input as given, zero
      velocity and an infinite variance.

    Subclasses implement the memory as discrete-state groups and
    :meth:`_start`, :meth:`_advance`, :meth:`_coast` and :meth:`_predict`.

    Args:
        period_s: T_h (s).
        delay_steps: d >= 0, how many samples ahead of the newest measurement to predict.
        measurement_std_m: σ_z (m) of the measurement model, > 0.
        max_coast_steps: the longest gap (samples) bridged without a restart, >= 0.
        size: number of axes m (each filtered independently; one valid flag for all).
    """

    def __init__(
        self,
        *,
        period_s: float,
        delay_steps: int,
        measurement_std_m: float = DEFAULT_MEASUREMENT_STD_M,
        max_coast_steps: int = DEFAULT_MAX_COAST_STEPS,
        size: int = 1,
    ):
        super().__init__(period_s=period_s, size=size)
        self._delay_steps = check_count("delay_steps", delay_steps)
        self._measurement_std = check_positive("measurement_std_m", measurement_std_m)
        self._max_coast_steps = check_count("max_coast_steps", max_coast_steps)
        self._status = self.DeclareDiscreteState(2)  # [started, missed]
        self._memory_groups: tuple = ()
        self._step_cache = self.DeclareCacheEntry(
            "predictor step k",
            ValueProducer(allocate=lambda: Value[object](None), calc=self._calc_step),
            {self.all_input_ports_ticket(), self.xd_ticket()},
        )
        self.DeclarePeriodicDiscreteUpdateEvent(self.period_s, 0.0, self._update)

    @property
    def delay_steps(self) -> int:
        return self._delay_steps

    @property
    def measurement_std_m(self) -> float:
        return self._measurement_std

    @property
    def max_coast_steps(self) -> int:
        return self._max_coast_steps

    def step(self, context) -> PredictorStep:
        """The cached step-k computation for ``context`` (outputs and next memory)."""
        return self._step_cache.Eval(context)

    # -- for subclasses ----------------------------------------------------------------
    def _declare_memory(self, *sizes: int) -> tuple:
        """Declares more discrete-state groups of the memory (zeros until the first start)."""
        groups = tuple(self.DeclareDiscreteState(n) for n in sizes)
        self._memory_groups += groups
        return groups

    def _start(self, memory: tuple, measurement: np.ndarray) -> tuple:
        raise NotImplementedError

    def _advance(self, memory: tuple, measurement: np.ndarray) -> tuple:
        raise NotImplementedError

    def _coast(self, memory: tuple) -> tuple:
        raise NotImplementedError

    def _predict(self, memory: tuple) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        raise NotImplementedError

    # -- the step ------------------------------------------------------------------------
    def _calc_step(self, context, value):
        measurement = self._delayed_target_port.Eval(context)
        valid = self._valid_port.Eval(context)[0] > 0.5
        started, missed = context.get_discrete_state(self._status).get_value()
        memory = tuple([context.get_discrete_state(g).get_value() for g in self._memory_groups])
        if valid:
            if not started or missed > self._max_coast_steps:
                memory = self._start(memory, measurement)
            else:
                memory = self._advance(memory, measurement)
            status = _JUST_MEASURED
        elif started:
            memory = self._coast(memory)
            status = np.array([1.0, missed + 1.0])
        else:
            value.set_value(
                PredictorStep(
                    measurement.copy(),
                    np.zeros(self.size),
                    np.full(self.size, math.inf),
                    np.zeros(2),
                    memory,
                )
            )
            return
        position, velocity, variance = self._predict(memory)
        value.set_value(PredictorStep(position, velocity, variance, status, memory))

    def _calc_position(self, context, output):
        output.SetFromVector(self.step(context).position)

    def _calc_velocity(self, context, output):
        output.SetFromVector(self.step(context).velocity)

    def _calc_variance(self, context, output):
        output.SetFromVector(self.step(context).variance)

    def _update(self, context, discrete_state):
        step = self.step(context)
        discrete_state.set_value(self._status, step.status)
        for group, value in zip(self._memory_groups, step.memory, strict=True):
            discrete_state.set_value(group, value)
