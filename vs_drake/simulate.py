"""Run a scenario's diagram and return its samples at the kinematic instants t_k."""

from __future__ import annotations

import csv
import math
import os
import tempfile
import time
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np
from pydrake.systems.analysis import Simulator
from pydrake.systems.framework import DiagramBuilder, PortDataType
from pydrake.systems.primitives import AffineSystem, Multiplexer

from vs_drake.builder import build_diagram
from vs_drake.scenario import Scenario
from vs_drake.systems.frame_tap import FrameTap

__all__ = ["SimulationResult", "simulate", "write_csv", "CSV_COLUMNS", "DIVERGENCE_LIMIT_M"]

DIVERGENCE_LIMIT_M = 1e6  # |x_r| beyond this (or non-finite) ends a run as diverged
CSV_COLUMNS = ("t", "x_t", "x_r", "dx", "dx_ref", "u", "xt_hat", "xt_hat_error")


@dataclass
class SimulationResult:
    """Samples at t_k = k·T_h, k = 0 … (to t_final, or to the divergence).

    Signals are 1-D arrays (samples,) for a single-axis scenario and 2-D arrays
    (samples, axes) — axes X, Y — for the Cartesian experiment.
    """

    scenario: Scenario
    t: np.ndarray  # s
    x_t: np.ndarray  # m, target position x_t(k)
    x_r: np.ndarray  # m, robot position x_r(k)
    dx_ref: np.ndarray  # m, Δx_Ref(k)
    u: np.ndarray  # m/s, ẋ_rCont(k), held over [t_k, t_{k+1})
    delayed_measurement: np.ndarray  # m, k_v Δx(k−d), what the camera delivers at t_k
    predicted_target: np.ndarray  # m, x̂_t(k)
    diverged_at: float | None  # s, first time |x_r| > limit or non-finite; None if not
    wall_time_s: float
    extras: dict = field(default_factory=dict)  # other outputs by name (joint_state, …)

    @property
    def dx(self) -> np.ndarray:
        """Δx(k) = x_t(k) − x_r(k), m."""
        return self.x_t - self.x_r

    @property
    def prediction_error(self) -> np.ndarray:
        """x̂_t(k) − x_t(k), m: the predictor's error (0 for the perfect predictor)."""
        return self.predicted_target - self.x_t

    @property
    def error(self) -> np.ndarray:
        """Tracking error Δx(k) − Δx_Ref(k) = x_rRef(k) − x_r(k), m."""
        return self.dx - self.dx_ref

    @property
    def diverged(self) -> bool:
        return self.diverged_at is not None

    @property
    def real_time_factor(self) -> float:
        simulated = self.t[-1] if self.t.size else 0.0
        return simulated / self.wall_time_s if self.wall_time_s > 0 else math.inf

    def target_lost_intervals(self) -> list[tuple[float, float]]:
        """[(first, last)] sample times of each run of frames without the marker."""
        valid = self.extras.get("valid")
        if valid is None:
            return []
        lost = np.concatenate([[False], np.asarray(valid).reshape(-1) < 0.5, [False]])
        edges = np.flatnonzero(np.diff(lost.astype(int)))
        starts, ends = edges[::2], edges[1::2]
        return [(float(self.t[a]), float(self.t[b - 1])) for a, b in zip(starts, ends, strict=True)]

    def max_abs_error(self, last_s: float = 5.0) -> float:
        """max |Δx − Δx_Ref| over the last ``last_s`` seconds of the run (nan if diverged)."""
        window = self._last(last_s)
        return math.nan if window is None else float(np.max(np.abs(self.error[window])))

    def rms_error(self, last_s: float = 5.0) -> float:
        """RMS of Δx − Δx_Ref over the last ``last_s`` s, all axes pooled (nan if diverged)."""
        window = self._last(last_s)
        return math.nan if window is None else float(np.sqrt(np.mean(self.error[window] ** 2)))

    def rms_prediction_error(self, last_s: float = 5.0) -> float:
        """RMS of x̂_t − x_t over the last ``last_s`` s, all axes pooled (nan if diverged)."""
        window = self._last(last_s)
        if window is None:
            return math.nan
        return float(np.sqrt(np.mean(self.prediction_error[window] ** 2)))

    def _last(self, last_s: float):
        """The samples of the last ``last_s`` seconds, or None for a diverged or empty run."""
        if self.diverged or not self.t.size:
            return None
        return self.t >= self.t[-1] - last_s - 1e-9

    def error_amplitude(self, omega_rad_s: float, last_s: float):
        """Amplitude of the error's sinusoid at ω over the last ``last_s`` seconds (m).

        Least-squares fit of a·sin(ωt) + b·cos(ωt) to Δx − Δx_Ref on those samples,
        √(a² + b²): the steady-state amplitude once the transient has died out. A float
        for a single-axis run (one per axis for 2-D signals); nan if the run diverged.
        """
        if self.diverged or not self.t.size:
            return math.nan
        window = self.t >= self.t[-1] - last_s - 1e-9
        t = self.t[window]
        basis = np.column_stack([np.sin(omega_rad_s * t), np.cos(omega_rad_s * t)])
        coefficients, *_ = np.linalg.lstsq(basis, self.error[window], rcond=None)
        amplitude = np.hypot(coefficients[0], coefficients[1])
        return float(amplitude) if np.ndim(amplitude) == 0 else amplitude


