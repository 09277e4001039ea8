"""Industrial PID with friction feed-forward (docs/baselines.md §2).

U = (R/Kt)[J (yd'' − Kp e1 − Ki χ − Kd e2) + (Kt Ke/R) ω + F̂c tanh(ω/ε) + σ̂2 ω],
χ = ∫e1 with conditional-integration anti-windup (``common.integrator_rate``).
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit

from eots.control.common import integrator_rate
from eots.control.states import S


@njit(cache=True, inline="always")
def pid_law(p, x: np.ndarray, theta: float, omega: float, yd: float, yd1: float,
            yd2: float, dx: np.ndarray, relax: np.ndarray):
    """(U, s = e1, F̂ = feed-forward friction); χ' (with anti-windup) into dx."""
    kp, ki, kd, fc_ff, s2_ff, eps = p.kp, p.ki, p.kd, p.coulomb_ff, p.viscous_ff, p.ff_width
    e1 = theta - yd
    e2 = omega - yd1
    f_ff = fc_ff * math.tanh(omega / eps) + s2_ff * omega
    torque = (p.inertia * (yd2 - kp * e1 - ki * x[S.integral] - kd * e2)
              + p.torque_constant * p.back_emf_constant / p.resistance * omega + f_ff)
    u = torque * p.resistance / p.torque_constant
    dx[S.integral] = integrator_rate(e1, u, p.umax)
    return u, e1, f_ff

