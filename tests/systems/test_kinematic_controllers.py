"""Each kinematic law, one step against the paper's equation written out by hand."""

import numpy as np
import pytest
from pydrake.systems.analysis import Simulator
from pydrake.systems.framework import DiagramBuilder
from pydrake.systems.primitives import ConstantVectorSource, LogVectorOutput

from vs_drake.systems.expression_source import ExpressionSource
from vs_drake.systems.kinematic_controllers import (
    CONTROLLERS,
    CorkeController,
    CorkePredictiveController,
    PDController,
    ProposedController,
)

T = 0.04
INPUTS = {
    "proposed": ["predicted_target_position", "dx_ref", "robot_position"],
    "corke": ["delayed_measurement", "delayed_target_position", "dx_ref"],
    "corke_predictive": ["delayed_measurement", "predicted_target_velocity", "dx_ref"],
    "pd": ["predicted_target_position", "dx_ref", "robot_position"],
}
VALUES = {  # one set of inputs at step k
    "predicted_target_position": 1.2,
    "predicted_target_velocity": 0.7,
    "delayed_measurement": 0.3,
    "delayed_target_position": 1.05,
    "dx_ref": 0.1,
    "robot_position": 0.8,
}


def _context(controller, scheme, values=VALUES):
    context = controller.CreateDefaultContext()
    for name in INPUTS[scheme]:
        controller.GetInputPort(name).FixValue(context, [values[name]])
    return context


@pytest.mark.parametrize("scheme", list(CONTROLLERS))
def test_structure(scheme):
    controller = CONTROLLERS[scheme](period_s=T, gain=2.0, size=1)
    names = [controller.get_input_port(i).get_name() for i in range(controller.num_input_ports())]
    assert names == INPUTS[scheme]
    assert controller.num_output_ports() == 1
    assert controller.GetOutputPort("velocity_command").size() == 1
    groups = controller.CreateDefaultContext().num_discrete_state_groups()
    assert groups == (0 if scheme == "corke_predictive" else 2)  # Der(z) memory + started
    for index in range(controller.num_input_ports()):  # the command is step-k feedthrough
        assert controller.HasDirectFeedthrough(index, 0)


def test_proposed_law_eq_12_13():
    K = 3.0
    controller = ProposedController(period_s=T, gain=K)
    context = _context(controller, "proposed")
    r = 1.2 - 0.1  # x̂_rRef(k) = x̂_t(k) − Δx_Ref(k)
    # k = 0, at rest: Der(z) x̂_rRef = 0
    assert controller.get_output_port().Eval(context)[0] == pytest.approx(K * (r - 0.8), rel=1e-15)
    context.SetDiscreteState(0, [0.9])  # x̂_rRef(k−1)
    context.SetDiscreteState(1, [1.0])
    expected = (r - 0.9) / T + K * (r - 0.8)
    assert controller.get_output_port().Eval(context)[0] == pytest.approx(expected, rel=1e-14)
    update = controller.EvalUniquePeriodicDiscreteUpdate(context)
    assert update.get_vector(0).get_value()[0] == pytest.approx(r, rel=1e-15)


def test_corke_law_eq_19_20():
    K = 4.0
    controller = CorkeController(period_s=T, gain=K)
    context = _context(controller, "corke")
    context.SetDiscreteState(0, [1.0])  # x_t(k−1−d)
    context.SetDiscreteState(1, [1.0])
    expected = (1.05 - 1.0) / T + K * (0.3 - 0.1)
    assert controller.get_output_port().Eval(context)[0] == pytest.approx(expected, rel=1e-14)
    update = controller.EvalUniquePeriodicDiscreteUpdate(context)
    assert update.get_vector(0).get_value()[0] == 1.05


def test_corke_predictive_law_eq_31():
    controller = CorkePredictiveController(period_s=T, gain=5.0)
    context = _context(controller, "corke_predictive")
    assert controller.get_output_port().Eval(context)[0] == pytest.approx(0.7 + 5.0 * (0.3 - 0.1))


