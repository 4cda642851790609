"""VelocityPIController: D(z) with M(z), low-pass and anti-windup, against hand-written oracles."""

import math

import numpy as np
import pytest
from pydrake.systems.analysis import Simulator
from pydrake.systems.framework import DiagramBuilder
from pydrake.systems.primitives import ConstantVectorSource, LinearSystem, LogVectorOutput

from vs_drake.systems.velocity_controller import VelocityPIController

TS = 0.001


def make(**overrides):
    options = dict(
        period_s=TS,
        proportional_gain_Ns_per_m=1000.0,
        integral_gain_N_per_m=10000.0,
        force_limit_N=800.0,
        filter_time_constant_s=0.003,
    )
    options.update(overrides)
    return VelocityPIController(**options)


def test_structure():
    pi = make(size=3)
    assert pi.GetInputPort("velocity_reference").size() == 3
    assert pi.GetInputPort("joint_state").size() == 6  # [q; v], the plant's
    assert pi.GetOutputPort("actuator_force").size() == 3
    assert pi.GetOutputPort("estimated_velocity").size() == 3
    context = pi.CreateDefaultContext()
    assert context.num_discrete_state_groups() == 2  # memory (with the velocity estimate), force
    # The force is state: held over [t_j, t_{j+1}), no feedthrough from the encoder.
    for i in range(pi.num_input_ports()):
        assert not pi.HasDirectFeedthrough(i, pi.GetOutputPort("actuator_force").get_index())


def test_one_update_is_the_difference_equation():
    kp, ki, tau = 1000.0, 10000.0, 0.003
    pi = make(proportional_gain_Ns_per_m=kp, integral_gain_N_per_m=ki, filter_time_constant_s=tau)
    context = pi.CreateDefaultContext()
    pi.GetInputPort("velocity_reference").FixValue(context, [0.5])
    pi.GetInputPort("joint_state").FixValue(context, [0.1003, 0.0])
    # Memory: p(j−1) = 0.1, v_f(j−1) = 0.2, I(j−1) = 30 N, v_ref(j−1) = 0, tick j = 1.
    context.SetDiscreteState(0, [0.1, 0.2, 30.0, 0.0, 1.0])
    update = pi.EvalUniquePeriodicDiscreteUpdate(context)
    a = math.exp(-TS / tau)
    v_hat = (0.1003 - 0.1) / TS  # M(z) = (z − 1)/(T_s z)
    v_f = a * 0.2 + (1 - a) * v_hat
    e = 0.5 - v_f
    integral = 30.0 + ki * TS * e
    force = kp * e + integral
    np.testing.assert_allclose(
        update.get_vector(0).get_value(), [0.1003, v_f, integral, 0.5, 2.0], rtol=1e-14
    )
    assert update.get_vector(1).get_value()[0] == pytest.approx(force, rel=1e-14)
    assert update.get_vector(0).get_value()[1] == pytest.approx(v_f, rel=1e-14)


def test_first_sample_is_at_rest():
    pi = make(initial_integral_N=5.0)
    context = pi.CreateDefaultContext()
    pi.GetInputPort("velocity_reference").FixValue(context, [0.0])
    pi.GetInputPort("joint_state").FixValue(context, [3.0, 0.0])  # wherever the axis is
    update = pi.EvalUniquePeriodicDiscreteUpdate(context)
    assert update.get_vector(0).get_value()[1] == 0.0  # no velocity from p(−1) = p(0)
    assert update.get_vector(1).get_value()[0] == 5.0  # the preloaded integral only


