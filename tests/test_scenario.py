"""Scenario loading: packaged files, overrides, one-line errors, fuzzing."""

import contextlib
import math
import re

import pytest
import yaml
from hypothesis import given
from hypothesis import strategies as st

from vs_drake.scenario import Scenario, ScenarioError, load_scenario, packaged_scenario_names

FIGURE_PANELS = [f"fig5{p}" for p in "abcd"] + [f"fig6{p}" for p in "abcd"] + ["fig7a", "fig7b"]


def test_every_figure_panel_is_packaged():
    assert set(FIGURE_PANELS) <= set(packaged_scenario_names())


@pytest.mark.parametrize("name", FIGURE_PANELS)
def test_packaged_scenarios_load(name):
    scenario = load_scenario(name)
    assert isinstance(scenario, Scenario)
    assert scenario.d == 2 and scenario.Th in (0.04, 0.002)


def test_figure_parameters_are_the_papers():
    assert load_scenario("fig5c").K == [15.46]  # Fig. 5c caption
    assert load_scenario("fig5d").K == [50.0]  # 2/T_h, Eq. (32)
    assert load_scenario("fig5b").Th == 0.002
    assert [load_scenario(f"fig6{p}").n for p in "abcd"] == [1, 2, 10, 10]
    assert load_scenario("fig6a").K == [0.4 / 0.04]  # Eq. (33)
    assert load_scenario("fig7b").dx_ref == "2*sin(pi/2*t) - 2*t"


def test_defaults_are_the_papers_dynamic_framework():
    s = load_scenario()
    assert (s.Th, s.d, s.n, s.robot, s.kv) == (0.04, 2, 10, "transfer_function", 1.0)
    assert s.low_level_numerator == [0.125, 0.1057]
    assert s.low_level_denominator == [1.0, -1.3758, 0.6065]


def test_overrides_are_parsed_as_yaml_values():
    s = load_scenario(
        "fig6c",
        [
            "K=15",
            "saturation=1.5",
            "target=2*sin(pi/2*t)",
            "Th=1e-3",
            "scheme=corke",
            "saturation=null",
        ],
    )
    assert s.K == [15.0] and s.saturation is None and s.Th == 0.001 and s.scheme == "corke"
    assert s.target == "2*sin(pi/2*t)"


def test_a_file_is_loaded_and_overridden(tmp_path):
    path = tmp_path / "mine.yaml"
    path.write_text("scheme: corke\nK: 4\nd: 3\n")
    s = load_scenario(path, ["d=1"])
    assert (s.scheme, s.K, s.d) == ("corke", [4.0], 1)


