"""Encoder: joint positions as an incremental encoder reports them (quantised)."""

from __future__ import annotations

import math

from pydrake.systems.framework import BasicVector, LeafSystem

from vs_drake.validation import check_size

__all__ = ["Encoder", "encoder_reading", "quantize"]


def encoder_reading(q: float, resolution_m: float) -> float:
    """r·round(q/r): the position a resolution-r encoder reports (r = 0: q itself)."""
    return resolution_m * round(q / resolution_m) if resolution_m > 0 else q


def quantize(values, resolution_m: float) -> list[float]:
    """:func:`encoder_reading` of each q. Scalar arithmetic, for short vectors."""
    return [encoder_reading(q, resolution_m) for q in values]


class Encoder(LeafSystem):
    r"""Reads the joint positions q out of a model's state [q; v] and quantises them.

    .. math::

        p = r \cdot \mathrm{round}(q / r)

    with r the resolution (m per count); r = 0 reports q exactly. Direct feedthrough,
    stateless: sampled by whoever reads it (the kinematic loop at T_h; the velocity
    loop at T_s counts with the same resolution itself). Quantisation is what makes the
    backward-difference velocity estimate M(z) noisy and the low-pass filter of
    Section 6.2 worthwhile.

    .. pydrake_system::

        name: Encoder
        input_ports:
        - joint_state
        output_ports:
        - measured_position

    Args:
        num_joints: number of joints (the state has 2·num_joints entries).
        resolution_m: r (m per count), >= 0.
        read_joints: the indices of the joints whose encoders are read, in output order
            (default: all of them).
    """

    def __init__(self, *, num_joints: int, resolution_m: float = 0.0, read_joints=None):
        super().__init__()
        check_size(num_joints)
        read = list(range(num_joints)) if read_joints is None else list(read_joints)
        if not read or any(
            isinstance(j, bool) or not isinstance(j, int) or not 0 <= j < num_joints for j in read
        ):
            raise ValueError(
                f"read_joints must be a non-empty list of joint indices in [0, {num_joints}),"
                f" got {read_joints!r}"
            )
        self._read_joints = read
        if not (isinstance(resolution_m, int | float) and math.isfinite(resolution_m)):
            raise ValueError(f"resolution_m must be a finite number, got {resolution_m!r}")
        if resolution_m < 0:
            raise ValueError(f"resolution_m must be >= 0, got {resolution_m!r}")
        self._resolution = float(resolution_m)
        self._state_port = self.DeclareVectorInputPort("joint_state", 2 * num_joints)
        self._position_port = self.DeclareVectorOutputPort(
            "measured_position",
            BasicVector(len(read)),
            self._calc_position,
            prerequisites_of_calc={self._state_port.ticket()},
        )

    def _calc_position(self, context, output):
        state = self._state_port.Eval(context)
        output.SetFromVector(quantize([state[j] for j in self._read_joints], self._resolution))
