"""The camera chain of Section 6: calibration, rendered vs synthetic vs projected, tracking."""

import csv
import json
import os
import shutil
import subprocess
import sys

import numpy as np
import pytest
from cli_runner import run_cli

from vs_drake.figures.turntable_panels import turntable_metrics
from vs_drake.scenario import load_scenario
from vs_drake.simulate import simulate

# Hand-written pinhole model of the experiment: the camera looks straight down from
# h = 1 m, f = 400 px, 640×480, principal point at the image centre, which is
# (319.5, 239.5) with pixel centres at integers; image rows grow towards world −Y.
F_PX, HEIGHT_M, CENTRE = 400.0, 1.0, (319.5, 239.5)


def projected(result):
    """The marker's pixel by the hand-written pinhole model."""
    offset = result.x_t - result.x_r  # marker relative to the camera, world X and Y
    return np.column_stack(
        [CENTRE[0] + F_PX * offset[:, 0] / HEIGHT_M, CENTRE[1] - F_PX * offset[:, 1] / HEIGHT_M]
    )


CAMERAS = {  # name: the scenario settings of that camera
    "rendered": ["camera=rendered"],  # RenderEngineVtk through EGL
    "rendered_gl": ["camera=rendered", "vision.render_engine=gl"],  # RenderEngineGl (X)
    "synthetic": ["camera=synthetic"],
}
HAS_X = bool(os.environ.get("DISPLAY")) or shutil.which("Xvfb") is not None


REVOLUTION = ["saturation=1e-9", "x_r0=[0, 0]", "t_final=2.5"]


class Revolution:
    """What the tests read of a run: x_t, x_r and the detector's extras."""

    def __init__(self, x_t, x_r, extras):
        self.x_t, self.x_r, self.extras = np.asarray(x_t), np.asarray(x_r), extras


def one_revolution(camera):
    """The camera held above the axle (commands saturated at 1 nm/s) while the marker
    goes round once: its image circles the centre at 0.177 m × 400 px/m = 71 px, and the
    cameras see the same scene sample by sample. RenderEngineGl runs in a process of its
    own: its GLX context cannot share one with VTK's EGL context."""
    settings = CAMERAS[camera] + REVOLUTION
    if camera != "rendered_gl":
        result = simulate(load_scenario("fig11", settings))
        return Revolution(result.x_t, result.x_r, result.extras)
    script = (
        "import json, sys\n"
        "from vs_drake.scenario import load_scenario\n"
        "from vs_drake.simulate import simulate\n"
        "r = simulate(load_scenario('fig11', sys.argv[1:]))\n"
        "print(json.dumps({'x_t': r.x_t.tolist(), 'x_r': r.x_r.tolist(),"
        " 'centroid_px': r.extras['centroid_px'].tolist(),"
        " 'valid': r.extras['valid'].tolist()}))\n"
    )
    out = subprocess.run(
        [sys.executable, "-c", script, *settings], capture_output=True, text=True, check=True
    )
    data = json.loads(out.stdout.strip().splitlines()[-1])
    extras = {key: np.asarray(data[key]) for key in ("centroid_px", "valid")}
    return Revolution(data["x_t"], data["x_r"], extras)


@pytest.fixture(scope="module")
def revolutions():
    available = [c for c in CAMERAS if c != "rendered_gl" or HAS_X]
    return {camera: one_revolution(camera) for camera in available}


def _revolution(revolutions, camera):
    if camera not in revolutions:
        pytest.skip("RenderEngineGl needs an X display or Xvfb (apt-get install xvfb)")
    return revolutions[camera]


def test_calibration_is_400_px_per_m_about_the_image_centre():
    scenario = load_scenario("fig11", ["camera=synthetic", "t_final=0.04"])
    from vs_drake.builder import build_diagram

    detector = build_diagram(scenario).GetSubsystemByName("blob_detector")
    assert detector.scale_px_per_m == pytest.approx(400.0, rel=1e-12)  # Section 6.2
    result = simulate(scenario)  # the camera starts right above the marker
    np.testing.assert_allclose(result.extras["centroid_px"][0], CENTRE, atol=0.01)


