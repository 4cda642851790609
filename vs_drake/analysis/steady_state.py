r"""Steady-state errors: the final-value theorem (Props. 2–4) and sinusoidal targets.

The tracking error e = Δx − Δx_Ref = x_rRef − x_r is G_target(z)·x_t + G_dx_ref(z)·Δx_Ref
(:meth:`LoopSpec.error_polynomials`: G_target = F2, G_dx_ref = F1 − 1, Eq. 26). For an
input t^m/m! sampled at T_h (a position step m = 0, velocity ramp m = 1,
acceleration ramp m = 2, the paper's "position / velocity / acceleration error",
Section 3.1) the final-value theorem gives, for a stable loop,

.. math::

    e(\infty) = \lim_{z \to 1} (z - 1)\,G(z)\,\mathcal{Z}[t^m/m!]
              = T_h^m \left.\frac{G(z)}{(z - 1)^m}\right|_{z=1}

so the error is null iff G has a zero of multiplicity > m at z = 1, constant if
exactly m, unbounded if fewer. The paper's propositions read, in these terms:

- Prop. 2 (proposed): e depends on x_rRef only (G_dx_ref = −G_target), with a double
  zero at z = 1: null iff ẍ_rRef = 0 (Eq. 18). With R = Int the acceleration error is
  T_h/K per m/s², which vanishes with T_h (Prop. 1's continuous limit).
- Prop. 3 (Corke): G_target has a double zero, G_dx_ref a single one: null iff
  ẍ_t = 0 and Δẋ_Ref = 0 (Eq. 22).
- Prop. 4 (PD without feedforward): single zeros: null iff ẋ_rRef = 0 (Eq. 25).

For x_t = A sin(ωt) the steady-state error is a sinusoid of amplitude
A·|G_target(e^{jωT_h})|, the frequency response at the sampling instants.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from vs_drake.analysis.loops import LoopSpec, check_gain
from vs_drake.analysis.polynomials import root_multiplicity_at_one

__all__ = [
    "ERROR_ORDERS",
    "SteadyStateErrors",
    "steady_state_errors",
    "steady_state_errors_of",
    "sinusoid_error_amplitude",
    "sinusoid_error_amplitude_of",
]

ERROR_ORDERS = ("position", "velocity", "acceleration")  # input t^m/m!, m = 0, 1, 2


@dataclass(frozen=True)
class SteadyStateErrors:
    """e(∞) for unit inputs t^m/m! on x_t (``target``) and on Δx_Ref (``dx_ref``).

    Each is a dict ``{"position": …, "velocity": …, "acceleration": …}`` in m per
    unit input (m, m/s, m/s²): exactly 0.0 when the error is null, ``math.inf`` when
    it grows without bound. ``nan`` everywhere when the loop is unstable (the
    final-value theorem needs Assumption 3). ``zero_multiplicity`` is the number of
    zeros at z = 1 of each error transfer function.
    """

    stable: bool
    target: dict
    dx_ref: dict
    zero_multiplicity: dict

    def null(self, source: str, order: str) -> bool:
        """Is the steady-state error to input ``order`` on ``source`` null?"""
        return self.stable and getattr(self, source)[order] == 0.0


def steady_state_errors(scheme: str, *, K: float, **loop) -> SteadyStateErrors:
    """The final-value theorem applied to e for each input (see the module docstring).

    ``loop``: the keyword arguments of :func:`~vs_drake.analysis.stability.k_max`.
    """
    return steady_state_errors_of(LoopSpec(scheme, **loop), K)


def steady_state_errors_of(spec: LoopSpec, K: float) -> SteadyStateErrors:
    """:func:`steady_state_errors` of a :class:`LoopSpec` at gain K."""
    K = check_gain(K)
    Th = spec.Th
    stable = spec.spectral_radius(K) < 1.0
    results, multiplicities = {}, {}
    for source, (num, den) in spec.error_polynomials(K).items():
        zeros, reduced = root_multiplicity_at_one(num)
        multiplicities[source] = zeros
        den_at_one = float(np.sum(den))
        values = {}
        for m, order in enumerate(ERROR_ORDERS):
            if not stable:
                values[order] = math.nan
            elif zeros > m:
                values[order] = 0.0
            elif zeros == m:
                values[order] = Th**m * reduced / den_at_one
            else:
                values[order] = math.inf
        results[source] = values
    return SteadyStateErrors(
        stable=stable,
        target=results["target"],
        dx_ref=results["dx_ref"],
        zero_multiplicity=multiplicities,
    )


def sinusoid_error_amplitude(
    scheme: str,
    *,
    K: float,
    omega_rad_s: float,
    target_amplitude_m: float = 1.0,
    dx_ref_amplitude_m: float = 0.0,
    **loop,
) -> float:
    """Steady-state amplitude of e for x_t = A_t sin(ωt), Δx_Ref = A_r sin(ωt) (same phase).

    |G_target(e^{jωT_h})·A_t + G_dx_ref(e^{jωT_h})·A_r|, valid for a stable loop (nan
    otherwise); cos instead of sin gives the same amplitude. ``loop``: the keyword
    arguments of :func:`~vs_drake.analysis.stability.k_max`.
    """
    return sinusoid_error_amplitude_of(
        LoopSpec(scheme, **loop),
        K,
        omega_rad_s=omega_rad_s,
        target_amplitude_m=target_amplitude_m,
        dx_ref_amplitude_m=dx_ref_amplitude_m,
    )


def sinusoid_error_amplitude_of(
    spec: LoopSpec,
    K: float,
    *,
    omega_rad_s: float,
    target_amplitude_m: float = 1.0,
    dx_ref_amplitude_m: float = 0.0,
) -> float:
    """:func:`sinusoid_error_amplitude` of a :class:`LoopSpec` at gain K."""
    if not (isinstance(omega_rad_s, int | float) and math.isfinite(omega_rad_s)):
        raise ValueError(f"omega_rad_s must be a finite number, got {omega_rad_s!r}")
    K = check_gain(K)
    if not spec.spectral_radius(K) < 1.0:
        return math.nan
    z = np.exp(1j * omega_rad_s * spec.Th)
    error = spec.error_polynomials(K)
    phasor = sum(
        amplitude * np.polyval(num, z) / np.polyval(den, z)
        for amplitude, (num, den) in (
            (target_amplitude_m, error["target"]),
            (dx_ref_amplitude_m, error["dx_ref"]),
        )
    )
    return float(abs(phasor))
