"""One gimbal axis, eq. 1 / 6: DC motor (no inductance), rigid inertia, LuGre friction.

The plant is packed into a float vector for the kernels; the index names below are
the layout. ``axis_rates`` returns (ω', z', F_f, |ω|/g(ω)); ``momentum_rates`` the same
dynamics in the generalized momentum p = J ω + μ σ1 z, the form the engine integrates.
"""

from __future__ import annotations

import numpy as np
from numba import njit

from eots.config.plant import Axis
from eots.model.friction import relaxation_rate

J, KT, KE, R, SIGMA0, SIGMA1, SIGMA2, FC, FS, OMEGA_S, MU, NU = range(12)


def plant_vector(axis: Axis, *, nominal: bool = False) -> np.ndarray:
    """Pack an :class:`Axis` for the kernels; ``nominal`` sets μ = ν = 1."""
    m, f = axis.motor, axis.friction
    mu, nu = (1.0, 1.0) if nominal else (f.mu, f.nu)
    return np.array([
        m.inertia, m.torque_constant, m.back_emf_constant, m.resistance,
        f.sigma0, f.sigma1, f.sigma2, f.coulomb, f.stiction, f.stribeck_velocity, mu, nu,
    ])


@njit(cache=True, inline="always")
def motor_torque(u: float, omega: float, P: np.ndarray) -> float:
    """T_m = Kt (U − Ke ω) / R (eq. 1)."""
    return P[KT] * (u - P[KE] * omega) / P[R]


@njit(cache=True, inline="always")
def momentum(omega: float, z: float, P: np.ndarray) -> float:
    """p = J ω + μ σ1 z: the state the engine integrates in place of ω."""
    return P[J] * omega + P[MU] * P[SIGMA1] * z


@njit(cache=True, inline="always")
def rate_from_momentum(p: float, z: float, P: np.ndarray) -> float:
    """ω = (p − μ σ1 z) / J, the inverse of :func:`momentum`."""
    return (p - P[MU] * P[SIGMA1] * z) / P[J]


@njit(cache=True, inline="always")
def momentum_rates(z: float, omega: float, u: float, delta: float, P: np.ndarray):
    """(p', z', F_f, |ω|/g(ω)) with p' = T_m − μ σ0 z − ν σ2 ω − Δ (eq. 1, 3, 5).

    Since J ω' = T_m − μ (σ0 z + σ1 z') − ν σ2 ω − Δ, the bristle damping μ σ1 z' is the
    time derivative of μ σ1 z and moves into p. In (θ, p, z) the one stiff term left is
    z's own relaxation −|ω| z / g(ω), with no stiff coupling back into the momentum.
    """
    a = relaxation_rate(omega, P[SIGMA0], P[FC], P[FS], P[OMEGA_S])
    zdot = omega - a * z
    ff = P[MU] * (P[SIGMA0] * z + P[SIGMA1] * zdot) + P[NU] * P[SIGMA2] * omega
    pdot = motor_torque(u, omega, P) - P[MU] * P[SIGMA0] * z - P[NU] * P[SIGMA2] * omega - delta
    return pdot, zdot, ff, a


@njit(cache=True, inline="always")
def axis_rates(z: float, omega: float, u: float, delta: float, P: np.ndarray):
    """(ω', z', F_f, |ω|/g(ω)): J ω' = T_m − F_f − Δ, z' = ω − |ω| z/g(ω) (eq. 1, 3, 5)."""
    pdot, zdot, ff, a = momentum_rates(z, omega, u, delta, P)
    return (pdot - P[MU] * P[SIGMA1] * zdot) / P[J], zdot, ff, a
