"""One entry for every law, so one engine serves all controllers (DESIGN "Layers")."""

from __future__ import annotations

import numpy as np
from numba import njit

from eots.control.aibsm import aibsm_law
from eots.control.common import integrator_rate, saturate
from eots.control.estimation import clamp_estimates, estimation_rates
from eots.control.layout import AIBSM, CHI, NFTSM, PID, UMAX
from eots.control.nftsm import nftsm_law
from eots.control.pid import pid_law


@njit(cache=True, inline="always")
def control_law(kind: int, p: np.ndarray, x: np.ndarray, theta: float, omega: float,
                yd: float, yd1: float, yd2: float):
    """(U before saturation, sliding variable, estimator drive q, F̂, |ω|/g(ω))."""
    if kind == NFTSM:
        return nftsm_law(p, x, theta, omega, yd, yd1, yd2)
    if kind == AIBSM:
        return aibsm_law(p, x, theta, omega, yd, yd1, yd2)
    return pid_law(p, x, theta, omega, yd, yd1, yd2)


@njit(cache=True, inline="always")
def evaluate(kind: int, p: np.ndarray, x: np.ndarray, theta: float, omega: float,
             yd: float, yd1: float, yd2: float, dx: np.ndarray, relax: np.ndarray):
    """The law and its state rates at one instant.

    Fills dx (state rates) and relax (linear decay rates, integrated exactly by the
    engine); returns (U saturated, U before saturation, sliding variable, F̂).
    """
    u_raw, s, q, f_hat, a = control_law(kind, p, x, theta, omega, yd, yd1, yd2)
    for i in range(relax.size):
        relax[i] = 0.0
    if kind == PID:
        for i in range(dx.size):
            dx[i] = 0.0
    else:
        estimation_rates(p, x, omega, a, q, dx, relax)
    if kind == NFTSM:
        dx[CHI] = 0.0
    else:
        dx[CHI] = integrator_rate(theta - yd, u_raw, p[UMAX])
    return saturate(u_raw, p[UMAX]), u_raw, s, f_hat


@njit(cache=True, inline="always")
def clamp_states(kind: int, p: np.ndarray, x: np.ndarray) -> None:
    """Projection after a step (no-op for PID)."""
    if kind != PID:
        clamp_estimates(p, x)
