"""Friction observer and adaptive laws shared by NFTSM and AIBSM
(docs/model.md §3, docs/baselines.md §1).

Both laws drive the same estimator with a scalar "sliding factor" q: q = ρ s for
NFTSM (corrected eq. 37–41), q = e2 for AIBSM. With κ = σ0 − σ1|ω|/g(ω):

    ẑ' = ω − |ω| ẑ/g(ω) − γ q κ / J
    μ̂' = −η2 q (ẑ κ + σ1 ω)/J,  ν̂' = −η3 q σ2 ω / J,  Δ̂' = −η1 q / J

The relaxation |ω|/g(ω) of ẑ is returned separately so the engine can advance it
exactly (docs/model.md §3a.3).
"""

from __future__ import annotations

import numpy as np
from numba import njit

from eots.control.states import S
from eots.model.friction import relaxation_rate


@njit(cache=True, inline="always")
def nominal_relaxation(p, omega: float) -> float:
    """|ω|/g(ω) with the controller's nominal friction."""
    return relaxation_rate(omega, p.sigma0, p.coulomb, p.stiction, p.stribeck_velocity)


@njit(cache=True, inline="always")
def friction_estimate(p, x: np.ndarray, omega: float, kappa: float) -> float:
    """F̂ = μ̂ ẑ κ + (μ̂ σ1 + ν̂ σ2) ω: the friction the law compensates (0 if off)."""
    if p.compensation == 0.0:
        return 0.0
    return x[S.muhat] * x[S.zhat] * kappa + (x[S.muhat] * p.sigma1 + x[S.nuhat] * p.sigma2) * omega


@njit(cache=True, inline="always")
def compensation(p, x: np.ndarray, omega: float):
    """(|ω|/g(ω), F̂, F̂ + Δ̂): what NFTSM and AIBSM feed forward (0 without compensation)."""
    a = nominal_relaxation(p, omega)
    f_hat = friction_estimate(p, x, omega, p.sigma0 - p.sigma1 * a)
    d_hat = x[S.deltahat] if p.compensation != 0.0 else 0.0
    return a, f_hat, f_hat + d_hat


@njit(cache=True, inline="always")
def _project(rate: float, value: float, low: float, high: float) -> float:
    """Projection operator: no motion further out of [low, high]."""
    if value >= high and rate > 0.0:
        return 0.0
    if value <= low and rate < 0.0:
        return 0.0
    return rate


@njit(cache=True, inline="always")
def estimation_rates(p, x: np.ndarray, omega: float, a: float, q: float,
                     dx: np.ndarray, relax: np.ndarray) -> None:
    """Fill dx[ẑ, μ̂, ν̂, Δ̂] and relax[ẑ] (docs/model.md §3 corrected eq. 37–41); a = |ω|/g(ω)."""
    if p.compensation == 0.0:
        dx[S.zhat] = dx[S.muhat] = dx[S.nuhat] = dx[S.deltahat] = 0.0
        relax[S.zhat] = 0.0
        return
    kappa = p.sigma0 - p.sigma1 * a
    w = q / p.inertia
    relax[S.zhat] = a
    dx[S.zhat] = omega - a * x[S.zhat] - p.gamma * w * kappa
    if p.adaptation != 0.0:
        dx[S.muhat] = -p.eta2 * w * (x[S.zhat] * kappa + p.sigma1 * omega)
        dx[S.nuhat] = -p.eta3 * w * p.sigma2 * omega
        dx[S.deltahat] = -p.eta1 * w
    else:
        dx[S.muhat] = dx[S.nuhat] = dx[S.deltahat] = 0.0
    if p.projection != 0.0:
        dx[S.zhat] = _project(dx[S.zhat], x[S.zhat], -p.z_bound, p.z_bound)
        dx[S.muhat] = _project(dx[S.muhat], x[S.muhat], p.mu_lo, p.mu_hi)
        dx[S.nuhat] = _project(dx[S.nuhat], x[S.nuhat], p.nu_lo, p.nu_hi)
        dx[S.deltahat] = _project(dx[S.deltahat], x[S.deltahat], -p.delta_bound, p.delta_bound)

