"""The two-axis engine: an azimuth-over-elevation gimbal on a moving base (docs/gimbal.md).

Like :mod:`eots.sim.engine` (whose ETDRK4 stages it reuses) this module is a template:
:mod:`eots.sim.kernels` appends it to the engine's copy for each controller kind, so
``LAW`` is that kind's law, the same for both axes (each with its own gains).

State X = [θa, θe, θa', θe', za, ze, φa, φe, q0, q1, q2, q3, azimuth controller states…,
elevation controller states…] (ideal mode; rig mode integrates the first 12 alone):
gimbal angles and rates relative to their carriers, bristle deflections, the inertial
angles φ the controllers hold (∫ of the rates their gyros measure, docs/gimbal.md §4) and
the base attitude quaternion. The elevation gyro measures q_E about the elevation axis;
the azimuth gyro either the LOS cross-elevation rate r_E, secant-corrected to r_E/cos θe
(``plant.xel_gyro`` = 1, a gyro on the elevation gimbal: holding it holds the LOS, eq.
G13), or the rate r_A about the azimuth axis (0, a gyro on the azimuth gimbal: holding it
leaves the LOS turning at sin θe p_A). The momenta p_i = J_i(θe) θi' + μ_i σ1_i z_i replace the
rates inside a step (docs/gimbal.md §3, eq. G10), so each z's relaxation is again the
only stiff term. The controllers track references in the inertial angles φ: their angle
input is φ_i (rig: the quantised encoder angle plus the base's contribution, taken from
the vehicle's navigation solution as exact), their rate input the inertial rate about
the axis (ideal: exact; rig: gyro, encoder-derived or a blend, ``AzElSensors``).
"""

# ruff: noqa: I001  (the template-imports block must stay one block)
from __future__ import annotations

import math

import numpy as np
from numba import njit

# <template-imports>: in the per-kind copy these names come from the engine above
from eots.sim.engine import (
    _F,
    _RL,
    _W_ROWS,
    _XS,
    clamp,
    _Y,
    INTERRUPTED,
    NONFINITE,
    OK,
    STOP_EVERY_SAMPLES,
    STOP_EVERY_STEPS,
    TOO_FAST,
    _evaluate,
    etd_first_stage,
    etd_stage,
    sample_update,
)

# </template-imports>
from eots.model.axis import momentum_rates
from eots.model.gimbal import (
    attitude_rates,
    azel_coupling,
    azel_inertia,
    gyro_rates,
    los_error,
    los_rates,
)
from eots.sim.rate_estimators import MEMORY, estimate_rate
from eots.sim.waveforms import disturbance_at, reference_at

N_AZEL = 12
AZEL_STATES = ("angle_az", "angle_el", "rate_az", "rate_el", "bristle_az", "bristle_el",
               "inertial_angle_az", "inertial_angle_el", "q0", "q1", "q2", "q3")
AZEL_SHARED_COLUMNS = ("t", "los_el", "los_xel", "base_rate_x", "base_rate_y", "base_rate_z",
                       "los_rate_el", "los_rate_xel", "locked_rate_el", "locked_rate_xel")
AXIS_COLUMNS = ("yd", "yd_rate", "yd_accel", "angle", "inertial_angle", "rate",
                "inertial_rate", "bristle", "voltage", "friction", "disturbance", "angle_meas",
                "rate_meas", "sliding", "friction_est")
N_SHARED, N_AXIS = len(AZEL_SHARED_COLUMNS), len(AXIS_COLUMNS)
# per-axis out = [U, F_f, Δ, s, F̂, yd, yd', yd'', inertial rate]; shared = base ω, ω'
_AXIS_OUT, _SHARED_OUT = 9, 6
RATE_ENCODER, RATE_GYRO, RATE_BLEND = 0, 1, 2


