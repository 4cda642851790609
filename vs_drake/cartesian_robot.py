"""The Section 6 hardware as a continuous MultibodyPlant: the gantry and the turntable.

Models are loaded from ``package://vs_drake/...`` (``vs_drake/models``, see the URDF
headers for the masses, friction and the servo-to-force transmission). Loading checks
that every joint, actuator and body the scenario names exists and says which is
missing. The plant is continuous (time_step = 0) and registered with a SceneGraph.

The turntable is driven like the paper's (an induction motor under a speed-controlled
drive): a speed servo applies τ = b_t·(ω − φ̇) to the disk, so from rest it reaches ω
with time constant J/b_t (0.05 s by default) and then turns at ω. Inside the plant
that is joint damping b_t on the disk's joint plus a constant torque b_t·ω (the
``turntable_drive`` source): the same τ, computed by MultibodyPlant itself rather
than by a system re-evaluated at every derivative evaluation.
"""

from __future__ import annotations

from dataclasses import dataclass
from importlib import resources

import numpy as np
from pydrake.multibody.parsing import Parser
from pydrake.multibody.plant import AddMultibodyPlantSceneGraph, MultibodyPlant
from pydrake.systems.framework import DiagramBuilder
from pydrake.systems.primitives import ConstantVectorSource

__all__ = ["CartesianModelError", "CartesianPlant", "add_cartesian_plant", "models_package_xml"]

GRAVITY_MPS2 = 9.81


class CartesianModelError(ValueError):
    """A model the scenario names lacks a joint, actuator or body it needs."""


@dataclass
class CartesianPlant:
    plant: MultibodyPlant
    scene_graph: object
    gantry: object  # ModelInstanceIndex
    turntable: object  # ModelInstanceIndex
    joints: list  # the gantry's prismatic joints, X, Y, Z
    force_limits_N: np.ndarray  # actuator effort limits, X, Y, Z
    z_carried_mass_kg: float  # what the Z actuator holds up against gravity
    turntable_drive: object  # the source of the servo's constant torque b_t·ω


def models_package_xml() -> str:
    return str(resources.files("vs_drake") / "models" / "package.xml")


def add_cartesian_plant(builder: DiagramBuilder, options) -> CartesianPlant:
    """Adds plant, scene graph and turntable drive to ``builder``; ``options`` is a
    :class:`vs_drake.scenario.CartesianOptions`."""
    plant, scene_graph = AddMultibodyPlantSceneGraph(builder, time_step=0.0)
    plant.set_name("plant")
    scene_graph.set_name("scene_graph")
    parser = Parser(plant)
    parser.package_map().AddPackageXml(models_package_xml())
    gantry = _load(parser, options.gantry_model)
    turntable = _load(parser, options.turntable_model)
    spin = _joint(plant, options.turntable_joint, turntable, "turntable_model")
    # The servo's −b_t·φ̇, added to whatever damping the turntable model declares itself.
    spin.set_default_damping(spin.default_damping() + options.turntable_drive_gain_Nms_per_rad)
    plant.Finalize()
    for body_index in plant.GetFloatingBaseBodies():
        body = plant.get_body(body_index)
        raise CartesianModelError(
            f"link {body.name()!r} of {plant.GetModelInstanceName(body.model_instance())!r} is"
            " not attached to the world: the models' fixed parts must be the link named 'world'"
        )

    joints = [_joint(plant, name, gantry, "gantry_model") for name in options.gantry_joints]
    limits = []
    for joint in joints:
        actuators = [
            plant.get_joint_actuator(i)
            for i in plant.GetJointActuatorIndices(gantry)
            if plant.get_joint_actuator(i).joint().index() == joint.index()
        ]
        if not actuators:
            raise CartesianModelError(
                f"gantry_model: joint {joint.name()!r} has no actuator (add a <transmission>)"
            )
        limits.append(actuators[0].effort_limit())
    for name in (options.camera_frame, options.marker_frame):
        if not plant.HasFrameNamed(name):
            raise CartesianModelError(f"the models have no frame named {name!r}")
    if plant.num_actuated_dofs(turntable) != 0:
        raise CartesianModelError(
            "turntable_model: the disk is driven by the speed servo, not an actuator"
        )

    z_joint = joints[2]
    z_carried = sum(
        plant.get_body(b).default_mass()
        for b in plant.GetBodiesKinematicallyAffectedBy([z_joint.index()])
    )
    drive = builder.AddNamedSystem("turntable_drive", _speed_servo_torque(plant, spin, options))
    builder.Connect(drive.get_output_port(), plant.get_applied_generalized_force_input_port())
    spin.set_default_angle(options.initial_marker_angle_rad)
    return CartesianPlant(
        plant=plant,
        scene_graph=scene_graph,
        gantry=gantry,
        turntable=turntable,
        joints=joints,
        force_limits_N=np.asarray(limits),
        z_carried_mass_kg=z_carried,
        turntable_drive=drive,
    )


def _load(parser: Parser, url: str):
    try:
        instances = parser.AddModelsFromUrl(url)
    except RuntimeError as error:
        message = str(error).strip().splitlines()[0]
        raise CartesianModelError(f"cannot load {url!r}: {message}") from None
    if len(instances) != 1:
        raise CartesianModelError(f"{url!r} must hold exactly one model, it holds {len(instances)}")
    return instances[0]


def _joint(plant: MultibodyPlant, name: str, instance, field: str):
    if not plant.HasJointNamed(name, instance):
        names = [plant.get_joint(j).name() for j in plant.GetJointIndices(instance)]
        raise CartesianModelError(f"{field}: no joint named {name!r} (it has {', '.join(names)})")
    return plant.GetJointByName(name, instance)


def _speed_servo_torque(plant: MultibodyPlant, joint, options) -> ConstantVectorSource:
    """The servo's constant part b_t·ω, as generalized force on the whole plant (its
    −b_t·φ̇ part is the joint's damping)."""
    torque = np.zeros(plant.num_velocities())
    torque[joint.velocity_start()] = options.turntable_drive_gain_Nms_per_rad * (
        options.turntable_speed_radps
    )
    return ConstantVectorSource(torque)
