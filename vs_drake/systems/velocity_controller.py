"""VelocityPIController: the low-level joint velocity loop D(z), M(z) of Fig. 3, at T_s."""

from __future__ import annotations

import math

import numpy as np
from pydrake.systems.framework import LeafSystem

from vs_drake.systems.encoder import encoder_reading
from vs_drake.validation import check_axis_vector, check_period, check_size

__all__ = ["VelocityPIController"]


class VelocityPIController(LeafSystem):
    r"""PI velocity control with an encoder velocity estimate, one loop per axis.

    At every t_j = j·T_s, from the encoder position p(j) = r·round(q(j)/r) of the joint
    position q(j) (read out of the axes' joint state [q; v] as the plant outputs it, by
    an encoder of resolution r like :class:`~vs_drake.systems.encoder.Encoder`'s: the
    control card reads it at T_s) and the velocity reference v_ref(j):

    .. math::

        v_{ref}(j) &= w\big(n \lfloor j/n \rfloor\big)
            \quad\text{(} w \text{: the reference input, sampled every } n
            \text{ ticks and held)} \\
        \hat v(j) &= M(z)\,p = \frac{p(j) - p(j-1)}{T_s}
            \quad\text{(backward Euler, Section 2)} \\
        v_f(j) &= a\,v_f(j-1) + (1 - a)\,\hat v(j), \quad a = e^{-T_s/\tau}
            \quad\text{(optional low-pass, Section 6.2; } \tau = 0 \Rightarrow a = 0) \\
        e(j) &= v_{ref}(j) - v_f(j) \\
        F(j) &= \mathrm{sat}_{F_{max}}\big(K_p\,e(j) + I(j-1) + K_i T_s\,e(j)\big)
            \quad\text{i.e. } D(z) = K_p + K_i T_s \tfrac{z}{z-1} \\
        I(j) &= I(j-1) + K_i T_s\,e(j) \quad\text{unless the force is saturated and } e(j)
            \text{ pushes further into the limit (anti-windup by clamping).}

    With n = T_h/T_s the reference is the kinematic command ẋ_rCont(k), read at t_k and
    held until t_{k+1}: the ZOH_Th of Fig. 3, i.e. the control card latching the command
    the vision loop sends every T_h. It is read at t_k itself, so the update of t_k
    already uses ẋ_rCont(k) (no extra fast period of delay). n = 1 reads it every tick.

    The force F(j) is held over [t_j, t_{j+1}) (the ZOH_Ts of Fig. 3): the output is
    state, so the continuous plant sees a piecewise-constant force computed from the
    encoder sample at t_j. At rest before t = 0 (p(−1) = p(0), v_f = 0); the integral
    starts at ``initial_integral_N`` (e.g. the weight an axis carries).

    .. pydrake_system::

        name: VelocityPIController
        input_ports:
        - velocity_reference
        - joint_state
        output_ports:
        - actuator_force
        - estimated_velocity

    Args:
        period_s: T_s (s).
        proportional_gain_Ns_per_m: K_p per axis (N·s/m), > 0.
        integral_gain_N_per_m: K_i per axis (N/m), >= 0.
        force_limit_N: F_max per axis (N), > 0: the actuator's peak force.
        filter_time_constant_s: τ of the velocity low-pass (s), >= 0; 0 for none.
        encoder_resolution_m: r (m per count), >= 0; 0 reads q exactly.
        initial_integral_N: I(−1) per axis (N).
        size: number of axes.
        reference_period_ticks: n >= 1, read the reference every n ticks and hold it.
        fixed_references_mps: constant velocity references of the last axes, which then
            have no entry in ``velocity_reference`` (e.g. [0.0]: Z holds its position).
    """

    def __init__(
        self,
        *,
        period_s: float,
        proportional_gain_Ns_per_m,
        integral_gain_N_per_m,
        force_limit_N,
        filter_time_constant_s=0.0,
        encoder_resolution_m: float = 0.0,
        initial_integral_N=0.0,
        size: int = 1,
        reference_period_ticks: int = 1,
        fixed_references_mps=(),
    ):
        super().__init__()
        self._period_s = check_period("period_s", period_s)
        self._size = check_size(size)
        self._kp = check_axis_vector("proportional_gain_Ns_per_m", proportional_gain_Ns_per_m, size)
        if np.any(self._kp <= 0):
            raise ValueError(
                f"proportional_gain_Ns_per_m must be > 0, got {proportional_gain_Ns_per_m!r}"
            )
        self._ki = check_axis_vector(
            "integral_gain_N_per_m", integral_gain_N_per_m, size, minimum=0.0
        )
        self._force_limit = check_axis_vector("force_limit_N", force_limit_N, size)
        if np.any(self._force_limit <= 0):
            raise ValueError(f"force_limit_N must be > 0, got {force_limit_N!r}")
        tau = check_axis_vector("filter_time_constant_s", filter_time_constant_s, size, minimum=0.0)
        self._filter_pole = np.array([math.exp(-self._period_s / t) if t > 0 else 0.0 for t in tau])
        initial_integral = check_axis_vector("initial_integral_N", initial_integral_N, size)
        n = reference_period_ticks
        if isinstance(n, bool) or not isinstance(n, int) or n < 1:
            raise ValueError(f"reference_period_ticks must be an integer >= 1, got {n!r}")
        self._reference_period_ticks = float(n)
        fixed = list(fixed_references_mps)
        if len(fixed) >= size or not all(
            isinstance(v, int | float) and not isinstance(v, bool) and math.isfinite(v)
            for v in fixed
        ):
            raise ValueError(
                f"fixed_references_mps must be fewer than {size} finite numbers,"
                f" got {fixed_references_mps!r}"
            )
        self._fixed_references = [float(v) for v in fixed]

        self._reference_port = self.DeclareVectorInputPort(
            "velocity_reference", size - len(self._fixed_references)
        )
        if not (isinstance(encoder_resolution_m, int | float) and encoder_resolution_m >= 0):
            raise ValueError(f"encoder_resolution_m must be >= 0, got {encoder_resolution_m!r}")
        self._resolution = float(encoder_resolution_m)
        # The axes' joint state [q; v] as the plant gives it; only q is read (the encoder).
        self._joint_state_port = self.DeclareVectorInputPort("joint_state", 2 * size)
        # Memory [p(j−1), v_f(j−1), I(j−1), v_ref(j−1), j] is one state vector, read and
        # written whole (this runs at 1 kHz and every state access is a Python call); the
        # force is a state group of its own so that Drake, not Python, copies it to the
        # plant's input. The tick count j (exact in a double) says when to read the
        # reference; j = 0 is the first sample, at rest before it.
        self._memory = self.DeclareDiscreteState(
            np.concatenate([np.zeros(2 * size), initial_integral, np.zeros(size), [0.0]])
        )
        self._force = self.DeclareDiscreteState(size)
        self.DeclarePeriodicDiscreteUpdateEvent(self._period_s, 0.0, self._update)
        self._force_port = self.DeclareStateOutputPort("actuator_force", self._force)
        self._velocity_port = self.DeclareVectorOutputPort(
            "estimated_velocity",
            size,
            lambda context, output: output.SetFromVector(
                context.get_discrete_state(self._memory).get_value()[size : 2 * size]
            ),
            prerequisites_of_calc={self.xd_ticket()},
        )
        self._axis_constants = list(
            zip(
                self._kp.tolist(),
                (self._ki * self._period_s).tolist(),
                self._force_limit.tolist(),
                self._filter_pole.tolist(),
                strict=True,
            )
        )

    @property
    def period_s(self) -> float:
        return self._period_s

    @property
    def force_limit_N(self) -> np.ndarray:
        return self._force_limit.copy()

    def _update(self, context, discrete_state):
        # This runs at 1 kHz and every pybind call costs about as much as the arithmetic of
        # one axis, so: Drake hands ``discrete_state`` over holding the current values; the
        # memory is read and rewritten in place through one view, and the axes are scalar
        # Python (cheaper than numpy on three numbers).
        m = self._size
        memory = discrete_state.get_mutable_value(self._memory)
        state = memory.tolist()
        joint_state = self._joint_state_port.Eval(context).tolist()
        tick = state[-1]
        if tick % self._reference_period_ticks == 0.0:
            references = self._reference_port.Eval(context).tolist() + self._fixed_references
        else:
            references = state[3 * m : 4 * m]
        r = self._resolution
        inverse_period = 1.0 / self._period_s if tick else 0.0
        positions, velocities, integrals, forces = [], [], [], []
        for i, (kp, ki_ts, limit, pole) in enumerate(self._axis_constants):
            position = encoder_reading(joint_state[i], r)
            velocity = pole * state[m + i] + (1.0 - pole) * (position - state[i]) * inverse_period
            error = references[i] - velocity
            integral = state[2 * m + i]
            candidate = integral + ki_ts * error
            unsaturated = kp * error + candidate
            # Anti-windup by clamping: stop integrating while the error pushes into the limit.
            if unsaturated > limit:
                forces.append(limit)
                integrals.append(integral if error > 0 else candidate)
            elif unsaturated < -limit:
                forces.append(-limit)
                integrals.append(integral if error < 0 else candidate)
            else:
                forces.append(unsaturated)
                integrals.append(candidate)
            positions.append(position)
            velocities.append(velocity)
        memory[:] = positions + velocities + integrals + references + [tick + 1.0]
        discrete_state.get_mutable_value(self._force)[:] = forces
