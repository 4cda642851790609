"""Speed of the turntable experiment with the camera in the loop (issue: vision).

10 s of the Fig. 11 experiment with ``camera: rendered`` (RenderEngineVtk through EGL,
or with ``--engine gl`` RenderEngineGl through an X display — a private Xvfb when
DISPLAY is unset —, 640×480) and ``camera: synthetic`` (OpenCV): wall time and
real-time factor; the time
per image, measured apart by evaluating the camera output for 50 turntable positions,
and its share of the wall time (rendering's floor); and what the whole vision chain
adds over the geometric camera. Targets: real-time factor >= 2.5 rendered, >= 15
synthetic.

    python benchmarks/bench_vision.py [--repeats 3] [--engine vtk|gl]
"""

import argparse
import statistics
import time

import numpy as np
from machine_reference import reference_ms

from vs_drake.builder import build_diagram
from vs_drake.scenario import load_scenario
from vs_drake.simulate import simulate


def seconds_per_image(scenario, frames=50):
    """Median time to make one image, the turntable at ``frames`` angles."""
    diagram = build_diagram(scenario)
    context = diagram.CreateDefaultContext()
    plant = diagram.GetSubsystemByName("plant")
    camera = diagram.GetSubsystemByName("camera")
    plant_context = plant.GetMyContextFromRoot(context)
    camera_context = camera.GetMyContextFromRoot(context)
    image_port = camera.GetOutputPort("color_image")
    image_port.Eval(camera_context)  # the first image starts the renderer
    times = []
    q = plant.GetPositions(plant_context)
    for k in range(frames):
        q[-1] = 2 * np.pi * k / frames  # the turntable angle: a new scene each time
        plant.SetPositions(plant_context, q)
        start = time.perf_counter()
        image_port.Eval(camera_context)
        times.append(time.perf_counter() - start)
    return statistics.median(times)


def median_wall(scenario, repeats):
    simulate(scenario)  # warm-up (the first render starts the GL context)
    return statistics.median(simulate(scenario).wall_time_s for _ in range(repeats))


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeats", type=int, default=3)
    parser.add_argument("--engine", choices=["vtk", "gl"], default="vtk", help="render engine")
    args = parser.parse_args()
    print(f"machine reference (benchmarks/machine_reference.py): {reference_ms():.1f} ms")
    geometric = median_wall(load_scenario("fig11", ["t_final=10"]), args.repeats)
    print(
        f"geometric: 10 s simulated in {geometric:.2f} s -> real-time factor {10 / geometric:.1f}"
    )
    for camera, target in (("rendered", 2.5), ("synthetic", 15.0)):
        engine = [f"vision.render_engine={args.engine}"] if camera == "rendered" else []
        label = f"{camera} ({args.engine})" if engine else camera
        scenario = load_scenario("fig11", [f"camera={camera}", "t_final=10", *engine])
        wall = median_wall(scenario, args.repeats)
        image_s = seconds_per_image(scenario)
        frames = scenario.periods().num_samples(10.0)
        print(
            f"{label:9s}: 10 s simulated in {wall:.2f} s (median of {args.repeats}) -> real-time"
            f" factor {10 / wall:.1f} (target >= {target}); {1e3 * image_s:.1f} ms per image,"
            f" {frames} images = {100 * frames * image_s / wall:.0f} % of the wall time;"
            f" the vision chain adds {wall - geometric:.2f} s to the geometric run"
        )
    print(f"machine reference after: {reference_ms():.1f} ms")


if __name__ == "__main__":
    main()
