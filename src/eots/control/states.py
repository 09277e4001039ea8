"""The state layout the built-in controllers share: [ẑ, μ̂, ν̂, Δ̂, χ] (docs/model.md §3).

NFTSM and AIBSM drive the friction observer ẑ and the estimates μ̂, ν̂, Δ̂; AIBSM and PID
integrate χ = ∫e1. Keeping one layout for all three lets the report and the step-by-step
API name every state the same way; a new controller may declare its own names instead
(:class:`eots.control.registry.ControllerKind`). Kernels index with ``S.zhat``, … (a
namedtuple of constants, frozen at compile time).
"""

from __future__ import annotations

from typing import NamedTuple

import numpy as np


class StandardStates(NamedTuple):
    zhat: int
    muhat: int
    nuhat: int
    deltahat: int
    integral: int


S = StandardStates(*range(5))
STANDARD_STATES: tuple[str, ...] = StandardStates._fields
STANDARD_UNITS = {"zhat": "rad", "muhat": "-", "nuhat": "-", "deltahat": "N*m",
                  "integral": "rad*s"}


def standard_bounds(p) -> tuple[np.ndarray, np.ndarray]:
    """(lower, upper) of each state: with projection and compensation on, μ̂, ν̂ in the
    axis's bounds, |Δ̂| ≤ δ and |ẑ| ≤ max(Fs, Fc)/σ0 (docs/model.md §3a.2); else none."""
    lower = np.full(len(STANDARD_STATES), -np.inf)
    upper = np.full(len(STANDARD_STATES), np.inf)
    if p["projection"] != 0.0 and p["compensation"] != 0.0:
        lower[S.zhat], upper[S.zhat] = -p["z_bound"], p["z_bound"]
        lower[S.muhat], upper[S.muhat] = p["mu_lo"], p["mu_hi"]
        lower[S.nuhat], upper[S.nuhat] = p["nu_lo"], p["nu_hi"]
        lower[S.deltahat], upper[S.deltahat] = -p["delta_bound"], p["delta_bound"]
    return lower, upper


def standard_initial_state(gains) -> np.ndarray:
    """ẑ = 0, μ̂ = μ0, ν̂ = ν0, Δ̂ = Δ0, χ = 0 (docs/model.md §3a.7).

    All zero without compensation (or for a controller without an estimator).
    """
    x = np.zeros(len(STANDARD_STATES))
    est = getattr(gains, "estimation", None)
    if est is not None and est.compensation:
        x[S.muhat], x[S.nuhat], x[S.deltahat] = est.mu0, est.nu0, est.delta0
    return x
