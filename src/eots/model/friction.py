"""Modified LuGre friction (paper eq. 2–5, 7; SPEC §1) as scalar numba kernels.

Arguments are plain floats in SI radians so that the plant and the controllers' nominal
models share one implementation. ``stribeck_g`` has units of rad.
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit, vectorize


@njit(cache=True, inline="always")
def stribeck_g(omega: float, sigma0: float, fc: float, fs: float, omega_s: float) -> float:
    """g(ω) = (Fc + (Fs − Fc) exp(−(ω/ωs)²)) / σ0 (eq. 4)."""
    r = omega / omega_s
    return (fc + (fs - fc) * math.exp(-r * r)) / sigma0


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


def breakaway_torque(fc: float, fs: float) -> float:
    """The largest steady friction at rest, max(Fs, Fc): a torque below it does not slide."""
    return max(fc, fs)
