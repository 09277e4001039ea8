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

from eots.control.layout import (
    ADAPTATION,
    COMPENSATION,
    DELTA_BOUND,
    DELTAHAT,
    ETA1,
    ETA2,
    ETA3,
    FC,
    FS,
    GAMMA,
    MU_HI,
    MU_LO,
    MUHAT,
    NU_HI,
    NU_LO,
    NUHAT,
    OMEGA_S,
    PROJECTION,
    SIGMA0,
    SIGMA1,
    SIGMA2,
    Z_BOUND,
    ZHAT,
    J,
)
from eots.model.friction import relaxation_rate


@njit(cache=True, inline="always")
def nominal_relaxation(p: np.ndarray, omega: float) -> float:
    """|ω|/g(ω) with the controller's nominal friction."""
    return relaxation_rate(omega, p[SIGMA0], p[FC], p[FS], p[OMEGA_S])


@njit(cache=True, inline="always")
def friction_estimate(p: np.ndarray, x: np.ndarray, omega: float, kappa: float) -> float:
    """F̂ = μ̂ ẑ κ + (μ̂ σ1 + ν̂ σ2) ω: the friction the law compensates (0 if off)."""
    if p[COMPENSATION] == 0.0:
        return 0.0
    return x[MUHAT] * x[ZHAT] * kappa + (x[MUHAT] * p[SIGMA1] + x[NUHAT] * p[SIGMA2]) * omega


@njit(cache=True, inline="always")
def compensation(p: np.ndarray, x: np.ndarray, omega: float):
    """(|ω|/g(ω), F̂, F̂ + Δ̂): what NFTSM and AIBSM feed forward (0 without compensation)."""
    a = nominal_relaxation(p, omega)
    f_hat = friction_estimate(p, x, omega, p[SIGMA0] - p[SIGMA1] * a)
    d_hat = x[DELTAHAT] if p[COMPENSATION] != 0.0 else 0.0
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
def estimation_rates(p: np.ndarray, x: np.ndarray, omega: float, a: float, q: float,
                     dx: np.ndarray, relax: np.ndarray) -> None:
    """Fill dx[ẑ, μ̂, ν̂, Δ̂] and relax[ẑ] (docs/model.md §3 corrected eq. 37–41); a = |ω|/g(ω)."""
    if p[COMPENSATION] == 0.0:
        dx[ZHAT] = dx[MUHAT] = dx[NUHAT] = dx[DELTAHAT] = 0.0
        relax[ZHAT] = 0.0
        return
    kappa = p[SIGMA0] - p[SIGMA1] * a
    w = q / p[J]
    relax[ZHAT] = a
    dx[ZHAT] = omega - a * x[ZHAT] - p[GAMMA] * w * kappa
    if p[ADAPTATION] != 0.0:
        dx[MUHAT] = -p[ETA2] * w * (x[ZHAT] * kappa + p[SIGMA1] * omega)
        dx[NUHAT] = -p[ETA3] * w * p[SIGMA2] * omega
        dx[DELTAHAT] = -p[ETA1] * w
    else:
        dx[MUHAT] = dx[NUHAT] = dx[DELTAHAT] = 0.0
    if p[PROJECTION] != 0.0:
        dx[ZHAT] = _project(dx[ZHAT], x[ZHAT], -p[Z_BOUND], p[Z_BOUND])
        dx[MUHAT] = _project(dx[MUHAT], x[MUHAT], p[MU_LO], p[MU_HI])
        dx[NUHAT] = _project(dx[NUHAT], x[NUHAT], p[NU_LO], p[NU_HI])
        dx[DELTAHAT] = _project(dx[DELTAHAT], x[DELTAHAT], -p[DELTA_BOUND], p[DELTA_BOUND])


@njit(cache=True, inline="always")
def clamp_estimates(p: np.ndarray, x: np.ndarray) -> None:
    """After a step, put projected estimates back inside their bounds (docs/model.md §3a.2)."""
    if p[PROJECTION] == 0.0 or p[COMPENSATION] == 0.0:
        return
    x[ZHAT] = min(p[Z_BOUND], max(-p[Z_BOUND], x[ZHAT]))
    x[MUHAT] = min(p[MU_HI], max(p[MU_LO], x[MUHAT]))
    x[NUHAT] = min(p[NU_HI], max(p[NU_LO], x[NUHAT]))
    x[DELTAHAT] = min(p[DELTA_BOUND], max(-p[DELTA_BOUND], x[DELTAHAT]))
