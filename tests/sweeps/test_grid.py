"""--grid FIELD=SPEC: ranges, lists, YAML lists; bad specs rejected naming the grid."""

import pytest

from vs_drake.scenario import ScenarioError, load_scenario
from vs_drake.sweeps.grid import parse_grid


def test_range_includes_both_ends():
    axis = parse_grid("K=1:60:60")
    assert axis.field == "K"
    assert [float(v) for v in axis.values] == [float(k) for k in range(1, 61)]
    assert axis.overrides()[:2] == ["K=1.0", "K=2.0"]


def test_range_of_fractions_is_evenly_spaced():
    values = [float(v) for v in parse_grid("Th=0.01:0.04:4").values]
    assert values == pytest.approx([0.01, 0.02, 0.03, 0.04], abs=1e-15)


def test_comma_list_keeps_the_texts():
    assert parse_grid("d=0,1,2,4,8").values == ("0", "1", "2", "4", "8")
    assert parse_grid("scheme = proposed, corke").values == ("proposed", "corke")


def test_yaml_list_for_values_with_commas():
    axis = parse_grid("low_level_numerator=[[0.125, 0.1057], [0.2, 0.05]]")
    scenarios = [load_scenario(None, [o]) for o in axis.overrides()]
    assert [s.low_level_numerator for s in scenarios] == [[0.125, 0.1057], [0.2, 0.05]]
    targets = parse_grid("target=[2*t, 2*sin(pi/2*t)]").values
    assert targets == ("2*t", "2*sin(pi/2*t)")


@pytest.mark.parametrize(
    "text,message",
    [
        ("K", "--grid: expected FIELD=SPEC, got 'K'"),
        ("Kp=1,2", "--grid: unknown field 'Kp' (scenario has: name, scheme"),
        ("predictor_options.a=1", "--grid: unknown field 'predictor_options.a' (predictor_"),
        ("K=1:60", "--grid K: expected start:stop:count (three numbers), got '1:60'"),
        ("K=1:a:3", "--grid K: expected start:stop:count"),
        ("K=1:2:0", "--grid K: count must be an integer >= 1, got '1:2:0'"),
        ("K=1:2:1.5", "--grid K: count must be an integer >= 1"),
        ("K=1:2:1", "--grid K: one value needs start == stop, got '1:2:1'"),
        ("K=nan:1:3", "--grid K: start and stop must be finite"),
        ("K=1:2:1e9", "--grid K: more than 100000 values"),
        ("d=1,1", "--grid d: value '1' is given twice"),
        ("K=", "--grid K: expected values, got ''"),
        ("K=1,,2", "--grid K: expected values, got '1,,2'"),
        ("K=[1", "--grid K: expected a YAML list, got '[1'"),
        ("K=[]", "--grid K: expected values, got '[]'"),
    ],
)
def test_bad_grid_is_rejected_naming_it(text, message):
    with pytest.raises(ScenarioError) as error:
        parse_grid(text)
    assert message in str(error.value)
