"""Run a scenario's diagram and return its samples at the kinematic instants t_k."""

from __future__ import annotations

import csv
import math
import os
import tempfile
import time
from dataclasses import dataclass
from pathlib import Path

import numpy as np
from pydrake.systems.analysis import Simulator
from pydrake.systems.framework import DiagramBuilder, EventStatus
from pydrake.systems.primitives import LogVectorOutput

from vs_drake.builder import LOGGED_OUTPUTS, build_diagram
from vs_drake.scenario import Scenario

__all__ = ["SimulationResult", "simulate", "write_csv", "CSV_COLUMNS", "DIVERGENCE_LIMIT_M"]

DIVERGENCE_LIMIT_M = 1e6  # |x_r| beyond this (or non-finite) ends a run as diverged
CSV_COLUMNS = ("t", "x_t", "x_r", "dx", "dx_ref", "u")


@dataclass
class SimulationResult:
    """Samples at t_k = k·T_h, k = 0 … (to t_final, or to the divergence)."""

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

    @property
    def dx(self) -> np.ndarray:
        """Δx(k) = x_t(k) − x_r(k), m."""
        return self.x_t - self.x_r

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

    def max_abs_error(self, last_s: float = 5.0) -> float:
        """max |Δx − Δx_Ref| over the last ``last_s`` seconds of the run (nan if diverged)."""
        if self.diverged or not self.t.size:
            return math.nan
        window = self.t >= self.t[-1] - last_s - 1e-9
        return float(np.max(np.abs(self.error[window])))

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


def simulate(
    scenario: Scenario, *, divergence_limit_m: float = DIVERGENCE_LIMIT_M
) -> SimulationResult:
    """Simulates ``scenario`` from 0 to its t_final with Drake's Simulator.

    Every logged sample is read at t_k before the discrete updates of t_k, i.e. the
    step-k values of the difference equations. A run whose robot position leaves
    ±``divergence_limit_m`` or becomes non-finite stops there (Simulator monitor) and
    keeps the samples so far; ``diverged_at`` says when.
    """
    periods = scenario.periods()
    builder = DiagramBuilder()
    loop = builder.AddNamedSystem("loop", build_diagram(scenario))
    loggers = {
        name: LogVectorOutput(loop.GetOutputPort(name), builder, periods.kinematic_s)
        for name in LOGGED_OUTPUTS
    }
    diagram = builder.Build()
    simulator = Simulator(diagram)
    root_context = simulator.get_mutable_context()
    loop_context = loop.GetMyContextFromRoot(root_context)
    robot_position = loop.GetOutputPort("robot_position")
    diverged_at: list[float] = []

    succeeded = EventStatus.Succeeded()

    def monitor(context):
        # Plain comparisons: NaN fails them, and numpy reductions would cost more than
        # the rest of a fast step.
        if all(
            -divergence_limit_m <= x <= divergence_limit_m
            for x in robot_position.Eval(loop_context)
        ):
            return succeeded
        diverged_at.append(context.get_time())
        return EventStatus.ReachedTermination(diagram, "diverged")

    simulator.set_monitor(monitor)
    t_end = (periods.num_samples(scenario.t_final) - 1) * periods.kinematic_s
    start = time.perf_counter()
    simulator.Initialize()
    if not diverged_at:
        simulator.AdvanceTo(t_end)
    wall = time.perf_counter() - start

    logs = {name: logger.FindLog(root_context) for name, logger in loggers.items()}
    t = logs["robot_position"].sample_times().copy()

    def row(name):
        return logs[name].data()[0].copy()

    return SimulationResult(
        scenario=scenario,
        t=t,
        x_t=row("target_position"),
        x_r=row("robot_position"),
        dx_ref=row("dx_ref"),
        u=row("velocity_command"),
        delayed_measurement=row("delayed_measurement"),
        predicted_target=row("predicted_target_position"),
        diverged_at=diverged_at[0] if diverged_at else None,
        wall_time_s=wall,
    )


def write_csv(result: SimulationResult, path: str | Path) -> None:
    """Writes ``t,x_t,x_r,dx,dx_ref,u``, one row per T_h sample, atomically."""
    columns = (result.t, result.x_t, result.x_r, result.dx, result.dx_ref, result.u)
    write_rows_atomically(path, CSV_COLUMNS, zip(*columns, strict=True))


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
