"""One gimbal axis, eq. 1 / 6: DC motor (no inductance), rigid inertia, LuGre friction.

The plant is packed into a record (``PLANT_DTYPE``, fields named as in the config) for
the kernels. ``axis_rates`` returns (ω', z', F_f, |ω|/g(ω)); ``momentum_rates`` the same
dynamics in the generalized momentum p = J ω + μ σ1 z, the form the engine integrates.
"""

from __future__ import annotations

import numpy as np
from numba import njit

from eots.config.plant import Axis
from eots.model.friction import relaxation_rate
from eots.model.records import float_dtype, make_record

#: motor (eq. 1), LuGre (eq. 2–4) and the modification factors μ, ν (eq. 5)
MOTOR_FIELDS = ("inertia", "torque_constant", "back_emf_constant", "resistance")
LUGRE_FIELDS = ("sigma0", "sigma1", "sigma2", "coulomb", "stiction", "stribeck_velocity")
PLANT_DTYPE = float_dtype((*MOTOR_FIELDS, *LUGRE_FIELDS, "mu", "nu"))


def model_values(axis: Axis) -> dict[str, float]:
    """The motor and LuGre fields of ``axis`` by name (SI)."""
    m, f = axis.motor, axis.friction
    return {**{n: getattr(m, n) for n in MOTOR_FIELDS}, **{n: getattr(f, n) for n in LUGRE_FIELDS}}


def plant_vector(axis: Axis, *, nominal: bool = False) -> np.void:
    """Pack an :class:`Axis` into a ``PLANT_DTYPE`` record; ``nominal`` sets μ = ν = 1."""
    f = axis.friction
    mu, nu = (1.0, 1.0) if nominal else (f.mu, f.nu)
    return make_record(PLANT_DTYPE, {**model_values(axis), "mu": mu, "nu": nu})


@njit(cache=True, inline="always")
def motor_torque(u: float, omega: float, P) -> float:
    """T_m = Kt (U − Ke ω) / R (eq. 1)."""
    return P.torque_constant * (u - P.back_emf_constant * omega) / P.resistance


@njit(cache=True, inline="always")
def momentum(omega: float, z: float, P) -> float:
    """p = J ω + μ σ1 z: the state the engine integrates in place of ω."""
    return P.inertia * omega + P.mu * P.sigma1 * z


@njit(cache=True, inline="always")
def rate_from_momentum(p: float, z: float, P) -> float:
    """ω = (p − μ σ1 z) / J, the inverse of :func:`momentum`."""
    return (p - P.mu * P.sigma1 * z) / P.inertia


@njit(cache=True, inline="always")
def momentum_rates(z: float, omega: float, u: float, delta: float, P):
    """(p', z', F_f, |ω|/g(ω)) with p' = T_m − μ σ0 z − ν σ2 ω − Δ (eq. 1, 3, 5).

    Since J ω' = T_m − μ (σ0 z + σ1 z') − ν σ2 ω − Δ, the bristle damping μ σ1 z' is the
    time derivative of μ σ1 z and moves into p. In (θ, p, z) the one stiff term left is
    z's own relaxation −|ω| z / g(ω), with no stiff coupling back into the momentum.
    """
    a = relaxation_rate(omega, P.sigma0, P.coulomb, P.stiction, P.stribeck_velocity)
    zdot = omega - a * z
    ff = P.mu * (P.sigma0 * z + P.sigma1 * zdot) + P.nu * P.sigma2 * omega
    pdot = motor_torque(u, omega, P) - P.mu * P.sigma0 * z - P.nu * P.sigma2 * omega - delta
    return pdot, zdot, ff, a


@njit(cache=True, inline="always")
def axis_rates(z: float, omega: float, u: float, delta: float, P):
    """(ω', z', F_f, |ω|/g(ω)): J ω' = T_m − F_f − Δ, z' = ω − |ω| z/g(ω) (eq. 1, 3, 5)."""
    pdot, zdot, ff, a = momentum_rates(z, omega, u, delta, P)
    return (pdot - P.mu * P.sigma1 * zdot) / P.inertia, zdot, ff, a
