"""The kinematic part of Figs. 1–2, shared by every robot: V(z), E(z), the controller.

    measurement Δx ──► "camera_delay" k_v z^-d ──► Δx(k−d) ─┬──────────────► controller
    robot x_r ───────►        (also x_r, valid)   x_r(k−d) ─┴► "target_reconstruction"
                                                               x_t(k−d) ──► "predictor" E(z)
    "dx_ref" Δx_Ref(t) ─────────────────────────────────────────────────────► controller

Each controller input is connected by name from the signal of the same name, so a
scheme needs no wiring code of its own.
"""

from __future__ import annotations

from dataclasses import dataclass

from pydrake.systems.framework import DiagramBuilder, OutputPort
from pydrake.systems.primitives import Adder, ConstantVectorSource

from vs_drake.expressions import parse_expression
from vs_drake.predictors import make_predictor
from vs_drake.systems.camera_delay import CameraDelay
from vs_drake.systems.expression_source import ExpressionSource
from vs_drake.systems.kinematic_controllers import CONTROLLERS, PDController

__all__ = ["KinematicLoop", "add_kinematic_loop", "export_loop_outputs"]


@dataclass
class KinematicLoop:
    """Output ports of the kinematic loop, all exact at the kinematic instants t_k."""

    velocity_command: OutputPort  # ẋ_rCont(k)
    dx_ref: OutputPort  # Δx_Ref(k)
    delayed_measurement: OutputPort  # k_v Δx(k−d)
    predicted_target_position: OutputPort  # x̂_t(k)


def add_kinematic_loop(
    builder: DiagramBuilder,
    scenario,
    *,
    measurement: OutputPort,
    valid: OutputPort,
    robot_position: OutputPort,
    true_target_position: OutputPort,
) -> KinematicLoop:
    """Adds camera delay, target reconstruction, predictor, Δx_Ref source and controller.

    ``robot_position`` is x_r as the controller and the camera's time stamp see it;
    the predictor is the scenario's (:func:`vs_drake.predictors.make_predictor`), and
    ``true_target_position`` feeds only the perfect one (Assumption 1).
    """
    period = scenario.periods().kinematic_s
    size = scenario.num_axes
    dx_ref = _add_dx_ref(builder, scenario.dx_ref, size)
    delay = builder.AddNamedSystem(
        "camera_delay",
        CameraDelay(period_s=period, delay_steps=scenario.d, gain=scenario.kv, size=size),
    )
    reconstruction = builder.AddNamedSystem("target_reconstruction", Adder(2, size))
    predictor = builder.AddNamedSystem(
        "predictor",
        make_predictor(
            scenario.predictor,
            scenario.predictor_options,
            period_s=period,
            delay_steps=scenario.d,
            size=size,
        ),
    )

    controller_type = CONTROLLERS[scenario.scheme]
    options = dict(
        period_s=period, gain=scenario.gains(), saturation_mps=scenario.saturation, size=size
    )
    if controller_type is PDController:
        options["derivative_gain"] = scenario.per_axis("Kd")
    controller = builder.AddNamedSystem("controller", controller_type(**options))

    builder.Connect(measurement, delay.GetInputPort("measurement"))
    builder.Connect(robot_position, delay.GetInputPort("robot_position"))
    builder.Connect(valid, delay.GetInputPort("valid"))
    builder.Connect(delay.GetOutputPort("delayed_measurement"), reconstruction.get_input_port(0))
    builder.Connect(delay.GetOutputPort("delayed_robot_position"), reconstruction.get_input_port(1))
    x_t_delayed = reconstruction.get_output_port()
    builder.Connect(x_t_delayed, predictor.GetInputPort("delayed_target_position"))
    builder.Connect(
        delay.GetOutputPort("delayed_valid"), predictor.GetInputPort("measurement_valid")
    )
    if predictor.HasInputPort("true_target_position"):  # the perfect oracle only
        builder.Connect(true_target_position, predictor.GetInputPort("true_target_position"))

    signals = {
        "predicted_target_position": predictor.GetOutputPort("predicted_target_position"),
        "predicted_target_velocity": predictor.GetOutputPort("predicted_target_velocity"),
        "delayed_measurement": delay.GetOutputPort("delayed_measurement"),
        "delayed_target_position": x_t_delayed,
        "robot_position": robot_position,
        "dx_ref": dx_ref,
    }
    for index in range(controller.num_input_ports()):
        port = controller.get_input_port(index)
        builder.Connect(signals[port.get_name()], port)
    return KinematicLoop(
        velocity_command=controller.GetOutputPort("velocity_command"),
        dx_ref=dx_ref,
        delayed_measurement=delay.GetOutputPort("delayed_measurement"),
        predicted_target_position=predictor.GetOutputPort("predicted_target_position"),
    )


def _add_dx_ref(builder: DiagramBuilder, text: str, size: int) -> OutputPort:
    """Δx_Ref(t): a C++ constant source when the text has no t (the usual 0), else an
    ExpressionSource (every Python system costs each 1 kHz step of the Cartesian
    experiment something, a constant source less)."""
    expression = parse_expression(text)
    if expression.uses_time:
        source = ExpressionSource(expressions=[expression] * size)
        return builder.AddNamedSystem("dx_ref", source).GetOutputPort("signal")
    value = float(expression(0.0))
    return builder.AddNamedSystem("dx_ref", ConstantVectorSource([value] * size)).get_output_port()


def export_loop_outputs(
    builder: DiagramBuilder,
    loop: KinematicLoop,
    *,
    target_position: OutputPort,
    robot_position: OutputPort,
    **more: OutputPort,
) -> None:
    """Exports what every visual-servo diagram offers, all exact at the instants t_k:
    ``target_position`` x_t(k), ``robot_position`` x_r(k), ``dx_ref`` Δx_Ref(k),
    ``velocity_command`` ẋ_rCont(k) (held over [t_k, t_{k+1})), ``delayed_measurement``
    k_v Δx(k−d) and ``predicted_target_position`` x̂_t(k) — then ``more``, by name."""
    ports = {
        "target_position": target_position,
        "robot_position": robot_position,
        "dx_ref": loop.dx_ref,
        "velocity_command": loop.velocity_command,
        "delayed_measurement": loop.delayed_measurement,
        "predicted_target_position": loop.predicted_target_position,
        **more,
    }
    for name, port in ports.items():
        builder.ExportOutput(port, name)
