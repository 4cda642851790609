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

:func:`simulated_gain_limit` finds the stability limit in K the same way, by
bisection on whether the simulated free response grows (the check of
:func:`vs_drake.analysis.k_max` against the diagram).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from vs_drake.scenario import Scenario
from vs_drake.simulate import SimulationResult, simulate

__all__ = [
    "StabilityVerdict",
    "assess_stability",
    "PERTURBATION_M",
    "GROWTH_THRESHOLD",
    "SimulatedGainLimit",
    "free_response_grows",
    "simulated_gain_limit",
]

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


@dataclass(frozen=True)
class SimulatedGainLimit:
    """The gain limit bracketed by simulation: the loop's free response decays at ``low``
    and grows at ``high``."""

    low: float  # 1/s
    high: float  # 1/s
    runs: int  # simulations used

    @property
    def estimate(self) -> float:
        return 0.5 * (self.low + self.high)


def free_response_grows(scenario: Scenario, K: float, *, samples: int = 4000) -> bool:
    """Does the Drake loop's free response grow at gain K?

    Simulates ``samples`` periods from x_r0 = 1 m with x_t = 0, Δx_Ref = 0 and no
    saturation, so the run *is* the free response. It grows if the run diverges or if
    its largest |x_r| over the last quarter exceeds that over the quarter before: by
    then the faster modes have died out and the ratio is the dominant mode's
    |λ|^(samples/4).
    """
    if samples < 8:
        raise ValueError(f"samples must be >= 8, got {samples}")
    period = scenario.periods().kinematic_s
    run = scenario.replace(
        K=[float(K)],
        target="0",
        dx_ref="0",
        x_r0=1.0,
        saturation=None,
        t_final=(samples - 1) * period,
    )
    result = simulate(run)
    if result.diverged:
        return True
    quarter = result.x_r.size // 4
    late = float(np.max(np.abs(result.x_r[-quarter:])))
    before = float(np.max(np.abs(result.x_r[-2 * quarter : -quarter])))
    return late > before


def simulated_gain_limit(
    scenario: Scenario,
    *,
    k_guess: float,
    rel_tol: float = 1e-3,
    bracket_factor: float = 2.0,
    samples: int = 4000,
    max_runs: int = 80,
) -> SimulatedGainLimit:
    """Bisects K on :func:`free_response_grows` of the Drake diagram.

    Starts at ``k_guess`` and multiplies or divides by ``bracket_factor`` until the
    free response decays at one gain and grows at the next, then halves that bracket
    until (high − low) <= ``rel_tol``·low. Both ends are always simulated verdicts.
    """
    if not (k_guess > 0 and math.isfinite(k_guess)):
        raise ValueError(f"k_guess must be a finite number > 0, got {k_guess!r}")
    if not bracket_factor > 1:
        raise ValueError(f"bracket_factor must be > 1, got {bracket_factor!r}")
    if not rel_tol > 0:
        raise ValueError(f"rel_tol must be > 0, got {rel_tol!r}")
    runs = 0

    def grows(K):
        nonlocal runs
        if runs >= max_runs:
            raise RuntimeError(f"no gain limit found within {max_runs} simulations")
        runs += 1
        return free_response_grows(scenario, K, samples=samples)

    if grows(k_guess):
        high, low = k_guess, k_guess / bracket_factor
        while grows(low):
            high, low = low, low / bracket_factor
    else:
        low, high = k_guess, k_guess * bracket_factor
        while not grows(high):
            low, high = high, high * bracket_factor
    while high - low > rel_tol * low:
        middle = 0.5 * (low + high)
        if grows(middle):
            high = middle
        else:
            low = middle
    return SimulatedGainLimit(low=low, high=high, runs=runs)
