"""Rate-loop stabilizer: an inner PI rate loop on the measured rate with an optional
lead/lag and an optional notch, inside an outer angle loop (docs/rate_loop.md §1).

    e_θ   = θ − yd                                   (held-angle error)
    ω_cmd = yd' − K_θ e_θ − K_iθ χ_θ,   χ_θ' = e_θ    (outer loop, eq. R1)
    e_ω   = ω − ω_cmd,                  χ_ω' = e_ω    (rate error, eq. R2)
    v     = −K_p e_ω − K_i χ_ω                        (PI, rad/s², eq. R3)
    v_L   = (ωp/ωz) v + (1 − ωp/ωz) x_L,   x_L' = ωp (v − x_L)          (lead/lag, eq. R4)
    v_N   = v_L − 2(ζp − ζz) ωn q2,   q1' = q2,   q2' = v_L − ωn² q1 − 2ζp ωn q2   (notch, R5)
    U     = (R/Kt) [J (yd'' + v_N) + (Kt Ke/R) ω + F̂c tanh(ω/ε) + σ̂2 ω]           (eq. R6)

Both integrators stop while the drive saturates and the error would deepen it
(``common.integrator_rate``). x_L and q2 report their linear decay (ωp, 2ζp ωn) in
``relax`` so the engine advances it exactly.
"""

from __future__ import annotations

import math
from typing import NamedTuple

import numpy as np
from numba import njit

from eots.control.common import integrator_rate


class RateLoopStates(NamedTuple):
    angle_integral: int
    rate_integral: int
    lead: int
    notch_position: int
    notch_rate: int


R = RateLoopStates(*range(5))
STATES: tuple[str, ...] = RateLoopStates._fields
UNITS = {"angle_integral": "rad*s", "rate_integral": "rad", "lead": "rad/s**2",
         "notch_position": "rad", "notch_rate": "rad/s"}


def initial_state(gains) -> np.ndarray:
    """Every state starts at zero (filters at rest, integrators empty)."""
    return np.zeros(len(STATES))


@njit(cache=True, inline="always")
def rate_loop_law(p, x: np.ndarray, theta: float, omega: float, yd: float, yd1: float,
                  yd2: float, dx: np.ndarray, relax: np.ndarray):
    """(U, s = e_ω, F̂ = friction feed-forward) of eqs. R1–R6; the states' rates into dx."""
    e_theta = theta - yd
    omega_cmd = yd1 - p.k_theta * e_theta - p.ki_theta * x[R.angle_integral]
    e_omega = omega - omega_cmd
    v = -p.kp_rate * e_omega - p.ki_rate * x[R.rate_integral]
    if p.lead_on != 0.0:
        ratio = p.lead_pole / p.lead_zero
        dx[R.lead] = p.lead_pole * (v - x[R.lead])
        relax[R.lead] = p.lead_pole
        v = ratio * v + (1.0 - ratio) * x[R.lead]
    if p.notch_on != 0.0:
        wn = p.notch_omega
        q1, q2 = x[R.notch_position], x[R.notch_rate]
        dx[R.notch_position] = q2
        dx[R.notch_rate] = v - wn * wn * q1 - 2.0 * p.notch_zeta_pole * wn * q2
        relax[R.notch_rate] = 2.0 * p.notch_zeta_pole * wn
        v = v - 2.0 * (p.notch_zeta_pole - p.notch_zeta_zero) * wn * q2
    f_ff = 0.0
    if p.friction_ff != 0.0:
        f_ff = p.coulomb * math.tanh(omega / p.ff_width) + p.sigma2 * omega
    torque = (p.inertia * (yd2 + v) + p.torque_constant * p.back_emf_constant / p.resistance
              * omega + f_ff)
    u = torque * p.resistance / p.torque_constant
    if p.ki_theta != 0.0:
        dx[R.angle_integral] = integrator_rate(e_theta, u, p.umax)
    if p.ki_rate != 0.0:
        dx[R.rate_integral] = integrator_rate(e_omega, u, p.umax)
    return u, e_omega, f_ff