def test_anti_windup_stops_the_integral_at_the_limit():
    pi = make(force_limit_N=100.0, filter_time_constant_s=0.0)
    context = pi.CreateDefaultContext()
    pi.GetInputPort("velocity_reference").FixValue(context, [10.0])  # far beyond reach
    pi.GetInputPort("joint_state").FixValue(context, [0.0, 0.0])
    context.SetDiscreteState(0, [0.0, 0.0, 50.0, 0.0, 1.0])
    update = pi.EvalUniquePeriodicDiscreteUpdate(context)
    assert update.get_vector(1).get_value()[0] == 100.0  # clamped
    assert update.get_vector(0).get_value()[2] == 50.0  # integral held, not 50 + Ki·Ts·e
    # Still saturated, but an error that pulls back out of the limit integrates again.
    context.SetDiscreteState(0, [0.0, 0.0, 500.0, 0.0, 1.0])
    pi.GetInputPort("velocity_reference").FixValue(context, [-0.01])
    update = pi.EvalUniquePeriodicDiscreteUpdate(context)
    assert update.get_vector(1).get_value()[0] == 100.0
    assert update.get_vector(0).get_value()[2] == pytest.approx(500.0 - 10000.0 * TS * 0.01)


def test_the_reference_is_read_every_n_ticks_and_held():
    """v_ref(j) = r(n·floor(j/n)): with n = 3 a new reference at ticks 1, 2 is not seen
    until tick 3 (the ZOH_Th of Fig. 3 when n = T_h/T_s); the integral shows which."""
    ki = 10000.0
    pi = make(reference_period_ticks=3, filter_time_constant_s=0.0, integral_gain_N_per_m=ki)
    context = pi.CreateDefaultContext()
    pi.GetInputPort("joint_state").FixValue(context, [0.0, 0.0])  # v_f stays 0: e = v_ref
    integrals = []
    for j, reference in enumerate([0.1, 0.2, 0.3, 0.4, 0.5]):
        pi.GetInputPort("velocity_reference").FixValue(context, [reference])
        update = pi.EvalUniquePeriodicDiscreteUpdate(context)
        memory = update.get_vector(0).get_value()
        assert memory[-1] == j + 1  # the tick count
        context.SetDiscreteState(0, memory)
        integrals.append(memory[2])
    held = [0.1, 0.1, 0.1, 0.4, 0.4]  # read at j = 0 and j = 3
    np.testing.assert_allclose(integrals, np.cumsum(held) * ki * TS, rtol=1e-14)


def test_fixed_references_take_the_last_axes():
    pi = make(size=3, fixed_references_mps=[0.25], filter_time_constant_s=0.0)
    assert pi.GetInputPort("velocity_reference").size() == 2
    context = pi.CreateDefaultContext()
    pi.GetInputPort("velocity_reference").FixValue(context, [0.5, -0.5])
    pi.GetInputPort("joint_state").FixValue(context, np.zeros(6))  # at rest: e = v_ref
    memory = pi.EvalUniquePeriodicDiscreteUpdate(context).get_vector(0).get_value()
    np.testing.assert_array_equal(memory[9:12], [0.5, -0.5, 0.25])  # the references held
    np.testing.assert_allclose(memory[6:9], np.array([0.5, -0.5, 0.25]) * 10000.0 * TS)


def _mass_damper_oracle(m, b, kp, ki, limit, tau, steps, v_ref):
    """Exact ZOH discretisation of m dv/dt = F − b v under the same PI (written out here)."""
    decay = math.exp(-b / m * TS)
    pole = math.exp(-TS / tau) if tau > 0 else 0.0
    v = p = p_previous = v_f = integral = 0.0
    velocities = []
    for j in range(steps):
        raw = (p - p_previous) / TS if j else 0.0
        p_previous = p
        v_f = pole * v_f + (1 - pole) * raw
        e = v_ref - v_f
        candidate = integral + ki * TS * e
        unsaturated = kp * e + candidate
        force = min(max(unsaturated, -limit), limit)
        if not (force != unsaturated and (e > 0) == (unsaturated > 0)):
            integral = candidate
        p += force / b * TS + (v - force / b) * m / b * (1 - decay)
        v = decay * v + (1 - decay) * force / b
        velocities.append(v)
    return np.array(velocities)


