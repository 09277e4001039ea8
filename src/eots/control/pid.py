"""Industrial PID with friction feed-forward (docs/baselines.md §2).

U = (R/Kt)[J (yd'' − Kp e1 − Ki χ − Kd e2) + (Kt Ke/R) ω + F̂c tanh(ω/ε) + σ̂2 ω],
χ = ∫e1 with conditional-integration anti-windup (``common.integrator_rate``).
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit

from eots.control.layout import CHI, KE, KT, LAW, J, R


@njit(cache=True, inline="always")
def pid_law(p: np.ndarray, x: np.ndarray, theta: float, omega: float, yd: float,
            yd1: float, yd2: float):
    """Return (U, s = e1, q = 0, F̂ = feed-forward friction, 0)."""
    kp, ki, kd, fc_ff, s2_ff, eps = p[LAW], p[LAW + 1], p[LAW + 2], p[LAW + 3], p[LAW + 4], \
        p[LAW + 5]
    e1 = theta - yd
    e2 = omega - yd1
    f_ff = fc_ff * math.tanh(omega / eps) + s2_ff * omega
    torque = p[J] * (yd2 - kp * e1 - ki * x[CHI] - kd * e2) + p[KT] * p[KE] / p[R] * omega + f_ff
    return torque * p[R] / p[KT], e1, 0.0, f_ff, 0.0
