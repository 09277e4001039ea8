"""Advancing controller states over one sample, as on the DSP (docs/model.md §3a).

The engine's ``sample_update`` (used by its rig mode and by
:class:`eots.control.stepper.DigitalController`) evaluates the law, then calls these:
estimator states advance by exponential Euler over the sample period, exact for the ẑ
relaxation with the rest of its rate frozen (docs/model.md §3a.3), forward Euler for the
others; then they are clamped into their bounds.
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit


@njit(cache=True, error_model="numpy")
def exponential_euler(x: np.ndarray, dx: np.ndarray, relax: np.ndarray, h: float) -> None:
    """x ← x + h φ1(−λh)(dx) with φ1(z) = (e^z − 1)/z; plain Euler where λ = 0."""
    for i in range(x.size):
        lam = relax[i]
        if lam > 0.0:
            decay = math.exp(-lam * h)
            x[i] = decay * x[i] + (1.0 - decay) / lam * (dx[i] + lam * x[i])
        else:
            x[i] += h * dx[i]


@njit(cache=True, inline="always")
def clamp(x: np.ndarray, lower: np.ndarray, upper: np.ndarray) -> None:
    """Put the states back into [lower, upper] after a step (projection, docs/model.md §3a.2)."""
    for i in range(x.size):
        x[i] = min(upper[i], max(lower[i], x[i]))

