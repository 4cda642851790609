r"""The closed loops of the four schemes as polynomials in z, read off the block diagram.

Each scheme's command is linear in the target x_t, the reference Δx_Ref and the robot
position x_r (the perfect predictor of Assumption 1, C(z) = K, no saturation):

.. math::

    u = A_t(z)\,x_t + A_{ref}(z)\,\Delta x_{Ref} - L_c(z)\,x_r, \qquad x_r = R(z)\,u

with Der(z) = (z − 1)/(T_h z), the camera V(z) = k_v z^-d and, exactly as the Drake
diagram computes them (vs_drake/systems/kinematic_controllers.py):

=====================  ====================  ==============  ============================
scheme                 A_t                   A_ref           L_c
=====================  ====================  ==============  ============================
proposed (Eq. 12–13)   Der + K               −(Der + K)      K
corke (Eq. 19–20)      k_v z^-d (Der + K)    −K              z^-d (k_v K − (1 − k_v) Der)
corke_predictive (31)  Der + k_v K z^-d      −K              k_v K z^-d
pd (Eq. 23)            K + K_d Der           −(K + K_d Der)  K + K_d Der
=====================  ====================  ==============  ============================

Corke's feedforward differentiates x_t(k−d) = k_v Δx(k−d) + x_r(k−d), rebuilt from
the delayed measurement; with k_v ≠ 1 that carries x_r into the loop through Der.
The perfect predictor's velocity is Der(z) x_t (E(z) = 1, then Der).

Then, with Δx = x_t − x_r (Eq. 26, Δx = F1 Δx_Ref + F2 x_t):

.. math::

    F_1 = \frac{-R A_{ref}}{1 + R L_c}, \qquad F_2 = \frac{1 + R L_c - R A_t}{1 + R L_c},

which are Eqs. 27, 28 and 31 with E(z) = 1 (and Eq. 24's denominator for pd). The
paper's Eq. 29 then uses Der(z)·Int(z) = 1; the block diagram gives
Der(z)·Int(z) = 1/z, so in the discrete ideal framework

.. math::

    F_{1p} = \frac{z^{-1} + K\,\mathrm{Int}}{1 + K\,\mathrm{Int}} \ne 1, \qquad
    F_{2p} = \frac{1 - z^{-1}}{1 + K\,\mathrm{Int}} \ne 0,

and likewise F_2cm = (1 − z^-1)/(1 + z^-d K Int) ≠ 0 in Eq. 31 and the numerator of
F_2c in Eq. 30 is 1 − z^-(d+1), not 1 − z^-d. We follow the block diagram, which is
what the simulator runs.

All controller terms are written over the common denominator T_h z^(d+1) and every
result is divided by the powers of z common to its numerator and denominator.
"""

from __future__ import annotations

import functools
import math
from collections.abc import Sequence
from dataclasses import dataclass, field

import numpy as np

from vs_drake.analysis.polynomials import poly_add, strip_common_z, z_power
from vs_drake.analysis.robot_model import ROBOTS, robot_polynomials
from vs_drake.low_level_model import EQ35_DENOMINATOR, EQ35_NUMERATOR

__all__ = ["SCHEMES", "LoopSpec", "loop_spec_from_scenario", "check_gain"]

SCHEMES = ("proposed", "corke", "corke_predictive", "pd")
MAX_DELAY_STEPS = 10_000
MAX_RATIO = 10_000


@dataclass(frozen=True)
class _Linear:
    """A controller transfer (constant + K·gain)/(T_h z^(d+1)), numerators only."""

    constant: np.ndarray
    gain: np.ndarray

    def at(self, K: float) -> np.ndarray:
        return poly_add(self.constant, K * self.gain)


