import numpy as np
import pytest

from vs_drake.systems.geometric_camera import GeometricCamera


def test_structure():
    camera = GeometricCamera(size=2)
    assert camera.GetInputPort("target_position").size() == 2
    assert camera.GetInputPort("robot_position").size() == 2
    assert camera.GetOutputPort("measurement").size() == 2
    assert camera.GetOutputPort("valid").size() == 1
    assert camera.CreateDefaultContext().num_discrete_state_groups() == 0
    measurement = camera.GetOutputPort("measurement").get_index()
    assert camera.HasDirectFeedthrough(
        camera.GetInputPort("target_position").get_index(), measurement
    )


def test_measurement_is_target_minus_robot():
    camera = GeometricCamera(size=2)
    context = camera.CreateDefaultContext()
    camera.GetInputPort("target_position").FixValue(context, [2.0, -1.0])
    camera.GetInputPort("robot_position").FixValue(context, [0.5, 0.25])
    np.testing.assert_array_equal(camera.GetOutputPort("measurement").Eval(context), [1.5, -1.25])
    assert camera.GetOutputPort("valid").Eval(context)[0] == 1.0


def test_bad_arguments():
    for size in (0, 1.0, True):
        with pytest.raises(ValueError, match="size must be an integer >= 1"):
            GeometricCamera(size=size)


def _noisy_context(camera, t):
    context = camera.CreateDefaultContext()
    context.SetTime(t)
    camera.GetInputPort("target_position").FixValue(context, [2.0, -1.0])
    camera.GetInputPort("robot_position").FixValue(context, [0.5, 0.25])
    return context


def _noise_at(camera, k, period=0.04):
    context = _noisy_context(camera, k * period)
    return camera.GetOutputPort("measurement").Eval(context) - np.array([1.5, -1.25])


def test_noise_is_a_function_of_seed_and_sample():
    camera = GeometricCamera(size=2, noise_std_m=0.01, seed=42, period_s=0.04)
    again = GeometricCamera(size=2, noise_std_m=0.01, seed=42, period_s=0.04)
    other = GeometricCamera(size=2, noise_std_m=0.01, seed=43, period_s=0.04)
    first = _noise_at(camera, 7)
    np.testing.assert_array_equal(first, _noise_at(camera, 7))  # evaluated twice
    np.testing.assert_array_equal(first, _noise_at(again, 7))  # another instance
    assert not np.array_equal(first, _noise_at(other, 7))
    assert not np.array_equal(first, _noise_at(camera, 8))
    # Held over the frame: the sample taken at t_k until t_{k+1}.
    np.testing.assert_array_equal(first, _noise_at(camera, 7.5))
    np.testing.assert_array_equal(first, _noise_at(camera, 7 + 1e-9))


def test_noise_statistics():
    sigma, samples = 0.01, 4000
    camera = GeometricCamera(size=1, noise_std_m=sigma, seed=3, period_s=0.04)
    noise = np.array([camera.noise(k)[0] for k in range(samples)])
    # Mean within 4 standard errors, std within 5 %, lag-1 correlation within 4/√N.
    assert abs(noise.mean()) < 4 * sigma / np.sqrt(samples)
    assert noise.std() == pytest.approx(sigma, rel=0.05)
    assert abs(np.corrcoef(noise[:-1], noise[1:])[0, 1]) < 4 / np.sqrt(samples)


def test_noise_free_camera_needs_no_period():
    camera = GeometricCamera(size=2)
    context = _noisy_context(camera, 123.456)
    np.testing.assert_array_equal(camera.GetOutputPort("measurement").Eval(context), [1.5, -1.25])


@pytest.mark.parametrize(
    "kwargs,message",
    [
        ({"noise_std_m": -0.1, "period_s": 0.04}, "noise_std_m must be a finite number >= 0"),
        ({"noise_std_m": float("nan"), "period_s": 0.04}, "noise_std_m must be a finite"),
        ({"noise_std_m": 0.1}, "period_s must be given when noise_std_m > 0, got None"),
        ({"noise_std_m": 0.1, "period_s": 0.0}, "period_s must be > 0"),
        ({"seed": -1}, r"seed must be an integer in \[0, 2\*\*128\), got -1"),
        ({"seed": 1.0}, "seed must be an integer"),
    ],
)
def test_bad_noise_arguments(kwargs, message):
    with pytest.raises(ValueError, match=message):
        GeometricCamera(**kwargs)
