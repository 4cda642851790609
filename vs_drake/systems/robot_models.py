"""Robot models R(z) of Section 3: a zero-order hold at T_h followed by the low level.

Each model is a small Diagram named like Fig. 3's R(z) block: ``command_hold``
(ZOH_Th, :class:`~vs_drake.systems.command_hold.CommandHold`) samples the kinematic
command ẋ_rCont(k) at t_k and holds it over [t_k, t_{k+1}); ``low_level`` turns the
held command into the robot position. Three low levels are provided:

- ``integrator``: the discrete kinematic framework, R(z) = Int(z) = T_h/(z − 1);
- ``continuous_integrator``: the continuous kinematic plant 1/s (Drake Integrator);
- ``transfer_function``: the dynamic framework at T_s = T_h/n,
  R_Ts(z) = T_s/(z − 1)·N(z)/D(z), by default Eq. (35).

Ports: input ``velocity_command`` (the step-k command, unsampled), outputs
``position`` (x_r, exact at every sample instant) and ``held_command`` (the command
being applied).

Timing: the hold samples at t_k before the discrete updates of t_k, so a discrete
low level updating at t_j reads the command of [t_j, t_{j+1}) and its state becomes
σ(j+1) = A σ(j) + B u(j); its output C σ + x_r0, read at t_j before the updates, is
x_r(j). Between sample instants a discrete low level already shows the value the
next sample will read.
"""

from __future__ import annotations

from collections.abc import Sequence
from fractions import Fraction

import numpy as np
from pydrake.systems.framework import Diagram, DiagramBuilder
from pydrake.systems.primitives import AffineSystem, Integrator

from vs_drake.low_level_model import EQ35_DENOMINATOR, EQ35_NUMERATOR, position_realization
from vs_drake.systems.command_hold import CommandHold
from vs_drake.validation import check_axis_vector, check_period, check_size

__all__ = [
    "RobotModel",
    "make_integrator_robot",
    "make_continuous_integrator_robot",
    "make_transfer_function_robot",
    "position_realization",
    "EQ35_NUMERATOR",
    "EQ35_DENOMINATOR",
]


class RobotModel(Diagram):
    """A command hold at ``kinematic_period_s`` followed by a low-level plant."""

    def __init__(self, *, kinematic_period_s: float, low_level, low_level_period_s, size: int):
        super().__init__()
        builder = DiagramBuilder()
        hold = builder.AddNamedSystem(
            "command_hold", CommandHold(period_s=kinematic_period_s, size=size)
        )
        plant = builder.AddNamedSystem("low_level", low_level)
        builder.Connect(hold.get_output_port(), plant.get_input_port())
        builder.ExportInput(hold.get_input_port(), "velocity_command")
        builder.ExportOutput(plant.get_output_port(), "position")
        builder.ExportOutput(hold.get_output_port(), "held_command")
        builder.BuildInto(self)
        self.set_name("robot")
        self.kinematic_period_s = kinematic_period_s
        self.low_level_period_s = low_level_period_s  # None for a continuous plant
        self.size = size


def _sampled_system(a, b, c, *, period_s: float, initial_position: np.ndarray):
    """AffineSystem σ ← Aσ + Bu, y = Cσ + x_r0, one copy per axis; σ = 0 is at rest."""
    size = initial_position.size
    eye = np.eye(size)
    a_all, b_all, c_all = np.kron(eye, a), np.kron(eye, b), np.kron(eye, c)
    return AffineSystem(
        A=a_all,
        B=b_all,
        f0=np.zeros(a_all.shape[0]),
        C=c_all,
        D=np.zeros((size, size)),
        y0=initial_position,
        time_period=period_s,
    )


def make_integrator_robot(*, kinematic_period_s: float, initial_position=0.0, size: int = 1):
    """The discrete kinematic framework: R(z) = Int(z) = T_h/(z − 1) (Section 3.1)."""
    period = check_period("kinematic_period_s", kinematic_period_s)
    size = check_size(size)
    x0 = check_axis_vector("initial_position", initial_position, size)
    a, b, c = position_realization(period, [1.0], [1.0])
    plant = _sampled_system(a, b, c, period_s=period, initial_position=x0)
    return RobotModel(
        kinematic_period_s=period, low_level=plant, low_level_period_s=period, size=size
    )


def make_continuous_integrator_robot(
    *, kinematic_period_s: float, initial_position=0.0, size: int = 1
):
    """The continuous kinematic plant ẋ_r = ẋ_rCont, integrated through the hold."""
    period = check_period("kinematic_period_s", kinematic_period_s)
    size = check_size(size)
    x0 = check_axis_vector("initial_position", initial_position, size)
    plant = Integrator(size)
    plant.set_default_integral_value(x0)
    return RobotModel(
        kinematic_period_s=period, low_level=plant, low_level_period_s=None, size=size
    )


def make_transfer_function_robot(
    *,
    kinematic_period_s: float,
    low_level_period_s: float,
    numerator: Sequence[float] = EQ35_NUMERATOR,
    denominator: Sequence[float] = EQ35_DENOMINATOR,
    initial_position=0.0,
    size: int = 1,
):
    """The dynamic framework: R_Ts(z) = T_s/(z − 1)·N(z)/D(z) at T_s, default Eq. (35).

    ``kinematic_period_s`` must be an exact integer multiple of ``low_level_period_s``
    in real arithmetic, not just after rounding, so that every k·T_h is a fast
    instant (see :func:`vs_drake.timing.commensurate_periods`).
    """
    slow = check_period("kinematic_period_s", kinematic_period_s)
    fast = check_period("low_level_period_s", low_level_period_s)
    ratio = round(slow / fast)
    if ratio < 1 or Fraction(slow) != ratio * Fraction(fast):
        raise ValueError(
            f"kinematic_period_s {slow!r} must be an exact multiple of low_level_period_s"
            f" {fast!r}; build the pair with vs_drake.timing.commensurate_periods"
        )
    size = check_size(size)
    x0 = check_axis_vector("initial_position", initial_position, size)
    a, b, c = position_realization(fast, numerator, denominator)
    plant = _sampled_system(a, b, c, period_s=fast, initial_position=x0)
    return RobotModel(kinematic_period_s=slow, low_level=plant, low_level_period_s=fast, size=size)
