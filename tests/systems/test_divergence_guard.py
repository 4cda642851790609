import numpy as np
import pytest
from pydrake.systems.analysis import Simulator, SimulatorStatus
from pydrake.systems.framework import DiagramBuilder

from vs_drake.systems.divergence_guard import DivergenceGuard
from vs_drake.systems.expression_source import ExpressionSource


def test_structure():
    guard = DivergenceGuard(period_s=0.04, limit_m=1.0, size=2)
    assert guard.get_input_port().get_name() == "position"
    assert guard.get_input_port().size() == 2
    assert guard.num_output_ports() == 0
    assert guard.CreateDefaultContext().num_discrete_state_groups() == 0


def _run(expression, limit=1.0):
    builder = DiagramBuilder()
    source = builder.AddSystem(ExpressionSource(expressions=[expression]))
    guard = builder.AddSystem(DivergenceGuard(period_s=0.04, limit_m=limit))
    builder.Connect(source.get_output_port(), guard.get_input_port())
    simulator = Simulator(builder.Build())
    status = simulator.AdvanceTo(2.0)
    return status, simulator.get_context().get_time()


def test_stops_at_the_first_kinematic_instant_beyond_the_limit():
    status, time = _run("t")  # crosses 1.0 between t = 1.0 (not beyond) and t = 1.04
    assert status.reason() == SimulatorStatus.ReturnReason.kReachedTerminationCondition
    assert time == pytest.approx(1.04, abs=1e-12)


def test_non_finite_is_divergence():
    status, time = _run("log(1 - t)", limit=1e300)  # −inf at t = 1, nan after
    assert status.reason() == SimulatorStatus.ReturnReason.kReachedTerminationCondition
    assert time == pytest.approx(1.0, abs=1e-12)


def test_bounded_run_reaches_the_end():
    status, time = _run("0.5*sin(t)")
    assert status.reason() == SimulatorStatus.ReturnReason.kReachedBoundaryTime
    assert time == 2.0
    assert np.isfinite(time)


def test_per_axis_limits():
    builder = DiagramBuilder()
    source = builder.AddSystem(ExpressionSource(expressions=["t", "0.5*t"]))
    guard = builder.AddSystem(DivergenceGuard(period_s=0.04, limit_m=[10.0, 0.5], size=2))
    builder.Connect(source.get_output_port(), guard.get_input_port())
    simulator = Simulator(builder.Build())
    simulator.AdvanceTo(5.0)
    assert simulator.get_context().get_time() == pytest.approx(1.04)  # Y passes 0.5 first


def test_bad_arguments():
    with pytest.raises(ValueError, match="limit_m must be > 0"):
        DivergenceGuard(period_s=0.04, limit_m=0.0)
    with pytest.raises(ValueError, match="limit_m must be a number or 2 numbers"):
        DivergenceGuard(period_s=0.04, limit_m=[1.0, 2.0, 3.0], size=2)
    with pytest.raises(ValueError, match="period_s must be > 0"):
        DivergenceGuard(period_s=-1.0, limit_m=1.0)
