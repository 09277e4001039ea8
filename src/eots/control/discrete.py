"""One controller sample, as on the DSP (docs/model.md §3a; issue "step-by-step API").

The engine's rig mode and :class:`eots.control.stepper.DigitalController` both call
``sample_update``, so they give the same numbers. Estimator states advance by
exponential Euler over the sample period: exact for the ẑ relaxation with the rest of
its rate frozen (docs/model.md §3a.3), forward Euler for the others.
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit

from eots.control.dispatch import clamp_states, evaluate


@njit(cache=True)
def exponential_euler(x: np.ndarray, dx: np.ndarray, relax: np.ndarray, h: float) -> None:
    """x ← x + h φ1(−λh)(dx) with φ1(z) = (e^z − 1)/z; plain Euler where λ = 0."""
    for i in range(x.size):
        lam = relax[i]
        if lam > 0.0:
            decay = math.exp(-lam * h)
            x[i] = decay * x[i] + (1.0 - decay) / lam * (dx[i] + lam * x[i])
        else:
            x[i] += h * dx[i]


@njit(cache=True)
def sample_update(kind: int, p: np.ndarray, x: np.ndarray, theta: float, omega: float,
                  yd: float, yd1: float, yd2: float, ts: float, dx: np.ndarray,
                  relax: np.ndarray):
    """Compute U from the measurements, then advance the controller's states by ``ts``.

    Returns (U saturated, U before saturation, sliding variable, friction estimate).
    """
    u, u_raw, s, f_hat = evaluate(kind, p, x, theta, omega, yd, yd1, yd2, dx, relax)
    exponential_euler(x, dx, relax, ts)
    clamp_states(kind, p, x)
    return u, u_raw, s, f_hat