@pytest.mark.parametrize(
    "override,message",
    [
        (
            "scheme=foo",
            "scheme: must be one of proposed | corke | corke_predictive | pd, got 'foo'",
        ),
        ("robot=arm", "robot: must be one of"),
        ("bogus=1", "--set: unknown field 'bogus'"),
        ("d=-1", "d: must be an integer in [0, 10000], got -1"),
        ("d=1.5", "d: expected an integer, got 1.5"),
        ("n=0", "n: must be an integer in [1, 10000], got 0"),
        ("Th=0", "Th: must be > 0, got 0.0"),
        ("Th=-0.04", "Th: must be > 0"),
        ("K=nan", "K: must be finite, got [nan]"),
        ("K=inf", "K: must be finite"),
        ("x_r0=.inf", "x_r0: must be finite, got [inf]"),
        ("kv=0", "kv: must be non-zero"),
        ("K=-3", "K: must be >= 0"),
        ("K=[1, 2]", "K: must be one number"),
        ("t_final=0", "t_final: must be > 0"),
        ("saturation=0", "saturation: must be > 0 or null"),
        ("target=__import__('os').system('echo hi')", "target: unknown name '__import__'"),
        ("target=2t", "target: unexpected 't' at position 1"),
        ("target=log(t - 1)", "target: is not finite at t=0 s"),
        ("dx_ref=1/0", "dx_ref: is not finite at t=0 s"),
        ("n=true", "n: expected a number, got True"),
        ("target=[1]", "target: expected text, got [1]"),
        ("K", "--set: expected key=value, got 'K'"),
        ("low_level_numerator=[1, 2, 3, 4]", "low_level_numerator: must not have a higher degree"),
        ("low_level_denominator=[0, 1]", "low_level_denominator: must have a non-zero leading"),
        ("K=[]", "K: expected at least one value, got []"),
        ("predictor=oracle", "predictor: must be one of perfect | extrapolation | alpha_beta"),
        (
            "predictor_options.nope=1",
            "--set: unknown field 'predictor_options.nope' (predictor_opt",
        ),
        ("predictor_options=3", "predictor_options: expected a mapping of fields, got 3"),
        (
            "predictor_options.alpha=0.5",
            "predictor_options.alpha: is not read by predictor 'perfect'"
            " (only by alpha_beta, alpha_beta_gamma), got 0.5",
        ),
        (
            "predictor_options.measurement_std_m=0",
            "predictor_options.measurement_std_m: must be > 0",
        ),
        ("predictor_options.max_coast_steps=1.5", "predictor_options.max_coast_steps: expected an"),
        ("predictor_options.fuzzy_width=x", "predictor_options.fuzzy_width: expected a number"),
        ("camera_noise_std=-0.01", "camera_noise_std: must be >= 0, got -0.01"),
        ("camera_noise_std=nan", "camera_noise_std: must be finite"),
        ("seed=-1", "seed: must be an integer in [0, 2**64 - 1], got -1"),
        ("seed=0.5", "seed: expected an integer, got 0.5"),
        ("seed=18446744073709551616", "seed: must be an integer in [0, 2**64 - 1]"),
    ],
)
def test_bad_values_give_one_line_errors_naming_the_field(override, message):
    with pytest.raises(ScenarioError, match=re.escape(message)) as error:
        load_scenario(None, [override])
    assert "\n" not in str(error.value)


def test_a_bad_render_engine_names_the_field():
    message = "vision.render_engine: must be one of vtk | gl, got 'opengl'"
    with pytest.raises(ScenarioError, match=re.escape(message)):
        load_scenario("fig11", ["camera=rendered", "vision.render_engine=opengl"])


@pytest.mark.parametrize(
    "predictor,option,message",
    [
        ("extrapolation", "window_samples=1", "window_samples: must be an integer >= 2, got 1"),
        ("alpha_beta", "alpha=2.5;beta=0.1", "alpha: must be in (0, 2)"),
        ("alpha_beta", "alpha=0.5", "beta: must be given with alpha (all gains or none)"),
        ("alpha_beta", "gamma=0.1", "gamma: is not read by predictor 'alpha_beta'"),
        ("alpha_beta_gamma", "tracking_index=0", "tracking_index: must be > 0"),
        ("kalman_cv", "acceleration_std_mps2=-1", "acceleration_std_mps2: must be > 0"),
        ("kalman_jerk", "jerk_correlation_time_s=0", "jerk_correlation_time_s: must be > 0"),
        ("fuzzy", "fuzzy_visibility_memory=1", "fuzzy_visibility_memory: must be in [0, 1)"),
        ("fuzzy", "tracking_index=1", "tracking_index: is not read by predictor 'fuzzy'"),
    ],
)
def test_bad_predictor_options_name_the_field(predictor, option, message):
    overrides = [f"predictor={predictor}"] + [f"predictor_options.{o}" for o in option.split(";")]
    with pytest.raises(ScenarioError, match=re.escape(f"predictor_options.{message}")) as error:
        load_scenario(None, overrides)
    assert "\n" not in str(error.value)


