"""Fig. 13's long delay (d = 14) on the turntable, and why a predictor can destabilise it."""

import numpy as np

from vs_drake.figures.turntable_panels import turntable_metrics
from vs_drake.scenario import load_scenario
from vs_drake.simulate import simulate


def metrics(*overrides):
    return turntable_metrics(simulate(load_scenario("fig11", list(overrides))))


def test_calibrated_camera_keeps_the_predictor_outside_the_loop():
    """k_v = 1: x_t(k−d) is rebuilt exactly, a poor 0.56 s prediction is a large error
    but the loop stays stable: no saturation."""
    m = metrics("predictor=fuzzy", "d=14", "t_final=7.5")
    assert not m.diverged
    assert np.all(m.saturated_fraction == 0.0)
    assert np.all(m.rms_error > 0.03)  # far worse than with d = 2 (under 0.011 m)


def test_a_ten_percent_calibration_error_closes_a_loop_that_d_14_destabilises():
    unstable = metrics("predictor=fuzzy", "d=14", "kv=0.9", "t_final=7.5")
    assert unstable.virtually_unstable(0) and unstable.virtually_unstable(1)
    short = metrics("predictor=fuzzy", "d=2", "kv=0.9", "t_final=7.5")
    assert short.tracks(0) and short.tracks(1)  # the same error is harmless at d = 2


def test_perfect_predictor_kinematic_framework_ignores_the_delay():
    """Section 6.2: "under the kinematic framework the proposed control scheme should
    never be unstable, regardless of the value of the vision system delay d"."""
    runs = [
        simulate(
            load_scenario(
                None,
                [
                    "robot=integrator",
                    "K=3",
                    f"d={d}",
                    "x_r0=0.177",
                    "target=0.177*cos(2*pi/2.5*t)",
                    "t_final=10",
                ],
            )
        )
        for d in (2, 14, 40)
    ]
    for run in runs[1:]:
        np.testing.assert_array_equal(run.x_r, runs[0].x_r)
    assert runs[0].max_abs_error(5.0) < 0.02
