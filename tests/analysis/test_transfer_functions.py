"""The python-control TransferFunction objects, against the hand-written difference equations."""

import control
import numpy as np
import pytest
from reference_loops import reference_loop

from vs_drake.analysis import error_tfs, gain_loop_tf, k_max, output_tfs, robot_tf

TH = 0.04
T_FINAL = 6.0


def _inputs():
    t = np.arange(round(T_FINAL / TH) + 1) * TH
    return t, 2 * np.sin(np.pi / 2 * t) + 0.5 * t, 0.3 * np.sin(3 * t)  # x_t, Δx_Ref: 0 at t = 0


@pytest.mark.parametrize(
    "scheme,robot,n,d,K,extra",
    [
        ("proposed", "integrator", 1, 2, 5.0, {}),
        ("corke", "integrator", 1, 2, 8.0, {"kv": 0.9}),
        ("corke_predictive", "transfer_function", 10, 3, 6.0, {}),
        ("pd", "transfer_function", 2, 1, 5.0, {"Kd": 0.2}),
        ("corke", "transfer_function", 7, 2, 10.0, {}),
    ],
)
def test_f1_f2_reproduce_the_difference_equations(scheme, robot, n, d, K, extra):
    """Δx = F1·Δx_Ref + F2·x_t (Eq. 26) sample by sample, from rest (zero initial state)."""
    t, x_t, dx_ref = _inputs()
    loop = dict(n=n, robot=robot, **extra)
    tfs = output_tfs(scheme, K=K, Th=TH, d=d, **loop)
    assert all(isinstance(f, control.TransferFunction) and f.dt == TH for f in tfs.values())
    predicted = (
        control.forced_response(tfs["F1"], T=t, U=dx_ref).outputs
        + control.forced_response(tfs["F2"], T=t, U=x_t).outputs
    )
    _, x_t_ref, x_r, _ = reference_loop(
        scheme,
        K=K,
        Th=TH,
        d=d,
        target=lambda s: 2 * np.sin(np.pi / 2 * s) + 0.5 * s,
        dx_ref=lambda s: 0.3 * np.sin(3 * s),
        t_final=T_FINAL,
        **loop,
    )
    np.testing.assert_allclose(predicted, x_t_ref - x_r, rtol=0, atol=1e-9)
    errors = error_tfs(scheme, K=K, Th=TH, d=d, **loop)
    tracking = (
        control.forced_response(errors["target"], T=t, U=x_t).outputs
        + control.forced_response(errors["dx_ref"], T=t, U=dx_ref).outputs
    )
    np.testing.assert_allclose(tracking, x_t_ref - x_r - dx_ref, rtol=0, atol=1e-9)


def test_robot_tf_is_int_in_the_kinematic_framework():
    R = robot_tf("integrator", Th=TH)
    assert R.dt == TH
    assert complex(R(1.5)) == pytest.approx(TH / 0.5)


def test_gain_loop_tf_root_locus_meets_the_circle_at_k_max():
    L = gain_loop_tf("corke", Th=TH, d=2)
    limit = k_max("corke", Th=TH, d=2)
    poles = control.feedback(limit * L, 1).poles()
    assert np.max(np.abs(poles)) == pytest.approx(1.0, abs=1e-9)
