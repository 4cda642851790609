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
    "parse_override",
    "scenario_from_mapping",
    "packaged_scenario_names",
    "SCHEMES",
    "ROBOTS",
    "PREDICTORS",
]

SCHEMES = tuple(CONTROLLERS)
ROBOTS = ("integrator", "continuous_integrator", "transfer_function", "cartesian_urdf")
TURNTABLE_TARGET = "turntable"  # the target of robot: cartesian_urdf
INTEGRATION_SCHEMES = ("runge_kutta2", "runge_kutta3", "runge_kutta5", "semi_explicit_euler")
CAMERAS = ("geometric", "rendered", "synthetic")
RENDER_BACKENDS = ("EGL", "GLX")
RENDER_ENGINES = ("vtk", "gl")
PREDICTORS = tuple(PREDICTOR_KINDS)
MAX_SAMPLES = 10_000_000  # kinematic samples in a run
MAX_FAST_STEPS = 100_000_000  # low-level steps in a run
MAX_RATIO = 10_000  # n
MAX_DELAY_STEPS = 10_000  # d
MAX_SEED = 2**64 - 1


# libyaml's safe loader and dumper when PyYAML was built with it (same results, ~10×
# faster: sweeps load thousands of scenarios), else PyYAML's pure-Python ones.
_YAML_LOADER = getattr(yaml, "CSafeLoader", yaml.SafeLoader)
_YAML_DUMPER = getattr(yaml, "CSafeDumper", yaml.SafeDumper)


class ScenarioError(ValueError):
    """A scenario field has a bad value; the message names the field and the value."""


@dataclass
class CartesianOptions:
    """The Section 6 experiment (robot: cartesian_urdf): gantry, low-level loops, turntable."""

    gantry_model: str = "package://vs_drake/cartesian_gantry.urdf"
    turntable_model: str = "package://vs_drake/turntable.urdf"
    gantry_joints: list[str] = field(default_factory=lambda: ["x_joint", "y_joint", "z_joint"])
    camera_frame: str = "camera_optical"  # its origin is x_r
    marker_frame: str = "marker"  # its origin is x_t
    turntable_joint: str = "turntable_joint"
    turntable_speed_radps: float = 2 * math.pi / 2.5  # ω of Section 6.2
    turntable_drive_gain_Nms_per_rad: float = 2.0  # speed servo b_t: J/b_t = 0.047 s
    initial_marker_angle_rad: float = 0.0
    # Low-level PI velocity loops (X, Y, Z), tuned for Fig. 10's 99 % settling times of a
    # 0.7 m/s step, 0.33 s (X) and 0.25 s (Y), 20 % overshoot: tools/tune_velocity_loops.py.
    proportional_gain_Ns_per_m: list[float] = field(default_factory=lambda: [1230.0, 790.0, 375.0])
    integral_gain_N_per_m: list[float] = field(default_factory=lambda: [13700.0, 11300.0, 7000.0])
    velocity_filter_time_constant_s: float = 0.003  # low-pass on M(z)'s estimate, 0 for none
    encoder_resolution_m: float = 7.67e-6  # 2π·0.02 m / 16384 counts; 0 for exact
    z_velocity_reference_mps: float = 0.0  # Z holds its position
    # Continuous-plant integration: fixed steps of T_s (one per PI period, the force being
    # constant over each), or error-controlled at `integration_accuracy` when it is set.
    integration_scheme: str = "runge_kutta2"
    integration_accuracy: float | None = None


@dataclass
class VisionOptions:
    """The camera and blob detector of Section 6.1 (camera: rendered | synthetic)."""

    width_px: int = 640
    height_px: int = 480
    focal_px: float = 400.0  # 400 px/m on the turntable plane, 1 m below the camera
    # camera: rendered's renderer: vtk (RenderEngineVtk, headless through EGL) | gl
    # (RenderEngineGl: about 3× faster here, but through GLX: it needs an X display, and
    # starts a private Xvfb when DISPLAY is unset — see vs_drake/virtual_display.py)
    render_engine: str = "vtk"
    render_backend: str = "EGL"  # RenderEngineVtk backend for camera: rendered
    min_area_px: float = 20.0  # smaller blobs are not the marker
    # Real-world effects, off by default, drawn from (seed, frame index):
    pixel_noise_std_px: float = 0.0  # Gaussian noise on the centroid
    frame_drop_probability: float = 0.0  # each frame lost with this probability
    occlusions_s: list[list[float]] = field(default_factory=list)  # [[t0, t1], …] marker hidden


