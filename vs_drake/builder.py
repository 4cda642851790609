"""build_diagram(scenario) -> the paper's visual-servo loop as a Drake Diagram.

The single-axis loops of Sections 3–4 read like Figs. 1–3 (system names in quotes)::

    "target" x_t(t) ──┬──────────► "camera" Δx = x_t − x_r ─► kinematic loop (V(z), E(z),
                      │                         ▲               controller: see
                      └─► predictor (perfect)   │               vs_drake/kinematic_loop.py)
                                                │                      │ ẋ_rCont(k)
                                    "robot" R(z): ZOH_Th + low level ◄─┘
                                                └── x_r

The Section 6 experiment (robot: cartesian_urdf) is built by
:mod:`vs_drake.cartesian_experiment`. The function is pure: no I/O, no simulation.
"""

from __future__ import annotations

from pydrake.systems.framework import Diagram, DiagramBuilder

from vs_drake.kinematic_loop import add_kinematic_loop, export_loop_outputs
from vs_drake.scenario import Scenario
from vs_drake.systems.expression_source import ExpressionSource
from vs_drake.systems.geometric_camera import GeometricCamera
from vs_drake.systems.robot_models import (
    RobotModel,
    make_continuous_integrator_robot,
    make_integrator_robot,
    make_transfer_function_robot,
)

__all__ = ["build_diagram", "build_robot"]


def build_robot(scenario: Scenario) -> RobotModel:
    """The single-axis robot model R(z) the scenario names, at rest at x_r0."""
    periods = scenario.periods()
    x0 = scenario.per_axis("x_r0")
    if scenario.robot == "integrator":
        return make_integrator_robot(kinematic_period_s=periods.kinematic_s, initial_position=x0)
    if scenario.robot == "continuous_integrator":
        return make_continuous_integrator_robot(
            kinematic_period_s=periods.kinematic_s, initial_position=x0
        )
    if scenario.robot == "transfer_function":
        return make_transfer_function_robot(
            kinematic_period_s=periods.kinematic_s,
            low_level_period_s=periods.low_level_s,
            numerator=scenario.low_level_numerator,
            denominator=scenario.low_level_denominator,
            initial_position=x0,
        )
    raise ValueError(f"robot {scenario.robot!r} is not a single-axis model")


def build_diagram(scenario: Scenario) -> Diagram:
    """The closed visual-servo loop of ``scenario`` (a validated :class:`Scenario`)."""
    if scenario.robot == "cartesian_urdf":
        from vs_drake.cartesian_experiment import build_cartesian_diagram

        return build_cartesian_diagram(scenario)

    builder = DiagramBuilder()
    target = builder.AddNamedSystem("target", ExpressionSource(expressions=[scenario.target]))
    robot = builder.AddNamedSystem("robot", build_robot(scenario))
    camera = builder.AddNamedSystem(
        "camera",
        GeometricCamera(
            noise_std_m=scenario.camera_noise_std,
            seed=scenario.seed,
            period_s=scenario.periods().kinematic_s,
        ),
    )
    x_t = target.GetOutputPort("signal")
    x_r = robot.GetOutputPort("position")
    builder.Connect(x_t, camera.GetInputPort("target_position"))
    builder.Connect(x_r, camera.GetInputPort("robot_position"))
    loop = add_kinematic_loop(
        builder,
        scenario,
        measurement=camera.GetOutputPort("measurement"),
        valid=camera.GetOutputPort("valid"),
        robot_position=x_r,
        true_target_position=x_t,
    )
    builder.Connect(loop.velocity_command, robot.GetInputPort("velocity_command"))
    export_loop_outputs(builder, loop, target_position=x_t, robot_position=x_r)
    diagram = builder.Build()
    diagram.set_name(f"visual_servo_{scenario.scheme}")
    return diagram
