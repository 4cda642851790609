"""build_diagram(scenario) -> the paper's visual-servo loop as a Drake Diagram.

The Diagram reads like Figs. 1–3 (system names in quotes)::

    "target" x_t(t) ──┬───────────────► "camera" Δx = x_t − x_r ─► "camera_delay" k_v z^-d
                      │                        ▲                       │ Δx(k−d), x_r(k−d), valid
                      │                        │                       ▼
                      │                        │            "target_reconstruction" x_t(k−d)
                      │                        │                       │
                      └► "predictor" E(z) ◄────┼───────────────────────┘
                            │ x̂_t(k), ẋ̂_t(k)   │
    "dx_ref" Δx_Ref(t) ─► "controller" ────────┼──► "robot" R(z): ZOH_Th + low level
                             ẋ_rCont(k)        └──────── x_r ◄──┘

Each controller input is connected by name from the signal of the same name, so a
scheme needs no wiring code of its own. The function is pure: no I/O, no simulation.
"""

from __future__ import annotations

from pydrake.systems.framework import Diagram, DiagramBuilder
from pydrake.systems.primitives import Adder

from vs_drake.predictors import make_predictor
from vs_drake.scenario import Scenario
from vs_drake.systems.camera_delay import CameraDelay
from vs_drake.systems.expression_source import ExpressionSource
from vs_drake.systems.geometric_camera import GeometricCamera
from vs_drake.systems.kinematic_controllers import CONTROLLERS, PDController
from vs_drake.systems.robot_models import (
    RobotModel,
    make_continuous_integrator_robot,
    make_integrator_robot,
    make_transfer_function_robot,
)

__all__ = ["build_diagram", "build_robot", "LOGGED_OUTPUTS"]

# Diagram outputs, all exact at the kinematic instants t_k (before that instant's updates).
LOGGED_OUTPUTS = (
    "target_position",  # x_t(k)
    "robot_position",  # x_r(k)
    "dx_ref",  # Δx_Ref(k)
    "velocity_command",  # ẋ_rCont(k), held over [t_k, t_{k+1})
    "delayed_measurement",  # k_v Δx(k−d)
    "predicted_target_position",  # x̂_t(k)
)


def build_robot(scenario: Scenario) -> RobotModel:
    """The robot model R(z) the scenario names, at rest at x_r0."""
    periods = scenario.periods()
    if scenario.robot == "integrator":
        return make_integrator_robot(
            kinematic_period_s=periods.kinematic_s, initial_position=scenario.x_r0
        )
    if scenario.robot == "continuous_integrator":
        return make_continuous_integrator_robot(
            kinematic_period_s=periods.kinematic_s, initial_position=scenario.x_r0
        )
    return make_transfer_function_robot(
        kinematic_period_s=periods.kinematic_s,
        low_level_period_s=periods.low_level_s,
        numerator=scenario.low_level_numerator,
        denominator=scenario.low_level_denominator,
        initial_position=scenario.x_r0,
    )


def build_diagram(scenario: Scenario) -> Diagram:
    """The closed visual-servo loop of ``scenario`` (a validated :class:`Scenario`)."""
    period = scenario.periods().kinematic_s
    builder = DiagramBuilder()

    target = builder.AddNamedSystem("target", ExpressionSource(expressions=[scenario.target]))
    dx_ref = builder.AddNamedSystem("dx_ref", ExpressionSource(expressions=[scenario.dx_ref]))
    robot = builder.AddNamedSystem("robot", build_robot(scenario))
    camera = builder.AddNamedSystem(
        "camera",
        GeometricCamera(noise_std_m=scenario.camera_noise_std, seed=scenario.seed, period_s=period),
    )
    delay = builder.AddNamedSystem(
        "camera_delay", CameraDelay(period_s=period, delay_steps=scenario.d, gain=scenario.kv)
    )
    reconstruction = builder.AddNamedSystem("target_reconstruction", Adder(2, 1))
    predictor = builder.AddNamedSystem(
        "predictor",
        make_predictor(
            scenario.predictor, scenario.predictor_options, period_s=period, delay_steps=scenario.d
        ),
    )

    controller_type = CONTROLLERS[scenario.scheme]
    options = dict(period_s=period, gain=scenario.gains(), saturation_mps=scenario.saturation)
    if controller_type is PDController:
        options["derivative_gain"] = scenario.Kd
    controller = builder.AddNamedSystem("controller", controller_type(**options))

    x_r = robot.GetOutputPort("position")
    x_t = target.GetOutputPort("signal")
    builder.Connect(x_t, camera.GetInputPort("target_position"))
    builder.Connect(x_r, camera.GetInputPort("robot_position"))
    builder.Connect(camera.GetOutputPort("measurement"), delay.GetInputPort("measurement"))
    builder.Connect(x_r, delay.GetInputPort("robot_position"))
    builder.Connect(camera.GetOutputPort("valid"), delay.GetInputPort("valid"))
    builder.Connect(delay.GetOutputPort("delayed_measurement"), reconstruction.get_input_port(0))
    builder.Connect(delay.GetOutputPort("delayed_robot_position"), reconstruction.get_input_port(1))
    x_t_delayed = reconstruction.get_output_port()
    builder.Connect(x_t_delayed, predictor.GetInputPort("delayed_target_position"))
    builder.Connect(
        delay.GetOutputPort("delayed_valid"), predictor.GetInputPort("measurement_valid")
    )
    if predictor.HasInputPort("true_target_position"):  # the perfect oracle only
        builder.Connect(x_t, predictor.GetInputPort("true_target_position"))

    signals = {
        "predicted_target_position": predictor.GetOutputPort("predicted_target_position"),
        "predicted_target_velocity": predictor.GetOutputPort("predicted_target_velocity"),
        "delayed_measurement": delay.GetOutputPort("delayed_measurement"),
        "delayed_target_position": x_t_delayed,
        "robot_position": x_r,
        "dx_ref": dx_ref.GetOutputPort("signal"),
    }
    for index in range(controller.num_input_ports()):
        port = controller.get_input_port(index)
        builder.Connect(signals[port.get_name()], port)
    builder.Connect(
        controller.GetOutputPort("velocity_command"), robot.GetInputPort("velocity_command")
    )

    exports = {
        "target_position": x_t,
        "robot_position": x_r,
        "dx_ref": dx_ref.GetOutputPort("signal"),
        "velocity_command": controller.GetOutputPort("velocity_command"),
        "delayed_measurement": delay.GetOutputPort("delayed_measurement"),
        "predicted_target_position": predictor.GetOutputPort("predicted_target_position"),
    }
    for name in LOGGED_OUTPUTS:
        builder.ExportOutput(exports[name], name)
    diagram = builder.Build()
    diagram.set_name(f"visual_servo_{scenario.scheme}")
    return diagram