@dataclass(frozen=True)
class LoopSpec:
    """One scheme's loop: everything but the gain K. Arguments as :func:`k_max`."""

    scheme: str
    Th: float  # s, kinematic period T_h
    d: int  # camera delay, samples of T_h
    n: int = 1  # T_h/T_s (transfer_function robot only)
    robot: str = "integrator"
    numerator: Sequence[float] = EQ35_NUMERATOR  # N(z) at T_s
    denominator: Sequence[float] = EQ35_DENOMINATOR  # D(z) at T_s
    Kd: float = 0.0  # pd only, dimensionless
    kv: float = 1.0  # camera gain
    _robot: tuple = field(init=False, repr=False, compare=False)

    def __post_init__(self):
        _validate(self)
        object.__setattr__(self, "numerator", tuple(float(v) for v in self.numerator))
        object.__setattr__(self, "denominator", tuple(float(v) for v in self.denominator))
        robot = _robot_polynomials(self.robot, self.Th, self.n, self.numerator, self.denominator)
        object.__setattr__(self, "_robot", robot)

    # -- the blocks --------------------------------------------------------------------
    @property
    def robot_polynomials(self) -> tuple[np.ndarray, np.ndarray]:
        """(num, den) of R(z) at T_h."""
        num, den = self._robot
        return num.copy(), den.copy()

    def _controller(self) -> tuple[_Linear, _Linear, _Linear]:
        """(A_t, A_ref, L_c) over the common denominator T_h z^(d+1)."""
        T, d, kv, Kd = self.Th, self.d, self.kv, self.Kd
        der = np.concatenate([[1.0, -1.0], np.zeros(d)])  # (z − 1) z^d = T z^(d+1)·Der
        delayed_der = np.array([1.0, -1.0])  # (z − 1) = T z^(d+1)·z^-d·Der
        one = z_power(d + 1, T)  # T z^(d+1)
        delayed_one = z_power(1, T)  # T z = T z^(d+1)·z^-d
        zero = np.zeros(1)
        if self.scheme == "proposed":
            a_t = _Linear(der, one)
            return a_t, _Linear(-der, -one), _Linear(zero, one)
        if self.scheme == "corke":
            return (
                _Linear(kv * delayed_der, kv * delayed_one),
                _Linear(zero, -one),
                _Linear(-(1.0 - kv) * delayed_der, kv * delayed_one),
            )
        if self.scheme == "corke_predictive":
            return (
                _Linear(der, kv * delayed_one),
                _Linear(zero, -one),
                _Linear(zero, kv * delayed_one),
            )
        pd = _Linear(Kd * der, one)
        return pd, _Linear(-Kd * der, -one), pd

    # -- the closed loop ---------------------------------------------------------------
    def characteristic(self) -> tuple[np.ndarray, np.ndarray]:
        """(P0, P1): the loop's characteristic polynomial is P0(z) + K·P1(z) (same length).

        1 + R(z)L_c(z) = 0 multiplied out; the roots z = 0 common to every K (memories
        outside the feedback loop: the Der(z) of a feedforward, a delay line that only
        carries the target) are divided out. P1/P0 is the loop gain at K = 1.
        """
        num_r, den_r = self._robot
        p0, p1 = self.characteristic_rows(num_r[None, :], den_r[None, :])
        return p0[0], p1[0]

    def characteristic_rows(self, num_r: np.ndarray, den_r: np.ndarray):
        """:meth:`characteristic` for many robots at once: R(z) = num_r/den_r row by row.

        Rows of (B, m + 1) arrays in, (B, L) arrays out; the powers of z divided out
        are those common to every row (a K_max table: one d, many n).
        """
        _, _, loop = self._controller()
        p0 = _convolve_rows(den_r, z_power(self.d + 1, self.Th))
        p0 = _add_rows(p0, _convolve_rows(num_r, loop.constant))
        p1 = _convolve_rows(num_r, loop.gain)
        p0, p1 = _add_rows(p0, 0 * p1), _add_rows(p1, 0 * p0)  # same width
        nonzero = np.flatnonzero(np.any(p0 != 0, axis=0) | np.any(p1 != 0, axis=0))
        end = nonzero[-1] + 1  # strip the columns of z^0, z^1, … that are zero in every row
        lead = np.flatnonzero(np.any(p0 != 0, axis=0))[0]
        return p0[:, lead:end], p1[:, lead:end]

    def poles(self, K: float) -> np.ndarray:
        """Roots of P0 + K·P1, by decreasing modulus (then angle)."""
        p0, p1 = self.characteristic()
        poles = np.roots(p0 + check_gain(K) * p1)
        return poles[np.lexsort((np.angle(poles), -np.abs(poles)))]

    def spectral_radius(self, K: float) -> float:
        """max |pole|: the loop is stable iff it is < 1."""
        poles = self.poles(K)
        return float(np.max(np.abs(poles))) if poles.size else 0.0

    def output_polynomials(self, K: float) -> dict[str, tuple[np.ndarray, np.ndarray]]:
        """{"F1": (num, den), "F2": (num, den)} of Eq. 26 at gain K, common z powers removed."""
        num_r, den_r = self._robot
        a_t, a_ref, loop = (part.at(K) for part in self._controller())
        closed = poly_add(
            np.convolve(den_r, z_power(self.d + 1, self.Th)), np.convolve(num_r, loop)
        )
        f1 = (-np.convolve(num_r, a_ref), closed)
        f2 = (poly_add(closed, -np.convolve(num_r, a_t)), closed)
        return {"F1": _lowest_terms(*f1), "F2": _lowest_terms(*f2)}

    def error_polynomials(self, K: float) -> dict[str, tuple[np.ndarray, np.ndarray]]:
        """Tracking error e = Δx − Δx_Ref = G_target·x_t + G_dx_ref·Δx_Ref.

        {"target": F2, "dx_ref": F1 − 1}, as (num, den).
        """
        outputs = self.output_polynomials(K)
        num_1, den_1 = outputs["F1"]
        return {
            "target": outputs["F2"],
            "dx_ref": _lowest_terms(poly_add(num_1, -den_1), den_1),
        }