def test_pd_law_eq_23():
    K, Kd = 2.0, 0.5
    controller = PDController(period_s=T, gain=K, derivative_gain=Kd)
    context = _context(controller, "pd")
    e = 1.2 - 0.1 - 0.8
    assert controller.get_output_port().Eval(context)[0] == pytest.approx(K * e, rel=1e-14)
    context.SetDiscreteState(0, [0.25])  # e(k−1)
    context.SetDiscreteState(1, [1.0])
    expected = K * e + Kd * (e - 0.25) / T
    assert controller.get_output_port().Eval(context)[0] == pytest.approx(expected, rel=1e-14)


@pytest.mark.parametrize("scheme", list(CONTROLLERS))
def test_saturation_clips_the_command(scheme):
    options = dict(period_s=T, gain=1000.0, saturation_mps=1.5)
    controller = CONTROLLERS[scheme](**options)
    context = _context(controller, scheme)
    assert abs(controller.get_output_port().Eval(context)[0]) == 1.5
    unclipped = CONTROLLERS[scheme](period_s=T, gain=1000.0)
    assert abs(unclipped.get_output_port().Eval(_context(unclipped, scheme))[0]) > 1.5


def test_per_axis_gains():
    controller = ProposedController(period_s=T, gain=[1.0, 10.0], size=2)
    context = controller.CreateDefaultContext()
    controller.GetInputPort("predicted_target_position").FixValue(context, [1.0, 1.0])
    controller.GetInputPort("dx_ref").FixValue(context, [0.0, 0.0])
    controller.GetInputPort("robot_position").FixValue(context, [0.0, 0.0])
    np.testing.assert_allclose(controller.get_output_port().Eval(context), [1.0, 10.0])


def test_derivative_memory_updates_once_per_period():
    """In a simulation Der(z) sees x̂_rRef(k) − x̂_rRef(k−1) at every t_k, starting at 0."""
    builder = DiagramBuilder()
    target = builder.AddSystem(ExpressionSource(expressions=["3*t"]))
    zero = builder.AddSystem(ConstantVectorSource([0.0]))
    controller = builder.AddSystem(ProposedController(period_s=T, gain=0.0))
    builder.Connect(target.get_output_port(), controller.GetInputPort("predicted_target_position"))
    builder.Connect(zero.get_output_port(), controller.GetInputPort("dx_ref"))
    builder.Connect(zero.get_output_port(), controller.GetInputPort("robot_position"))
    log = LogVectorOutput(controller.get_output_port(), builder, T)
    simulator = Simulator(builder.Build())
    simulator.AdvanceTo(5 * T)
    np.testing.assert_allclose(
        log.FindLog(simulator.get_context()).data()[0], [0.0, 3.0, 3.0, 3.0, 3.0, 3.0], rtol=1e-12
    )


@pytest.mark.parametrize(
    "kwargs,message",
    [
        (dict(period_s=0.0, gain=1.0), "period_s must be > 0"),
        (dict(period_s=T, gain=-1.0), "gain must be >= 0"),
        (dict(period_s=T, gain=float("nan")), "gain must be finite"),
        (dict(period_s=T, gain=[1.0, 2.0, 3.0], size=2), "gain must be a number or 2 numbers"),
        (dict(period_s=T, gain="fast"), "gain must be a number"),
        (dict(period_s=T, gain=1.0, saturation_mps=0.0), "saturation_mps must be > 0"),
        (dict(period_s=T, gain=1.0, size=0), "size must be an integer >= 1"),
    ],
)
@pytest.mark.parametrize("scheme", list(CONTROLLERS))
def test_bad_arguments(scheme, kwargs, message):
    with pytest.raises(ValueError, match=message):
        CONTROLLERS[scheme](**kwargs)


def test_bad_derivative_gain():
    with pytest.raises(ValueError, match="derivative_gain must be >= 0"):
        PDController(period_s=T, gain=1.0, derivative_gain=-0.1)
