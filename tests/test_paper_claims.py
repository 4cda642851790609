"""The paper's claims of Sections 3–4, checked by simulating the Drake diagrams."""

import pytest

from vs_drake.scenario import load_scenario
from vs_drake.simulate import simulate
from vs_drake.simulated_stability import assess_stability

ZERO = 1e-6  # m: a steady-state error below this is null
CLEARLY_NONZERO = 1e-3  # m


def verdict(name, *overrides):
    return assess_stability(load_scenario(name, list(overrides))).verdict


# Fig. 5 / Eq. (32): discrete kinematic framework, d = 2, T_h = 0.04 s.
@pytest.mark.parametrize("KT,expected", [(0.5, "stable"), (1.9, "stable"), (2.1, "unstable")])
def test_proposed_is_stable_iff_K_Th_below_2(KT, expected):
    assert verdict("fig5a", "scheme=proposed", f"K={KT / 0.04}") == expected


@pytest.mark.parametrize("KT,expected", [(0.3, "stable"), (0.6, "stable"), (0.64, "unstable")])
def test_corke_is_stable_iff_K_Th_below_0_618(KT, expected):
    assert verdict("fig5a", "scheme=corke", f"K={KT / 0.04}") == expected


def test_at_the_limits_the_loops_are_marginal():
    """Fig. 5c/5d: K = 15.46 ≈ 0.618/T_h for Corke, K = 50 = 2/T_h for the proposed scheme."""
    assert verdict("fig5c", "scheme=corke") == "marginal"
    assert verdict("fig5d", "scheme=proposed") == "marginal"
    assert verdict("fig5c", "scheme=proposed") == "stable"
    assert verdict("fig5d", "scheme=corke") == "unstable"


# Fig. 6: Eq. (35), K = 0.4/T_h, T_h = 0.04 s, d = 2.
def test_fig6a_n1_both_unstable():
    assert verdict("fig6a", "scheme=proposed") == "unstable"
    assert verdict("fig6a", "scheme=corke") == "unstable"


def test_fig6b_n2_corke_unstable_proposed_stable():
    assert verdict("fig6b", "scheme=proposed") == "stable"
    assert verdict("fig6b", "scheme=corke") == "unstable"


@pytest.mark.parametrize("scheme", ["proposed", "corke"])
def test_fig6c_n10_stable_with_zero_velocity_error(scheme):
    scenario = load_scenario("fig6c", [f"scheme={scheme}"])
    result = simulate(scenario)
    assert assess_stability(scenario, result).verdict == "stable"
    assert result.max_abs_error(5.0) < ZERO


@pytest.mark.parametrize("scheme", ["proposed", "corke"])
def test_fig6d_n10_sinusoid_leaves_an_error(scheme):
    scenario = load_scenario("fig6d", [f"scheme={scheme}"])
    result = simulate(scenario)
    assert assess_stability(scenario, result).verdict == "stable"
    assert result.max_abs_error(5.0) > CLEARLY_NONZERO


# Fig. 7 and Props. 2-4.
@pytest.mark.parametrize("panel", ["fig7a", "fig7b"])
def test_fig7_proposed_zero_corke_nonzero(panel):
    proposed = simulate(load_scenario(panel, ["scheme=proposed"]))
    corke = simulate(load_scenario(panel, ["scheme=corke"]))
    assert proposed.max_abs_error(5.0) < ZERO  # Prop. 2: ẍ_rRef = 0
    assert corke.max_abs_error(5.0) > CLEARLY_NONZERO  # Prop. 3: Δẋ_Ref ≠ 0


def test_pd_without_feedforward_has_a_velocity_error_on_the_ramp():
    pd = simulate(load_scenario("fig7a", ["scheme=pd"]))  # x_rRef = 2t − t = t: ẋ_rRef ≠ 0
    assert pd.max_abs_error(5.0) > CLEARLY_NONZERO


def test_pd_has_no_error_when_the_reference_is_still():
    """Prop. 4's other direction: ẋ_rRef = 0 (constant target) gives a null error."""
    pd = simulate(load_scenario("fig6c", ["scheme=pd", "target=1.5", "Kd=[0.5]"]))
    assert pd.max_abs_error(5.0) < ZERO


def test_corke_has_zero_error_when_the_reference_is_constant_and_the_target_a_ramp():
    """Prop. 3's other direction: Δẋ_Ref = 0 and ẍ_t = 0 give a null error."""
    corke = simulate(load_scenario("fig7a", ["scheme=corke", "dx_ref=0.3"]))
    assert corke.max_abs_error(5.0) < ZERO
