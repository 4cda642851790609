"""simulate() stops at the first t_k whose robot position is out of bounds, keeping it."""

import numpy as np
import pytest

from vs_drake.builder import build_diagram
from vs_drake.cartesian_experiment import travel_limits
from vs_drake.scenario import load_scenario
from vs_drake.simulate import simulate


def test_a_run_stops_at_the_first_sample_beyond_the_limit_and_keeps_it():
    scenario = load_scenario("fig5a", ["K=100", "t_final=2"])  # far beyond K_max: diverges
    free = simulate(scenario, divergence_limit_m=1e300)  # the same run, never stopped
    limit = 10.0
    first = int(np.flatnonzero(np.abs(free.x_r) > limit)[0])
    stopped = simulate(scenario, divergence_limit_m=limit)
    assert stopped.diverged and stopped.diverged_at == free.t[first]
    assert stopped.t.size == first + 1  # the sample that diverged is kept, none after it
    np.testing.assert_array_equal(stopped.x_r, free.x_r[: first + 1])
    np.testing.assert_array_equal(stopped.u, free.u[: first + 1])


def test_a_run_within_the_limit_does_not_diverge():
    result = simulate(load_scenario("fig5a", ["t_final=2"]), divergence_limit_m=10.0)
    assert not result.diverged and result.diverged_at is None
    assert result.t[-1] == pytest.approx(2.0)


def test_the_gantry_stops_at_its_travel_limits():
    scenario = load_scenario("fig11", ["K=[200, 200]", "saturation=null", "t_final=4"])
    result = simulate(scenario)
    travel = travel_limits(build_diagram(scenario), scenario)
    assert result.diverged
    inside = np.all(np.abs(result.x_r[:-1]) <= travel, axis=1)
    assert inside.all()  # every sample before the last was within the travel
    assert np.any(np.abs(result.x_r[-1]) > travel)  # the last one left it