@njit(cache=True, inline="always")
def _base_at(table, t):
    """(ωx, ωy, ωz, ωx', ωy', ωz') of the base at t: the table's rows interpolated
    linearly, held beyond its ends (as ``table_value``, with one search for six columns)."""
    n = table.shape[0]
    j = np.searchsorted(table[:, 0], t, side="right") - 1
    if j < 0:
        j, f = 0, 0.0
    elif j >= n - 1:
        j, f = n - 1, 0.0
    else:
        f = (t - table[j, 0]) / (table[j + 1, 0] - table[j, 0])
    k = min(j + 1, n - 1)
    return (table[j, 1] + f * (table[k, 1] - table[j, 1]),
            table[j, 2] + f * (table[k, 2] - table[j, 2]),
            table[j, 3] + f * (table[k, 3] - table[j, 3]),
            table[j, 4] + f * (table[k, 4] - table[j, 4]),
            table[j, 5] + f * (table[k, 5] - table[j, 5]),
            table[j, 6] + f * (table[k, 6] - table[j, 6]))


@njit(cache=True, inline="always")
def _gyros(plant, th_a, th_e, rate_a, rate_e, wx, wy, wz):
    """The inertial rates the two gyros measure (without their sensor errors)."""
    r_a, q_e = gyro_rates(th_a, th_e, rate_a, rate_e, wx, wy, wz)
    if plant.xel_gyro != 0.0:
        _, r_e = los_rates(th_a, th_e, rate_a, rate_e, wx, wy, wz)
        return r_e / math.cos(th_e), q_e
    return r_a, q_e


@njit(cache=True, inline="always")
def _tracked_angles(q0, q1, q2, q3, th_a, th_e, yd_a, yd_e):
    """The angles a video tracker gives (``plant.tracker``): each reference plus the LOS
    pointing error about that axis, err_xel / cos θe for azimuth and err_el for elevation
    (eq. G14: the error is LOS − target, positive to starboard and up)."""
    ce = math.cos(yd_e)
    el, xel = los_error(q0, q1, q2, q3, th_a, th_e, ce * math.cos(yd_a), ce * math.sin(yd_a),
                        -math.sin(yd_e))
    return yd_a + xel / math.cos(th_e), yd_e + el


@njit(cache=True, inline="always")
def _axis_signals(ideal, sig, t):
    if ideal:
        yd, yd1, yd2 = reference_at(sig.ref_kind, sig.ref_params, sig.ref_table, t)
    else:
        yd = yd1 = yd2 = 0.0
    return yd, yd1, yd2, disturbance_at(sig.dist_params, sig.dist_table, t)


@njit(cache=True, inline="always")
def _law(W, offset, cp, theta, omega, sig, xc, dxc, rlc, out):
    """One axis's controller in ideal mode: its states from W at ``offset``, their rates
    into W; (U, s, F̂) into out."""
    yd, yd1, yd2, _ = sig
    for i in range(xc.size):
        xc[i] = W[_XS, offset + i]
    u, _, s, f_hat = _evaluate(cp.params, xc, theta, omega, yd, yd1, yd2, dxc, rlc)
    for i in range(xc.size):
        W[_F, offset + i] = dxc[i]
        W[_RL, offset + i] = rlc[i]
    out[3], out[4] = s, f_hat
    return u