@pytest.mark.parametrize("camera", list(CAMERAS))
def test_centroid_within_one_pixel_of_the_projection_over_a_revolution(revolutions, camera):
    result = _revolution(revolutions, camera)
    assert result.extras["valid"].all()
    error = np.abs(result.extras["centroid_px"] - projected(result))
    assert error.max() <= 1.0, error.max()
    # The marker really went round the image centre.
    radius = np.hypot(*(result.extras["centroid_px"] - CENTRE).T)
    np.testing.assert_allclose(radius, 0.177 * 400, atol=1.0)


@pytest.mark.parametrize("rendered", ["rendered", "rendered_gl"])
def test_rendered_and_synthetic_agree_within_one_pixel(revolutions, rendered):
    image, synthetic = _revolution(revolutions, rendered), revolutions["synthetic"]
    np.testing.assert_allclose(image.x_r, synthetic.x_r, atol=1e-8)
    difference = np.abs(image.extras["centroid_px"] - synthetic.extras["centroid_px"])
    assert difference.max() <= 1.0, difference.max()


def test_one_render_engine_per_process():
    from vs_drake.builder import build_diagram
    from vs_drake.vision import RenderingUnavailableError

    build_diagram(load_scenario("fig11", ["camera=rendered"]))  # VTK through EGL
    gl = load_scenario("fig11", ["camera=rendered", "vision.render_engine=gl"])
    with pytest.raises(RenderingUnavailableError, match="use one render engine per process"):
        build_diagram(gl)


def test_fig11_with_the_rendered_camera_tracks_like_the_geometric_one():
    geometric = turntable_metrics(simulate(load_scenario("fig11")))
    rendered = turntable_metrics(simulate(load_scenario("fig11", ["camera=rendered"])))
    np.testing.assert_allclose(rendered.rms_error, geometric.rms_error, rtol=0.10)


def test_marker_out_of_view_is_reported_and_the_run_goes_on():
    # Start 1.1 m away: the marker is outside the 1.6 m × 1.2 m field of view until the
    # perfect predictor (which knows where it is) has brought the camera over it.
    result = simulate(load_scenario("fig11", ["camera=synthetic", "x_r0=[-0.9, 0]", "t_final=3"]))
    lost = result.target_lost_intervals()
    assert lost and lost[0][0] == 0.0 and lost[0][1] > 0.0
    assert not result.diverged and result.extras["valid"][-1] == 1.0


def test_cli_writes_frames_video_and_camera_columns(tmp_path):
    frames, video, out = tmp_path / "frames", tmp_path / "run.mp4", tmp_path / "run.csv"
    completed = run_cli(
        "simulate",
        "fig11",
        "--set",
        "camera=synthetic",
        "--set",
        "t_final=1",
        "--set",
        "vision.occlusions_s=[[0.4, 0.5]]",
        "--frames",
        str(frames),
        "--frame-every",
        "5",
        "--video",
        str(video),
        "--csv",
        str(out),
    )
    assert completed.returncode == 0, completed.stderr
    assert sorted(p.name for p in frames.iterdir()) == [
        f"frame_{k:06d}.png" for k in range(0, 26, 5)
    ]
    import cv2

    capture = cv2.VideoCapture(str(video))
    assert capture.get(cv2.CAP_PROP_FRAME_COUNT) == 26
    rows = list(csv.DictReader(out.open()))
    assert [float(r["valid"]) for r in rows].count(0.0) == 3  # t = 0.40, 0.44, 0.48
    assert "target lost 1 time(s)" in completed.stderr
    assert not [p for p in tmp_path.iterdir() if p.name.startswith(".")]  # no leftovers


@pytest.mark.parametrize(
    "args,message",
    [
        (["--frames", "FRAMES"], "--frames/--video: the scenario has no images"),
        (
            ["--set", "camera=synthetic", "--frames", "FRAMES", "--frame-every", "0"],
            "--frame-every: must be >= 1",
        ),
    ],
)
def test_cli_frame_errors(tmp_path, args, message):
    args = [a.replace("FRAMES", str(tmp_path / "f")) for a in args]
    completed = run_cli("simulate", "fig11", *args)
    assert completed.returncode == 2 and message in completed.stderr
    assert list(tmp_path.iterdir()) == []
