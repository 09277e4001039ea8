"""One gimbal axis, eq. 1 / 6: DC motor (no inductance), rigid inertia, LuGre friction.

The plant is packed into a float vector for the kernels; the index names below are
the layout. ``axis_rates`` returns (ω', z', F_f).
"""

from __future__ import annotations

import numpy as np
from numba import njit

from eots.config.plant import Axis
from eots.model.friction import relaxation_rate

J, KT, KE, R, SIGMA0, SIGMA1, SIGMA2, FC, FS, OMEGA_S, MU, NU = range(12)
PLANT_SIZE = 12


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
def axis_rates(z: float, omega: float, u: float, delta: float, P: np.ndarray):
    """(ω', z', F_f, |ω|/g(ω)): J ω' = T_m − F_f − Δ, z' = ω − |ω| z/g(ω) (eq. 1, 3, 5)."""
    a = relaxation_rate(omega, P[SIGMA0], P[FC], P[FS], P[OMEGA_S])
    zdot = omega - a * z
    ff = P[MU] * (P[SIGMA0] * z + P[SIGMA1] * zdot) + P[NU] * P[SIGMA2] * omega
    domega = (motor_torque(u, omega, P) - ff - delta) / P[J]
    return domega, zdot, ff, a

