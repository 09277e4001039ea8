"""The two-axis engine: an azimuth-over-elevation gimbal on a moving base (docs/gimbal.md).

It steps by the ETDRK4 of :mod:`eots.sim.etdrk4` and, like :mod:`eots.sim.engine`, calls
the law by the address in each axis's ``ControllerInputs`` (the same kind on both axes,
each with its own gains): compiled once for every controller kind.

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

Performance (docs/gimbal.md §10), besides the one-axis engine's measures: the sines and
cosines of θa, θe are computed once per stage for every gimbal kernel (their ``*_sc``
forms), and the step's end hands those of the new angles to the next step's start; the
tables are searched by ``waveforms.table_row`` (a linear guess on evenly spaced rows);
the values a logged row needs are written at the logged stages only. In rig mode, where
X is the plant's 12 states and U is held, the gimbal is the second instance of the plant
interface of :mod:`eots.sim.etdrk4` (``_gimbal_*``: the one-axis plant is the first), so
a step runs on 12-tuples instead of W's rows, and the stage-4 inputs of one step serve the
next step's start when its time is the same number. All of it leaves the arithmetic, and
so every result, unchanged.
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit

from eots.control.discrete import clamp
from eots.model.axis import momentum_rates
from eots.model.gimbal import (
    attitude_rates,
    coupling_sc,
    gyro_rates_sc,
    inertia_sc,
    los_error_sc,
    los_rates_sc,
)
from eots.sim import etdrk4 as etd
from eots.sim.engine import _law, sample_update
from eots.sim.rate_estimators import MEMORY, estimate_rate
from eots.sim.rig_sample import plant_over_sample
from eots.sim.status import (
    INTERRUPTED,
    NONFINITE,
    OK,
    STOP_EVERY_STEPS,
    TOO_FAST,
    after_sample,
    stop_asked,
)
from eots.sim.waveforms import (
    disturbance_at,
    disturbance_sample,
    reference_at,
    reference_sample,
    table_at,
    table_lerp,
)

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
    """(ωx, ωy, ωz, ωx', ωy', ωz') of the base at t: ``waveforms.table_value`` of the
    table's six columns, with one search."""
    j, between = table_at(table, t)
    if not between:
        return table[j, 1], table[j, 2], table[j, 3], table[j, 4], table[j, 5], table[j, 6]
    return (table_lerp(table, j, 1, t), table_lerp(table, j, 2, t), table_lerp(table, j, 3, t),
            table_lerp(table, j, 4, t), table_lerp(table, j, 5, t), table_lerp(table, j, 6, t))


@njit(cache=True, inline="always")
def _azel_trig(th_a, th_e):
    """(sin θa, cos θa, sin θe, cos θe), computed once per stage for every gimbal kernel."""
    return math.sin(th_a), math.cos(th_a), math.sin(th_e), math.cos(th_e)


@njit(cache=True, inline="always")
def _gyros(plant, trig, rate_a, rate_e, wx, wy, wz):
    """The inertial rates the two gyros measure (without their sensor errors)."""
    sa, ca, se, ce = trig
    r_a, q_e = gyro_rates_sc(sa, ca, rate_a, rate_e, wx, wy, wz)
    if plant.xel_gyro != 0.0:
        _, r_e = los_rates_sc(sa, ca, se, ce, rate_a, rate_e, wx, wy, wz)
        return r_e / ce, q_e
    return r_a, q_e


@njit(cache=True, error_model="numpy")
def _tracked_angles(q0, q1, q2, q3, trig, yd_a, yd_e):
    """The angles a video tracker gives (``plant.tracker``): each reference plus the LOS
    pointing error about that axis, err_xel / cos θe for azimuth and err_el for elevation
    (eq. G14: the error is LOS − target, positive to starboard and up)."""
    sa, ca, se, ce = trig
    cd = math.cos(yd_e)
    el, xel = los_error_sc(q0, q1, q2, q3, sa, ca, se, ce, cd * math.cos(yd_a),
                           cd * math.sin(yd_a), -math.sin(yd_e))
    return yd_a + xel / ce, yd_e + el


@njit(cache=True, inline="always")
def _axis_signals(sig, t):
    """(yd, yd', yd'', Δ) of one axis at t."""
    yd, yd1, yd2 = reference_at(sig.ref_kind, sig.ref_params, sig.ref_table, t)
    return yd, yd1, yd2, disturbance_at(sig.dist_params, sig.dist_table, t)


@njit(cache=True, inline="always")
def _azel_signals_at(signals, base, t):
    """Both axes' (yd, yd', yd'', Δ) and the base motion at t (ideal mode)."""
    return _axis_signals(signals.az, t), _axis_signals(signals.el, t), _base_at(base, t)


@njit(cache=True, inline="always")
def _azel_kinematics(plant, trig, y, base):
    """(θa', θe', the two gyros' rates, dJ_a/dθe) at the plant states y (a 12-tuple in Y's
    variables, momenta for the rates; eq. G10) under the base rates ``base``."""
    Pa, Pe = plant.az, plant.el
    ja, je, dja = inertia_sc(trig[2], trig[3], plant.gimbal)
    rate_a = (y[2] - Pa.mu * Pa.sigma1 * y[4]) / ja
    rate_e = (y[3] - Pe.mu * Pe.sigma1 * y[5]) / je
    g_a, g_e = _gyros(plant, trig, rate_a, rate_e, base[0], base[1], base[2])
    return rate_a, rate_e, g_a, g_e, dja


@njit(cache=True, inline="always")
def _azel_dynamics(plant, trig, y, kin, ua, ue, delta_a, delta_e, base):
    """(Y' as a 12-tuple, the bristles' relaxation rates a_a, a_e, the frictions F_a, F_e)
    at y under the voltages ua, ue (eq. G10, G12, the quaternion's q' = ½ q ⊗ ω);
    ``kin`` is :func:`_azel_kinematics` at y."""
    rate_a, rate_e, g_a, g_e, dja = kin
    wx, wy, wz, wxd, wyd, wzd = base
    dpa, dza, ffa, aa = momentum_rates(y[4], rate_a, ua, delta_a, plant.az)
    dpe, dze, ffe, ae = momentum_rates(y[5], rate_e, ue, delta_e, plant.el)
    tau_a, tau_e = coupling_sc(trig[0], trig[1], trig[2], trig[3], rate_a, rate_e, wx, wy, wz,
                               wxd, wyd, wzd, plant.gimbal)
    dq0, dq1, dq2, dq3 = attitude_rates(y[8], y[9], y[10], y[11], wx, wy, wz)
    dy = (rate_a, rate_e, dpa + tau_a + dja * rate_e * rate_a, dpe + tau_e, dza, dze, g_a, g_e,
          dq0, dq1, dq2, dq3)
    return dy, aa, ae, ffa, ffe


@njit(cache=True, error_model="numpy")
def _log_values(out_a, out_e, out_s, at, u, ff, g, s, f_hat):
    """The values a logged row takes from a stage-1 evaluation: per axis (a pair for each
    argument) into out_a, out_e, the base motion into out_s."""
    for k in range(2):
        out, sig = (out_a, at[0]) if k == 0 else (out_e, at[1])
        out[0], out[1], out[2] = u[k], ff[k], sig[3]
        out[3], out[4] = s[k], f_hat[k]
        out[5], out[6], out[7] = sig[0], sig[1], sig[2]
        out[8] = g[k]
    for i in range(6):
        out_s[i] = at[2][i]


@njit(cache=True, inline="always")
def _state_row(W, r):
    """W[r, 0:12] as a tuple."""
    return (W[r, 0], W[r, 1], W[r, 2], W[r, 3], W[r, 4], W[r, 5], W[r, 6], W[r, 7], W[r, 8],
            W[r, 9], W[r, 10], W[r, 11])


@njit(cache=True, inline="always")
def _azel_rates(W, log, plant, cps, at, trig, xca, xce, dxc, rlc, out_a, out_e, out_s):
    """W[etd.F] = Y', W[etd.RL] = relaxation rates at Y = W[etd.XS] in ideal mode (both laws
    inside), with ``at`` the signals and base motion (:func:`_azel_signals_at`) and
    ``trig`` the sines and cosines of θa = W[etd.XS, 0], θe = W[etd.XS, 1]; the values a
    row logs into out_a, out_e, out_s if ``log``. W[etd.RL, 0:12] but the bristles' stay 0
    from the allocation."""
    sig_a, sig_e, base = at
    y = _state_row(W, etd.XS)
    kin = _azel_kinematics(plant, trig, y, base)
    g_a, g_e = kin[2], kin[3]
    ang_a, ang_e = y[6], y[7]
    if plant.tracker != 0.0:
        ang_a, ang_e = _tracked_angles(y[8], y[9], y[10], y[11], trig, sig_a[0], sig_e[0])
    ua = s_a = f_a = ue = s_e = f_e = 0.0
    for k in range(2):  # one call of the law: compiled once, not once per axis
        if k == 0:
            cp, ang, g, sig, xc, offset = cps.az, ang_a, g_a, sig_a, xca, N_AZEL
        else:
            cp, ang, g, sig, xc, offset = cps.el, ang_e, g_e, sig_e, xce, N_AZEL + xca.size
        u, s_k, f_k = _law(W, offset, cp, ang, g, sig, xc, dxc, rlc)
        if k == 0:
            ua, s_a, f_a = u, s_k, f_k
        else:
            ue, s_e, f_e = u, s_k, f_k
    dy, aa, ae, ffa, ffe = _azel_dynamics(plant, trig, y, kin, ua, ue, sig_a[3], sig_e[3], base)
    for i in range(N_AZEL):
        W[etd.F, i] = dy[i]
    W[etd.RL, 4], W[etd.RL, 5] = aa, ae
    if log:
        _log_values(out_a, out_e, out_s, at, (ua, ue), (ffa, ffe), (g_a, g_e), (s_a, s_e),
                    (f_a, f_e))


@njit(cache=True, inline="always")
def _rates_from_momenta(X, trig, plant):
    """X[2], X[3] from the momenta back to the rates, at the new θe (``trig`` of X[0:2])."""
    ja, je, _ = inertia_sc(trig[2], trig[3], plant.gimbal)
    X[2] = (X[2] - plant.az.mu * plant.az.sigma1 * X[4]) / ja
    X[3] = (X[3] - plant.el.mu * plant.el.sigma1 * X[5]) / je


@njit(cache=True, inline="always")
def _azel_load_start(X, trig, plant, W):
    """Stage 1's state: Y = X with the momenta for the rates, into W[etd.Y] and W[etd.XS]."""
    ja, je, _ = inertia_sc(trig[2], trig[3], plant.gimbal)
    for i in range(X.size):
        W[etd.Y, i] = X[i]
    W[etd.Y, 2] = ja * X[2] + plant.az.mu * plant.az.sigma1 * X[4]
    W[etd.Y, 3] = je * X[3] + plant.el.mu * plant.el.sigma1 * X[5]
    for i in range(X.size):
        W[etd.XS, i] = W[etd.Y, i]


_NO_SIGNALS = ((0.0, 0.0, 0.0, 0.0), (0.0, 0.0, 0.0, 0.0), (0.0, 0.0, 0.0, 0.0, 0.0, 0.0))
_NO_INPUTS = (0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0)  # the rig plant's, not evaluated yet


@njit(cache=True, inline="always")
def _azel_step(X, trig, t, h, last, log, row, logs, plant, cps, signals, W, xca, xce, dxc,
               rlc, out_a, out_e, out_s, meas, t_sig, at):
    """Stages 1..``last`` (4: a whole step; 1: the start alone, for the last row) of the
    ideal ETDRK4 step of size h from t, as the one-axis engine's ``_stages``: stage 1 loads
    Y from X (``trig`` of X[0], X[1]) and, if ``log``, writes log column ``row``; stages
    2 and 3 share the signals at t + h/2; after stage 4 the rates come back from the
    momenta. One call of :func:`_azel_rates`, so the law is compiled once per kernel. The
    signals of the last stage, (``t_sig``, ``at``), serve a stage at that very time.
    Returns (``trig`` of the new angles, t_sig, at)."""
    n = X.size
    for stage in range(1, last + 1):
        if stage == 1:
            _azel_load_start(X, trig, plant, W)
            tr = trig
        else:
            if stage == 2:
                etd.first_stage(W, n, h)
            tr = _azel_trig(W[etd.XS, 0], W[etd.XS, 1])
        ts = etd.stage_time(stage, t, h)
        if ts != t_sig:  # one call site: the references are compiled once too
            t_sig, at = ts, _azel_signals_at(signals, plant.base, ts)
        _azel_rates(W, log and stage == 1, plant, cps, at, tr, xca, xce, dxc, rlc, out_a,
                    out_e, out_s)
        if stage == 1 and log:
            meas[0], meas[1], meas[2], meas[3] = X[6], out_a[8], X[7], out_e[8]
            _azel_log(logs, row, t, X, trig, xca, xce, out_a, out_e, out_s, meas)
        if stage > 1:
            etd.stage(W, n, stage, X)
    if last < 4:
        return trig, t_sig, at
    trig = _azel_trig(X[0], X[1])
    _rates_from_momenta(X, trig, plant)
    return trig, t_sig, at


# The gimbal's plant (the 12 states alone) as an instance of etdrk4's plant interface,
# for the rig mode's plant step on tuples (U held); ctx = (plant, signals). Only the
# bristles relax (L0 = a_a, a_e); the ten other states step by classical RK4. The sines
# and cosines of θa, θe are the interface's per-stage values (``prepare``), and the step's
# end hands those of the new angles to the next step's start (docs/gimbal.md §10).
@njit(cache=True, inline="always")
def _gimbal_inputs(ctx, t):
    """(Δa, Δe, ωx, ωy, ωz, ωx', ωy', ωz') at t: the disturbance torques and the base."""
    plant, signals = ctx
    wx, wy, wz, wxd, wyd, wzd = _base_at(plant.base, t)
    return (disturbance_sample(signals.az.dist_params, signals.az.dist_table, t),
            disturbance_sample(signals.el.dist_params, signals.el.dist_table, t),
            wx, wy, wz, wxd, wyd, wzd)


@njit(cache=True, inline="always")
def _gimbal_load(ctx, X, trig):
    """Y from X: the momenta for the rates, at θe (``trig`` of X[0], X[1])."""
    plant = ctx[0]
    ja, je, _ = inertia_sc(trig[2], trig[3], plant.gimbal)
    return (X[0], X[1], ja * X[2] + plant.az.mu * plant.az.sigma1 * X[4],
            je * X[3] + plant.el.mu * plant.el.sigma1 * X[5], X[4], X[5], X[6], X[7], X[8],
            X[9], X[10], X[11])


@njit(cache=True, inline="always")
def _gimbal_prepare(ctx, y):
    """The sines and cosines of a stage's angles, for every gimbal kernel."""
    return _azel_trig(y[0], y[1])


@njit(cache=True, inline="always")
def _gimbal_rates(ctx, y, trig, sig, u):
    """(Y', L0, (F_a, F_e, the gyros' rates)) at the 12-tuple y under U = u = (ua, ue)."""
    plant = ctx[0]
    base = (sig[2], sig[3], sig[4], sig[5], sig[6], sig[7])
    kin = _azel_kinematics(plant, trig, y, base)
    dy, aa, ae, ffa, ffe = _azel_dynamics(plant, trig, y, kin, u[0], u[1], sig[0], sig[1],
                                          base)
    return (dy, (0.0, 0.0, 0.0, 0.0, aa, ae, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0),
            (ffa, ffe, kin[2], kin[3]))


@njit(cache=True, inline="always")
def _gimbal_store(ctx, X, x):
    """X from Y's variables x: the rates back from the momenta at the new θe; returns the
    new angles' sines and cosines."""
    for i in range(N_AZEL):
        X[i] = x[i]
    trig = _azel_trig(X[0], X[1])
    _rates_from_momenta(X, trig, ctx[0])
    return trig


@njit(cache=True, _nrt=False, error_model="numpy")
def _azel_check(X, max_rate):
    for i in range(X.size):
        if not math.isfinite(X[i]):
            return NONFINITE
    if abs(X[2]) > max_rate or abs(X[3]) > max_rate:
        return TOO_FAST
    return OK


@njit(cache=True, _nrt=False, error_model="numpy")
def _azel_log(logs, row, t, X, trig, xa, xe, out_a, out_e, out_s, meas):
    """Column ``row``: shared columns, then each axis's (``AXIS_COLUMNS`` + its states);
    ``trig`` is :func:`_azel_trig` of X[0], X[1]."""
    yda, yde = out_a[5], out_e[5]
    cd = math.cos(yde)
    sa, ca, se, ce = trig
    # the target: the inertial direction at the references' azimuth and elevation
    el, xel = los_error_sc(X[8], X[9], X[10], X[11], sa, ca, se, ce, cd * math.cos(yda),
                           cd * math.sin(yda), -math.sin(yde))
    wx, wy, wz = out_s[0], out_s[1], out_s[2]
    q_e, r_e = los_rates_sc(sa, ca, se, ce, X[2], X[3], wx, wy, wz)
    q_0, r_0 = los_rates_sc(sa, ca, se, ce, 0.0, 0.0, wx, wy, wz)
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


@njit(cache=True, inline="always")
def _gimbal_check(ctx, X, max_rate):
    """:func:`_azel_check` in the plant interface's form (:mod:`eots.sim.rig_sample`)."""
    return _azel_check(X, max_rate)


@njit(cache=True, inline="always")
def _gimbal_record(rec, j, tj, Xp, trig, start, row, step):
    """The rig loop's record of a plant step's start (:mod:`eots.sim.rig_sample`): the
    logged row on the log grid. ``rec`` = (logs, log_every, the states each axis's held U
    was computed from, out_a, out_e, out_s, meas, U, (s, F̂) of both axes, both axes'
    references at the sample, both axes' signals)."""
    logs, log_every, la, le, out_a, out_e, out_s, meas, u, sf, ref_a, ref_e, sa, se = rec
    if step % log_every != 0 or row >= logs.shape[1]:
        return row
    sig, extra = start[3], start[4]
    at = ((0.0, 0.0, 0.0, sig[0]), (0.0, 0.0, 0.0, sig[1]),
          (sig[2], sig[3], sig[4], sig[5], sig[6], sig[7]))
    _log_values(out_a, out_e, out_s, at, u, (extra[0], extra[1]), (extra[2], extra[3]),
                (sf[0], sf[2]), (sf[1], sf[3]))
    if j == 0:  # tj is t: the sample's references
        out_a[5], out_a[6], out_a[7] = ref_a
        out_e[5], out_e[6], out_e[7] = ref_e
    else:
        out_a[5], out_a[6], out_a[7] = reference_sample(sa.ref_kind, sa.ref_params,
                                                        sa.ref_table, tj)
        out_e[5], out_e[6], out_e[7] = reference_sample(se.ref_kind, se.ref_params,
                                                        se.ref_table, tj)
    _azel_log(logs, row, tj, Xp, trig, la, le, out_a, out_e, out_s, meas)
    return row + 1


@njit(cache=True, _nrt=False, error_model="numpy")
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


@njit(cache=True, nogil=True, error_model="numpy")
def run_azel_ideal(X, plant, cps, signals, steps, logs):
    """Both continuous controllers (ideal mode). Returns (rows, status, time reached)."""
    n = (X.size - N_AZEL) // 2
    return _azel_ideal_loop(X, plant, cps, signals, steps, logs, np.zeros((etd.ROWS, X.size)),
                            np.zeros(n), np.zeros(n), np.zeros(n),
                            np.zeros(n), np.zeros(_AXIS_OUT), np.zeros(_AXIS_OUT),
                            np.zeros(_SHARED_OUT), np.zeros(4))


@njit(cache=True, _nrt=False, error_model="numpy")
def _azel_ideal_loop(X, plant, cps, signals, steps, logs, W, xa, xe, dxc, rlc, out_a,
                     out_e, out_s, meas):
    h, n_steps, log_every = steps.h, steps.count, steps.log_every
    row = 0
    trig = _azel_trig(X[0], X[1])
    t_sig, at = math.nan, _NO_SIGNALS  # the signals of the last stage (none yet)
    for k in range(n_steps + 1):
        t = k * h
        logging = k % log_every == 0 and row < logs.shape[1]
        if k == n_steps and not logging:
            break
        trig, t_sig, at = _azel_step(X, trig, t, h, 1 if k == n_steps else 4, logging, row,
                                     logs, plant, cps, signals, W, xa, xe, dxc, rlc, out_a,
                                     out_e, out_s, meas, t_sig, at)
        if logging:
            row += 1
        if k == n_steps:
            break
        _azel_clamp(cps, X, xa, xe)
        status = _azel_check(X, steps.max_rate)
        if status != OK:
            return row, status, t + h
        if stop_asked(k, STOP_EVERY_STEPS, steps.stop):
            return row, INTERRUPTED, t + h
    return row, OK, n_steps * h


@njit(cache=True, error_model="numpy")
def _measure(k, axis, sensors, rig, est, angle_true, inertial_angle, tracked, inertial_rate,
             gyro_state, u_prev, ts, tracker):
    """(angle, rate) the controller of ``axis`` (0 az, 1 el) reads at sample k (rig mode).

    The angle: the tracker's with the rig's angle noise; or the quantised encoder angle
    plus the base's share from the navigation solution, taken as exact; or
    (``sensors.gyro_angle``) the gyro-held angle, the sum of the measured gyro rates
    times Ts from the true inertial angle at t = 0, which drifts with the gyro's noise
    and bias (docs/gimbal.md §4). ``gyro_state`` = [filter az, el, held angle az, el].
    """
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
    if sensors.gyro_angle != 0.0:
        if k == 0:
            gyro_state[2 + axis] = inertial_angle
        angle = gyro_state[2 + axis]  # the rates of samples 0 … k − 1, integrated
        gyro_state[2 + axis] += ts * rate
    if sensors.rate_source == RATE_GYRO:
        return angle, rate
    return angle, sensors.blend * rate + (1.0 - sensors.blend) * encoder_rate


@njit(cache=True, nogil=True, error_model="numpy")
def run_azel_rig(X, plant, cps, signals, steps, rig_a, rig_e, sensors, logs):
    """Both controllers sampled with ZOH (rig mode). Returns (rows, status, failure time)."""
    n = (X.size - N_AZEL) // 2
    return _azel_rig_loop(X, plant, cps, signals, steps, rig_a, rig_e, sensors, logs,
                          np.zeros(N_AZEL),
                          np.zeros(n), np.zeros(n), np.zeros(n), np.zeros(n), np.zeros(n),
                          np.zeros(n), np.zeros(MEMORY), np.zeros(MEMORY), np.zeros(_AXIS_OUT),
                          np.zeros(_AXIS_OUT), np.zeros(_SHARED_OUT), np.zeros(4), np.zeros(4),
                          np.zeros(2))


@njit(cache=True, _nrt=False, error_model="numpy")
def _azel_rig_loop(X, plant, cps, signals, steps, rig_a, rig_e, sensors, logs, Xp,
                   xa, xe, la, le, dxc, rlc, est_a, est_e, out_a, out_e, out_s, meas,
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
    trig = _azel_trig(Xp[0], Xp[1])
    ctx = (plant, signals)
    t_sig, sig = math.nan, _NO_INPUTS  # the inputs of the last stage (none yet)
    for k in range(steps.count):
        t = k * ts
        wx, wy, wz, _, _, _ = _base_at(plant.base, t)
        g_a, g_e = _gyros(plant, trig, Xp[2], Xp[3], wx, wy, wz)
        yda, yda1, yda2 = reference_sample(sa.ref_kind, sa.ref_params, sa.ref_table, t)
        yde, yde1, yde2 = reference_sample(se.ref_kind, se.ref_params, se.ref_table, t)
        tr_a = tr_e = 0.0
        if tracker:
            tr_a, tr_e = _tracked_angles(Xp[8], Xp[9], Xp[10], Xp[11], trig, yda, yde)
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
        rec = (logs, steps.log_every, la, le, out_a, out_e, out_s, meas, (ua, ue),
               (s_a, f_a, s_e, f_e), (yda, yda1, yda2), (yde, yde1, yde2), sa, se)
        status, t_reached, trig, t_sig, sig, step, row = plant_over_sample(
            _gimbal_inputs, _gimbal_load, _gimbal_prepare, _gimbal_rates, _gimbal_store,
            _gimbal_record, _gimbal_check, ctx, Xp, trig, t, h, substeps, (ua, ue), t_sig, sig,
            rec, step, row, steps.max_rate)
        status, t_end = after_sample(status, t_reached, t_end, k, t, ts, steps.stop)
        if status != OK:
            break
    for i in range(N_AZEL):
        X[i] = Xp[i]
    for i in range(n):
        X[N_AZEL + i] = xa[i]
        X[N_AZEL + n + i] = xe[i]
    return row, status, t_end