@njit(cache=True, inline="always")
def _azel_rates(W, ideal, ua_hold, ue_hold, plant, cps, sig_a, sig_e, base, xca, xce, dxc,
                rlc, out_a, out_e, out_s):
    """W[_F] = Y', W[_RL] = relaxation rates at Y = W[_XS] (eq. G10, G12, quaternion)."""
    Pa, Pe, G = plant.az, plant.el, plant.gimbal
    th_a, th_e, z_a, z_e = W[_XS, 0], W[_XS, 1], W[_XS, 4], W[_XS, 5]
    ja, je, dja = azel_inertia(th_e, G)
    rate_a = (W[_XS, 2] - Pa.mu * Pa.sigma1 * z_a) / ja
    rate_e = (W[_XS, 3] - Pe.mu * Pe.sigma1 * z_e) / je
    wx, wy, wz, wxd, wyd, wzd = base
    g_a, g_e = _gyros(plant, th_a, th_e, rate_a, rate_e, wx, wy, wz)
    if ideal:
        n = xca.size
        ang_a, ang_e = W[_XS, 6], W[_XS, 7]
        if plant.tracker != 0.0:
            ang_a, ang_e = _tracked_angles(W[_XS, 8], W[_XS, 9], W[_XS, 10], W[_XS, 11], th_a,
                                           th_e, sig_a[0], sig_e[0])
        ua = _law(W, N_AZEL, cps.az, ang_a, g_a, sig_a, xca, dxc, rlc, out_a)
        ue = _law(W, N_AZEL + n, cps.el, ang_e, g_e, sig_e, xce, dxc, rlc, out_e)
    else:
        ua, ue = ua_hold, ue_hold
    dpa, dza, ffa, aa = momentum_rates(z_a, rate_a, ua, sig_a[3], Pa)
    dpe, dze, ffe, ae = momentum_rates(z_e, rate_e, ue, sig_e[3], Pe)
    tau_a, tau_e = azel_coupling(th_a, th_e, rate_a, rate_e, wx, wy, wz, wxd, wyd, wzd, G)
    W[_F, 0], W[_F, 1] = rate_a, rate_e
    W[_F, 2] = dpa + tau_a + dja * rate_e * rate_a
    W[_F, 3] = dpe + tau_e
    W[_F, 4], W[_F, 5] = dza, dze
    W[_F, 6], W[_F, 7] = g_a, g_e
    dq = attitude_rates(W[_XS, 8], W[_XS, 9], W[_XS, 10], W[_XS, 11], wx, wy, wz)
    for i in range(4):
        W[_F, 8 + i] = dq[i]
    for i in range(N_AZEL):
        W[_RL, i] = 0.0
    W[_RL, 4], W[_RL, 5] = aa, ae
    for out, u, ff, sig, g in ((out_a, ua, ffa, sig_a, g_a), (out_e, ue, ffe, sig_e, g_e)):
        out[0], out[1], out[2] = u, ff, sig[3]
        out[5], out[6], out[7] = sig[0], sig[1], sig[2]
        out[8] = g
    for i in range(6):
        out_s[i] = base[i]


@njit(cache=True, inline="always")
def _azel_start(X, t, ideal, ua, ue, plant, cps, signals, W, xca, xce, dxc, rlc, out_a,
                out_e, out_s):
    """Stage 1: Y = X with the momenta for the rates, rates at (t, Y), values into out."""
    ja, je, _ = azel_inertia(X[1], plant.gimbal)
    for i in range(X.size):
        W[_Y, i] = X[i]
    W[_Y, 2] = ja * X[2] + plant.az.mu * plant.az.sigma1 * X[4]
    W[_Y, 3] = je * X[3] + plant.el.mu * plant.el.sigma1 * X[5]
    for i in range(X.size):
        W[_XS, i] = W[_Y, i]
    _azel_rates(W, ideal, ua, ue, plant, cps, _axis_signals(ideal, signals.az, t),
                _axis_signals(ideal, signals.el, t), _base_at(plant.base, t), xca, xce, dxc,
                rlc, out_a, out_e, out_s)


@njit(cache=True, inline="always")
def _azel_advance(X, t, h, ideal, ua, ue, plant, cps, signals, W, xca, xce, dxc, rlc, ta, te,
                  ts_):
    """Stages 2–4 of the ETDRK4 step begun by :func:`_azel_start` (as the one-axis
    engine's ``_advance``: stages 2 and 3 share the signals at t + h/2), then the rates
    back from the momenta at the new θe."""
    n = X.size
    etd_first_stage(W, n, h)
    tt = t + 0.5 * h
    sig_a, sig_e = _axis_signals(ideal, signals.az, tt), _axis_signals(ideal, signals.el, tt)
    base = _base_at(plant.base, tt)
    for stage in range(2, 5):
        if stage == 4:
            sig_a = _axis_signals(ideal, signals.az, t + h)
            sig_e = _axis_signals(ideal, signals.el, t + h)
            base = _base_at(plant.base, t + h)
        _azel_rates(W, ideal, ua, ue, plant, cps, sig_a, sig_e, base, xca, xce, dxc, rlc, ta,
                    te, ts_)
        etd_stage(W, n, stage, X)
    ja, je, _ = azel_inertia(X[1], plant.gimbal)
    X[2] = (X[2] - plant.az.mu * plant.az.sigma1 * X[4]) / ja
    X[3] = (X[3] - plant.el.mu * plant.el.sigma1 * X[5]) / je


