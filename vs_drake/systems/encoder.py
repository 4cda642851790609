"""Encoder: joint positions as an incremental encoder reports them (quantised)."""

from __future__ import annotations

import math

from pydrake.systems.framework import BasicVector, LeafSystem

from vs_drake.validation import check_size

__all__ = ["Encoder"]


class Encoder(LeafSystem):
    r"""Reads the joint positions q out of a model's state [q; v] and quantises them.

    .. math::

        p = r \cdot \mathrm{round}(q / r)

    with r the resolution (m per count); r = 0 reports q exactly. Direct feedthrough,
    stateless: sampled by whoever reads it (the velocity loop at T_s, the kinematic
    loop at T_h). Quantisation is what makes the backward-difference velocity
    estimate M(z) noisy and the low-pass filter of Section 6.2 worthwhile.

    .. pydrake_system::

        name: Encoder
        input_ports:
        - joint_state
        output_ports:
        - measured_position

    Args:
        num_joints: number of joints (the state has 2·num_joints entries).
        resolution_m: r (m per count), >= 0.
    """

    def __init__(self, *, num_joints: int, resolution_m: float = 0.0):
        super().__init__()
        check_size(num_joints)
        if not (isinstance(resolution_m, int | float) and math.isfinite(resolution_m)):
            raise ValueError(f"resolution_m must be a finite number, got {resolution_m!r}")
        if resolution_m < 0:
            raise ValueError(f"resolution_m must be >= 0, got {resolution_m!r}")
        self._resolution = float(resolution_m)
        self._num_joints = num_joints
        self._state_port = self.DeclareVectorInputPort("joint_state", 2 * num_joints)
        self._position_port = self.DeclareVectorOutputPort(
            "measured_position", BasicVector(num_joints), self._calc_position
        )

    def _calc_position(self, context, output):
        q = self._state_port.Eval(context)[: self._num_joints]
        if self._resolution > 0:
            r = self._resolution  # scalar arithmetic: cheaper than numpy on 3 values
            q = [r * round(x / r) for x in q.tolist()]
        output.SetFromVector(q)
