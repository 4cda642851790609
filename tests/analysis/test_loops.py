"""The loops' polynomials against the paper's equations and the difference equations.

F1, F2 (Eq. 26) are checked against Eqs. 27, 28 and 31 as printed (E = 1), and
against the block diagram's signal equations solved by hand at sample points z; the
characteristic polynomial against the free response of the hand-written loops of
tests/reference_loops.py, which must obey its recurrence.
"""

from types import SimpleNamespace

import numpy as np
import pytest
from reference_loops import reference_loop

from vs_drake.analysis.loops import LoopSpec, loop_spec_from_scenario
from vs_drake.analysis.robot_model import robot_polynomials

POINTS = (1.7, -0.3 + 0.8j, np.exp(0.4j), 0.2 - 1.1j)
TH = 0.04
LOOPS = [
    # scheme, robot, n, d, K, Kd, kv
    ("proposed", "integrator", 1, 2, 7.0, 0.0, 1.0),
    ("corke", "integrator", 1, 3, 5.0, 0.0, 1.0),
    ("corke", "transfer_function", 4, 2, 9.0, 0.0, 0.8),
    ("corke_predictive", "transfer_function", 10, 5, 6.0, 0.0, 1.2),
    ("pd", "integrator", 1, 1, 4.0, 0.3, 1.0),
    ("pd", "transfer_function", 3, 2, 8.0, 0.0, 1.0),
    ("proposed", "transfer_function", 10, 0, 10.0, 0.0, 1.0),
]


def _robot(z, robot, n):
    num, den = robot_polynomials(robot, Th=TH, n=n)
    return np.polyval(num, z) / np.polyval(den, z)


def _solve_block_diagram(scheme, z, *, x_t, dx_ref, R, d, K, Kd, kv):
    """Δx at z for inputs x_t, Δx_Ref: the controllers' signal equations, x_r = R·u."""
    der, delay = (z - 1) / (TH * z), z ** (-d)

    def command(x_r):
        dx = x_t - x_r
        measured = kv * delay * dx  # camera: k_v Δx(k−d)
        rebuilt = measured + delay * x_r  # x_t(k−d) = k_v Δx(k−d) + x_r(k−d)
        reference = x_t - dx_ref  # x_rRef with the perfect predictor
        if scheme == "proposed":
            return der * reference + K * (reference - x_r)
        if scheme == "corke":
            return der * rebuilt + K * (measured - dx_ref)
        if scheme == "corke_predictive":
            return der * x_t + K * (measured - dx_ref)
        error = reference - x_r
        return K * error + Kd * der * error

    constant, slope = command(0.0), command(1.0) - command(0.0)  # u = α + β x_r
    x_r = R * constant / (1 - R * slope)
    return x_t - x_r


def _evaluate(pair, z):
    num, den = pair
    return np.polyval(num, z) / np.polyval(den, z)


@pytest.mark.parametrize("scheme,robot,n,d,K,Kd,kv", LOOPS)
def test_f1_f2_solve_the_block_diagram(scheme, robot, n, d, K, Kd, kv):
    spec = LoopSpec(scheme, TH, d, n, robot, Kd=Kd, kv=kv)
    outputs = spec.output_polynomials(K)
    errors = spec.error_polynomials(K)
    for z in POINTS:
        common = dict(R=_robot(z, robot, n), d=d, K=K, Kd=Kd, kv=kv)
        f2 = _solve_block_diagram(scheme, z, x_t=1.0, dx_ref=0.0, **common)
        f1 = _solve_block_diagram(scheme, z, x_t=0.0, dx_ref=1.0, **common)
        assert _evaluate(outputs["F2"], z) == pytest.approx(f2, rel=1e-10)
        assert _evaluate(outputs["F1"], z) == pytest.approx(f1, rel=1e-10)
        assert _evaluate(errors["target"], z) == pytest.approx(f2, rel=1e-10)
        assert _evaluate(errors["dx_ref"], z) == pytest.approx(f1 - 1, rel=1e-10)


@pytest.mark.parametrize("robot,n", [("integrator", 1), ("transfer_function", 10)])
def test_the_paper_equations_27_28_31_with_a_perfect_estimator(robot, n):
    K, d = 6.0, 2
    for z in POINTS:
        R, der, C, E = _robot(z, robot, n), (z - 1) / (TH * z), K, 1.0
        expected = {
            "proposed": (  # Eq. 27
                R * (C + der) / (1 + R * C),
                (1 + R * (C * (1 - E) - der)) / (1 + R * C),
            ),
            "corke": (  # Eq. 28
                R * C / (1 + z**-d * R * C),
                (1 - z**-d * R * E * der) / (1 + z**-d * R * C),
            ),
            "corke_predictive": (  # Eq. 28's F1, Eq. 31's F2
                R * C / (1 + z**-d * R * C),
                (1 - R * E * der) / (1 + z**-d * R * C),
            ),
        }
        for scheme, (f1, f2) in expected.items():
            outputs = LoopSpec(scheme, TH, d, n, robot).output_polynomials(K)
            assert _evaluate(outputs["F1"], z) == pytest.approx(f1, rel=1e-10)
            assert _evaluate(outputs["F2"], z) == pytest.approx(f2, rel=1e-10)


