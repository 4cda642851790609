"""The analysis' closed-loop poles are the eigenvalues of the Drake diagram's one-period map.

A is the finite-difference Jacobian of one simulated period at T_h over the diagram's
full state (camera delay line, Der(z) memories, command hold, low level with its n
fast steps), with the "started" flags held at 1. Its eigenvalues are the analysis'
poles (matched one to one, to 1e-7) and zeros: memories outside the loop. The zeros
form nilpotent blocks whose computed eigenvalues scatter by rounding to
(ε‖A‖)^(1/m) for a block of size m, so they are checked exactly instead: the minimal
polynomial of A divides z^q·P(z), i.e. A^q·P(A) = 0.
"""

import numpy as np
import pytest
from scipy.optimize import linear_sum_assignment

from vs_drake.analysis import loop_spec_from_scenario
from vs_drake.period_map import one_period_map
from vs_drake.scenario import load_scenario

CASES = [
    # discrete kinematic framework, R(z) = Int(z)
    ("proposed", "integrator", 2, 1, 10.0, {}),
    ("corke", "integrator", 2, 1, 15.46, {}),
    ("corke", "integrator", 5, 1, 10.0, {"kv": 0.8}),
    ("corke_predictive", "integrator", 3, 1, 12.0, {}),
    ("pd", "integrator", 2, 1, 10.0, {"Kd": 0.3}),
    ("corke", "continuous_integrator", 2, 1, 10.0, {}),
    # Eq. (35) at T_s = T_h/n
    ("proposed", "transfer_function", 2, 1, 10.0, {}),
    ("proposed", "transfer_function", 2, 10, 10.0, {}),
    ("corke", "transfer_function", 2, 2, 10.0, {}),
    ("corke", "transfer_function", 4, 3, 10.0, {"kv": 1.1}),
    ("corke", "transfer_function", 12, 10, 4.0, {}),
    ("corke_predictive", "transfer_function", 2, 7, 8.0, {}),
    ("pd", "transfer_function", 1, 2, 5.0, {"Kd": 0.2}),
]


@pytest.mark.parametrize("scheme,robot,d,n,K,extra", CASES)
def test_poles_are_the_eigenvalues_of_the_diagram_period_map(scheme, robot, d, n, K, extra):
    overrides = [f"scheme={scheme}", f"robot={robot}", f"d={d}", f"n={n}", f"K={K}"]
    scenario = load_scenario(None, overrides + [f"{k}={v}" for k, v in extra.items()])
    period_map = one_period_map(scenario)
    A = period_map.A
    eigenvalues = period_map.eigenvalues()
    poles = loop_spec_from_scenario(scenario).poles(K)

    distance = np.abs(poles[:, None] - eigenvalues[None, :])
    rows, columns = linear_sum_assignment(distance)
    assert rows.size == poles.size
    assert np.max(distance[rows, columns]) <= 1e-7 * max(1.0, np.max(np.abs(poles)))

    # The other eigenvalues are zeros: A^q·P(A) = 0 puts every eigenvalue in the poles
    # or 0, and the power sums trace(A^k) = Σ pole^k (k = 1, 2, 3; no eigensolver
    # involved) rule out a pole counted twice.
    size, scale = A.shape[0], np.max(np.abs(A))
    product = np.linalg.matrix_power(A, size - poles.size).astype(complex)
    for pole in poles:
        product = product @ (A - pole * np.eye(size))
    assert np.max(np.abs(product)) <= 1e-9 * scale
    for k in (1, 2, 3):
        power_sum = np.trace(np.linalg.matrix_power(A, k))
        assert power_sum == pytest.approx(np.sum(poles**k).real, abs=1e-12 * size * scale**k)


def test_period_map_of_the_simplest_loop_by_hand():
    """Proposed, Int(z), d = 0: e(k+1) = (1 − K T_h) e(k); every other mode is a memory."""
    scenario = load_scenario(None, ["scheme=proposed", "robot=integrator", "d=0", "K=5"])
    period_map = one_period_map(scenario)
    eigenvalues = sorted(period_map.eigenvalues(), key=abs)
    assert eigenvalues[-1] == pytest.approx(1 - 5 * 0.04, abs=1e-12)
    assert np.allclose(eigenvalues[:-1], 0.0, atol=1e-12)
    # State: controller Der memory, predictor Der memory, hold, plant; flags held at 1.
    assert len(period_map.labels) == 4
    assert all("started" not in label for label in period_map.labels)
    assert len(period_map.held) == 2  # the controller's and the predictor's started flags
    assert any("::robot::low_level[" in label for label in period_map.labels)