def test_predictor_options_from_a_file_and_dotted_overrides(tmp_path):
    path = tmp_path / "p.yaml"
    path.write_text(
        "predictor: alpha_beta\npredictor_options:\n  alpha: 0.4\n  beta: 0.1\n"
        "  measurement_std_m: 0.002\ncamera_noise_std: 0.001\nseed: 7\n"
    )
    s = load_scenario(path, ["predictor_options.beta=0.2", "seed=18446744073709551615"])
    options = s.predictor_options
    assert (options.alpha, options.beta, options.measurement_std_m) == (0.4, 0.2, 0.002)
    assert options.window_samples == 2  # untouched options keep their defaults
    assert (s.camera_noise_std, s.seed) == (0.001, 2**64 - 1)
    assert s.replace(K=[3.0]).predictor_options == options
    whole = load_scenario(path, ["predictor_options={alpha: 0.3, beta: 0.05}"])
    assert whole.predictor_options.measurement_std_m == 0.001  # a mapping replaces the group


def test_camera_noise_is_for_the_geometric_camera():
    overrides = ["robot=cartesian_urdf", "target=turntable", "camera=synthetic", "K=3"]
    with pytest.raises(ScenarioError, match="camera_noise_std: applies to camera: geometric"):
        load_scenario(None, [*overrides, "camera_noise_std=0.001"])
    assert load_scenario(None, overrides).camera_noise_std == 0.0


def test_defaults_keep_the_perfect_predictor_and_no_noise():
    s = load_scenario()
    assert (s.predictor, s.camera_noise_std, s.seed) == ("perfect", 0.0, 0)


def test_missing_file(tmp_path):
    with pytest.raises(ScenarioError, match="no such file or packaged scenario"):
        load_scenario(tmp_path / "missing.yaml")


@pytest.mark.parametrize(
    "text,message",
    [
        ("scheme: [", "not valid YAML"),
        ("- 1\n- 2\n", "expected a mapping of fields, got list"),
        ("speed: 3\n", "unknown field 'speed'"),
        ("K: {a: 1}\n", "K: expected a number"),
    ],
)
def test_bad_files(tmp_path, text, message):
    path = tmp_path / "bad.yaml"
    path.write_text(text)
    with pytest.raises(ScenarioError, match=re.escape(message)):
        load_scenario(path)


def test_replace_validates():
    s = load_scenario("fig6c")
    assert s.replace(K=[3.0]).K == [3.0]
    with pytest.raises(ScenarioError, match="d: must be an integer"):
        s.replace(d=-2)


_FIELDS = [
    "scheme",
    "robot",
    "K",
    "Kd",
    "Th",
    "n",
    "d",
    "kv",
    "target",
    "dx_ref",
    "t_final",
    "x_r0",
    "saturation",
    "low_level_numerator",
    "name",
    "predictor",
    "predictor_options",
    "predictor_options.alpha",
    "predictor_options.window_samples",
    "camera_noise_std",
    "seed",
    "unknown",
]
_VALUES = st.one_of(
    st.none(),
    st.booleans(),
    st.integers(-(10**6), 10**6),
    st.floats(allow_nan=True, allow_infinity=True),
    st.text(max_size=20),
    st.lists(st.floats(allow_nan=True), max_size=4),
    st.dictionaries(st.text(max_size=3), st.integers(), max_size=2),
)


@given(st.dictionaries(st.sampled_from(_FIELDS), _VALUES, max_size=6))
def test_fuzz_any_mapping_loads_or_raises_scenario_error(tmp_path_factory, data):
    path = tmp_path_factory.mktemp("fuzz") / "s.yaml"
    path.write_text(yaml.safe_dump(data))
    try:
        scenario = load_scenario(path)
    except ScenarioError as error:
        assert "\n" not in str(error)
        return
    assert math.isfinite(scenario.Th) and scenario.Th > 0 and scenario.d >= 0 and scenario.n >= 1


@given(st.text(max_size=60))
def test_fuzz_any_text_file_loads_or_raises_scenario_error(tmp_path_factory, text):
    path = tmp_path_factory.mktemp("fuzz") / "s.yaml"
    path.write_text(text, encoding="utf-8")
    with contextlib.suppress(ScenarioError):
        load_scenario(path)


@given(st.sampled_from(_FIELDS), st.text(max_size=30))
def test_fuzz_any_override_loads_or_raises_scenario_error(key, value):
    with contextlib.suppress(ScenarioError):
        load_scenario(None, [f"{key}={value}"])
