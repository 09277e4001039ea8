"""Robust adaptive nonsingular fast terminal sliding mode control (docs/model.md §2–3).

Convention: e1 = y − yd, e2 = ω − yd' (paper §III). Surface (eq. 24)
s = e1 + k1 sig^φ1(e1) + k2 sig^φ2(e2), ρ = k2 φ2 |e2|^(φ2−1), and the corrected law
(eq. 36)

    U = (1/b)[yd'' + (Kt Ke/(J R)) ω + μ̂ ẑ κ/J + (μ̂ σ1 + ν̂ σ2) ω/J + Δ̂/J
              − sig^(2−φ2)(e2)(1 + k1 φ1 |e1|^(φ1−1))/(k2 φ2) − k3 sw(s) − k4 s]

with the estimator driven by q = ρ s (``estimation.py``).
"""

from __future__ import annotations

import numpy as np
from numba import njit

from eots.control.common import switch
from eots.control.estimation import compensation
from eots.control.layout import (
    BL_KIND,
    BL_WIDTH,
    KE,
    KT,
    LAW,
    J,
    R,
)


@njit(cache=True, inline="always")
def nftsm_surface(e1: float, e2: float, k1: float, k2: float, phi1: float, phi2: float):
    """(s, ρ, |e1|^(φ1−1), |e2|^(φ2−1)) of eq. 24 and docs/model.md §2, with one power per error."""
    p1 = abs(e1) ** (phi1 - 1.0)
    p2 = abs(e2) ** (phi2 - 1.0)
    s = e1 + k1 * e1 * p1 + k2 * e2 * p2
    return s, k2 * phi2 * p2, p1, p2


@njit(cache=True, inline="always")
def nftsm_law(p: np.ndarray, x: np.ndarray, theta: float, omega: float, yd: float,
              yd1: float, yd2: float):
    """Return (U, s, q = ρ s, F̂, |ω|/g(ω)) for the corrected eq. 36."""
    k1, k2, phi1, phi2, k3, k4 = p[LAW], p[LAW + 1], p[LAW + 2], p[LAW + 3], p[LAW + 4], \
        p[LAW + 5]
    e1 = theta - yd
    e2 = omega - yd1
    s, rho, p1, p2 = nftsm_surface(e1, e2, k1, k2, phi1, phi2)
    a, f_hat, feedforward = compensation(p, x, omega)
    # sig^(2−φ2)(e2) = e2 / |e2|^(φ2−1), 0 at e2 = 0
    sig_e2 = e2 / p2 if e2 != 0.0 else 0.0
    shaping = sig_e2 * (1.0 + k1 * phi1 * p1) / (k2 * phi2)
    bracket = (yd2 + p[KT] * p[KE] / (p[J] * p[R]) * omega + feedforward / p[J]
               - shaping - k3 * switch(s, p[BL_KIND], p[BL_WIDTH]) - k4 * s)
    u = bracket * p[J] * p[R] / p[KT]
    return u, s, rho * s, f_hat, a
