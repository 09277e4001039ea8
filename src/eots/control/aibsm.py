"""AIBSM baseline derived after [3] (docs/baselines.md §1): adaptive integral backstepping SMC.

χ = ∫e1, α1 = yd' − c1 e1 − λχ, e2 = ω − α1 (the sliding variable),
α1' = yd'' − c1 (ω − yd') − λ e1, and

    U = (1/b)[α1' + (Kt Ke/(J R)) ω + (μ̂ ẑ κ + (μ̂ σ1 + ν̂ σ2) ω + Δ̂)/J
              − e1 − c2 e2 − k sw(e2)]

with the same estimator as NFTSM driven by q = e2.
"""

from __future__ import annotations

import numpy as np
from numba import njit

from eots.control.common import integrator_rate, switch
from eots.control.estimation import compensation, estimation_rates
from eots.control.states import S


@njit(cache=True, inline="always")
def aibsm_law(p, x: np.ndarray, theta: float, omega: float, yd: float, yd1: float,
              yd2: float, dx: np.ndarray, relax: np.ndarray):
    """(U, s = e2, F̂); the estimator rates (q = e2) and χ' (with anti-windup) into dx."""
    c1, c2, lam, k = p.c1, p.c2, p.lam, p.k
    e1 = theta - yd
    alpha1 = yd1 - c1 * e1 - lam * x[S.integral]
    alpha1_dot = yd2 - c1 * (omega - yd1) - lam * e1
    e2 = omega - alpha1
    a, f_hat, feedforward = compensation(p, x, omega)
    bracket = (alpha1_dot + p.torque_constant * p.back_emf_constant
               / (p.inertia * p.resistance) * omega + feedforward / p.inertia
               - e1 - c2 * e2 - k * switch(e2, p.bl_kind, p.bl_width))
    u = bracket * p.inertia * p.resistance / p.torque_constant
    estimation_rates(p, x, omega, a, e2, dx, relax)
    dx[S.integral] = integrator_rate(e1, u, p.umax)
    return u, e2, f_hat

