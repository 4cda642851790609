"""Scenario: everything that defines one simulation, loaded from YAML.

A scenario is a dataclass read with ``pydrake.common.yaml.yaml_load_typed`` (the
Drake convention). Before that, :func:`load_scenario` checks the text field by
field so that a mistake gets a one-line :class:`ScenarioError` naming the field and
the value, and applies command-line overrides (``--set key=value``, the value read
as a YAML scalar or list, never evaluated).

The defaults are the paper's dynamic framework of Figs. 6–7: T_h = 40 ms, d = 2,
n = 10, Eq. (35) low level, K = 0.4/T_h = 10 (Eq. 33), x_t = 2t, the perfect
predictor and a noise-free camera.
"""

import dataclasses
import math
import types
import typing
from collections.abc import Iterable, Mapping
from dataclasses import dataclass, field
from importlib import resources
from pathlib import Path

import numpy as np
import yaml
from pydrake.common.yaml import yaml_load_typed

from vs_drake.expressions import Expression, ExpressionError, parse_expression
from vs_drake.predictors import PREDICTORS as PREDICTOR_KINDS
from vs_drake.predictors import PredictorOptions, check_predictor_options
from vs_drake.systems.kinematic_controllers import CONTROLLERS
from vs_drake.systems.robot_models import EQ35_DENOMINATOR, EQ35_NUMERATOR
from vs_drake.timing import MultiRatePeriods, commensurate_periods

__all__ = [
    "Scenario",
    "ScenarioError",
    "load_scenario",
    "packaged_scenario_names",
    "SCHEMES",
    "ROBOTS",
    "PREDICTORS",
]

SCHEMES = tuple(CONTROLLERS)
ROBOTS = ("integrator", "continuous_integrator", "transfer_function")
PREDICTORS = tuple(PREDICTOR_KINDS)
MAX_SAMPLES = 10_000_000  # kinematic samples in a run
MAX_FAST_STEPS = 100_000_000  # low-level steps in a run
MAX_RATIO = 10_000  # n
MAX_DELAY_STEPS = 10_000  # d
MAX_SEED = 2**64 - 1


class ScenarioError(ValueError):
    """A scenario field has a bad value; the message names the field and the value."""


@dataclass
class Scenario:
    """One simulation of a single-axis visual-servo loop (Sections 3–4)."""

    name: str = ""  # free text shown in figure titles and summaries
    scheme: str = "proposed"  # proposed | corke | corke_predictive | pd
    robot: str = "transfer_function"  # integrator | continuous_integrator | transfer_function
    # perfect (Assumption 1) | extrapolation | alpha_beta | alpha_beta_gamma | kalman_cv |
    # kalman_ca | kalman_jerk | fuzzy (vs_drake.predictors), predicting d samples ahead
    predictor: str = "perfect"
    predictor_options: PredictorOptions = field(default_factory=PredictorOptions)  # units there
    K: list[float] = field(default_factory=lambda: [10.0])  # 1/s, C(z) = K; Eq. (33): 0.4/T_h
    Kd: list[float] = field(default_factory=lambda: [0.0])  # dimensionless, pd only
    Th: float = 0.04  # s, kinematic (camera) period T_h
    n: int = 10  # T_h / T_s, low-level rate ratio (transfer_function robot only)
    d: int = 2  # camera delay in samples of T_h
    kv: float = 1.0  # camera gain k_v
    target: str = "2*t"  # x_t(t) in m, an expression of t in s
    dx_ref: str = "0"  # Δx_Ref(t) in m, an expression of t in s
    t_final: float = 30.0  # s, last sample time (inclusive)
    x_r0: float = 0.0  # m, robot position at t = 0 (at rest)
    saturation: float | None = None  # m/s, |ẋ_rCont| limit; null for none
    camera_noise_std: float = 0.0  # m, std of the Gaussian noise on the measured Δx (0: exact)
    seed: int = 0  # integer in [0, 2**64 - 1]: the noise is a function of (seed, sample k)
    low_level_numerator: list[float] = field(default_factory=lambda: list(EQ35_NUMERATOR))
    low_level_denominator: list[float] = field(default_factory=lambda: list(EQ35_DENOMINATOR))

    # -- derived quantities, valid after load_scenario() ------------------------------
    def periods(self) -> MultiRatePeriods:
        """The exact (T_h, T_s) pair; T_s = T_h unless the robot has a fast low level."""
        ratio = self.n if self.robot == "transfer_function" else 1
        return commensurate_periods(self.Th, ratio)

    def gains(self) -> np.ndarray:
        """K per axis (1/s)."""
        return np.asarray(self.K, dtype=float)

    def target_expression(self) -> Expression:
        return parse_expression(self.target)

    def dx_ref_expression(self) -> Expression:
        return parse_expression(self.dx_ref)

    def sample_times(self) -> np.ndarray:
        periods = self.periods()
        return np.arange(periods.num_samples(self.t_final)) * periods.kinematic_s

    def replace(self, **changes) -> "Scenario":
        """A validated copy with some fields changed."""
        data = dataclasses.asdict(self)
        data.update(changes)
        return scenario_from_mapping(data)


