"""The Section 6 experiment: the gantry tracking the turntable marker in X and Y.

A hybrid Diagram: a continuous MultibodyPlant (time_step 0, with SceneGraph) under
two discrete rates — the kinematic loops at T_h (40 ms, 25 fps) and the PI velocity
loops at T_s = T_h/n (1 ms with n = 40), their instants coinciding exactly::

    "plant" ─ body poses ─► "frames" camera, marker XY ─► "camera" Δx = x_t − x_r
     ▲ │                                                        │
     │ ├─ gantry state ─► "encoders" (quantised q of X, Y) ─► x_r(k)
     │ │                                                        ▼
     │ │                            kinematic loop (V(z), E(z), controller, K_x, K_y)
     │ ▼ gantry state                                           │ ẋ_rCont(k)
     ├── force ── "velocity_controller" PI at T_s ◄───────────────────────┘
     │     (reads ẋ_rCont of X, Y at each t_k, holds it: the ZOH_Th; Z: a constant)
     └── "turntable_drive" b_t·ω (with the joint's damping b_t: the speed servo)

X and Y each run their own kinematic loop (their own K); Z holds its position (its
PI on a zero velocity reference integrates the position error; its integral starts
at the carried weight). Δx is measured geometrically (the marker's position relative
to the camera's optical centre along world X and Y), delayed d frames — or, with
``camera: rendered | synthetic``, by the vision chain of :mod:`vs_drake.vision`: an
image of the turntable at every t_k, a colour-blob detector, then the same delay.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from pydrake.systems.analysis import ApplySimulatorConfig, Simulator, SimulatorConfig
from pydrake.systems.framework import Diagram, DiagramBuilder
from pydrake.systems.primitives import (
    ConstantVectorSource,
    LogVectorOutput,
)

from vs_drake.cartesian_robot import GRAVITY_MPS2, add_cartesian_plant
from vs_drake.kinematic_loop import add_kinematic_loop, export_loop_outputs
from vs_drake.systems.encoder import Encoder
from vs_drake.systems.frame_positions import FramePositions
from vs_drake.systems.geometric_camera import GeometricCamera
from vs_drake.systems.velocity_controller import VelocityPIController
from vs_drake.vision import add_camera

__all__ = [
    "build_cartesian_diagram",
    "configure_simulator",
    "travel_limits",
    "simulate_velocity_step",
    "VelocityStep",
]


def build_cartesian_diagram(scenario) -> Diagram:
    options = scenario.cartesian
    periods = scenario.periods()
    builder = DiagramBuilder()
    hardware = add_cartesian_plant(builder, options)
    plant = hardware.plant

    x_r0 = scenario.per_axis("x_r0")
    for joint, position in zip(hardware.joints, [x_r0[0], x_r0[1], 0.0], strict=True):
        joint.set_default_translation(position)

    gantry_state = plant.get_state_output_port(hardware.gantry)
    encoders = add_encoders(builder, hardware, options)

    frames = builder.AddNamedSystem(
        "frames",
        FramePositions(
            plant=plant, frames={"camera": options.camera_frame, "marker": options.marker_frame}
        ),
    )
    builder.Connect(plant.get_body_poses_output_port(), frames.get_input_port())
    x_t = frames.GetOutputPort("marker_position")
    x_r = frames.GetOutputPort("camera_position")
    vision_exports = {}
    if scenario.camera == "geometric":
        camera = builder.AddNamedSystem(
            "camera",
            GeometricCamera(
                size=2,
                noise_std_m=scenario.camera_noise_std,
                seed=scenario.seed,
                period_s=periods.kinematic_s,
            ),
        )
        builder.Connect(x_t, camera.GetInputPort("target_position"))
        builder.Connect(x_r, camera.GetInputPort("robot_position"))
        measurement, valid = camera.GetOutputPort("measurement"), camera.GetOutputPort("valid")
    else:
        model = add_camera(builder, hardware, scenario)
        detector = model.detector
        measurement, valid = detector.GetOutputPort("measurement"), detector.GetOutputPort("valid")
        vision_exports = {
            "centroid_px": detector.GetOutputPort("centroid_px"),
            "valid": valid,
            "blob_area_px": detector.GetOutputPort("area_px"),
            "color_image": model.image,
        }

    loop = add_kinematic_loop(
        builder,
        scenario,
        measurement=measurement,
        valid=valid,
        robot_position=encoders.get_output_port(),
        true_target_position=x_t,
    )

    # The PI reads the X, Y commands at every t_k and holds them (the ZOH_Th of Fig. 3);
    # Z's velocity reference is a constant of the PI (Z holds its position).
    controller = add_velocity_loops(
        builder,
        hardware,
        loop.velocity_command,
        options,
        periods,
        hold_ticks=periods.ratio,
        fixed_references_mps=[options.z_velocity_reference_mps],
    )

    export_loop_outputs(
        builder,
        loop,
        target_position=x_t,
        robot_position=x_r,
        # [q; v] of X, Y, Z, exported as the plant outputs it (no selection system: every
        # system costs each 1 kHz step something); the axes' velocities are v.
        joint_state=gantry_state,
        actuator_force=controller.GetOutputPort("actuator_force"),
        estimated_velocity=controller.GetOutputPort("estimated_velocity"),
        **vision_exports,
    )
    # For visualisers (Meshcat) outside this diagram.
    builder.ExportOutput(hardware.scene_graph.get_query_output_port(), "query_object")
    diagram = builder.Build()
    diagram.set_name(f"turntable_experiment_{scenario.scheme}")
    return diagram


def travel_limits(diagram, scenario) -> np.ndarray:
    """|x_r| bounds of the X and Y axes (m): the smaller end of each joint's travel.

    The continuous plant does not enforce joint limits; a run that leaves them has
    driven the real robot into its end stops, which simulate() reports as divergence.
    """
    plant = diagram.GetSubsystemByName("plant")
    joints = [plant.GetJointByName(name) for name in scenario.cartesian.gantry_joints[:2]]
    return np.array(
        [min(-j.position_lower_limits()[0], j.position_upper_limits()[0]) for j in joints]
    )


def configure_simulator(simulator: Simulator, scenario) -> None:
    """The integrator of ``scenario.cartesian``: by default RK2 in fixed steps of T_s.

    The force is constant over each T_s, so one RK2 step per period tracks a run
    integrated at accuracy 1e-12 to about a micrometre (tests/test_cartesian_experiment.py).
    """
    options = scenario.cartesian
    config = SimulatorConfig(
        integration_scheme=options.integration_scheme,
        max_step_size=scenario.periods().low_level_s,
        use_error_control=options.integration_accuracy is not None,
        accuracy=options.integration_accuracy or 1e-4,
    )
    ApplySimulatorConfig(config, simulator)


def add_encoders(builder: DiagramBuilder, hardware, options):
    """The X and Y encoders as the kinematic loop reads them: quantised joint positions."""
    encoders = builder.AddNamedSystem(
        "encoders",
        Encoder(num_joints=3, resolution_m=options.encoder_resolution_m, read_joints=[0, 1]),
    )
    builder.Connect(
        hardware.plant.get_state_output_port(hardware.gantry), encoders.get_input_port()
    )
    return encoders


def add_velocity_loops(
    builder: DiagramBuilder,
    hardware,
    reference,
    options,
    periods,
    *,
    hold_ticks: int = 1,
    fixed_references_mps=(),
):
    """The PI velocity loops of X, Y, Z at T_s, from ``reference`` (m/s) to the actuators;
    the reference is read every ``hold_ticks`` T_s and held, and the last axes may take
    constant references instead (``fixed_references_mps``).

    The PI reads the joint positions and counts them with the encoders' resolution
    itself (one system, not two Python calls, at 1 kHz)."""
    controller = builder.AddNamedSystem(
        "velocity_controller",
        VelocityPIController(
            period_s=periods.low_level_s,
            proportional_gain_Ns_per_m=options.proportional_gain_Ns_per_m,
            integral_gain_N_per_m=options.integral_gain_N_per_m,
            force_limit_N=hardware.force_limits_N,
            filter_time_constant_s=options.velocity_filter_time_constant_s,
            encoder_resolution_m=options.encoder_resolution_m,
            initial_integral_N=[0.0, 0.0, hardware.z_carried_mass_kg * GRAVITY_MPS2],
            size=3,
            reference_period_ticks=hold_ticks,
            fixed_references_mps=fixed_references_mps,
        ),
    )
    builder.Connect(reference, controller.GetInputPort("velocity_reference"))
    builder.Connect(
        hardware.plant.get_state_output_port(hardware.gantry),
        controller.GetInputPort("joint_state"),
    )
    builder.Connect(
        controller.GetOutputPort("actuator_force"),
        hardware.plant.get_actuation_input_port(hardware.gantry),
    )
    return controller


@dataclass
class VelocityStep:
    """A low-level velocity step response (Fig. 10), sampled every T_s."""

    t: np.ndarray  # s
    velocity: np.ndarray  # m/s, the axis's true velocity
    estimated_velocity: np.ndarray  # m/s, M(z) + low-pass: what the PI saw at the last tick
    force: np.ndarray  # N, the force held since the last tick
    reference_mps: float

    def settling_time(self, band: float = 0.01) -> float:
        """First time after which |v − v_ref| stays within band·|v_ref| (99 %: band 0.01)."""
        outside = np.abs(self.velocity - self.reference_mps) > band * abs(self.reference_mps)
        if outside[-1]:
            return math.inf
        indices = np.flatnonzero(outside)
        return float(self.t[indices[-1] + 1]) if indices.size else float(self.t[0])


def simulate_velocity_step(
    scenario, *, axis: int, speed_mps: float = 0.7, duration_s: float = 1.0
) -> VelocityStep:
    """Steps one gantry axis's velocity reference (0 X, 1 Y, 2 Z) from 0 to speed at t = 0."""
    if axis not in (0, 1, 2):
        raise ValueError(f"axis must be 0, 1 or 2, got {axis!r}")
    options = scenario.cartesian
    periods = scenario.periods()
    period = periods.low_level_s
    builder = DiagramBuilder()
    hardware = add_cartesian_plant(builder, options)
    step = np.zeros(3)
    step[axis] = speed_mps
    reference = builder.AddNamedSystem("velocity_reference", ConstantVectorSource(step))
    controller = add_velocity_loops(
        builder, hardware, reference.get_output_port(), options, periods
    )
    gantry_state = hardware.plant.get_state_output_port(hardware.gantry)
    state_log = LogVectorOutput(gantry_state, builder, period)
    estimate_log = LogVectorOutput(controller.GetOutputPort("estimated_velocity"), builder, period)
    force_log = LogVectorOutput(controller.GetOutputPort("actuator_force"), builder, period)
    simulator = Simulator(builder.Build())
    configure_simulator(simulator, scenario)
    simulator.AdvanceTo(duration_s)
    context = simulator.get_context()
    states = state_log.FindLog(context)
    return VelocityStep(
        t=states.sample_times().copy(),
        velocity=states.data()[3 + axis].copy(),
        estimated_velocity=estimate_log.FindLog(context).data()[axis].copy(),
        force=force_log.FindLog(context).data()[axis].copy(),
        reference_mps=speed_mps,
    )
