"""The predictor E(z) a scenario names: the registry, its options and the factory.

``predictor: perfect | extrapolation | alpha_beta | alpha_beta_gamma | kalman_cv |
kalman_ca | kalman_jerk | fuzzy`` picks the LeafSystem; :class:`PredictorOptions`
(the scenario's ``predictor_options``) holds the parameters of all of them, each
predictor reading the ones it lists in :data:`PREDICTORS`. Every predictor but the
perfect one sees only the delayed measurement x_t(k−d) and its valid flag, and
predicts d = the scenario's camera delay samples ahead.
"""

# No `from __future__ import annotations`: pydrake's yaml_load_typed reads the
# dataclass field types, which must be types, not strings.
import functools
from dataclasses import astuple, dataclass, fields, replace

from vs_drake.systems.alpha_beta_predictors import AlphaBetaGammaPredictor, AlphaBetaPredictor
from vs_drake.systems.extrapolation_predictor import (
    DEFAULT_WINDOW_SAMPLES,
    ExtrapolationPredictor,
)
from vs_drake.systems.fuzzy_predictor import (
    DEFAULT_FUZZY_ACCELERATION_SCALE_MPS2,
    DEFAULT_FUZZY_JERK_SCALE_MPS3,
    DEFAULT_FUZZY_VISIBILITY_MEMORY,
    DEFAULT_FUZZY_WIDTH,
    FuzzyPredictor,
)
from vs_drake.systems.kalman_predictors import (
    DEFAULT_ACCELERATION_INCREMENT_STD_MPS2,
    DEFAULT_ACCELERATION_STD_MPS2,
    DEFAULT_JERK_CORRELATION_TIME_S,
    DEFAULT_JERK_STD_MPS3,
    KalmanCAPredictor,
    KalmanCVPredictor,
    KalmanJerkPredictor,
)
from vs_drake.systems.perfect_predictor import PerfectPredictor
from vs_drake.systems.predictor_interface import TargetPredictor
from vs_drake.systems.recursive_predictor import (
    DEFAULT_MAX_COAST_STEPS,
    DEFAULT_MEASUREMENT_STD_M,
)
from vs_drake.systems.state_space_predictor import (
    DEFAULT_INITIAL_ACCELERATION_STD_MPS2,
    DEFAULT_INITIAL_JERK_STD_MPS3,
    DEFAULT_INITIAL_VELOCITY_STD_MPS,
)

__all__ = [
    "PredictorOptions",
    "PredictorKind",
    "PREDICTORS",
    "make_predictor",
    "check_predictor_options",
    "GAIN_OPTIONS",
]


@dataclass
class PredictorOptions:
    """Parameters of the predictors (the scenario's ``predictor_options``), units in comments."""

    # every predictor but perfect
    measurement_std_m: float = DEFAULT_MEASUREMENT_STD_M  # m, σ_z of the measurement model
    max_coast_steps: int = DEFAULT_MAX_COAST_STEPS  # samples; a longer gap restarts the filter
    # extrapolation
    window_samples: int = DEFAULT_WINDOW_SAMPLES  # m >= 2, line through the last m valid samples
    # motion models (Kalman filters; α-β(-γ) variance and default gains; fuzzy)
    acceleration_std_mps2: float = DEFAULT_ACCELERATION_STD_MPS2  # m/s², CV model noise σ_a
    acceleration_increment_std_mps2: float = DEFAULT_ACCELERATION_INCREMENT_STD_MPS2  # m/s², CA
    jerk_std_mps3: float = DEFAULT_JERK_STD_MPS3  # m/s³, Singer-jerk model σ_j
    jerk_correlation_time_s: float = DEFAULT_JERK_CORRELATION_TIME_S  # s, τ_j = 1/α
    # prior stds of the derivatives when a filter (re)starts
    initial_velocity_std_mps: float = DEFAULT_INITIAL_VELOCITY_STD_MPS  # m/s
    initial_acceleration_std_mps2: float = DEFAULT_INITIAL_ACCELERATION_STD_MPS2  # m/s²
    initial_jerk_std_mps3: float = DEFAULT_INITIAL_JERK_STD_MPS3  # m/s³
    # α-β and α-β-γ gains: all given, or a tracking index, or (null) from the model noise
    alpha: float | None = None  # dimensionless
    beta: float | None = None  # dimensionless
    gamma: float | None = None  # dimensionless, α-β-γ only
    tracking_index: float | None = None  # λ = σ T²/σ_z, dimensionless
    # fuzzy combination (FKF-NOTES §3 reconstruction)
    fuzzy_acceleration_scale_mps2: float = DEFAULT_FUZZY_ACCELERATION_SCALE_MPS2  # m/s²
    fuzzy_jerk_scale_mps3: float = DEFAULT_FUZZY_JERK_SCALE_MPS3  # m/s³
    fuzzy_width: float = DEFAULT_FUZZY_WIDTH  # width of the Gaussian membership functions
    fuzzy_visibility_memory: float = DEFAULT_FUZZY_VISIBILITY_MEMORY  # λ_v in [0, 1)


