"""plan_sweep: the grid product x seeds, each point validated as --set would validate it."""

import json

import pytest

from vs_drake.scenario import ScenarioError, load_scenario, scenario_from_mapping
from vs_drake.sweeps import plan as plan_module
from vs_drake.sweeps.grid import parse_grid
from vs_drake.sweeps.plan import plan_sweep, scenario_has_seed


def plan_of(*grids, seeds=1, overrides=("t_final=2",), source="fig5a"):
    return plan_sweep(source, list(overrides), [parse_grid(g) for g in grids], seeds=seeds)


def test_product_first_axis_slowest_seeds_innermost():
    plan = plan_of("K=1,2", "d=0,3", seeds=2)
    assert plan.fields == ("K", "d") and plan.num_grid_points == 4
    assert [(dict(p.parameters), p.seed) for p in plan.points] == [
        ({"K": k, "d": d}, seed) for k in ("1.0", "2.0") for d in ("0", "3") for seed in (0, 1)
    ]
    assert plan.columns[:3] == ("K", "d", "seed") and plan.columns[-1] == "scenario"


def test_each_point_is_the_scenario_set_would_give():
    for point in plan_of("K=1:3:3", "scheme=proposed,corke").points:
        values = dict(point.parameters)
        expected = load_scenario(
            "fig5a", ["t_final=2", f"K={values['K']}", f"scheme={values['scheme']}", "seed=0"]
        )
        assert scenario_from_mapping(json.loads(point.scenario_json)) == expected
        # What a worker gets: the fields off their defaults, the same scenario.
        assert scenario_from_mapping(json.loads(point.task_json)) == expected
        assert len(point.task_json) < len(point.scenario_json) / 3


def test_a_bad_grid_value_gets_the_message_set_gives():
    with pytest.raises(ScenarioError) as set_error:
        load_scenario("fig5a", ["d=2.6666666666666665"])
    with pytest.raises(ScenarioError) as grid_error:
        plan_of("d=0:8:4")
    assert str(grid_error.value) == f"--grid d=2.6666666666666665: {set_error.value}"


@pytest.mark.parametrize(
    "grids,overrides,seeds,message",
    [
        (["K=-1,1"], ["t_final=2"], 1, "--grid K=-1: K: must be >= 0, got [-1.0]"),
        (["d=1,1.0"], ["t_final=2"], 1, "--grid: d=1 and d=1.0 are the same scenario"),
        (["K=1,2", "K=3"], ["t_final=2"], 1, "--grid K: the field is given twice"),
        (["K=1,2"], ["K=3"], 1, "--grid K: the field is also given by --set"),
        (["K=1,2"], ["t_final=2"], 0, "--seeds: must be an integer >= 1, got 0"),
        (["K=1,2"], ["t_final=-2"], 1, "t_final: must be > 0, got -2.0"),
        (["t_final=2,1e9"], [], 1, "--grid t_final=1e9: t_final: gives more than"),
    ],
)
def test_bad_sweeps_are_rejected(grids, overrides, seeds, message):
    with pytest.raises(ScenarioError) as error:
        plan_of(*grids, overrides=overrides, seeds=seeds)
    assert message in str(error.value)


def test_each_seed_is_its_own_scenario():
    plan = plan_of("K=1,2", seeds=3)
    assert scenario_has_seed() and plan.seeded
    assert [json.loads(p.scenario_json)["seed"] for p in plan.points] == [0, 1, 2] * 2
    assert len({p.scenario_json for p in plan.points}) == 6
    for message, grids, overrides in (
        ("use --seeds", ["seed=1,2"], []),
        ("use --seeds", [], ["seed=3"]),
    ):
        with pytest.raises(ScenarioError, match=message):
            plan_sweep("fig5a", overrides, [parse_grid(g) for g in grids])


def test_the_seed_is_passed_as_the_override_seed_i(monkeypatch):
    requests = []

    def recording_load(source, overrides):
        requests.append(list(overrides))
        return load_scenario(source, overrides)

    monkeypatch.setattr(plan_module, "load_scenario", recording_load)
    plan_of("K=1,2", seeds=2)
    assert requests[1:] == [  # the first is the base scenario, checked on its own
        ["t_final=2", f"K={k}", f"seed={s}"] for k in (1, 2) for s in (0, 1)
    ]


def test_without_a_seed_field_the_seeds_share_one_scenario(monkeypatch):
    # A Scenario without randomness (no seed field): the seeds are one simulation.
    monkeypatch.setattr(plan_module, "scenario_has_seed", lambda: False)
    plan = plan_of("K=1,2", seeds=3)
    assert not plan.seeded
    for first, *others in (plan.points[0:3], plan.points[3:6]):
        assert {p.scenario_json for p in others} == {first.scenario_json}
        assert [p.seed for p in (first, *others)] == [0, 1, 2]
    assert len({p.key for p in plan.points}) == 6


def test_nested_fields_are_swept_with_dots():
    grid = "predictor_options.measurement_std_m=0.001,0.01"
    plan = plan_of(grid, overrides=["t_final=2", "predictor=kalman_cv"])
    assert plan.fields == ("predictor_options.measurement_std_m",)
    cells = [dict(p.parameters)["predictor_options.measurement_std_m"] for p in plan.points]
    assert cells == ["0.001", "0.01"]
    stds = [
        json.loads(p.scenario_json)["predictor_options"]["measurement_std_m"] for p in plan.points
    ]
    assert stds == [0.001, 0.01]