@dataclass
class Scenario:
    """One simulation: a single-axis loop of Sections 3–4 or the Section 6 experiment."""

    name: str = ""  # free text shown in figure titles and summaries
    scheme: str = "proposed"  # proposed | corke | corke_predictive | pd
    # integrator | continuous_integrator | transfer_function | cartesian_urdf
    robot: str = "transfer_function"
    # perfect (Assumption 1) | extrapolation | alpha_beta | alpha_beta_gamma | kalman_cv |
    # kalman_ca | kalman_jerk | fuzzy (vs_drake.predictors), predicting d samples ahead
    predictor: str = "perfect"
    predictor_options: PredictorOptions = field(default_factory=PredictorOptions)  # units there
    # Per-axis fields take one number (for every axis) or one per axis (X, Y).
    K: list[float] = field(default_factory=lambda: [10.0])  # 1/s, C(z) = K; Eq. (33): 0.4/T_h
    Kd: list[float] = field(default_factory=lambda: [0.0])  # dimensionless, pd only
    Th: float = 0.04  # s, kinematic (camera) period T_h
    n: int = 10  # T_h / T_s, low-level rate ratio (transfer_function, cartesian_urdf)
    d: int = 2  # camera delay in samples of T_h
    kv: float = 1.0  # camera gain k_v
    target: str = "2*t"  # x_t(t) in m, an expression of t in s; "turntable" for cartesian_urdf
    dx_ref: str = "0"  # Δx_Ref(t) in m, an expression of t in s
    t_final: float = 30.0  # s, last sample time (inclusive)
    x_r0: list[float] = field(default_factory=lambda: [0.0])  # m, per axis, at rest at t = 0
    saturation: float | None = None  # m/s, |ẋ_rCont| limit; null for none
    # m, std of the Gaussian noise on Δx of camera: geometric, drawn from (seed, sample k)
    camera_noise_std: float = 0.0
    low_level_numerator: list[float] = field(default_factory=lambda: list(EQ35_NUMERATOR))
    low_level_denominator: list[float] = field(default_factory=lambda: list(EQ35_DENOMINATOR))
    cartesian: CartesianOptions = field(default_factory=CartesianOptions)
    camera: str = "geometric"  # geometric | rendered | synthetic (the latter two: cartesian_urdf)
    vision: VisionOptions = field(default_factory=VisionOptions)
    seed: int = 0  # in [0, 2**64 - 1]; seeds every random effect: same seed, same numbers

    # -- derived quantities, valid after load_scenario() ------------------------------
    def periods(self) -> MultiRatePeriods:
        """The exact (T_h, T_s) pair; T_s = T_h unless the robot has a fast low level."""
        ratio = self.n if self.robot in ("transfer_function", "cartesian_urdf") else 1
        return commensurate_periods(self.Th, ratio)

    @property
    def num_axes(self) -> int:
        """1 for the single-axis loops, 2 (X, Y) for the Cartesian robot."""
        return 2 if self.robot == "cartesian_urdf" else 1

    @property
    def axis_names(self) -> tuple[str, ...]:
        return ("x", "y") if self.num_axes == 2 else ("x",)

    def per_axis(self, name: str) -> np.ndarray:
        """A per-axis field (K, Kd, x_r0) broadcast to one value per axis."""
        return np.broadcast_to(
            np.asarray(getattr(self, name), dtype=float), (self.num_axes,)
        ).copy()

    def gains(self) -> np.ndarray:
        """K per axis (1/s)."""
        return self.per_axis("K")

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
    YAML (``K=15``, ``saturation=null``, ``K=[3, 4]``, ``target=2*sin(pi/2*t)``);
    nested fields are reached with dots (``cartesian.encoder_resolution_m=0``).
    Raises :class:`ScenarioError` for anything wrong.
    """
    data = _read_source(source) if source is not None else {}
    for item in overrides:
        path, value = parse_override(item)
        target = data
        for part in path[:-1]:
            existing = target.get(part)
            target[part] = dict(existing) if isinstance(existing, dict) else {}
            target = target[part]
        target[path[-1]] = value
    return scenario_from_mapping(data)


def scenario_from_mapping(data: Mapping) -> Scenario:
    """Checks, loads (yaml_load_typed) and validates a mapping of scenario fields."""
    checked = _check_types(data)
    text = yaml.dump(checked, Dumper=_YAML_DUMPER, default_flow_style=True, sort_keys=True)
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
        data = yaml.load(path.read_text(encoding="utf-8"), Loader=_YAML_LOADER)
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


def parse_override(item: str) -> tuple[list[str], object]:
    """``"a.b=value"`` -> (["a", "b"], value): the field path checked, the value as YAML."""
    if not isinstance(item, str) or "=" not in item:
        raise ScenarioError(f"--set: expected key=value, got {item!r}")
    key, text = item.split("=", 1)
    path = [part.strip() for part in key.split(".")]
    schema = Scenario
    for depth, part in enumerate(path):
        fields = _fields(schema)
        if part not in fields:
            where = ".".join(path[:depth]) or "scenario"
            raise ScenarioError(
                f"--set: unknown field {key.strip()!r} ({where} has: {', '.join(fields)})"
            )
        schema = _hints(schema)[part]
        if depth < len(path) - 1 and not dataclasses.is_dataclass(schema):
            raise ScenarioError(f"--set: {'.'.join(path[: depth + 1])!r} has no fields")
    try:
        value = yaml.load(text, Loader=_YAML_LOADER) if text.strip() else ""
    except yaml.YAMLError:
        value = text  # e.g. an expression YAML cannot read; the field check decides
    return path, value


# -- field checks ----------------------------------------------------------------------
def _fields(schema) -> list[str]:
    return [f.name for f in dataclasses.fields(schema)]


def _hints(schema) -> dict:
    return typing.get_type_hints(schema)


def _check_types(data: Mapping, schema=Scenario, prefix: str = "") -> dict:
    fields = _fields(schema)
    unknown = [k for k in data if k not in fields]
    if unknown:
        where = prefix.rstrip(".") or "scenario"
        raise ScenarioError(
            f"{where}: unknown field {prefix + str(unknown[0])!r} (known: {', '.join(fields)})"
        )
    hints = _hints(schema)
    return {key: _check_value(prefix + key, hints[key], value) for key, value in data.items()}


def _check_value(key: str, hint, value):
    is_union = typing.get_origin(hint) in (typing.Union, types.UnionType)
    optional = is_union and type(None) in typing.get_args(hint)
    base = next(a for a in typing.get_args(hint) if a is not type(None)) if optional else hint
    if value is None:
        if optional:
            return None
        raise ScenarioError(f"{key}: must not be null")
    if dataclasses.is_dataclass(base):
        if not isinstance(value, dict):
            raise ScenarioError(f"{key}: expected a mapping of fields, got {value!r}")
        return _check_types(value, base, f"{key}.")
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
        (item_type,) = typing.get_args(base)
        return [_check_value(key, item_type, v) for v in items]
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

    for key in ("K", "Kd", "x_r0", "low_level_numerator", "low_level_denominator"):
        if not getattr(s, key):
            fail(key, "expected at least one value", getattr(s, key))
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
    if len(s.x_r0) not in (1, s.num_axes):
        fail("x_r0", f"must be one number or {s.num_axes} (one per axis)", s.x_r0)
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
        if len(value) not in (1, s.num_axes):
            axes = "one axis" if s.num_axes == 1 else f"{s.num_axes} axes"
            fail(key, f"must be one number or one per axis (this scenario has {axes})", value)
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
    expressions = ["dx_ref"]
    if s.camera not in CAMERAS:
        fail("camera", f"must be one of {' | '.join(CAMERAS)}", s.camera)
    if s.camera != "geometric" and s.camera_noise_std != 0:
        fail(
            "camera_noise_std",
            "applies to camera: geometric (a rendered or synthetic camera has"
            " vision.pixel_noise_std_px)",
            s.camera_noise_std,
        )
    if s.camera != "geometric" and s.robot != "cartesian_urdf":
        fail("camera", "needs robot cartesian_urdf (the single-axis loops have no scene)", s.camera)
    if s.robot == "cartesian_urdf":
        if s.target != TURNTABLE_TARGET:
            fail("target", f"must be {TURNTABLE_TARGET!r} for robot cartesian_urdf", s.target)
        _validate_cartesian(s.cartesian)
        _validate_vision(s.vision)
    else:
        expressions.append("target")
    for key in expressions:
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
        if option in _fields(PredictorOptions):
            raise ScenarioError(f"predictor_options.{option}: {rest}") from None
        raise ScenarioError(f"predictor_options: {error}") from None


def _validate_cartesian(c: CartesianOptions) -> None:
    def fail(key, message, value):
        raise ScenarioError(f"cartesian.{key}: {message}, got {value!r}")

    for key in ("turntable_speed_radps", "initial_marker_angle_rad", "z_velocity_reference_mps"):
        if not math.isfinite(getattr(c, key)):
            fail(key, "must be finite", getattr(c, key))
    if not (
        math.isfinite(c.turntable_drive_gain_Nms_per_rad) and c.turntable_drive_gain_Nms_per_rad > 0
    ):
        fail("turntable_drive_gain_Nms_per_rad", "must be > 0", c.turntable_drive_gain_Nms_per_rad)
    if c.integration_scheme not in INTEGRATION_SCHEMES:
        fail(
            "integration_scheme",
            f"must be one of {' | '.join(INTEGRATION_SCHEMES)}",
            c.integration_scheme,
        )
    accuracy = c.integration_accuracy
    if accuracy is not None and not (math.isfinite(accuracy) and 0 < accuracy < 1):
        fail("integration_accuracy", "must be in (0, 1) or null", accuracy)
    for key in ("velocity_filter_time_constant_s", "encoder_resolution_m"):
        value = getattr(c, key)
        if not (math.isfinite(value) and value >= 0):
            fail(key, "must be >= 0", value)
    if len(c.gantry_joints) != 3:
        fail("gantry_joints", "must name the X, Y and Z joints", c.gantry_joints)
    for key in ("proportional_gain_Ns_per_m", "integral_gain_N_per_m"):
        value = getattr(c, key)
        if len(value) not in (1, 3):  # (an empty list included)
            fail(key, "must be one number or three (X, Y, Z)", value)
        if not all(math.isfinite(v) and v >= 0 for v in value):
            fail(key, "must be finite and >= 0", value)
    if not all(v > 0 for v in c.proportional_gain_Ns_per_m):
        fail("proportional_gain_Ns_per_m", "must be > 0", c.proportional_gain_Ns_per_m)


def _validate_vision(v: VisionOptions) -> None:
    def fail(key, message, value):
        raise ScenarioError(f"vision.{key}: {message}, got {value!r}")

    for key in ("width_px", "height_px"):
        if not 16 <= getattr(v, key) <= 8192:
            fail(key, "must be an integer in [16, 8192]", getattr(v, key))
    for key in ("focal_px", "min_area_px"):
        value = getattr(v, key)
        if not (math.isfinite(value) and value > 0):
            fail(key, "must be > 0", value)
    if v.render_engine not in RENDER_ENGINES:
        fail("render_engine", f"must be one of {' | '.join(RENDER_ENGINES)}", v.render_engine)
    if v.render_backend not in RENDER_BACKENDS:
        fail("render_backend", f"must be one of {' | '.join(RENDER_BACKENDS)}", v.render_backend)
    if not (math.isfinite(v.pixel_noise_std_px) and v.pixel_noise_std_px >= 0):
        fail("pixel_noise_std_px", "must be >= 0", v.pixel_noise_std_px)
    if not 0 <= v.frame_drop_probability <= 1:
        fail("frame_drop_probability", "must be in [0, 1]", v.frame_drop_probability)
    for window in v.occlusions_s:
        if len(window) != 2 or not all(math.isfinite(t) for t in window) or window[0] > window[1]:
            fail("occlusions_s", "must be [start, end] pairs (s) with start <= end", v.occlusions_s)
