import numpy as np
import pytest
from pydrake.math import RigidTransform
from pydrake.multibody.plant import MultibodyPlant
from pydrake.multibody.tree import FixedOffsetFrame, PrismaticJoint, RevoluteJoint, SpatialInertia

from vs_drake.systems.frame_positions import FramePositions


def _plant():
    """A slider along x carrying a turntable about z with a frame 0.2 m off its axis."""
    plant = MultibodyPlant(0.0)
    inertia = SpatialInertia.SolidSphereWithMass(1.0, 0.1)
    slider = plant.AddRigidBody("slider", inertia)
    disk = plant.AddRigidBody("disk", inertia)
    plant.AddJoint(PrismaticJoint("x", plant.world_frame(), slider.body_frame(), [1, 0, 0]))
    plant.AddJoint(RevoluteJoint("spin", slider.body_frame(), disk.body_frame(), [0, 0, 1]))
    plant.AddFrame(FixedOffsetFrame("mark", disk.body_frame(), RigidTransform([0.2, 0, 0.05])))
    plant.Finalize()
    return plant


def test_structure():
    plant = _plant()
    frames = FramePositions(plant=plant, frames={"marker": "mark", "base": "slider"}, axes=(0, 1))
    assert frames.get_input_port().get_name() == "body_poses"
    assert frames.GetOutputPort("marker_position").size() == 2
    assert frames.GetOutputPort("base_position").size() == 2
    assert frames.CreateDefaultContext().num_discrete_state_groups() == 0


def test_positions_follow_the_kinematics_written_by_hand():
    plant = _plant()
    frames = FramePositions(plant=plant, frames={"marker": "mark"}, axes=(0, 1, 2))
    plant_context = plant.CreateDefaultContext()
    plant.SetPositions(plant_context, [0.5, np.pi / 3])
    context = frames.CreateDefaultContext()
    frames.get_input_port().FixValue(
        context, plant.get_body_poses_output_port().Eval(plant_context)
    )
    expected = [0.5 + 0.2 * np.cos(np.pi / 3), 0.2 * np.sin(np.pi / 3), 0.05]
    np.testing.assert_allclose(frames.get_output_port().Eval(context), expected, atol=1e-15)


def test_bad_arguments():
    plant = _plant()
    with pytest.raises(ValueError, match="no frame named 'nope'"):
        FramePositions(plant=plant, frames={"x": "nope"})
    with pytest.raises(ValueError, match="axes must be a non-empty list"):
        FramePositions(plant=plant, frames={"x": "mark"}, axes=(3,))
    with pytest.raises(ValueError, match="frames must name at least one frame"):
        FramePositions(plant=plant, frames={})
    unfinished = MultibodyPlant(0.0)
    with pytest.raises(ValueError, match="must be finalized"):
        FramePositions(plant=unfinished, frames={"x": "world"})
