"""The Drake diagram reproduces the paper's difference equations exactly (issue: timing).

Each case simulates a scenario with Drake and the hand-written recursion of
tests/reference_loops.py, and requires the trajectories to agree to 1e-9 m. A naive
chain of discrete systems (one extra sample per link) or a fast event one ulp off
its kinematic instant would miss by orders of magnitude more.
"""

import numpy as np
import pytest
from reference_loops import reference_loop

from vs_drake.scenario import load_scenario
from vs_drake.simulate import simulate

TARGETS = {
    "cosine": "2*cos(pi/2*t)",
    "ramp": "2*t",
    "sine": "2*sin(pi/2*t)",
}

CASES = [
    # scheme, robot, K, d, n, target, dx_ref, extra
    ("proposed", "integrator", 1.0, 2, 1, "cosine", "0", {}),
    ("corke", "integrator", 5.0, 2, 1, "cosine", "0", {}),
    ("corke", "integrator", 3.0, 0, 1, "sine", "0.5", {}),
    ("corke_predictive", "integrator", 8.0, 3, 1, "sine", "0", {}),
    ("pd", "integrator", 4.0, 1, 1, "ramp", "t", {"Kd": 0.3}),
    ("proposed", "continuous_integrator", 10.0, 2, 1, "cosine", "0", {}),
    ("corke", "continuous_integrator", 6.0, 4, 1, "ramp", "0", {}),
    ("pd", "continuous_integrator", 2.0, 2, 1, "sine", "0", {"Kd": 0.5, "x_r0": 0.3}),
    ("proposed", "transfer_function", 10.0, 2, 10, "ramp", "0", {}),
    ("corke", "transfer_function", 10.0, 2, 10, "sine", "0", {}),
    ("proposed", "transfer_function", 10.0, 2, 7, "sine", "2*sin(pi/2*t) - 2*t", {}),
    ("corke", "transfer_function", 10.0, 3, 6, "ramp", "t", {}),
    ("corke_predictive", "transfer_function", 7.0, 5, 3, "cosine", "0", {"kv": 0.9}),
    ("pd", "transfer_function", 5.0, 1, 2, "ramp", "0", {"Kd": 0.2, "x_r0": -0.4}),
    ("proposed", "transfer_function", 20.0, 0, 1, "sine", "0", {"saturation": 1.5}),
    ("corke", "integrator", 12.0, 2, 1, "cosine", "0", {"saturation": 1.5}),
]


@pytest.mark.parametrize("scheme,robot,K,d,n,target,dx_ref,extra", CASES)
def test_drake_trajectory_equals_difference_equations(
    scheme, robot, K, d, n, target, dx_ref, extra
):
    overrides = [
        f"scheme={scheme}",
        f"robot={robot}",
        f"K={K}",
        f"d={d}",
        f"n={n}",
        f"target={TARGETS[target]}",
        f"dx_ref={dx_ref}",
        "t_final=8",
    ] + [f"{key}={value}" for key, value in extra.items()]
    scenario = load_scenario(None, overrides)
    result = simulate(scenario)
    t, x_t, x_r, u = reference_loop(
        scheme,
        K=K,
        Th=0.04,
        d=d,
        n=n,
        target=scenario.target_expression(),
        dx_ref=scenario.dx_ref_expression(),
        t_final=8.0,
        robot=robot,
        x_r0=extra.get("x_r0", 0.0),
        Kd=extra.get("Kd", 0.0),
        kv=extra.get("kv", 1.0),
        saturation=extra.get("saturation"),
    )
    assert not result.diverged
    assert result.t.size == t.size == 201
    np.testing.assert_allclose(result.t, t, rtol=0, atol=1e-12)
    np.testing.assert_allclose(result.x_t, x_t, rtol=0, atol=1e-12)
    np.testing.assert_allclose(result.x_r, x_r, rtol=0, atol=1e-9)
    np.testing.assert_allclose(result.u, u, rtol=0, atol=1e-9 / 0.04)
    # The loop is not trivially at rest: the robot moved by a macroscopic amount.
    assert np.ptp(result.x_r) > 0.1


def test_one_extra_sample_of_delay_would_be_detected():
    """The oracle comparison is sharp: the same loop with d + 1 differs by far more than 1e-9."""
    scenario = load_scenario(
        None,
        ["scheme=corke", "robot=integrator", "K=5", "d=2", "target=2*cos(pi/2*t)", "t_final=8"],
    )
    result = simulate(scenario)
    _, _, x_r_delayed_more, _ = reference_loop(
        "corke", K=5.0, Th=0.04, d=3, target=scenario.target_expression(), t_final=8.0
    )
    assert np.max(np.abs(result.x_r - x_r_delayed_more)) > 1e-3


def test_discrete_integrator_reproduces_x_r_update_exactly():
    """x_r(k+1) = x_r(k) + T_h·ẋ_rCont(k) holds sample by sample in the Drake logs."""
    scenario = load_scenario("fig5a", ["scheme=corke", "t_final=5"])
    result = simulate(scenario)
    period = scenario.periods().kinematic_s
    np.testing.assert_allclose(
        result.x_r[1:], result.x_r[:-1] + period * result.u[:-1], rtol=0, atol=1e-12
    )
