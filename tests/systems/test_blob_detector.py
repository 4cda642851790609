"""The colour-blob detector: sub-pixel centroids on generated images, hold, seeded effects."""

import math

import cv2
import numpy as np
import pytest
from pydrake.systems.analysis import Simulator
from pydrake.systems.sensors import ImageRgba8U

from vs_drake.systems.blob_detector import BlobDetector, detect_blob

RED = (229, 26, 26)
BLUE_SKY = (204, 229, 255)


def blank(width=640, height=480):
    image = np.zeros((height, width, 3), np.uint8)
    image[:] = BLUE_SKY
    return image


def test_rectangle_centroid_is_exact():
    image = blank()
    image[100:111, 200:215] = RED  # rows 100..110, columns 200..214
    found = detect_blob(image)
    assert found.found and found.area == 11 * 15
    assert (found.u, found.v) == (207.0, 105.0)  # pixel centres at integers


def test_subpixel_disc_centroid():
    image = blank()
    u, v, r = 301.3125, 122.6875, 12.0  # what the synthetic camera draws at 1/16 px
    cv2.circle(image, (int(u * 16), int(v * 16)), int(r * 16), RED, -1, cv2.LINE_AA, 4)
    found = detect_blob(image)
    assert found.u == pytest.approx(u, abs=0.05) and found.v == pytest.approx(v, abs=0.05)
    # Anti-aliased edge pixels count when more red than blue: the area is the disc's to
    # within its one-pixel rim.
    assert math.pi * r**2 < found.area < math.pi * (r + 1) ** 2


def test_empty_image_finds_nothing():
    found = detect_blob(blank())
    assert not found.found and math.isnan(found.u) and found.area == 0.0


def test_two_blobs_gives_the_largest():
    image = blank()
    image[50:60, 50:60] = RED  # 100 px
    image[300:320, 400:420] = RED  # 400 px
    found = detect_blob(image)
    assert (found.u, found.v, found.area) == (409.5, 309.5, 400.0)


def test_isolated_noise_pixels_are_cleaned_away():
    rng = np.random.default_rng(7)
    image = blank()
    image[200:220, 300:320] = RED
    rows, cols = rng.integers(0, 480, 300), rng.integers(0, 640, 300)
    image[rows, cols] = RED  # salt noise: single red pixels
    image[210, 310] = BLUE_SKY  # a hole inside the blob: opening keeps the blob whole
    found = detect_blob(image)
    assert found.u == pytest.approx(309.5, abs=0.3) and found.v == pytest.approx(209.5, abs=0.3)


def test_blob_cut_by_the_border_gives_the_visible_part():
    image = blank()
    image[0:6, 100:120] = RED  # a blob whose top rows are outside the image
    found = detect_blob(image)
    assert found.found and (found.u, found.v) == (109.5, 2.5)


def test_small_blob_is_rejected():
    image = blank()
    image[10:14, 10:14] = RED  # 16 px
    assert not detect_blob(image, min_area_px=20).found
    assert detect_blob(image, min_area_px=10).found


def test_bad_image():
    with pytest.raises(ValueError, match="image must be H×W×3"):
        detect_blob(np.zeros((10, 10), np.uint8))


# -- the LeafSystem ----------------------------------------------------------------------
def detector(**overrides):
    options = dict(period_s=0.04, principal_point_px=(319.5, 239.5), scale_px_per_m=400.0)
    options.update(overrides)
    return BlobDetector(**options)


def image_with_square(u0, v0):
    image = ImageRgba8U(640, 480)
    pixels = image.mutable_data
    pixels[:, :, :3] = BLUE_SKY
    pixels[:, :, 3] = 255
    pixels[v0 : v0 + 10, u0 : u0 + 10, :3] = RED
    return image


def test_structure():
    system = detector()
    assert system.get_input_port().get_name() == "color_image"
    names = [system.get_output_port(i).get_name() for i in range(system.num_output_ports())]
    assert names == ["measurement", "valid", "centroid_px", "area_px"]
    assert system.GetOutputPort("measurement").size() == 2
    # The held Δx and the last centroid (the tracking window's centre).
    assert system.CreateDefaultContext().num_discrete_state_groups() == 2


def test_measurement_is_in_metres_with_robot_signs():
    system = detector()
    context = system.CreateDefaultContext()
    system.get_input_port().FixValue(context, image_with_square(400, 100))  # centroid 404.5, 104.5
    np.testing.assert_allclose(system.GetOutputPort("centroid_px").Eval(context), [404.5, 104.5])
    # Right of centre is +X; above centre (smaller row) is +Y: the camera's Y is world −Y.
    np.testing.assert_allclose(
        system.GetOutputPort("measurement").Eval(context),
        [(404.5 - 319.5) / 400, -(104.5 - 239.5) / 400],
    )
    assert system.GetOutputPort("valid").Eval(context)[0] == 1.0
    assert system.GetOutputPort("area_px").Eval(context)[0] == 100.0


