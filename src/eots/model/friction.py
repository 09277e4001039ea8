"""Modified LuGre friction (paper eq. 2–5, 7; docs/model.md §1) as scalar numba kernels.

Arguments are plain floats in SI radians so that the plant and the controllers' nominal
models share one implementation. ``stribeck_g`` has units of rad.

Breakaway: from rest, a constant torque T < Fs = σ0 g(0) leaves the axis in presliding
(bristle deflection z → T/σ0 < g(0), no drift); above Fs it slides. This holds even when
Fs < Fc (Table 1 as published): a torque between them then creeps at the speed where the
steady curve of eq. 7 reaches T, inside the Stribeck band.
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit, vectorize

# exp(−x) is exactly 0.0 in double precision for x above ~745.13
_EXP_UNDERFLOW = 746.0


@njit(cache=True, inline="always")
def stribeck_g(omega: float, sigma0: float, fc: float, fs: float, omega_s: float) -> float:
    """g(ω) = (Fc + (Fs − Fc) exp(−(ω/ωs)²)) / σ0 (eq. 4).

    Beyond |ω| ≈ 27 ωs the exponential underflows to 0: it is then skipped (same result,
    one exp() less per call, and the engine makes two calls per stage). Without bristles
    (σ0 = Fc = Fs = 0, the ``frictionless`` axis) g = ∞: z' = ω and F_f has no z term.
    """
    if sigma0 == 0.0:
        return math.inf
    r = omega / omega_s
    x = r * r
    dip = (fs - fc) * math.exp(-x) if x < _EXP_UNDERFLOW else 0.0
    return (fc + dip) / sigma0


@njit(cache=True, inline="always")
def relaxation_rate(omega: float, sigma0: float, fc: float, fs: float, omega_s: float) -> float:
    """|ω| / g(ω), the bristle relaxation rate of eq. 3 (s⁻¹); stiff at slew speed."""
    return abs(omega) / stribeck_g(omega, sigma0, fc, fs, omega_s)


@njit(cache=True, inline="always")
def bristle_rate(z: float, omega: float, sigma0: float, fc: float, fs: float,
                 omega_s: float) -> float:
    """z' = ω − |ω| z / g(ω) (eq. 3)."""
    return omega - relaxation_rate(omega, sigma0, fc, fs, omega_s) * z


@njit(cache=True, inline="always")
def friction_torque(z: float, omega: float, sigma0: float, sigma1: float, sigma2: float,
                    fc: float, fs: float, omega_s: float, mu: float, nu: float) -> float:
    """F_f = μ (σ0 z + σ1 z') + ν σ2 ω (modified LuGre, eq. 5)."""
    zdot = bristle_rate(z, omega, sigma0, fc, fs, omega_s)
    return mu * (sigma0 * z + sigma1 * zdot) + nu * sigma2 * omega


@vectorize(["float64(float64, float64, float64, float64, float64)"], cache=True)
def steady_state_friction(omega: float, fc: float, fs: float, omega_s: float,
                          sigma2: float) -> float:
    """F_ss(ω) = (Fc + (Fs − Fc) exp(−(ω/ωs)²)) sgn(ω) + σ2 ω (eq. 7, μ = ν = 1)."""
    r = omega / omega_s
    return (fc + (fs - fc) * math.exp(-r * r)) * np.sign(omega) + sigma2 * omega
