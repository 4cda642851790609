import numpy as np
import pytest
from pydrake.math import RigidTransform, RotationMatrix
from pydrake.systems.sensors import CameraInfo

from vs_drake.systems.blob_detector import detect_blob
from vs_drake.systems.synthetic_camera import Disc, SyntheticCamera

INFO = CameraInfo(
    width=640, height=480, focal_x=400.0, focal_y=400.0, center_x=320.0, center_y=240.0
)
# Body 0: the camera body, at 1 m looking down (camera +Z = world −Z, +X = world X).
X_WCamera = RigidTransform(RotationMatrix.MakeXRotation(np.pi), [0.0, 0.0, 1.0])
RED = (229, 26, 26, 255)


def _camera(discs):
    return SyntheticCamera(intrinsics=INFO, camera_body_index=0, X_BC=RigidTransform(), discs=discs)


def _image(camera, disc_pose):
    context = camera.CreateDefaultContext()
    camera.get_input_port().FixValue(context, [X_WCamera, disc_pose])
    return camera.get_output_port().Eval(context).data


def test_structure():
    camera = _camera([Disc(1, np.zeros(3), 0.03, RED)])
    assert camera.get_input_port().get_name() == "body_poses"
    assert camera.get_output_port().get_name() == "color_image"
    image = _image(camera, RigidTransform())
    assert image.shape == (480, 640, 4) and image.dtype == np.uint8


def test_disc_lands_at_its_pinhole_projection_at_400_px_per_m():
    camera = _camera([Disc(1, np.zeros(3), 0.03, RED)])
    # The disc centre at world (0.1, 0.05, 0): camera frame (0.1, −0.05, 1.0).
    found = detect_blob(_image(camera, RigidTransform([0.1, 0.05, 0.0])))
    # u = f X/Z + c_x − 1/2 (pixel centres): 40 + 319.5; v = f Y/Z + c_y − 1/2 = −20 + 239.5.
    assert found.u == pytest.approx(359.5, abs=0.05)
    assert found.v == pytest.approx(219.5, abs=0.05)
    radius_px = 0.03 * 400  # 400 px/m at 1 m
    assert np.pi * radius_px**2 < found.area < np.pi * (radius_px + 1) ** 2


def test_nearer_discs_are_drawn_over_farther_ones():
    black, red = (20, 20, 20, 255), RED
    camera = _camera(
        [Disc(1, np.array([0.0, 0.0, 0.001]), 0.03, red), Disc(1, np.zeros(3), 0.25, black)]
    )  # listed in the "wrong" order
    image = _image(camera, RigidTransform())
    np.testing.assert_array_equal(image[240, 320], red)
    np.testing.assert_array_equal(image[240, 320 + 60], black)
    np.testing.assert_array_equal(image[5, 5], (204, 229, 255, 255))


def test_bad_arguments():
    with pytest.raises(ValueError, match="discs must list at least one disc"):
        _camera([])