def test_lost_marker_holds_the_last_valid_measurement():
    system = detector()
    context = system.CreateDefaultContext()
    system.get_input_port().FixValue(context, image_with_square(400, 100))
    held = system.EvalUniquePeriodicDiscreteUpdate(context).get_vector(0).get_value().copy()
    context.SetDiscreteState(0, held)
    empty = ImageRgba8U(640, 480)
    empty.mutable_data[:] = 255
    system.get_input_port().FixValue(context, empty)
    assert system.GetOutputPort("valid").Eval(context)[0] == 0.0
    np.testing.assert_array_equal(system.GetOutputPort("measurement").Eval(context), held)
    assert np.all(np.isnan(system.GetOutputPort("centroid_px").Eval(context)))
    # The update keeps the held value while the marker is lost.
    again = system.EvalUniquePeriodicDiscreteUpdate(context).get_vector(0).get_value()
    np.testing.assert_array_equal(again, held)


def _centroids_over_frames(system, frames=200):
    simulator = Simulator(system)
    context = simulator.get_mutable_context()
    system.get_input_port().FixValue(context, image_with_square(300, 200))  # 304.5, 204.5
    seen = []
    for k in range(frames):
        simulator.AdvanceTo(k * 0.04)
        seen.append(
            (
                system.GetOutputPort("valid").Eval(context)[0],
                *system.GetOutputPort("centroid_px").Eval(context),
            )
        )
    return np.array(seen)


def test_seeded_pixel_noise_is_reproducible_and_has_the_requested_spread():
    first = _centroids_over_frames(detector(pixel_noise_std_px=0.8, seed=3))
    second = _centroids_over_frames(detector(pixel_noise_std_px=0.8, seed=3))
    other = _centroids_over_frames(detector(pixel_noise_std_px=0.8, seed=4))
    np.testing.assert_array_equal(first, second)
    assert not np.array_equal(first, other)
    errors = first[:, 1:] - [304.5, 204.5]
    assert np.std(errors) == pytest.approx(0.8, rel=0.15)
    assert abs(np.mean(errors)) < 0.15


def test_dropped_frames_and_occlusions():
    dropped = _centroids_over_frames(detector(frame_drop_probability=0.3, seed=1))
    assert 0.2 < 1 - dropped[:, 0].mean() < 0.4
    hidden = _centroids_over_frames(detector(occlusions_s=[[1.0, 1.999]]))
    lost = np.flatnonzero(hidden[:, 0] == 0)
    np.testing.assert_array_equal(lost, np.arange(25, 50))  # t_k in [1.0, 2.0)


def _detect_two_frames(system, first, second):
    """Centroid seen in ``second`` after ``first`` was seen one period earlier."""
    simulator = Simulator(system)
    context = simulator.get_mutable_context()
    system.get_input_port().FixValue(context, first)
    simulator.AdvanceTo(0.02)  # the update at t = 0 remembers the first centroid
    system.get_input_port().FixValue(context, second)
    return system.GetOutputPort("centroid_px").Eval(context)


def test_tracking_window_follows_the_marker_and_finds_it_after_a_jump():
    near, far = image_with_square(300, 200), image_with_square(500, 400)
    moved = image_with_square(310, 195)
    np.testing.assert_allclose(_detect_two_frames(detector(), near, moved), [314.5, 199.5])
    np.testing.assert_allclose(_detect_two_frames(detector(), near, far), [504.5, 404.5])


def test_tracking_window_keeps_the_tracked_blob_when_a_bigger_one_appears():
    second = image_with_square(305, 200)
    second.mutable_data[20:60, 20:60, :3] = RED  # a bigger red object far away
    tracked = _detect_two_frames(detector(), image_with_square(300, 200), second)
    np.testing.assert_allclose(tracked, [309.5, 204.5])
    whole = _detect_two_frames(detector(search_window_px=0), image_with_square(300, 200), second)
    np.testing.assert_allclose(whole, [39.5, 39.5])  # the largest blob in the image


def test_window_and_whole_image_agree_on_one_marker():
    image = image_with_square(123, 321)
    windowed = detect_blob(image.data, window=(100, 300, 160, 360))
    whole = detect_blob(image.data)
    assert (windowed.u, windowed.v, windowed.area) == (whole.u, whole.v, whole.area)
    assert detect_blob(image.data, window=(125, 300, 160, 360)) is None  # cut by the window


@pytest.mark.parametrize(
    "overrides,message",
    [
        (dict(search_window_px=-1), "search_window_px must be an integer >= 0"),
        (dict(period_s=0.0), "period_s must be > 0"),
        (dict(scale_px_per_m=-400.0), "scale_px_per_m must be > 0"),
        (dict(principal_point_px=(1.0,)), "principal_point_px must be two finite numbers"),
        (dict(pixel_noise_std_px=-1.0), "pixel_noise_std_px must be >= 0"),
        (dict(frame_drop_probability=1.5), r"frame_drop_probability must be in \[0, 1\]"),
        (dict(occlusions_s=[[2.0, 1.0]]), "occlusions_s must be"),
    ],
)
def test_bad_arguments(overrides, message):
    with pytest.raises(ValueError, match=message):
        detector(**overrides)