@njit(cache=True, _nrt=False)
def _azel_check(X, max_rate):
    for i in range(X.size):
        if not math.isfinite(X[i]):
            return NONFINITE
    if abs(X[2]) > max_rate or abs(X[3]) > max_rate:
        return TOO_FAST
    return OK


@njit(cache=True, _nrt=False)
def _azel_log(logs, row, t, X, xa, xe, out_a, out_e, out_s, meas):
    """Column ``row``: shared columns, then each axis's (``AXIS_COLUMNS`` + its states)."""
    yda, yde = out_a[5], out_e[5]
    ce = math.cos(yde)
    # the target: the inertial direction at the references' azimuth and elevation
    el, xel = los_error(X[8], X[9], X[10], X[11], X[0], X[1], ce * math.cos(yda),
                        ce * math.sin(yda), -math.sin(yde))
    wx, wy, wz = out_s[0], out_s[1], out_s[2]
    q_e, r_e = los_rates(X[0], X[1], X[2], X[3], wx, wy, wz)
    q_0, r_0 = los_rates(X[0], X[1], 0.0, 0.0, wx, wy, wz)
    shared = (t, el, xel, wx, wy, wz, q_e, r_e, q_0, r_0)
    for i in range(N_SHARED):
        logs[i, row] = shared[i]
    width = N_AXIS + xa.size
    for k in range(2):
        out, x, base = (out_a, xa, N_SHARED) if k == 0 else (out_e, xe, N_SHARED + width)
        values = (out[5], out[6], out[7], X[k], X[6 + k], X[2 + k], out[8], X[4 + k], out[0],
                  out[1], out[2], meas[2 * k], meas[2 * k + 1], out[3], out[4])
        for i in range(N_AXIS):
            logs[base + i, row] = values[i]
        for i in range(x.size):
            logs[base + N_AXIS + i, row] = x[i]


@njit(cache=True, _nrt=False)
def _azel_clamp(cps, X, xa, xe):
    n = xa.size
    for i in range(n):
        xa[i] = X[N_AZEL + i]
        xe[i] = X[N_AZEL + n + i]
    clamp(xa, cps.az.lower, cps.az.upper)
    clamp(xe, cps.el.lower, cps.el.upper)
    for i in range(n):
        X[N_AZEL + i] = xa[i]
        X[N_AZEL + n + i] = xe[i]


@njit(cache=True, nogil=True)
def run_azel_ideal(X, plant, cps, signals, steps, logs):
    """Both continuous controllers (ideal mode). Returns (rows, status, time reached)."""
    n = (X.size - N_AZEL) // 2
    return _azel_ideal_loop(X, plant, cps, signals, steps, logs, np.zeros((_W_ROWS, X.size)),
                            np.zeros(n), np.zeros(n), np.zeros(n), np.zeros(n),
                            np.zeros(_AXIS_OUT), np.zeros(_AXIS_OUT), np.zeros(_SHARED_OUT),
                            np.zeros(_AXIS_OUT), np.zeros(_AXIS_OUT), np.zeros(_SHARED_OUT),
                            np.zeros(4))


