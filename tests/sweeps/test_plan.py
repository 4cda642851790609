"""plan_sweep: the grid product x seeds, each point validated as --set would validate it."""

import dataclasses
import json

import pytest

from vs_drake.scenario import Scenario, ScenarioError, load_scenario
from vs_drake.sweeps import plan as plan_module
from vs_drake.sweeps.grid import GridAxis, parse_grid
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
            "fig5a", ["t_final=2", f"K={values['K']}", f"scheme={values['scheme']}"]
        )
        assert Scenario(**json.loads(point.scenario_json)) == expected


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
        (["Th=0.04,1e-9"], ["t_final=2"], 1, "--grid Th=1e-9: t_final: gives more than"),
    ],
)
def test_bad_sweeps_are_rejected(grids, overrides, seeds, message):
    with pytest.raises(ScenarioError) as error:
        plan_of(*grids, overrides=overrides, seeds=seeds)
    assert message in str(error.value)


@pytest.mark.skipif(scenario_has_seed(), reason="the Scenario has a seed field now")
def test_without_a_seed_field_the_seeds_share_one_scenario():
    plan = plan_of("K=1,2", seeds=3)
    assert not plan.seeded
    for first, *others in (plan.points[0:3], plan.points[3:6]):
        assert {p.scenario_json for p in others} == {first.scenario_json}
        assert [p.seed for p in (first, *others)] == [0, 1, 2]
    assert len({p.key for p in plan.points}) == 6


@pytest.mark.skipif(not scenario_has_seed(), reason="the Scenario has no seed field yet")
def test_with_a_seed_field_each_seed_is_its_own_scenario():
    plan = plan_of("K=1,2", seeds=3)
    assert plan.seeded
    assert [json.loads(p.scenario_json)["seed"] for p in plan.points] == [0, 1, 2] * 2
    with pytest.raises(ScenarioError, match="use --seeds"):
        plan_of("seed=1,2")


def test_the_seed_reaches_a_seeded_scenario_as_an_override(monkeypatch):
    # Until the seed field is on main: a Scenario with one, and a loader that takes it.
    @dataclasses.dataclass
    class SeededScenario(Scenario):
        seed: int = 0

    requests = []

    def load_with_seed(source, overrides):
        requests.append(list(overrides))
        seed = [int(o.split("=")[1]) for o in overrides if o.startswith("seed=")]
        plain = load_scenario(source, [o for o in overrides if not o.startswith("seed=")])
        return SeededScenario(**dataclasses.asdict(plain), seed=seed[0] if seed else 0)

    monkeypatch.setattr(plan_module, "scenario_has_seed", lambda: True)
    monkeypatch.setattr(plan_module, "load_scenario", load_with_seed)
    plan = plan_of("K=1,2", seeds=2)
    assert plan.seeded
    assert requests[1:] == [  # the first is the base scenario, checked on its own
        ["t_final=2", f"K={k}", f"seed={s}"] for k in (1, 2) for s in (0, 1)
    ]
    assert [json.loads(p.scenario_json)["seed"] for p in plan.points] == [0, 1, 0, 1]
    assert len({p.scenario_json for p in plan.points}) == 4
    with pytest.raises(ScenarioError, match="use --seeds"):
        plan_sweep("fig5a", [], [GridAxis("seed", ("1", "2"))])
    with pytest.raises(ScenarioError, match="use --seeds"):
        plan_sweep("fig5a", ["seed=3"], [])