@dataclass(frozen=True)
class PredictorKind:
    """A predictor LeafSystem and the options (constructor arguments) it reads."""

    system_type: type[TargetPredictor]
    option_names: tuple[str, ...]
    predicts_ahead: bool = True  # takes delay_steps; False for the perfect oracle


_COMMON = ("measurement_std_m", "max_coast_steps")
_FILTER = _COMMON + (
    "initial_velocity_std_mps",
    "initial_acceleration_std_mps2",
    "initial_jerk_std_mps3",
)
_JERK = ("jerk_std_mps3", "jerk_correlation_time_s")
GAIN_OPTIONS = ("alpha", "beta", "gamma", "tracking_index")

PREDICTORS: dict[str, PredictorKind] = {
    "perfect": PredictorKind(PerfectPredictor, (), predicts_ahead=False),
    "extrapolation": PredictorKind(ExtrapolationPredictor, _COMMON + ("window_samples",)),
    "alpha_beta": PredictorKind(
        AlphaBetaPredictor,
        _FILTER + ("alpha", "beta", "tracking_index", "acceleration_std_mps2"),
    ),
    "alpha_beta_gamma": PredictorKind(
        AlphaBetaGammaPredictor,
        _FILTER + GAIN_OPTIONS + ("acceleration_increment_std_mps2",),
    ),
    "kalman_cv": PredictorKind(KalmanCVPredictor, _FILTER + ("acceleration_std_mps2",)),
    "kalman_ca": PredictorKind(KalmanCAPredictor, _FILTER + ("acceleration_increment_std_mps2",)),
    "kalman_jerk": PredictorKind(KalmanJerkPredictor, _FILTER + _JERK),
    "fuzzy": PredictorKind(
        FuzzyPredictor,
        _FILTER
        + ("acceleration_std_mps2", "acceleration_increment_std_mps2")
        + _JERK
        + tuple(f.name for f in fields(PredictorOptions) if f.name.startswith("fuzzy_")),
    ),
}


def make_predictor(
    name: str,
    options: PredictorOptions | None = None,
    *,
    period_s: float,
    delay_steps: int,
    size: int = 1,
) -> TargetPredictor:
    """The predictor ``name`` at T_h = ``period_s``, predicting ``delay_steps`` ahead.

    Raises ValueError for an unknown name, for a gain option (alpha, beta, gamma,
    tracking_index) set for a predictor that does not read it, and for any bad value
    (the message starts with the option's name).
    """
    if name not in PREDICTORS:
        raise ValueError(f"predictor must be one of {' | '.join(PREDICTORS)}, got {name!r}")
    kind = PREDICTORS[name]
    options = options if options is not None else PredictorOptions()
    for option in GAIN_OPTIONS:
        if getattr(options, option) is not None and option not in kind.option_names:
            users = [n for n, k in PREDICTORS.items() if option in k.option_names]
            raise ValueError(
                f"{option} is not read by predictor {name!r} (only by {', '.join(users)}),"
                f" got {getattr(options, option)!r}"
            )
    arguments = {option: getattr(options, option) for option in kind.option_names}
    if kind.predicts_ahead:
        arguments["delay_steps"] = delay_steps
    return kind.system_type(period_s=period_s, size=size, **arguments)


def check_predictor_options(
    name: str, options: PredictorOptions, *, period_s: float, delay_steps: int
) -> None:
    """Raises ValueError (naming the option) if ``options`` are bad for any predictor.

    The chosen predictor is built as :func:`make_predictor` would; every other one is
    built too, without the gain options and with d = 0, so that a bad value is caught
    whichever predictor a sweep later picks (a few ms, once per distinct set of options:
    sweeps load thousands of scenarios that share them).
    """
    _check_options(name, astuple(options), period_s, delay_steps)


@functools.lru_cache(maxsize=256)
def _check_options(name: str, values: tuple, period_s: float, delay_steps: int) -> None:
    options = PredictorOptions(*values)
    make_predictor(name, options, period_s=period_s, delay_steps=delay_steps)
    without_gains = replace(options, **{option: None for option in GAIN_OPTIONS})
    for other in PREDICTORS:
        if other != name:
            make_predictor(other, without_gains, period_s=period_s, delay_steps=0)
