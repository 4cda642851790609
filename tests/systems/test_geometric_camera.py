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
