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
from eots.control.estimation import compensation, estimation_rates


@njit(cache=True, inline="always")
def nftsm_surface(e1: float, e2: float, k1: float, k2: float, phi1: float, phi2: float):
    """(s, ρ, |e1|^(φ1−1), |e2|^(φ2−1)) of eq. 24 and docs/model.md §2, with one power per error."""
    p1 = abs(e1) ** (phi1 - 1.0)
    p2 = abs(e2) ** (phi2 - 1.0)
    s = e1 + k1 * e1 * p1 + k2 * e2 * p2
    return s, k2 * phi2 * p2, p1, p2


@njit(cache=True, inline="always")
def nftsm_law(p, x: np.ndarray, theta: float, omega: float, yd: float, yd1: float,
              yd2: float, dx: np.ndarray, relax: np.ndarray):
    """(U, s, F̂) of the corrected eq. 36; the estimator rates (q = ρ s) into dx, relax."""
    k1, k2, phi1, phi2, k3, k4 = p.k1, p.k2, p.phi1, p.phi2, p.k3, p.k4
    e1 = theta - yd
    e2 = omega - yd1
    s, rho, p1, p2 = nftsm_surface(e1, e2, k1, k2, phi1, phi2)
    a, f_hat, feedforward = compensation(p, x, omega)
    # sig^(2−φ2)(e2) = e2 / |e2|^(φ2−1), 0 at e2 = 0
    sig_e2 = e2 / p2 if e2 != 0.0 else 0.0
    shaping = sig_e2 * (1.0 + k1 * phi1 * p1) / (k2 * phi2)
    bracket = (yd2 + p.torque_constant * p.back_emf_constant / (p.inertia * p.resistance)
               * omega + feedforward / p.inertia
               - shaping - k3 * switch(s, p.bl_kind, p.bl_width) - k4 * s)
    u = bracket * p.inertia * p.resistance / p.torque_constant
    estimation_rates(p, x, omega, a, rho * s, dx, relax)
    return u, s, f_hat