@njit(cache=True, _nrt=False)
def _azel_ideal_loop(X, plant, cps, signals, steps, logs, W, xa, xe, dxc, rlc, out_a, out_e,
                     out_s, ta, te, ts_, meas):
    h, n_steps, log_every = steps.h, steps.count, steps.log_every
    row = 0
    for k in range(n_steps + 1):
        t = k * h
        logging = k % log_every == 0 and row < logs.shape[1]
        if logging or k < n_steps:
            _azel_start(X, t, True, 0.0, 0.0, plant, cps, signals, W, xa, xe, dxc, rlc, out_a,
                        out_e, out_s)
        if logging:
            meas[0], meas[1], meas[2], meas[3] = X[6], out_a[8], X[7], out_e[8]
            _azel_log(logs, row, t, X, xa, xe, out_a, out_e, out_s, meas)
            row += 1
        if k == n_steps:
            break
        _azel_advance(X, t, h, True, 0.0, 0.0, plant, cps, signals, W, xa, xe, dxc, rlc, ta,
                      te, ts_)
        _azel_clamp(cps, X, xa, xe)
        status = _azel_check(X, steps.max_rate)
        if status != OK:
            return row, status, t + h
        if k % STOP_EVERY_STEPS == STOP_EVERY_STEPS - 1 and steps.stop[0] != 0:
            return row, INTERRUPTED, t + h
    return row, OK, n_steps * h


@njit(cache=True, inline="always")
def _measure(k, axis, sensors, rig, est, angle_true, inertial_angle, tracked, inertial_rate,
             gyro_state, u_prev, ts, tracker):
    """(angle, rate) the controller of ``axis`` (0 az, 1 el) reads at sample k (rig mode):
    the tracker's angle with the rig's angle noise, or the quantised encoder angle plus
    the base's share from the navigation solution."""
    if tracker:
        angle = tracked + rig.noise[k]
    else:
        angle = angle_true + rig.noise[k]
        if rig.resolution > 0.0:
            angle = rig.resolution * math.floor(angle / rig.resolution + 0.5)
        angle += inertial_angle - angle_true  # the base's share, from the navigation solution
    encoder_rate = estimate_rate(rig.est_kind, rig.est_params, est, k, angle, ts, u_prev)
    if sensors.rate_source == RATE_ENCODER:
        return angle, encoder_rate
    # gyro: first-order response (α = 1 − exp(−2π f_b Ts)), bias, white noise, counts
    alpha, bias, count = sensors.gyro[axis, 0], sensors.gyro[axis, 1], sensors.gyro[axis, 2]
    if k == 0:
        gyro_state[axis] = inertial_rate
    else:
        gyro_state[axis] += alpha * (inertial_rate - gyro_state[axis])
    rate = gyro_state[axis] + bias + sensors.gyro_noise[axis, k]
    if count > 0.0:
        rate = count * math.floor(rate / count + 0.5)
    if sensors.rate_source == RATE_GYRO:
        return angle, rate
    return angle, sensors.blend * rate + (1.0 - sensors.blend) * encoder_rate


@njit(cache=True, nogil=True)
def run_azel_rig(X, plant, cps, signals, steps, rig_a, rig_e, sensors, logs):
    """Both controllers sampled with ZOH (rig mode). Returns (rows, status, failure time)."""
    n = (X.size - N_AZEL) // 2
    return _azel_rig_loop(X, plant, cps, signals, steps, rig_a, rig_e, sensors, logs,
                          np.zeros((_W_ROWS, N_AZEL)), np.zeros(N_AZEL), np.zeros(n),
                          np.zeros(n), np.zeros(n), np.zeros(n), np.zeros(n), np.zeros(n),
                          np.zeros(MEMORY), np.zeros(MEMORY), np.zeros(_AXIS_OUT),
                          np.zeros(_AXIS_OUT), np.zeros(_SHARED_OUT), np.zeros(_AXIS_OUT),
                          np.zeros(_AXIS_OUT), np.zeros(_SHARED_OUT), np.zeros(4), np.zeros(2),
                          np.zeros(2))


