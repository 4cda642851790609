import numpy as np
import pytest
from pydrake.systems.analysis import Simulator
from pydrake.systems.framework import DiagramBuilder
from pydrake.systems.primitives import LogVectorOutput

from vs_drake.systems.expression_source import ExpressionSource
from vs_drake.systems.robot_models import (
    make_continuous_integrator_robot,
    make_integrator_robot,
    make_transfer_function_robot,
)
from vs_drake.timing import commensurate_periods

T = 0.04


def _robots(x0=0.0):
    periods = commensurate_periods(T, 4)
    return {
        "integrator": make_integrator_robot(kinematic_period_s=T, initial_position=x0),
        "continuous_integrator": make_continuous_integrator_robot(
            kinematic_period_s=T, initial_position=x0
        ),
        "transfer_function": make_transfer_function_robot(
            kinematic_period_s=periods.kinematic_s,
            low_level_period_s=periods.low_level_s,
            initial_position=x0,
        ),
    }


@pytest.mark.parametrize("kind", ["integrator", "continuous_integrator", "transfer_function"])
def test_structure(kind):
    robot = _robots()[kind]
    assert robot.get_name() == "robot"
    assert robot.GetInputPort("velocity_command").size() == 1
    assert robot.GetOutputPort("position").size() == 1
    assert robot.GetOutputPort("held_command").size() == 1
    assert {robot.GetSubsystemByName(n).get_name() for n in ("command_hold", "low_level")} == {
        "command_hold",
        "low_level",
    }
    # No feedthrough from the command: the hold breaks the kinematic loop.
    assert not robot.HasDirectFeedthrough(0, robot.GetOutputPort("position").get_index())


@pytest.mark.parametrize("kind", ["integrator", "continuous_integrator", "transfer_function"])
def test_default_context_is_at_rest_at_the_initial_position(kind):
    robot = _robots(x0=0.75)[kind]
    context = robot.CreateDefaultContext()
    robot.GetInputPort("velocity_command").FixValue(context, [3.0])
    assert robot.GetOutputPort("position").Eval(context)[0] == 0.75
    assert robot.GetOutputPort("held_command").Eval(context)[0] == 0.0  # commands before t=0


def _simulate_ramp_command(robot, period, steps):
    """u(t) = t fed to the hold: it samples u(k) = t_k and holds it over [t_k, t_{k+1})."""
    builder = DiagramBuilder()
    command = builder.AddSystem(ExpressionSource(expressions=["t"]))
    builder.AddSystem(robot)
    builder.Connect(command.get_output_port(), robot.GetInputPort("velocity_command"))
    log = LogVectorOutput(robot.GetOutputPort("position"), builder, period)
    simulator = Simulator(builder.Build())
    simulator.AdvanceTo(steps * period)
    return log.FindLog(simulator.get_context()).data()[0]


@pytest.mark.parametrize("kind", ["integrator", "continuous_integrator"])
def test_integrators_apply_the_sampled_command_from_its_instant_on(kind):
    x = _simulate_ramp_command(_robots(x0=0.5)[kind], T, 30)
    k = np.arange(31)
    # x(k) = x0 + T·Σ_{i<k} u(i) = x0 + T²·k(k−1)/2
    np.testing.assert_allclose(x, 0.5 + T**2 * k * (k - 1) / 2, rtol=0, atol=1e-12)


def test_transfer_function_robot_matches_its_arx_recursion_at_every_fast_instant():
    periods = commensurate_periods(T, 4)
    Ts = periods.low_level_s
    robot = make_transfer_function_robot(
        kinematic_period_s=periods.kinematic_s, low_level_period_s=Ts, initial_position=0.2
    )
    x = _simulate_ramp_command(robot, Ts, 400)
    # y(j) = 2.3758 y(j−1) − 1.9823 y(j−2) + 0.6065 y(j−3) + T_s (0.125 u(j−2) + 0.1057 u(j−3)),
    # the denominator (z − 1)(z² − 1.3758 z + 0.6065) expanded by hand; u(j) = t_k held.
    u = lambda j: (j // 4) * periods.kinematic_s if j >= 0 else 0.0  # noqa: E731
    y = {-3: 0.2, -2: 0.2, -1: 0.2}
    for j in range(401):
        y[j] = (
            2.3758 * y[j - 1]
            - 1.9823 * y[j - 2]
            + 0.6065 * y[j - 3]
            + Ts * (0.125 * u(j - 2) + 0.1057 * u(j - 3))
        )
    np.testing.assert_allclose(x, [y[j] for j in range(401)], rtol=0, atol=1e-12)
    assert x[-1] > 0.2 + 0.5  # it moved


def test_unit_static_gain_velocity_settles_to_the_command():
    """Eq. (35) is a unit-gain velocity response: a held 1 m/s moves the robot at 1 m/s."""
    periods = commensurate_periods(T, 10)
    robot = make_transfer_function_robot(
        kinematic_period_s=periods.kinematic_s, low_level_period_s=periods.low_level_s
    )
    builder = DiagramBuilder()
    command = builder.AddSystem(ExpressionSource(expressions=["1"]))
    builder.AddSystem(robot)
    builder.Connect(command.get_output_port(), robot.GetInputPort("velocity_command"))
    log = LogVectorOutput(robot.GetOutputPort("position"), builder, periods.low_level_s)
    simulator = Simulator(builder.Build())
    simulator.AdvanceTo(2.0)
    x = log.FindLog(simulator.get_context()).data()[0]
    velocity = np.diff(x) / periods.low_level_s
    assert velocity[-1] == pytest.approx(1.0, rel=1e-6)
    assert velocity.max() == pytest.approx(1.2, abs=0.03)  # ~20 % overshoot (Section 4)


@pytest.mark.parametrize(
    "make,kwargs,message",
    [
        (make_integrator_robot, dict(kinematic_period_s=0.0), "kinematic_period_s must be > 0"),
        (
            make_integrator_robot,
            dict(kinematic_period_s=T, initial_position=float("nan")),
            "initial_position must be finite",
        ),
        (
            make_continuous_integrator_robot,
            dict(kinematic_period_s=T, size=0),
            "size must be an integer >= 1",
        ),
        (
            make_transfer_function_robot,
            dict(kinematic_period_s=T, low_level_period_s=0.03),
            "must be an exact multiple",
        ),
        (
            make_transfer_function_robot,
            dict(kinematic_period_s=T, low_level_period_s=T / 7),
            "must be an exact multiple",
        ),
        (
            make_transfer_function_robot,
            dict(kinematic_period_s=T, low_level_period_s=T, numerator=[1, 2, 3, 4]),
            "must be proper",
        ),
        (
            make_transfer_function_robot,
            dict(kinematic_period_s=T, low_level_period_s=T, denominator=[0.0]),
            "denominator must have a non-zero coefficient",
        ),
    ],
)
def test_bad_arguments(make, kwargs, message):
    with pytest.raises(ValueError, match=message):
        make(**kwargs)