def packaged_scenario_names() -> list[str]:
    """Names of the scenarios shipped in ``vs_drake/scenarios`` (without ``.yaml``)."""
    folder = resources.files("vs_drake") / "scenarios"
    return sorted(p.name[: -len(".yaml")] for p in folder.iterdir() if p.name.endswith(".yaml"))


def load_scenario(source: str | Path | None = None, overrides: Iterable[str] = ()) -> Scenario:
    """Loads a scenario file (or a packaged scenario name, or the defaults for None).

    ``overrides`` are ``key=value`` strings applied on top; the value is parsed as
    YAML (``K=15``, ``saturation=null``, ``K=[3, 4]``, ``target=2*sin(pi/2*t)``); a
    dotted key sets one field of a nested group (``predictor_options.alpha=0.5``).
    Raises :class:`ScenarioError` for anything wrong.
    """
    data = _read_source(source) if source is not None else {}
    for item in overrides:
        key, value = _parse_override(item)
        group, dot, option = key.partition(".")
        if not dot:
            data[key] = value
            continue
        options = data.get(group)
        if options is None:
            options = {}
        elif not isinstance(options, dict):
            raise ScenarioError(f"{group}: expected a mapping of options, got {options!r}")
        data[group] = {**options, option: value}
    return scenario_from_mapping(data)


def scenario_from_mapping(data: Mapping) -> Scenario:
    """Checks, loads (yaml_load_typed) and validates a mapping of scenario fields."""
    checked = _check_types(data)
    text = yaml.safe_dump(checked, default_flow_style=True, sort_keys=True)
    scenario = yaml_load_typed(schema=Scenario, data=text)
    _validate(scenario)
    return scenario


# -- reading ---------------------------------------------------------------------------
def _read_source(source: str | Path) -> dict:
    path = Path(source)
    if not path.exists() and str(source) in packaged_scenario_names():
        path = Path(str(resources.files("vs_drake") / "scenarios" / f"{source}.yaml"))
    if not path.is_file():
        raise ScenarioError(
            f"scenario: no such file or packaged scenario {str(source)!r}"
            f" (packaged: {', '.join(packaged_scenario_names())})"
        )
    try:
        data = yaml.safe_load(path.read_text(encoding="utf-8"))
    except (yaml.YAMLError, UnicodeDecodeError) as error:
        first_line = str(error).strip().splitlines()[0] if str(error).strip() else type(error)
        raise ScenarioError(f"scenario {str(path)!r}: not valid YAML ({first_line})") from None
    if data is None:
        return {}
    if not isinstance(data, dict):
        raise ScenarioError(
            f"scenario {str(path)!r}: expected a mapping of fields, got {type(data).__name__}"
        )
    return dict(data)


def _parse_override(item: str) -> tuple[str, object]:
    if not isinstance(item, str) or "=" not in item:
        raise ScenarioError(f"--set: expected key=value, got {item!r}")
    key, text = item.split("=", 1)
    key = key.strip()
    group, dot, option = key.partition(".")
    if dot and group in _GROUPS:
        known = [f.name for f in dataclasses.fields(_GROUPS[group])]
        if option not in known:
            raise ScenarioError(f"--set: unknown field {key!r} (known: {', '.join(known)})")
    elif key not in _FIELDS:
        raise ScenarioError(f"--set: unknown field {key!r} (known: {', '.join(_FIELDS)})")
    try:
        value = yaml.safe_load(text) if text.strip() else ""
    except yaml.YAMLError:
        value = text  # e.g. an expression YAML cannot read; the field check decides
    return key, value


# -- field checks ----------------------------------------------------------------------
_FIELDS = {f.name: f for f in dataclasses.fields(Scenario)}
_HINTS = typing.get_type_hints(Scenario)
_GROUPS = {name: hint for name, hint in _HINTS.items() if dataclasses.is_dataclass(hint)}


def _check_types(data: Mapping, schema=Scenario, prefix: str = "") -> dict:
    hints = typing.get_type_hints(schema)
    unknown = [k for k in data if k not in hints]
    if unknown:
        where = prefix.rstrip(".") or "scenario"
        raise ScenarioError(
            f"{where}: unknown field {prefix}{unknown[0]!r} (known: {', '.join(hints)})"
        )
    return {key: _check_value(f"{prefix}{key}", hints[key], value) for key, value in data.items()}


def _check_value(key: str, hint, value):
    if dataclasses.is_dataclass(hint):
        if not isinstance(value, Mapping):
            raise ScenarioError(f"{key}: expected a mapping of options, got {value!r}")
        return _check_types(value, hint, prefix=f"{key}.")
    is_union = typing.get_origin(hint) in (typing.Union, types.UnionType)
    optional = is_union and type(None) in typing.get_args(hint)
    base = next(a for a in typing.get_args(hint) if a is not type(None)) if optional else hint
    if value is None:
        if optional:
            return None
        raise ScenarioError(f"{key}: must not be null")
    if base is str:
        if isinstance(value, bool | list | dict):
            raise ScenarioError(f"{key}: expected text, got {value!r}")
        return str(value)
    if base is int:
        if isinstance(value, int) and not isinstance(value, bool):
            return value  # exact, e.g. a 64-bit seed
        number = _as_number(key, value)
        if not math.isfinite(number) or number != int(number):
            raise ScenarioError(f"{key}: expected an integer, got {value!r}")
        return int(number)
    if base is float:
        return _as_number(key, value)
    if typing.get_origin(base) is list:
        items = value if isinstance(value, list) else [value]
        if not items:
            raise ScenarioError(f"{key}: expected at least one number, got []")
        return [_as_number(key, v) for v in items]
    raise AssertionError(f"unhandled field type {hint} for {key}")


