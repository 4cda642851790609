import math

import numpy as np
import pytest
from pydrake.systems.analysis import Simulator
from pydrake.systems.framework import DiagramBuilder
from pydrake.systems.primitives import LogVectorOutput

from vs_drake.expressions import ExpressionError
from vs_drake.systems.expression_source import ExpressionSource


def test_structure():
    source = ExpressionSource(expressions=["2*t", "cos(t)"])
    assert source.num_input_ports() == 0
    assert source.get_output_port().get_name() == "signal"
    assert source.get_output_port().size() == 2
    assert source.CreateDefaultContext().num_discrete_state_groups() == 0


def test_value_at_a_time_is_the_written_out_formula():
    source = ExpressionSource(expressions=["2*sin(pi/2*t) - 2*t", "2*cos(pi/2*t)"])
    context = source.CreateDefaultContext()
    context.SetTime(0.7)
    np.testing.assert_allclose(
        source.get_output_port().Eval(context),
        [2 * math.sin(math.pi / 2 * 0.7) - 1.4, 2 * math.cos(math.pi / 2 * 0.7)],
        rtol=1e-15,
    )


def test_logged_samples_follow_the_expression():
    builder = DiagramBuilder()
    source = builder.AddSystem(ExpressionSource(expressions=["t**2"]))
    log = LogVectorOutput(source.get_output_port(), builder, 0.25)
    simulator = Simulator(builder.Build())
    simulator.AdvanceTo(2.0)
    data = log.FindLog(simulator.get_context())
    np.testing.assert_allclose(data.sample_times(), np.arange(9) * 0.25)
    np.testing.assert_allclose(data.data()[0], (np.arange(9) * 0.25) ** 2)


def test_bad_arguments():
    with pytest.raises(ValueError, match="expressions must be a non-empty list"):
        ExpressionSource(expressions=[])
    with pytest.raises(ValueError, match="expressions must be a non-empty list"):
        ExpressionSource(expressions="2*t")
    with pytest.raises(ExpressionError, match="unknown name 'x'"):
        ExpressionSource(expressions=["x"])