@functools.lru_cache(maxsize=4096)
def _robot_polynomials(robot, Th, n, numerator, denominator):
    """R(z) at T_h, cached: a K_max table reuses one resampled robot for every d."""
    return robot_polynomials(robot, Th=Th, n=n, numerator=numerator, denominator=denominator)


def _convolve_rows(rows: np.ndarray, kernel: np.ndarray) -> np.ndarray:
    """Each row convolved with ``kernel`` (exact: only its non-zero taps are used)."""
    rows, kernel = np.atleast_2d(rows), np.asarray(kernel, dtype=float)
    out = np.zeros((rows.shape[0], rows.shape[1] + kernel.size - 1))
    for shift in np.flatnonzero(kernel):
        out[:, shift : shift + rows.shape[1]] += kernel[shift] * rows
    return out


def _add_rows(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """a + b, the narrower padded on the left (higher powers)."""
    width = max(a.shape[1], b.shape[1])
    return np.pad(a, ((0, 0), (width - a.shape[1], 0))) + np.pad(
        b, ((0, 0), (width - b.shape[1], 0))
    )


def _lowest_terms(num, den) -> tuple[np.ndarray, np.ndarray]:
    num, den = strip_common_z(*_same_length(num, den))
    num, den = _same_length(num, den)
    lead = np.flatnonzero(den)[0]
    return num[lead:], den[lead:]


def _same_length(*polynomials) -> list[np.ndarray]:
    length = max(np.size(p) for p in polynomials)
    return [poly_add(np.zeros(length), p) for p in polynomials]


def loop_spec_from_scenario(scenario) -> LoopSpec:
    """The :class:`LoopSpec` of a :class:`vs_drake.scenario.Scenario` (read by attribute).

    Only the single-axis loops of Sections 3–4 are analysed: ValueError for another
    robot model or for one gain per axis.
    """
    if scenario.robot not in ROBOTS:
        raise ValueError(
            f"robot must be one of {' | '.join(ROBOTS)} for the analysis, got {scenario.robot!r}"
        )
    for name in ("K", "Kd"):
        values = list(getattr(scenario, name))
        if len(values) != 1:
            raise ValueError(f"{name} must be one number for the analysis, got {values}")
    return LoopSpec(
        scheme=scenario.scheme,
        Th=float(scenario.Th),
        d=int(scenario.d),
        n=int(scenario.n) if scenario.robot == "transfer_function" else 1,
        robot=scenario.robot,
        numerator=tuple(scenario.low_level_numerator),
        denominator=tuple(scenario.low_level_denominator),
        Kd=float(scenario.Kd[0]),
        kv=float(scenario.kv),
    )


def check_gain(K) -> float:
    """K as a float, or ValueError naming it."""
    if not _is_number(K) or not math.isfinite(K) or K < 0:
        raise ValueError(f"K must be a finite number >= 0, got {K!r}")
    return float(K)


def _validate(spec: LoopSpec) -> None:
    if spec.scheme not in SCHEMES:
        raise ValueError(f"scheme must be one of {' | '.join(SCHEMES)}, got {spec.scheme!r}")
    if spec.robot not in ROBOTS:
        raise ValueError(f"robot must be one of {' | '.join(ROBOTS)}, got {spec.robot!r}")
    if not _is_number(spec.Th) or not math.isfinite(spec.Th) or spec.Th <= 0:
        raise ValueError(f"Th must be a finite number > 0, got {spec.Th!r}")
    for name, limit in (("d", MAX_DELAY_STEPS), ("n", MAX_RATIO)):
        value = getattr(spec, name)
        low = 0 if name == "d" else 1
        if isinstance(value, bool) or not isinstance(value, int | np.integer):
            raise ValueError(f"{name} must be an integer in [{low}, {limit}], got {value!r}")
        if not low <= value <= limit:
            raise ValueError(f"{name} must be an integer in [{low}, {limit}], got {value!r}")
    if not _is_number(spec.Kd) or not math.isfinite(spec.Kd) or spec.Kd < 0:
        raise ValueError(f"Kd must be a finite number >= 0, got {spec.Kd!r}")
    if not _is_number(spec.kv) or not math.isfinite(spec.kv) or spec.kv == 0:
        raise ValueError(f"kv must be a finite non-zero number, got {spec.kv!r}")
    for name in ("numerator", "denominator"):
        values = getattr(spec, name)
        if isinstance(values, str) or not all(_is_number(v) and math.isfinite(v) for v in values):
            raise ValueError(f"{name} must be a list of finite numbers, got {values!r}")
    if not spec.denominator or spec.denominator[0] == 0:
        raise ValueError(
            f"denominator must have a non-zero leading coefficient, got {spec.denominator!r}"
        )


def _is_number(value) -> bool:
    return not isinstance(value, bool) and isinstance(value, int | float | np.integer | np.floating)