_SIGNALS = {  # SimulationResult field: diagram output
    "x_t": "target_position",
    "x_r": "robot_position",
    "dx_ref": "dx_ref",
    "u": "velocity_command",
    "delayed_measurement": "delayed_measurement",
    "predicted_target": "predicted_target_position",
}


def simulate(
    scenario: Scenario,
    *,
    divergence_limit_m: float = DIVERGENCE_LIMIT_M,
    meshcat=None,
    on_frame=None,
    frame_every: int = 1,
) -> SimulationResult:
    """Simulates ``scenario`` from 0 to its t_final with Drake's Simulator.

    The Simulator advances from one kinematic instant t_k to the next, and every vector
    output of the scenario's diagram is read at t_k before the discrete updates of t_k,
    i.e. the step-k values of the difference equations. (Reading them from Python at
    25 Hz costs less than logger systems would: every system in the diagram costs every
    1 kHz step of the Cartesian experiment something.) A run whose robot position leaves
    ±``divergence_limit_m`` (and, for the Cartesian robot, the travel of its X and Y
    joints: the real machine would hit its end stops) or becomes non-finite stops at
    that kinematic instant and keeps the samples so far, that one included;
    ``diverged_at`` says when.

    ``meshcat``: a pydrake Meshcat to record the run into (scenarios with geometry,
    robot cartesian_urdf); afterwards ``meshcat.StaticHtml()`` is a self-contained replay.

    ``on_frame``: with a camera (``camera: rendered | synthetic``), called with every
    ``frame_every``-th :class:`~vs_drake.systems.frame_tap.CameraFrame` as the run goes.
    """
    periods = scenario.periods()
    loop = build_diagram(scenario)
    ports = [
        loop.get_output_port(i)
        for i in range(loop.num_output_ports())
        if loop.get_output_port(i).get_data_type() == PortDataType.kVectorValued
    ]
    limits = np.full(scenario.num_axes, divergence_limit_m)
    if scenario.robot == "cartesian_urdf":
        from vs_drake.cartesian_experiment import travel_limits

        limits = np.minimum(limits, travel_limits(loop, scenario))
    visualizer = None
    if meshcat is None and on_frame is None:
        diagram = loop  # nothing around it: every system costs every 1 kHz step something
    else:
        builder = DiagramBuilder()
        builder.AddNamedSystem("loop", loop)
        if meshcat is not None:
            visualizer = _add_meshcat(builder, loop, meshcat, periods.kinematic_s)
        if on_frame is not None:
            _add_frame_tap(builder, loop, on_frame, frame_every, periods.kinematic_s)
        diagram = builder.Build()
    simulator = Simulator(diagram)
    if scenario.robot == "cartesian_urdf":
        from vs_drake.cartesian_experiment import configure_simulator

        configure_simulator(simulator, scenario)
    root_context = simulator.get_mutable_context()
    context = loop.GetMyContextFromRoot(root_context)
    num_samples = periods.num_samples(scenario.t_final)
    rows = {port.get_name(): [] for port in ports}
    times = []
    diverged_at = None
    start = time.perf_counter()
    simulator.Initialize()
    if visualizer is not None:
        visualizer.StartRecording(False)
    for k in range(num_samples):
        # AdvanceTo(t_k) ends at t_k after its publishes, before its updates: the outputs
        # read here are the step-k values (kinematic_time is the instant Drake's periodic
        # events compute, so the run stops on it, not an ulp off).
        t_k = periods.kinematic_time(k)
        if k:
            simulator.AdvanceTo(t_k)
        times.append(t_k)
        for port in ports:
            rows[port.get_name()].append(port.Eval(context))
        # Plain comparisons: NaN fails them. The sample that diverged is kept.
        robot_position = rows["robot_position"][-1]
        if not all(-b <= x <= b for x, b in zip(robot_position, limits, strict=True)):
            diverged_at = t_k
            break
    wall = time.perf_counter() - start
    if visualizer is not None:
        visualizer.StopRecording()
        visualizer.PublishRecording()
    logs = {name: np.array(values).T for name, values in rows.items()}
    single_axis = scenario.num_axes == 1

    def samples(name):
        data = logs[name]
        return data[0].copy() if single_axis and data.shape[0] == 1 else data.T.copy()

    signals = {key: samples(port) for key, port in _SIGNALS.items()}
    extras = {name: samples(name) for name in logs if name not in _SIGNALS.values()}
    return SimulationResult(
        scenario=scenario,
        t=np.array(times),
        diverged_at=diverged_at,
        wall_time_s=wall,
        extras=extras,
        **signals,
    )


