"""The Section 6 hardware models: the gantry and turntable URDFs as loaded into Drake."""

import math

import numpy as np
import pytest
from pydrake.geometry import Box
from pydrake.systems.analysis import Simulator
from pydrake.systems.framework import DiagramBuilder
from pydrake.systems.primitives import ConstantVectorSource

from vs_drake.cartesian_robot import CartesianModelError, add_cartesian_plant
from vs_drake.scenario import CartesianOptions, load_scenario
from vs_drake.systems.frame_positions import FramePositions


def _hardware(options=None):
    builder = DiagramBuilder()
    hardware = add_cartesian_plant(builder, options or CartesianOptions())
    return builder, hardware


def test_gantry_has_the_documented_joints_limits_and_masses():
    _, hw = _hardware()
    plant = hw.plant
    assert [j.name() for j in hw.joints] == ["x_joint", "y_joint", "z_joint"]
    assert [j.type_name() for j in hw.joints] == ["prismatic"] * 3
    # Siemens 1FK6 stall torque through r = 0.02 m: 16 Nm -> 800 N, 11 Nm -> 550 N.
    np.testing.assert_array_equal(hw.force_limits_N, [16 / 0.02, 16 / 0.02, 11 / 0.02])
    assert [j.position_lower_limits()[0] for j in hw.joints] == [-1.0, -0.6, -0.3]
    assert [j.position_upper_limits()[0] for j in hw.joints] == [1.0, 0.6, 0.3]
    moving = [
        sum(
            plant.get_body(b).default_mass()
            for b in plant.GetBodiesKinematicallyAffectedBy([j.index()])
        )
        for j in hw.joints
    ]
    assert moving == pytest.approx([60.0, 30.0, 12.0])
    assert hw.z_carried_mass_kg == pytest.approx(12.0)
    assert [j.default_damping() for j in hw.joints] == [40.0, 25.0, 30.0]
    # The camera looks down (+Z of the camera frame along world −Z), 1 m above the axle at q = 0.
    context = plant.CreateDefaultContext()
    X_WC = plant.GetFrameByName("camera_optical").CalcPoseInWorld(context)
    np.testing.assert_allclose(X_WC.translation(), [0, 0, 1.0], atol=1e-12)
    np.testing.assert_allclose(X_WC.rotation().matrix()[:, 2], [0, 0, -1], atol=1e-12)
    np.testing.assert_allclose(X_WC.rotation().matrix()[:, 0], [1, 0, 0], atol=1e-12)


def test_frame_size_is_the_papers():
    """1.7 m high, 2.3 m long, 1.4 m wide (Section 6.1), from the frame's visual boxes."""
    _, hw = _hardware()
    inspector = hw.scene_graph.model_inspector()
    world = hw.plant.GetBodyFrameIdOrThrow(hw.plant.world_body().index())
    corners = []
    for geometry in inspector.GetGeometries(world):
        shape, X = inspector.GetShape(geometry), inspector.GetPoseInFrame(geometry)
        if not isinstance(shape, Box):
            continue  # the turntable's stand (a cylinder) is fixed to the world too
        half = np.array([shape.width(), shape.depth(), shape.height()]) / 2
        corners += [X.translation() - half, X.translation() + half]
    extent = np.ptp(np.array(corners), axis=0)
    np.testing.assert_allclose(extent, [2.3, 1.4, 1.7], atol=1e-9)


def test_marker_circles_at_radius_0177_and_omega():
    options = CartesianOptions()
    builder, hw = _hardware(options)
    builder.Connect(
        builder.AddSystem(ConstantVectorSource([0.0, 0.0, 117.72])).get_output_port(),
        hw.plant.get_actuation_input_port(hw.gantry),
    )
    frames = builder.AddSystem(FramePositions(plant=hw.plant, frames={"marker": "marker"}))
    builder.Connect(hw.plant.get_body_poses_output_port(), frames.get_input_port())
    diagram = builder.Build()
    simulator = Simulator(diagram)
    simulator.get_mutable_integrator().set_target_accuracy(1e-9)
    context = simulator.get_mutable_context()
    omega = 2 * math.pi / 2.5  # Section 6.2
    samples = []
    for t in np.arange(1.0, 3.6, 0.05):  # after the 0.05 s spin-up: one revolution and more
        simulator.AdvanceTo(t)
        samples.append((t, *frames.get_output_port().Eval(frames.GetMyContextFromRoot(context))))
    t, x, y = np.array(samples).T
    np.testing.assert_allclose(np.hypot(x, y), 0.177, atol=1e-9)
    angle = np.unwrap(np.arctan2(y, x))
    rate = np.polyfit(t, angle, 1)[0]
    assert rate == pytest.approx(omega, rel=1e-6)
    assert options.turntable_speed_radps == pytest.approx(omega)


@pytest.mark.parametrize(
    "change,message",
    [
        (dict(gantry_joints=["x_joint", "y_joint", "w_joint"]), "no joint named 'w_joint'"),
        (dict(turntable_joint="spin"), "no joint named 'spin'"),
        (dict(camera_frame="lens"), "no frame named 'lens'"),
        (dict(marker_frame="dot"), "no frame named 'dot'"),
        (dict(gantry_model="package://vs_drake/missing.urdf"), "cannot load"),
    ],
)
def test_missing_names_are_reported(change, message):
    options = CartesianOptions(**change)
    with pytest.raises(CartesianModelError, match=message):
        _hardware(options)


def test_a_model_not_attached_to_the_world_is_reported(tmp_path):
    loose = tmp_path / "loose.urdf"
    loose.write_text(
        '<robot name="loose"><link name="base"><inertial><mass value="1"/>'
        '<inertia ixx="1" iyy="1" izz="1" ixy="0" ixz="0" iyz="0"/></inertial></link>'
        '<link name="disk"><inertial><mass value="1"/>'
        '<inertia ixx="1" iyy="1" izz="1" ixy="0" ixz="0" iyz="0"/></inertial></link>'
        '<joint name="turntable_joint" type="continuous"><parent link="base"/>'
        '<child link="disk"/><axis xyz="0 0 1"/></joint><frame name="marker" link="disk"/>'
        "</robot>"
    )
    with pytest.raises(CartesianModelError, match="link 'base' of 'loose' is not attached"):
        _hardware(CartesianOptions(turntable_model=f"file://{loose}"))


def test_scenario_validates_the_cartesian_fields():
    from vs_drake.scenario import ScenarioError

    with pytest.raises(ScenarioError, match="target: must be 'turntable' for robot cartesian_urdf"):
        load_scenario("fig11", ["target=2*t"])
    with pytest.raises(
        ScenarioError, match=r"K: must be one number or one per axis \(this scenario has 2 axes\)"
    ):
        load_scenario("fig11", ["K=[1, 2, 3]"])
    with pytest.raises(ScenarioError, match="cartesian.encoder_resolution_m: must be >= 0"):
        load_scenario("fig11", ["cartesian.encoder_resolution_m=-1"])
    with pytest.raises(ScenarioError, match="--set: unknown field 'cartesian.colour'"):
        load_scenario("fig11", ["cartesian.colour=red"])
    with pytest.raises(ScenarioError, match="cartesian.integration_scheme: must be one of"):
        load_scenario("fig11", ["cartesian.integration_scheme=leapfrog"])
    assert (
        load_scenario("fig11", ["cartesian.encoder_resolution_m=0"]).cartesian.encoder_resolution_m
        == 0
    )
