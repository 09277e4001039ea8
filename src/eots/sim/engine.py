"""The closed-loop engine: one numba kernel for every controller (SPEC §1 "Numerics").

State X = [θ, ω, z, ẑ, μ̂, ν̂, Δ̂, χ]. Each step is a Lawson (integrating-factor) RK4:
the linear bristle relaxation −|ω|/g(ω)·z of the plant (and of the observer's ẑ) is
frozen at the step's start and integrated exactly, the rest by classical RK4. This
stays stable at slew speed where explicit RK4 at the same step is not.

Modes:
- ideal: the controller's states integrate with the plant's, and the law is evaluated
  at every RK stage (a continuous controller);
- rig: the controller runs every ``ts`` from the quantised, noisy angle and an
  estimated rate, its output held (ZOH), optionally delayed by one sample; the plant
  runs ``substeps`` Lawson steps per sample.

Logged columns are ``LOG_COLUMNS``. Status: 0 ok, 1 non-finite state, 2 |ω| too large.
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit

from eots.control.discrete import sample_update
from eots.control.dispatch import clamp_states, evaluate
from eots.control.layout import STATE_SIZE
from eots.model.axis import axis_rates
from eots.sim.rate_estimators import MEMORY, estimate_rate
from eots.sim.waveforms import disturbance_at, reference_at

N_STATE = 3 + STATE_SIZE
LOG_COLUMNS = (
    "t", "yd", "yd_rate", "yd_accel", "angle", "rate", "bristle", "voltage", "friction",
    "disturbance", "angle_meas", "rate_meas", "sliding", "friction_est",
    "zhat", "muhat", "nuhat", "deltahat", "integral",
)
N_LOG = len(LOG_COLUMNS)
OK, NONFINITE, TOO_FAST = 0, 1, 2


@njit(cache=True, inline="always")
def _rates(X, t, ideal, u_hold, P, kind, cp, rkind, rp, rtab, dp, dtab, F, RL, dxc, rlc, out):
    """Fill F = X' and RL (relaxation rates); out = [U, F_f, Δ, s, F̂, yd, yd', yd'']."""
    theta, omega = X[0], X[1]
    yd, yd1, yd2 = reference_at(rkind, rp, rtab, t)
    delta = disturbance_at(dp, dtab, t)
    if ideal:
        xc = X[3:]
        u, _, s, f_hat = evaluate(kind, cp, xc, theta, omega, yd, yd1, yd2, dxc, rlc)
        for i in range(STATE_SIZE):
            F[3 + i] = dxc[i]
            RL[3 + i] = rlc[i]
        out[3], out[4] = s, f_hat
    else:
        u = u_hold  # rig mode: X holds the plant only
    domega, dz, ff, a = axis_rates(X[2], omega, u, delta, P)
    F[0], F[1], F[2] = omega, domega, dz
    RL[0], RL[1], RL[2] = 0.0, 0.0, a
    out[0], out[1], out[2], out[5], out[6], out[7] = u, ff, delta, yd, yd1, yd2


@njit(cache=True)
def _lawson_step(X, t, h, ideal, u_hold, P, kind, cp, rkind, rp, rtab, dp, dtab, W, out):
    """Advance X by one Lawson-RK4 step of size h; ``out`` gets the start-of-step values."""
    F, RL, L0, E, E2, K1, K2, K3, Xs, dxc, rlc, tmp = (W[0], W[1], W[2], W[3], W[4], W[5],
                                                      W[6], W[7], W[8], W[9], W[10], W[11])
    n = X.size
    _rates(X, t, ideal, u_hold, P, kind, cp, rkind, rp, rtab, dp, dtab, F, RL, dxc, rlc, out)
    for i in range(n):
        L0[i] = RL[i]
        E2[i] = math.exp(-0.5 * h * L0[i])
        E[i] = E2[i] * E2[i]
        K1[i] = F[i] + L0[i] * X[i]
        Xs[i] = E2[i] * (X[i] + 0.5 * h * K1[i])
    _rates(Xs, t + 0.5 * h, ideal, u_hold, P, kind, cp, rkind, rp, rtab, dp, dtab, F, RL, dxc,
           rlc, tmp)
    for i in range(n):
        K2[i] = F[i] + L0[i] * Xs[i]
        Xs[i] = E2[i] * X[i] + 0.5 * h * K2[i]
    _rates(Xs, t + 0.5 * h, ideal, u_hold, P, kind, cp, rkind, rp, rtab, dp, dtab, F, RL, dxc,
           rlc, tmp)
    for i in range(n):
        K3[i] = F[i] + L0[i] * Xs[i]
        Xs[i] = E[i] * X[i] + h * E2[i] * K3[i]
    _rates(Xs, t + h, ideal, u_hold, P, kind, cp, rkind, rp, rtab, dp, dtab, F, RL, dxc, rlc,
           tmp)
    for i in range(n):
        K4 = F[i] + L0[i] * Xs[i]
        X[i] = E[i] * X[i] + h / 6.0 * (E[i] * K1[i] + 2.0 * E2[i] * (K2[i] + K3[i]) + K4)


@njit(cache=True)
def _check(X, max_rate):
    for i in range(X.size):
        if not math.isfinite(X[i]):
            return NONFINITE
    if abs(X[1]) > max_rate:
        return TOO_FAST
    return OK


@njit(cache=True)
def _log(logs, row, t, xp, xc, out, angle_meas, rate_meas):
    """Write one row of ``LOG_COLUMNS``."""
    logs[row, 0] = t
    logs[row, 1], logs[row, 2], logs[row, 3] = out[5], out[6], out[7]
    logs[row, 4], logs[row, 5], logs[row, 6] = xp[0], xp[1], xp[2]
    logs[row, 7], logs[row, 8], logs[row, 9] = out[0], out[1], out[2]
    logs[row, 10], logs[row, 11] = angle_meas, rate_meas
    logs[row, 12], logs[row, 13] = out[3], out[4]
    for i in range(STATE_SIZE):
        logs[row, 14 + i] = xc[i]


@njit(cache=True)
def run_ideal(X, P, kind, cp, rkind, rp, rtab, dp, dtab, h, n_steps, log_every, max_rate,
              logs):
    """Continuous controller (ideal mode). Returns (rows logged, status, time reached)."""
    W = np.zeros((12, X.size))
    out = np.zeros(8)
    Xlog = X.copy()
    row = 0
    for k in range(n_steps + 1):
        t = k * h
        logging = k % log_every == 0 and row < logs.shape[0]
        if k == n_steps:
            if logging:
                _rates(X, t, True, 0.0, P, kind, cp, rkind, rp, rtab, dp, dtab, W[0], W[1],
                       W[9], W[10], out)
                _log(logs, row, t, X[:3], X[3:], out, X[0], X[1])
                row += 1
            break
        Xlog[:] = X
        _lawson_step(X, t, h, True, 0.0, P, kind, cp, rkind, rp, rtab, dp, dtab, W, out)
        if logging:
            _log(logs, row, t, Xlog[:3], Xlog[3:], out, Xlog[0], Xlog[1])
            row += 1
        clamp_states(kind, cp, X[3:])
        status = _check(X, max_rate)
        if status != OK:
            return row, status, t + h
    return row, OK, n_steps * h


@njit(cache=True)
def run_rig(X, P, kind, cp, rkind, rp, rtab, dp, dtab, ts, substeps, n_samples, log_every,
            max_rate, resolution, noise, est_kind, ep, delay, logs):
    """Sampled controller with ZOH (rig mode). Returns (rows logged, status, failure time)."""
    W = np.zeros((12, 3))
    dxc = np.zeros(STATE_SIZE)
    rlc = np.zeros(STATE_SIZE)
    est = np.zeros(MEMORY)  # rate-estimator memory
    out = np.zeros(8)
    xc = X[3:].copy()
    Xp = X[:3].copy()
    Xs = Xp.copy()
    h = ts / substeps
    u_apply = 0.0  # voltage applied over the current interval
    u_pending = 0.0  # computed, waiting one sample (computation_delay)
    row = 0
    step = 0
    for k in range(n_samples):
        t = k * ts
        angle = Xp[0] + noise[k]
        if resolution > 0.0:
            angle = resolution * math.floor(angle / resolution + 0.5)
        rate = estimate_rate(est_kind, ep, est, k, angle, ts, u_apply)
        yd, yd1, yd2 = reference_at(rkind, rp, rtab, t)
        u_new, _u_raw, s, f_hat = sample_update(kind, cp, xc, angle, rate, yd, yd1, yd2, ts, dxc,
                                               rlc)
        if delay:
            u_apply, u_pending = u_pending, u_new
        else:
            u_apply = u_new
        for j in range(substeps):
            tj = t + j * h
            Xs[:] = Xp
            _lawson_step(Xp, tj, h, False, u_apply, P, kind, cp, rkind, rp, rtab, dp, dtab, W,
                         out)
            if step % log_every == 0 and row < logs.shape[0]:
                out[3], out[4] = s, f_hat
                _log(logs, row, tj, Xs, xc, out, angle, rate)
                row += 1
            step += 1
            status = _check(Xp, max_rate)
            if status != OK:
                X[:3] = Xp
                X[3:] = xc
                return row, status, tj + h
    X[:3] = Xp
    X[3:] = xc
    return row, OK, n_samples * ts
