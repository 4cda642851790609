"""The Drake diagram's own one-period map x(k+1) = A·x(k) at T_h, by finite differences.

``Linearize`` needs AutoDiff versions of every system, which the Python LeafSystems
here do not have; and the loop is linear (no saturation) in everything but the
"started" flags, so one simulated period from perturbed states gives A exactly up to
rounding. The state x is the diagram's full state at t_k *before* the updates of t_k
(what :func:`vs_drake.simulate.simulate` logs): the camera's delay line, the Der(z)
memories, the command hold, the robot's low level (its fast steps inside the period
included) and the continuous integrator if any.

Used to check the analysis (:mod:`vs_drake.analysis`): the eigenvalues of A are its
closed-loop poles plus zeros (memories outside the loop, the hold's previous command,
the delay line of the target).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from pydrake.systems.analysis import Simulator

from vs_drake.builder import build_diagram
from vs_drake.scenario import Scenario

__all__ = ["PeriodMap", "one_period_map"]


@dataclass(frozen=True)
class PeriodMap:
    """A (m × m) over the perturbed state entries, named in ``labels``."""

    A: np.ndarray
    labels: tuple[str, ...]
    held: tuple[str, ...]  # entries held at 1: started flags and camera "valid" slots

    def eigenvalues(self) -> np.ndarray:
        return np.linalg.eigvals(self.A)


def one_period_map(scenario: Scenario, *, perturbation: float = 1.0) -> PeriodMap:
    """A of the scenario's closed loop, from 2·m simulated periods (central differences).

    The loop is run at rest with x_t = 0, Δx_Ref = 0, x_r0 = 0 and no saturation, for
    one period so that every "started" flag is set; that state x0 (all zeros except
    the flags and the camera's "valid" slots, which stay 1) is the expansion point.
    Each other entry i is perturbed by ±``perturbation`` and the diagram advanced from
    t_1 to t_2: column i of A is the difference of the two end states over 2·δ.
    """
    at_rest = scenario.replace(target="0", dx_ref="0", x_r0=0.0, saturation=None)
    period = at_rest.periods().kinematic_s
    diagram = build_diagram(at_rest)
    simulator = Simulator(diagram)
    context = simulator.get_mutable_context()
    simulator.Initialize()
    simulator.AdvanceTo(period)  # the updates of t_0 set the flags
    start = context.get_time()
    x0 = _state(context)
    labels = _labels(diagram, context)
    held = np.flatnonzero(x0 == 1.0)
    free = np.flatnonzero(x0 != 1.0)
    if np.any(x0[free] != 0.0):
        raise RuntimeError("the loop did not stay at rest; cannot expand around it")

    def advance(x):
        context.SetTime(start)
        _set_state(context, x)
        simulator.Initialize()
        simulator.AdvanceTo(start + period)
        return _state(context)

    columns = []
    for i in free:
        step = np.zeros_like(x0)
        step[i] = perturbation
        columns.append((advance(x0 + step) - advance(x0 - step)) / (2 * perturbation))
    A = np.array(columns).T[free] if columns else np.zeros((0, 0))
    return PeriodMap(
        A=A,
        labels=tuple(labels[i] for i in free),
        held=tuple(labels[i] for i in held),
    )


def _state(context) -> np.ndarray:
    parts = [
        context.get_discrete_state(i).get_value()
        for i in range(context.num_discrete_state_groups())
    ]
    parts.append(context.get_continuous_state_vector().CopyToVector())
    return np.concatenate(parts) if parts else np.zeros(0)


def _set_state(context, x: np.ndarray) -> None:
    offset = 0
    for i in range(context.num_discrete_state_groups()):
        size = context.get_discrete_state(i).size()
        context.get_mutable_discrete_state(i).SetFromVector(x[offset : offset + size])
        offset += size
    continuous = context.get_continuous_state_vector().size()
    if continuous:
        context.get_mutable_continuous_state_vector().SetFromVector(x[offset:])


def _labels(diagram, context) -> list[str]:
    """ "<system path>[group][index]" of every entry of :func:`_state`, in order."""
    names = []
    for system in _leaf_systems(diagram):
        sub = system.GetMyContextFromRoot(context)
        for group in range(sub.num_discrete_state_groups()):
            size = sub.get_discrete_state(group).size()
            names += [f"{system.GetSystemPathname()}[{group}][{i}]" for i in range(size)]
    for system in _leaf_systems(diagram):
        sub = system.GetMyContextFromRoot(context)
        size = sub.get_continuous_state_vector().size()
        names += [f"{system.GetSystemPathname()}[x][{i}]" for i in range(size)]
    return names


def _leaf_systems(diagram):
    for system in diagram.GetSystems():
        if hasattr(system, "GetSystems"):
            yield from _leaf_systems(system)
        else:
            yield system