def _add_meshcat(builder, loop, meshcat, period_s):
    if not loop.HasOutputPort("query_object"):
        raise ValueError("this scenario has no geometry to show (robot cartesian_urdf has)")
    from pydrake.geometry import MeshcatVisualizer, MeshcatVisualizerParams

    meshcat.Delete()
    params = MeshcatVisualizerParams(publish_period=period_s)
    return MeshcatVisualizer.AddToBuilder(
        builder, loop.GetOutputPort("query_object"), meshcat, params
    )


def _add_frame_tap(builder, loop, on_frame, every, period_s):
    if not loop.HasOutputPort("color_image"):
        raise ValueError("this scenario has no camera images (camera: rendered | synthetic has)")
    detector = loop.GetSubsystemByName("blob_detector")
    # The marker's true pixel: the detector's calibration applied to the true Δx.
    to_pixels = detector.pixels_of_offset_matrix()
    true_px = builder.AddNamedSystem(
        "true_marker_pixels", AffineSystem(D=to_pixels[:, 1:], y0=to_pixels[:, 0])
    )
    offset = builder.AddNamedSystem("marker_offset", Multiplexer([2, 2]))
    builder.Connect(loop.GetOutputPort("target_position"), offset.get_input_port(0))
    builder.Connect(loop.GetOutputPort("robot_position"), offset.get_input_port(1))
    builder.Connect(offset.get_output_port(), true_px.get_input_port())
    tap = builder.AddNamedSystem(
        "frame_tap", FrameTap(period_s=period_s, callback=on_frame, every=every)
    )
    builder.Connect(loop.GetOutputPort("color_image"), tap.GetInputPort("color_image"))
    builder.Connect(loop.GetOutputPort("centroid_px"), tap.GetInputPort("centroid_px"))
    builder.Connect(loop.GetOutputPort("valid"), tap.GetInputPort("valid"))
    builder.Connect(true_px.get_output_port(), tap.GetInputPort("true_px"))


def write_csv(result: SimulationResult, path: str | Path) -> None:
    """One row per T_h sample, written atomically.

    Single axis: ``t,x_t,x_r,dx,dx_ref,u,xt_hat,xt_hat_error``. Several axes: ``t`` then,
    per axis a (x, y), ``x_t_a,x_r_a,dx_a,dx_ref_a,u_a,xt_hat_a,xt_hat_error_a``; with a
    camera, then ``u_px,v_px,valid``.
    """
    names = CSV_COLUMNS[1:]
    signals = [
        result.x_t,
        result.x_r,
        result.dx,
        result.dx_ref,
        result.u,
        result.predicted_target,
        result.prediction_error,
    ]
    if result.x_r.ndim == 1:
        header, columns = list(CSV_COLUMNS), [result.t, *signals]
    else:
        axes = result.scenario.axis_names
        header = ["t"] + [f"{name}_{axis}" for axis in axes for name in names]
        columns = [result.t] + [signal[:, a] for a in range(len(axes)) for signal in signals]
    if "centroid_px" in result.extras:  # the camera's view: centroid (NaN when lost), flag
        centroid = result.extras["centroid_px"]
        header += ["u_px", "v_px", "valid"]
        columns += [centroid[:, 0], centroid[:, 1], result.extras["valid"].reshape(-1)]
    write_rows_atomically(path, header, zip(*columns, strict=True))


def write_rows_atomically(path: str | Path, header, rows) -> None:
    """CSV to a temporary file beside ``path``, renamed over it only when complete."""
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    handle, temporary = tempfile.mkstemp(prefix=f".{path.name}.", dir=path.parent)
    try:
        with os.fdopen(handle, "w", newline="") as stream:
            writer = csv.writer(stream)
            writer.writerow(header)
            for values in rows:
                writer.writerow([_format(v) for v in values])
        os.replace(temporary, path)
    except BaseException:
        Path(temporary).unlink(missing_ok=True)
        raise


def _format(value) -> str:
    if isinstance(value, float | np.floating):
        return repr(float(value))
    return str(value)