def test_closed_loop_on_a_mass_damper_matches_the_sampled_data_oracle_and_settles():
    m, b, kp, ki, limit, tau = 60.0, 40.0, 1230.0, 13700.0, 800.0, 0.003
    builder = DiagramBuilder()
    # Continuous plant, state [p, v]: ṗ = v, m v̇ = F − b v.
    plant = builder.AddSystem(
        LinearSystem(A=[[0, 1], [0, -b / m]], B=[[0], [1 / m]], C=np.eye(2), D=np.zeros((2, 1)))
    )
    pi = builder.AddSystem(
        make(
            proportional_gain_Ns_per_m=kp,
            integral_gain_N_per_m=ki,
            force_limit_N=limit,
            filter_time_constant_s=tau,
        )
    )
    reference = builder.AddSystem(ConstantVectorSource([0.7]))
    builder.Connect(plant.get_output_port(), pi.GetInputPort("joint_state"))
    builder.Connect(reference.get_output_port(), pi.GetInputPort("velocity_reference"))
    builder.Connect(pi.GetOutputPort("actuator_force"), plant.get_input_port())
    log = LogVectorOutput(plant.get_output_port(), builder, TS)
    simulator = Simulator(builder.Build())
    simulator.get_mutable_integrator().set_target_accuracy(1e-10)
    simulator.AdvanceTo(0.6)
    velocity = log.FindLog(simulator.get_context()).data()[1][1:]  # v at t_1 … t_600
    expected = _mass_damper_oracle(m, b, kp, ki, limit, tau, 600, 0.7)
    np.testing.assert_allclose(velocity, expected, atol=1e-6)
    outside = np.abs(velocity - 0.7) > 0.007
    settling = (np.flatnonzero(outside)[-1] + 2) * TS
    assert settling == pytest.approx(0.33, abs=0.01)  # the gains tuned for Fig. 10's X axis
    assert velocity.max() > 0.7 * 1.1  # it overshoots (ζ = 0.7)


@pytest.mark.parametrize(
    "overrides,message",
    [
        (dict(period_s=0.0), "period_s must be > 0"),
        (dict(proportional_gain_Ns_per_m=0.0), "proportional_gain_Ns_per_m must be > 0"),
        (dict(integral_gain_N_per_m=-1.0), "integral_gain_N_per_m must be >= 0"),
        (dict(force_limit_N=0.0), "force_limit_N must be > 0"),
        (dict(force_limit_N=float("inf")), "force_limit_N must be finite"),
        (dict(filter_time_constant_s=-0.1), "filter_time_constant_s must be >= 0"),
        (
            dict(size=2, proportional_gain_Ns_per_m=[1.0, 2.0, 3.0]),
            "proportional_gain_Ns_per_m must be a number or 2 numbers",
        ),
        (dict(size=0), "size must be an integer >= 1"),
        (dict(encoder_resolution_m=-1e-6), "encoder_resolution_m must be >= 0"),
        (dict(reference_period_ticks=0), "reference_period_ticks must be an integer >= 1"),
        (dict(reference_period_ticks=2.5), "reference_period_ticks must be an integer >= 1"),
        (dict(fixed_references_mps=[0.0]), "fixed_references_mps must be fewer than 1 finite"),
        (
            dict(size=2, fixed_references_mps=[float("nan")]),
            "fixed_references_mps must be fewer than 2 finite",
        ),
    ],
)
def test_bad_arguments(overrides, message):
    with pytest.raises(ValueError, match=message):
        make(**overrides)


def test_the_encoder_is_read_with_its_resolution():
    """p(j) = r·round(q(j)/r): a move of a third of a count is not seen, one count is."""
    r = 1e-5
    pi = make(encoder_resolution_m=r, filter_time_constant_s=0.0)
    context = pi.CreateDefaultContext()
    pi.GetInputPort("velocity_reference").FixValue(context, [0.0])
    context.SetDiscreteState(0, [0.0, 0.0, 0.0, 0.0, 1.0])
    pi.GetInputPort("joint_state").FixValue(context, [r / 3, 0.0])
    assert pi.EvalUniquePeriodicDiscreteUpdate(context).get_vector(0).get_value()[1] == 0.0
    pi.GetInputPort("joint_state").FixValue(context, [r, 0.0])
    velocity = pi.EvalUniquePeriodicDiscreteUpdate(context).get_vector(0).get_value()[1]
    assert velocity == pytest.approx(r / TS)
