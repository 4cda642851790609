import math

import pytest

from vs_drake.analysis import k_max
from vs_drake.scenario import load_scenario
from vs_drake.simulated_stability import (
    assess_stability,
    free_response_grows,
    simulated_gain_limit,
)


def test_free_response_decays_for_a_stable_loop():
    result = assess_stability(load_scenario("fig5a", ["scheme=proposed", "K=10"]))
    # Proposed, discrete ideal framework: e(k+1) = (1 − K·T_h) e(k) + forcing, pole 0.6.
    # Over the run the perturbation shrinks by 0.6^375, far below the threshold.
    assert result.verdict == "stable" and result.growth_ratio < 1e-10


def test_pole_on_the_unit_circle_is_marginal():
    result = assess_stability(load_scenario("fig5d", ["scheme=proposed"]))  # pole −1
    assert result.verdict == "marginal"
    assert result.growth_ratio == pytest.approx(1.0, abs=0.01)


def test_divergence_is_unstable_with_its_time():
    result = assess_stability(load_scenario("fig5d", ["scheme=corke"]))
    assert result.verdict == "unstable" and math.isinf(result.growth_ratio)
    assert 0 < result.diverged_at < 20


def test_slow_growth_is_unstable():
    result = assess_stability(load_scenario("fig6b", ["scheme=corke"]))  # Fig. 6b
    assert result.verdict == "unstable" and result.diverged_at is None and result.growth_ratio > 2


# -- the gain limit, simulated against the analysis -------------------------------------
LIMIT_POINTS = [
    # scheme, robot, d, n, Kd: the discrete kinematic framework and Eq. (35)
    ("corke", "integrator", 2, 1, 0.0),  # K·T_h = 0.618 (Fig. 5c)
    ("proposed", "integrator", 2, 1, 0.0),  # K·T_h = 2 (Eq. 32)
    ("corke", "integrator", 7, 1, 0.0),
    ("proposed", "transfer_function", 2, 10, 0.0),
    ("corke", "transfer_function", 2, 2, 0.0),
    ("pd", "transfer_function", 1, 3, 0.3),
]


@pytest.mark.parametrize("scheme,robot,d,n,Kd", LIMIT_POINTS)
def test_analytic_k_max_separates_decaying_from_growing_simulations(scheme, robot, d, n, Kd):
    """0.5 % below vs_drake.analysis.k_max the Drake loop's free response decays, above it grows."""
    overrides = [f"scheme={scheme}", f"robot={robot}", f"d={d}", f"n={n}", f"Kd={Kd}"]
    scenario = load_scenario(None, overrides)
    limit = k_max(scheme, Th=0.04, d=d, n=n, robot=robot, Kd=Kd)
    assert not free_response_grows(scenario, 0.995 * limit, samples=1000)
    assert free_response_grows(scenario, 1.005 * limit, samples=1000)


def test_bisection_from_an_arbitrary_guess_finds_corkes_limit():
    scenario = load_scenario("fig5a", ["scheme=corke"])
    limit = simulated_gain_limit(scenario, k_guess=40.0, rel_tol=4e-3, samples=1000)
    assert limit.low < limit.high <= limit.low * 1.004
    assert limit.low * 0.04 <= 2 * math.sin(math.pi / 10) <= limit.high * 0.04  # 0.618
    assert limit.runs < 20


@pytest.mark.parametrize(
    "arguments,message",
    [
        (dict(k_guess=0.0), "k_guess must be a finite number > 0"),
        (dict(k_guess=1.0, bracket_factor=1.0), "bracket_factor must be > 1"),
        (dict(k_guess=1.0, rel_tol=0.0), "rel_tol must be > 0"),
    ],
)
def test_bad_bisection_arguments_are_rejected(arguments, message):
    with pytest.raises(ValueError, match=message):
        simulated_gain_limit(load_scenario("fig5a"), **arguments)
    with pytest.raises(ValueError, match="samples must be >= 8, got 4"):
        free_response_grows(load_scenario("fig5a"), 1.0, samples=4)