def test_der_times_int_is_one_over_z_not_one():
    """Eq. 29 uses Der·Int = 1; the block diagram gives 1/z, so F2p ≠ 0 and F1p ≠ 1."""
    K = 1.0
    outputs = LoopSpec("proposed", TH, 2).output_polynomials(K)
    for z in POINTS:
        integral = TH / (z - 1)
        assert _evaluate(outputs["F2"], z) == pytest.approx((1 - 1 / z) / (1 + K * integral))
        assert _evaluate(outputs["F1"], z) == pytest.approx(
            (1 / z + K * integral) / (1 + K * integral)
        )
    # Discrete ideal framework: F2p = (z − 1)^2 / (z (z − 1 + K T_h)) exactly.
    num, den = outputs["F2"]
    np.testing.assert_allclose(num / num[0], [1.0, -2.0, 1.0], atol=1e-15)
    np.testing.assert_allclose(den / num[0], [1.0, K * TH - 1, 0.0], atol=1e-15)


CHARACTERISTIC_CASES = [
    # scheme, robot, n, d, K, Kd, kv
    ("proposed", "integrator", 1, 2, 30.0, 0.0, 1.0),
    ("corke", "integrator", 1, 2, 10.0, 0.0, 1.0),
    ("corke", "integrator", 1, 4, 5.0, 0.0, 0.7),
    ("corke_predictive", "transfer_function", 3, 3, 6.0, 0.0, 1.0),
    ("pd", "transfer_function", 2, 1, 5.0, 0.2, 1.0),
    ("proposed", "transfer_function", 10, 2, 10.0, 0.0, 1.0),
    ("corke", "transfer_function", 7, 5, 4.0, 0.0, 1.3),
]


@pytest.mark.parametrize("scheme,robot,n,d,K,Kd,kv", CHARACTERISTIC_CASES)
def test_free_response_of_the_difference_equations_obeys_the_characteristic_recurrence(
    scheme, robot, n, d, K, Kd, kv
):
    """x_r of the hand-written loop from x_r0 = 1, x_t = 0: Σ_j P_j x_r(k − j) = 0."""
    p0, p1 = LoopSpec(scheme, TH, d, n, robot, Kd=Kd, kv=kv).characteristic()
    polynomial = (p0 + K * p1) / p0[0]
    _, _, x_r, _ = reference_loop(
        scheme,
        K=K,
        Th=TH,
        d=d,
        n=n,
        robot=robot,
        Kd=Kd,
        kv=kv,
        x_r0=1.0,
        target=lambda t: 0.0 * t,
        t_final=4.0,
    )
    order = polynomial.size - 1
    start = order + d + 4  # past the at-rest start-up
    residual = np.convolve(x_r, polynomial, mode="valid")[start:]  # Σ_j P_j x_r(k − j)
    scale = np.max(np.abs(x_r))
    assert np.max(np.abs(residual)) <= 1e-11 * scale
    # Sharp: the polynomial of a loop with one more sample of delay does not fit.
    wrong = LoopSpec(scheme, TH, d + 1, n, robot, Kd=Kd, kv=kv).characteristic()
    wrong = (wrong[0] + K * wrong[1]) / wrong[0][0]
    misfit = np.convolve(x_r, wrong, mode="valid")[start:]
    if scheme in ("proposed", "pd"):  # no delay in these loops (perfect predictor)
        assert np.max(np.abs(misfit)) <= 1e-11 * scale
    else:
        assert np.max(np.abs(misfit)) > 1e-6 * scale


@pytest.mark.parametrize(
    "changes,message",
    [
        (dict(scheme="pid"), "scheme must be one of"),
        (dict(robot="arm"), "robot must be one of"),
        (dict(Th=0.0), "Th must be a finite number > 0, got 0.0"),
        (dict(Th=float("inf")), "Th must be a finite number > 0"),
        (dict(d=-1), r"d must be an integer in \[0, 10000\], got -1"),
        (dict(d=1.5), r"d must be an integer in \[0, 10000\], got 1.5"),
        (dict(d=True), "d must be an integer"),
        (dict(n=0), r"n must be an integer in \[1, 10000\], got 0"),
        (dict(Kd=-0.1), "Kd must be a finite number >= 0, got -0.1"),
        (dict(kv=0.0), "kv must be a finite non-zero number, got 0.0"),
        (dict(numerator=(float("nan"),)), "numerator must be a list of finite numbers"),
        (dict(denominator=(0.0, 1.0)), "denominator must have a non-zero leading coefficient"),
    ],
)
def test_bad_loops_are_rejected(changes, message):
    arguments = dict(scheme="corke", Th=0.04, d=2) | changes
    with pytest.raises(ValueError, match=message):
        LoopSpec(**arguments)


def test_bad_gain_is_rejected():
    spec = LoopSpec("corke", 0.04, 2)
    for bad in (-1.0, float("nan"), "3"):
        with pytest.raises(ValueError, match="K must be a finite number >= 0"):
            spec.poles(bad)


def test_only_single_axis_loops_of_sections_3_4_come_from_scenarios():
    scenario = SimpleNamespace(
        scheme="corke",
        Th=0.04,
        d=2,
        n=10,
        robot="transfer_function",
        low_level_numerator=[0.125, 0.1057],
        low_level_denominator=[1.0, -1.3758, 0.6065],
        K=[10.0],
        Kd=[0.0],
        kv=1.0,
    )
    assert loop_spec_from_scenario(scenario) == LoopSpec("corke", 0.04, 2, 10, "transfer_function")
    with pytest.raises(ValueError, match="robot must be one of .* for the analysis, got 'gantry'"):
        loop_spec_from_scenario(SimpleNamespace(**{**vars(scenario), "robot": "gantry"}))
    with pytest.raises(
        ValueError, match=r"K must be one number for the analysis, got \[3.0, 4.0\]"
    ):
        loop_spec_from_scenario(SimpleNamespace(**{**vars(scenario), "K": [3.0, 4.0]}))
