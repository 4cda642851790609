import math

import pytest

from vs_drake.scenario import load_scenario
from vs_drake.simulated_stability import assess_stability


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