def _as_number(key: str, value) -> float:
    if isinstance(value, bool):
        raise ScenarioError(f"{key}: expected a number, got {value!r}")
    if isinstance(value, int | float):
        return float(value)
    if isinstance(value, str):
        try:
            return float(value.strip())
        except ValueError:
            pass
    raise ScenarioError(f"{key}: expected a number, got {value!r}")


def _validate(s: Scenario) -> None:
    def fail(key, message, value):
        raise ScenarioError(f"{key}: {message}, got {value!r}")

    def finite(key, value):
        values = value if isinstance(value, list) else [value]
        if not all(math.isfinite(v) for v in values):
            fail(key, "must be finite", value)

    if s.scheme not in SCHEMES:
        fail("scheme", f"must be one of {' | '.join(SCHEMES)}", s.scheme)
    if s.robot not in ROBOTS:
        fail("robot", f"must be one of {' | '.join(ROBOTS)}", s.robot)
    if s.predictor not in PREDICTORS:
        fail("predictor", f"must be one of {' | '.join(PREDICTORS)}", s.predictor)
    finite("camera_noise_std", s.camera_noise_std)
    if s.camera_noise_std < 0:
        fail("camera_noise_std", "must be >= 0", s.camera_noise_std)
    if not 0 <= s.seed <= MAX_SEED:
        fail("seed", "must be an integer in [0, 2**64 - 1]", s.seed)
    for key in ("Th", "kv", "t_final", "x_r0"):
        finite(key, getattr(s, key))
    if s.Th <= 0:
        fail("Th", "must be > 0", s.Th)
    if not 1 <= s.n <= MAX_RATIO:
        fail("n", f"must be an integer in [1, {MAX_RATIO}]", s.n)
    if not 0 <= s.d <= MAX_DELAY_STEPS:
        fail("d", f"must be an integer in [0, {MAX_DELAY_STEPS}]", s.d)
    if s.kv == 0:
        fail("kv", "must be non-zero", s.kv)
    if s.t_final <= 0:
        fail("t_final", "must be > 0", s.t_final)
    for key in ("K", "Kd"):
        value = getattr(s, key)
        finite(key, value)
        if len(value) != 1:
            fail(key, "must be one number (this scenario has one axis)", value)
        if any(v < 0 for v in value):
            fail(key, "must be >= 0", value)
    if s.saturation is not None:
        finite("saturation", s.saturation)
        if s.saturation <= 0:
            fail("saturation", "must be > 0 or null", s.saturation)
    for key in ("low_level_numerator", "low_level_denominator"):
        finite(key, getattr(s, key))
    if s.low_level_denominator[0] == 0:
        fail(
            "low_level_denominator",
            "must have a non-zero leading coefficient",
            s.low_level_denominator,
        )
    if len(np.trim_zeros(s.low_level_numerator, "f")) > len(s.low_level_denominator):
        fail(
            "low_level_numerator",
            "must not have a higher degree than the denominator",
            s.low_level_numerator,
        )
    try:
        periods = s.periods()
    except ValueError as error:
        raise ScenarioError(f"Th: {error}") from None
    _validate_predictor(s, periods.kinematic_s)
    if s.t_final / periods.kinematic_s > MAX_SAMPLES:
        fail("t_final", f"gives more than {MAX_SAMPLES} samples of T_h", s.t_final)
    if periods.num_samples(s.t_final) * periods.ratio > MAX_FAST_STEPS:
        fail("t_final", f"gives more than {MAX_FAST_STEPS} low-level steps", s.t_final)
    times = np.arange(periods.num_samples(s.t_final)) * periods.kinematic_s
    for key in ("target", "dx_ref"):
        text = getattr(s, key)
        try:
            expression = parse_expression(text)
        except ExpressionError as error:
            raise ScenarioError(f"{key}: {error}") from None
        values = np.broadcast_to(expression(times), times.shape)
        bad = ~np.isfinite(values)
        if bad.any():
            fail(key, f"is not finite at t={times[bad][0]:g} s", text)


def _validate_predictor(s: Scenario, period_s: float) -> None:
    """Builds the predictors once, so a bad option fails here naming its field."""
    try:
        check_predictor_options(
            s.predictor, s.predictor_options, period_s=period_s, delay_steps=s.d
        )
    except ValueError as error:
        option, _, rest = str(error).partition(" ")
        if option in _GROUPS["predictor_options"].__dataclass_fields__:
            raise ScenarioError(f"predictor_options.{option}: {rest}") from None
        raise ScenarioError(f"predictor_options: {error}") from None