@njit(cache=True, _nrt=False)
def _azel_rig_loop(X, plant, cps, signals, steps, rig_a, rig_e, sensors, logs, W, Xp, xa, xe,
                   la, le, dxc, rlc, est_a, est_e, out_a, out_e, out_s, ta, te, ts_, meas,
                   gyro_state, u_pending):
    n = xa.size
    for i in range(n):
        xa[i] = X[N_AZEL + i]
        xe[i] = X[N_AZEL + n + i]
    for i in range(N_AZEL):
        Xp[i] = X[i]
    ts, substeps = rig_a.ts, rig_a.substeps
    h = ts / substeps
    sa, se = signals.az, signals.el
    ua = ue = 0.0
    row = 0
    step = 0
    status = OK
    t_end = steps.count * ts
    tracker = plant.tracker != 0.0
    for k in range(steps.count):
        t = k * ts
        wx, wy, wz, _, _, _ = _base_at(plant.base, t)
        g_a, g_e = _gyros(plant, Xp[0], Xp[1], Xp[2], Xp[3], wx, wy, wz)
        yda, yda1, yda2 = reference_at(sa.ref_kind, sa.ref_params, sa.ref_table, t)
        yde, yde1, yde2 = reference_at(se.ref_kind, se.ref_params, se.ref_table, t)
        tr_a = tr_e = 0.0
        if tracker:
            tr_a, tr_e = _tracked_angles(Xp[8], Xp[9], Xp[10], Xp[11], Xp[0], Xp[1], yda, yde)
        meas[0], meas[1] = _measure(k, 0, sensors, rig_a, est_a, Xp[0], Xp[6], tr_a, g_a,
                                    gyro_state, ua, ts, tracker)
        meas[2], meas[3] = _measure(k, 1, sensors, rig_e, est_e, Xp[1], Xp[7], tr_e, g_e,
                                    gyro_state, ue, ts, tracker)
        for i in range(n):
            la[i] = xa[i]
            le[i] = xe[i]
        new_a, _, s_a, f_a = sample_update(cps.az, xa, meas[0], meas[1], yda, yda1, yda2, ts,
                                           dxc, rlc)
        new_e, _, s_e, f_e = sample_update(cps.el, xe, meas[2], meas[3], yde, yde1, yde2, ts,
                                           dxc, rlc)
        if rig_a.delay:
            ua, u_pending[0] = u_pending[0], new_a
            ue, u_pending[1] = u_pending[1], new_e
        else:
            ua, ue = new_a, new_e
        for j in range(substeps):
            tj = t + j * h
            _azel_start(Xp, tj, False, ua, ue, plant, cps, signals, W, xa, xe, dxc, rlc, out_a,
                        out_e, out_s)
            if step % steps.log_every == 0 and row < logs.shape[1]:
                out_a[3], out_a[4], out_e[3], out_e[4] = s_a, f_a, s_e, f_e
                out_a[5], out_a[6], out_a[7] = reference_at(sa.ref_kind, sa.ref_params,
                                                            sa.ref_table, tj)
                out_e[5], out_e[6], out_e[7] = reference_at(se.ref_kind, se.ref_params,
                                                            se.ref_table, tj)
                _azel_log(logs, row, tj, Xp, la, le, out_a, out_e, out_s, meas)
                row += 1
            _azel_advance(Xp, tj, h, False, ua, ue, plant, cps, signals, W, xa, xe, dxc, rlc,
                          ta, te, ts_)
            step += 1
            status = _azel_check(Xp, steps.max_rate)
            if status != OK:
                t_end = tj + h
                break
        if status == OK and k % STOP_EVERY_SAMPLES == STOP_EVERY_SAMPLES - 1 \
                and steps.stop[0] != 0:
            status, t_end = INTERRUPTED, t + ts
        if status != OK:
            break
    for i in range(N_AZEL):
        X[i] = Xp[i]
    for i in range(n):
        X[N_AZEL + i] = xa[i]
        X[N_AZEL + n + i] = xe[i]
    return row, status, t_end
