"""Independent difference-equation implementations of the paper's loops (test oracle).

Written from the paper's equations and PAPER-NOTES' conventions only: no vs_drake
system is used. Single axis, at rest before t = 0, the command u(k) computed at t_k
from Δx(k−d), x_r(k) and the predictor, held over [t_k, t_{k+1}).

The predictor is the perfect one unless ``predictor`` is given: an object whose
``step(z)`` takes z(k) = x_t(k−d) = Δx(k−d) + x_r(k−d) once per step k and returns
(x̂_t(k), ẋ̂_t(k)) — the oracles of tests/test_predictor_loops.py.
"""

from __future__ import annotations

import numpy as np

EQ35_NUM = (0.125, 0.1057)
EQ35_DEN = (1.0, -1.3758, 0.6065)


def reference_loop(
    scheme: str,
    *,
    K: float,
    Th: float,
    d: int,
    target,
    dx_ref=lambda t: 0.0 * t,
    t_final: float,
    robot: str = "integrator",
    n: int = 1,
    x_r0: float = 0.0,
    Kd: float = 0.0,
    kv: float = 1.0,
    saturation: float | None = None,
    numerator=EQ35_NUM,
    denominator=EQ35_DEN,
    predictor=None,
):
    """Returns (t, x_t, x_r, u) at t_k = k·T_h, k = 0 … t_final/T_h."""
    steps = int(np.floor(t_final / Th * (1 + 1e-12)))
    t = np.arange(steps + 1) * Th
    x_t = np.broadcast_to(np.asarray(target(t), dtype=float), t.shape).copy()
    ref = np.broadcast_to(np.asarray(dx_ref(t), dtype=float), t.shape).copy()
    x_r = np.zeros(steps + 1)
    u = np.zeros(steps + 1)

    def at(signal, k):  # at rest before t = 0
        return signal[max(k, 0)]

    fast = (
        _FastRobot(Th / n, numerator, denominator, x_r0) if robot == "transfer_function" else None
    )
    position = x_r0
    x_t_hat = np.zeros(steps + 1)  # x̂_t(k), the predictor's (or x_t for the perfect one)
    for k in range(steps + 1):
        x_r[k] = position
        dx = x_t - x_r  # valid up to index k
        dx_delayed = kv * at(dx, k - d)
        x_t_delayed = dx_delayed + at(x_r, k - d)
        x_t_delayed_previous = kv * at(dx, k - 1 - d) + at(x_r, k - 1 - d)
        if predictor is None:
            x_t_hat[k], velocity_hat = x_t[k], (x_t[k] - at(x_t, k - 1)) / Th
        else:
            x_t_hat[k], velocity_hat = predictor.step(x_t_delayed)
        r, r_previous = x_t_hat[k] - ref[k], at(x_t_hat, k - 1) - at(ref, k - 1)
        if scheme == "proposed":  # Eqs. 12-13
            command = (r - r_previous) / Th + K * (r - x_r[k])
        elif scheme == "corke":  # Eqs. 19-20, E(z) = 1 on x_t(k-d)
            command = (x_t_delayed - x_t_delayed_previous) / Th + K * (dx_delayed - ref[k])
        elif scheme == "corke_predictive":  # Eq. 31
            command = velocity_hat + K * (dx_delayed - ref[k])
        elif scheme == "pd":  # Eq. 23
            e, e_previous = r - x_r[k], r_previous - at(x_r, k - 1)
            command = K * e + Kd * (e - e_previous) / Th
        else:
            raise ValueError(scheme)
        if saturation is not None:
            command = min(max(command, -saturation), saturation)
        u[k] = command
        if fast is None:  # Int(z) = T_h/(z-1), or 1/s integrated over a held command
            position = position + Th * command
        else:
            position = fast.advance(command, n)
    return t, x_t, x_r, u


class _FastRobot:
    """y(z)/u(z) = T_s·N(z) / ((z − 1)·D(z)) as an ARX recursion at T_s."""

    def __init__(self, Ts, numerator, denominator, y0):
        den = np.polymul([1.0, -1.0], np.asarray(denominator, float))
        num = Ts * np.asarray(numerator, float)
        num = np.concatenate([np.zeros(den.size - num.size), num])
        self._a = den / den[0]
        self._b = num / den[0]
        order = den.size - 1
        self._y = [y0] * order  # y(j), y(j-1), ... newest first
        self._u = [0.0] * order  # u(j-1), u(j-2), ...

    def advance(self, command: float, steps: int) -> float:
        """Applies ``command`` over ``steps`` fast periods; returns y at the end."""
        for _ in range(steps):
            self._u = [command] + self._u[:-1]  # u(j) joins the history
            # y(j+1) = -sum a_i y(j+1-i) + sum b_i u(j+1-i), i = 1..order (b_0 = 0)
            y = -np.dot(self._a[1:], self._y) + np.dot(self._b[1:], self._u)
            self._y = [y] + self._y[:-1]
        return self._y[0]
