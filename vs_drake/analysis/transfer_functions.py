"""The loops' transfer functions as python-control discrete ``TransferFunction`` s (dt = T_h).

So that a user can go on with ``control.bode_plot``, ``control.margin``,
``control.root_locus``, ``control.forced_response``:

- :func:`robot_tf`: R(z) at T_h (Int(z), or Eq. 35 resampled from T_s, Fig. 3);
- :func:`output_tfs`: F1 and F2 of Eq. 26 (Eqs. 27, 28, 31 as the block diagram
  computes them, see :mod:`vs_drake.analysis.loops`);
- :func:`error_tfs`: the tracking error e = Δx − Δx_Ref from x_t and from Δx_Ref;
- :func:`gain_loop_tf`: L(z) = P1/P0, the loop gain at K = 1, so that the closed loop
  is 1 + K·L(z) = 0: its root locus is the poles against K and its gain margin is
  :func:`~vs_drake.analysis.stability.k_max` (when the loop is stable for small K).

This is the only module of the package that imports python-control (~1 s to import).
"""

from __future__ import annotations

import control
import numpy as np

from vs_drake.analysis.loops import LoopSpec
from vs_drake.analysis.robot_model import robot_polynomials
from vs_drake.low_level_model import EQ35_DENOMINATOR, EQ35_NUMERATOR

__all__ = ["robot_tf", "output_tfs", "error_tfs", "gain_loop_tf"]


def robot_tf(
    robot: str = "integrator",
    *,
    Th: float,
    n: int = 1,
    numerator=EQ35_NUMERATOR,
    denominator=EQ35_DENOMINATOR,
) -> control.TransferFunction:
    """R(z) = x_r(z)/ẋ_rCont(z) at T_h."""
    num, den = robot_polynomials(robot, Th=Th, n=n, numerator=numerator, denominator=denominator)
    return _tf(num, den, Th)


def output_tfs(scheme: str, *, K: float, Th: float, d: int, **loop) -> dict:
    """{"F1": F1(z), "F2": F2(z)}: Δx = F1·Δx_Ref + F2·x_t (Eq. 26)."""
    spec = LoopSpec(scheme, Th, d, **loop)
    return {name: _tf(*pair, Th) for name, pair in spec.output_polynomials(K).items()}


def error_tfs(scheme: str, *, K: float, Th: float, d: int, **loop) -> dict:
    """{"target": F2, "dx_ref": F1 − 1}: e = Δx − Δx_Ref from x_t and from Δx_Ref."""
    spec = LoopSpec(scheme, Th, d, **loop)
    return {name: _tf(*pair, Th) for name, pair in spec.error_polynomials(K).items()}


def gain_loop_tf(scheme: str, *, Th: float, d: int, **loop) -> control.TransferFunction:
    """L(z) with characteristic equation 1 + K·L(z) = 0 (e.g. R(z) for the proposed scheme).

    Its gain margin is K_max when the loop is stable for small K. python-control's
    ``stability_margins`` (0.10) reports the phase crossovers inside 0 < ω < π/T_h,
    plus a spurious one at ω = 0 (the integrator), but not one at z = −1: there the
    margin is −1/L(−1), which is the proposed scheme's limit with R = Int(z).
    """
    p0, p1 = LoopSpec(scheme, Th, d, **loop).characteristic()
    return _tf(p1, p0, Th)


def _tf(num, den, Th) -> control.TransferFunction:
    num = np.trim_zeros(np.asarray(num, dtype=float), "f")
    return control.tf(num if num.size else [0.0], np.trim_zeros(den, "f"), Th)
