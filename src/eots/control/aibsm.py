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

from eots.control.common import switch
from eots.control.estimation import compensation
from eots.control.layout import (
    BL_KIND,
    BL_WIDTH,
    CHI,
    KE,
    KT,
    LAW,
    J,
    R,
)


@njit(cache=True, inline="always")
def aibsm_law(p: np.ndarray, x: np.ndarray, theta: float, omega: float, yd: float,
              yd1: float, yd2: float):
    """Return (U, s = e2, q = e2, F̂, |ω|/g(ω))."""
    c1, c2, lam, k = p[LAW], p[LAW + 1], p[LAW + 2], p[LAW + 3]
    e1 = theta - yd
    alpha1 = yd1 - c1 * e1 - lam * x[CHI]
    alpha1_dot = yd2 - c1 * (omega - yd1) - lam * e1
    e2 = omega - alpha1
    a, f_hat, feedforward = compensation(p, x, omega)
    bracket = (alpha1_dot + p[KT] * p[KE] / (p[J] * p[R]) * omega + feedforward / p[J]
               - e1 - c2 * e2 - k * switch(e2, p[BL_KIND], p[BL_WIDTH]))
    return bracket * p[J] * p[R] / p[KT], e2, e2, f_hat, a
