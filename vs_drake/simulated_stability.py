"""Stability judged from simulation: does the loop's free response decay?

The loops of Sections 3–4 are linear (without saturation), so the difference of two
runs that differ only in the robot's initial position is the free response of the
closed loop from that perturbation, whatever the target does. We simulate the
scenario twice (x_r0 and x_r0 + δ) and compare the size of the difference in the
last quarter of the run with its size in the first quarter:

- ``stable``: it shrank by more than a factor of 2 (the transient dies out);
- ``unstable``: it grew by more than a factor of 2, or a run diverged;
- ``marginal``: neither, e.g. a pole on the unit circle (Fig. 5d: z = 1 − K·T_h = −1).

With saturation the answer is local (small perturbations). The analysis package
gives the exact poles; this check is what a user could do with any diagram.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from vs_drake.scenario import Scenario
from vs_drake.simulate import SimulationResult, simulate

__all__ = ["StabilityVerdict", "assess_stability", "PERTURBATION_M", "GROWTH_THRESHOLD"]

PERTURBATION_M = 1e-3  # δ, the perturbation of x_r0
GROWTH_THRESHOLD = 2.0  # late/early ratio beyond which the response is called growing


@dataclass(frozen=True)
class StabilityVerdict:
    verdict: str  # stable | marginal | unstable
    growth_ratio: float  # max|free response| last quarter / first quarter (inf if diverged)
    diverged_at: float | None  # s, when a run diverged


def assess_stability(
    scenario: Scenario, nominal: SimulationResult | None = None
) -> StabilityVerdict:
    """Classifies the closed loop of ``scenario`` from its simulated free response."""
    nominal = nominal if nominal is not None else simulate(scenario)
    perturbed = simulate(scenario.replace(x_r0=[x + PERTURBATION_M for x in scenario.x_r0]))
    diverged = [r.diverged_at for r in (nominal, perturbed) if r.diverged]
    if diverged:
        return StabilityVerdict("unstable", math.inf, min(diverged))
    free = perturbed.x_r - nominal.x_r
    quarter = max(1, free.size // 4)
    early = float(np.max(np.abs(free[:quarter])))
    late = float(np.max(np.abs(free[-quarter:])))
    ratio = late / early if early > 0 else math.inf
    if ratio > GROWTH_THRESHOLD:
        verdict = "unstable"
    elif ratio < 1 / GROWTH_THRESHOLD:
        verdict = "stable"
    else:
        verdict = "marginal"
    return StabilityVerdict(verdict, ratio, None)
