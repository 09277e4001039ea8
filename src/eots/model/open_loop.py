"""Open-loop axis driven by a sampled torque history (presliding tests, docs/model.md §5).

A current-mode drive: the commanded motor torque T_k is held (zero-order hold) over
[t_k, t_k+1), as a DSP writing a current command does; the current loop rejects the
back-EMF, so J ω' = T − F_f (eq. 1, 5 with Δ = 0). Each interval is integrated by
``substeps`` Lawson-RK4 steps that freeze the bristle relaxation rate |ω|/g(ω) at the
step's start and integrate it exactly. That form is accurate only while |ω|/g(ω)·h ≪ 1,
i.e. at presliding speeds; the closed-loop engine (``eots.sim.engine``) uses ETDRK4 in
the momentum variable, which stays stable and accurate at slew.
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit

from eots.model.axis import axis_rates
from eots.model.records import with_fields


def torque_driven(P: np.void) -> np.void:
    """A copy of plant record ``P`` whose drive input is the motor torque (Kt = R = 1, Ke = 0)."""
    return with_fields(P, torque_constant=1.0, resistance=1.0, back_emf_constant=0.0)


@njit(cache=True)
def _lawson_step(X, h, torque, P):
    """One Lawson-RK4 step of X = [θ, ω, z]; z's relaxation rate a is frozen at the start.

    The z-slopes k = z' + a z are the non-relaxing part, so the exp(−a h) factors carry
    the stiff decay exactly (the engine's former scheme; adequate at presliding speeds).
    """
    th, om, z = X[0], X[1], X[2]
    k1w, dz, _, a = axis_rates(z, om, torque, 0.0, P)
    k1t, k1z = om, dz + a * z
    e2 = math.exp(-0.5 * h * a)
    e1 = e2 * e2
    om2, z2 = om + 0.5 * h * k1w, e2 * (z + 0.5 * h * k1z)  # θ does not enter the rates
    k2w, dz, _, _ = axis_rates(z2, om2, torque, 0.0, P)
    k2t, k2z = om2, dz + a * z2
    om3, z3 = om + 0.5 * h * k2w, e2 * z + 0.5 * h * k2z
    k3w, dz, _, _ = axis_rates(z3, om3, torque, 0.0, P)
    k3t, k3z = om3, dz + a * z3
    om4, z4 = om + h * k3w, e1 * z + h * e2 * k3z
    k4w, dz, _, _ = axis_rates(z4, om4, torque, 0.0, P)
    k4t, k4z = om4, dz + a * z4
    X[0] = th + h / 6.0 * (k1t + 2.0 * (k2t + k3t) + k4t)
    X[1] = om + h / 6.0 * (k1w + 2.0 * (k2w + k3w) + k4w)
    X[2] = e1 * z + h / 6.0 * (e1 * k1z + 2.0 * e2 * (k2z + k3z) + k4z)


@njit(cache=True)
def run_open_loop(P: np.void, time: np.ndarray, torque: np.ndarray, X0: np.ndarray,
                  substeps: int) -> np.ndarray:
    """States [θ, ω, z] at every ``time[k]`` under torque ``torque[k]`` held to ``time[k+1]``.

    ``P`` is a plant record (see :func:`torque_driven`), ``X0`` the state at ``time[0]``.
    Returns an array of shape (len(time), 3); rows after a non-finite state are NaN.
    """
    n = time.size
    out = np.full((n, 3), np.nan)
    X = X0.copy()
    out[0] = X
    for k in range(n - 1):
        h = (time[k + 1] - time[k]) / substeps
        for _ in range(substeps):
            _lawson_step(X, h, torque[k], P)
        if not (math.isfinite(X[0]) and math.isfinite(X[1]) and math.isfinite(X[2])):
            break
        out[k + 1] = X
    return out
