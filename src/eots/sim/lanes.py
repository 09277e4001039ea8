"""The one-axis rig plant step of many runs at once, in SIMD lanes (docs/numerics.md
"Lockstep batch").

The same ETDRK4 step as the engine's (:func:`eots.sim.etdrk4.plant_start`,
:func:`~eots.sim.etdrk4.plant_advance` with the ``engine._axis_*`` plant), the same
operations in the same order, laid out as structure of arrays: every quantity is a row
of a flat work array ``S``, lane q of row r at ``r * LANES + q``, and each stage is a few
loops over the active lanes 0..m−1. The arithmetic loops have no branches (both forms
of φ are computed, then selected; L0 = 0 by a select), so that LLVM vectorises them
across runs (AVX2: 4 doubles). The libm calls (the Stribeck exp, the weights' exp and
expm1, the disturbance's sin) cannot be vectorised without SVML: they sit in their own
scalar loops, with the engine's skips. ``LANES`` is a compile-time constant, so that LLVM
sees the rows apart (with a run-time stride it gives up on "too many memory checks").

numba emits neither fast-math nor FMA contraction, and a vector lane does each run's
operations in the same order: every lane gives the bits the run gives alone (held by
tests/test_lockstep.py). Only the one-axis plant has this layout; the two-axis gimbal
runs per run.
"""

from __future__ import annotations

import math

from numba import njit

from eots.model.friction import _EXP_UNDERFLOW
from eots.sim.engine import _part
from eots.sim.etdrk4 import _SERIES_BELOW, phi_series, weights
from eots.sim.status import NONFINITE, OK, TOO_FAST
from eots.sim.waveforms import disturbance_at, table_at

LANES = 16  # runs per lockstep group: the work array's row stride

# rows of S: the plant record (per lane: a campaign varies it), the state and its inputs,
# then the step's work (Y, rates, relaxation, weights, slopes, stage states)
(J, KT, KE, R, SIG0, SIG1, SIG2, FC, FS, WS, MU, NU,
 TH, OM, Z, U, DLT, FF, MAXR,
 Y0, Y1, Y2, F0, F1, F2, LZ, FZ, EX, HZ, E2Z, EMH, EMF, EZ, P1Z, FUZ, FABZ, FCZ,
 K10, K11, K12, K20, K21, K22, K30, K31, K32, A0, A1, A2, S0, S1, S2) = range(52)
ROWS = 52


@njit(cache=True, inline="always")
def _at(row, q):
    return row * LANES + q


@njit(cache=True, _nrt=False, error_model="numpy")
def disturbances(S, m, members, runs, dist_params, dist_table, t, shared, sines):
    """Δ(t) of lanes 0..m−1 into S[DLT], ``engine._axis_inputs``'s numbers (lane q is run
    ``runs[members[q]]`` of the Ragged inputs). ``shared``: every lane's sines have the
    same frequencies and phases and its table the same time column
    (:func:`same_disturbance_shape`; a Monte Carlo family draws amplitudes and noise
    seeds), so each sine and the table row are evaluated once for all lanes (``sines``
    a scratch array of one entry per sine); otherwise each lane evaluates its own."""
    if not shared:
        for q in range(m):
            i = runs[members[q]]
            S[_at(DLT, q)] = disturbance_at(_part(dist_params, i), _part(dist_table, i), t)
        return
    first = runs[members[0]]
    dp0, tab0 = _part(dist_params, first), _part(dist_table, first)
    for k in range(sines.size):
        sines[k] = math.sin(dp0[2 + 3 * k] * t + dp0[3 + 3 * k])
    rows = tab0.shape[0]
    j, between = (0, False) if rows == 0 else table_at(tab0, t)
    span = tab0[j + 1, 0] - tab0[j, 0] if between else 1.0
    since = t - tab0[j, 0] if between else 0.0
    pv, pat, tv, tat = dist_params.values, dist_params.at, dist_table.values, dist_table.at
    for q in range(m):  # disturbance_at's sums in its order, with the shared values
        i = runs[members[q]]
        p, r = pat[i], tat[i] + j
        d = pv[p]
        for k in range(sines.size):
            d += pv[p + 1 + 3 * k] * sines[k]
        if rows > 0:  # waveforms.table_value: table_lerp's numbers, or the held row
            d += (tv[r + 1, 1] - tv[r, 1]) / span * since + tv[r, 1] if between else tv[r, 1]
        S[_at(DLT, q)] = d


@njit(cache=True, inline="always")
def same_bits(a, b):
    """a and b are the same float, bit for bit: equal, and of one sign where both are zero
    (configurations hold no NaN)."""
    return a == b and math.copysign(1.0, a) == math.copysign(1.0, b)


@njit(cache=True, error_model="numpy")
def same_disturbance_shape(runs, dist_params, dist_table):
    """Whether runs ``runs`` have the same sine frequencies and phases and the same table
    time column (bit for bit, :func:`same_bits`): :func:`disturbances` may then share
    them."""
    dp0, tab0 = _part(dist_params, runs[0]), _part(dist_table, runs[0])
    for i in runs[1:]:
        dp, tab = _part(dist_params, i), _part(dist_table, i)
        if dp.size != dp0.size or tab.shape[0] != tab0.shape[0]:
            return False
        for k in range((dp.size - 1) // 3):
            if not (same_bits(dp[2 + 3 * k], dp0[2 + 3 * k])
                    and same_bits(dp[3 + 3 * k], dp0[3 + 3 * k])):
                return False
        for r in range(tab.shape[0]):
            if not same_bits(tab[r, 0], tab0[r, 0]):
                return False
    return True


@njit(cache=True, _nrt=False, error_model="numpy")
def rates(S, m):
    """``engine._axis_rates`` of lanes 0..m−1 at the stage state (p, z) = (S[S1], S[S2])
    under S[U] and S[DLT]: (ω, p', z') into S[F0..F2] and the relaxation rate
    a = |ω|/g(ω) into S[FZ] (eq. 1, 3–5, :func:`eots.model.axis.momentum_rates`). Every
    row a constant, so that LLVM sees them apart and vectorises the loops."""
    for q in range(m):
        om = (S[_at(S1, q)] - S[_at(MU, q)] * S[_at(SIG1, q)] * S[_at(S2, q)]) / S[_at(J, q)]
        r = om / S[_at(WS, q)]
        S[_at(F0, q)] = om
        S[_at(EX, q)] = r * r
    for q in range(m):  # scalar: libm exp, skipped where it underflows
        x = S[_at(EX, q)]
        S[_at(EX, q)] = math.exp(-x) if x < _EXP_UNDERFLOW else 0.0
    for q in range(m):
        om, z, s0 = S[_at(F0, q)], S[_at(S2, q)], S[_at(SIG0, q)]
        fc = S[_at(FC, q)]
        g = (fc + (S[_at(FS, q)] - fc) * S[_at(EX, q)]) / s0
        a = abs(om) / (math.inf if s0 == 0.0 else g)
        zdot = om - a * z
        mu, nu = S[_at(MU, q)], S[_at(NU, q)]
        S[_at(F2, q)] = zdot
        S[_at(F1, q)] = (S[_at(KT, q)] * (S[_at(U, q)] - S[_at(KE, q)] * om) / S[_at(R, q)]
                         - mu * s0 * z - nu * S[_at(SIG2, q)] * om - S[_at(DLT, q)])
        S[_at(FZ, q)] = a


@njit(cache=True, _nrt=False, error_model="numpy")
def friction(S, m):
    """F_f = μ (σ0 z + σ1 z') + ν σ2 ω of lanes 0..m−1 into S[FF], from the rates at the
    stage state (:func:`rates`): what a logged row takes from a step's start."""
    for q in range(m):
        om, z, zdot = S[_at(F0, q)], S[_at(S2, q)], S[_at(F2, q)]
        S[_at(FF, q)] = (S[_at(MU, q)] * (S[_at(SIG0, q)] * z + S[_at(SIG1, q)] * zdot)
                         + S[_at(NU, q)] * S[_at(SIG2, q)] * om)


@njit(cache=True, _nrt=False, error_model="numpy")
def load(S, m):
    """Y = (θ, p, z) of lanes 0..m−1 from (θ, ω, z) (``engine._axis_load``), also the
    stage state of stage 1."""
    for q in range(m):
        z = S[_at(Z, q)]
        th = S[_at(TH, q)]
        p = S[_at(J, q)] * S[_at(OM, q)] + S[_at(MU, q)] * S[_at(SIG1, q)] * z
        S[_at(Y0, q)], S[_at(Y1, q)], S[_at(Y2, q)] = th, p, z
        S[_at(S0, q)], S[_at(S1, q)], S[_at(S2, q)] = th, p, z


@njit(cache=True, _nrt=False, error_model="numpy")
def start_weights(S, m, h):
    """After the stage-1 rates: z's ETDRK4 weights from L0 = S[FZ] (:func:`etdrk4.weights`,
    branch-free), N(Y) and the stage-2 state a (:func:`etdrk4.first_stage`'s numbers)."""
    for q in range(m):
        lz = S[_at(FZ, q)]
        S[_at(LZ, q)] = lz
        S[_at(HZ, q)] = -lz * h
    for q in range(m):  # scalar: exp unless L0 = 0, expm1 where the closed forms are used
        z = S[_at(HZ, q)]
        S[_at(E2Z, q)] = math.exp(0.5 * z) if S[_at(LZ, q)] != 0.0 else 1.0
        S[_at(EMH, q)] = math.expm1(0.5 * z) if -(0.5 * z) >= _SERIES_BELOW else 0.0
        S[_at(EMF, q)] = math.expm1(z) if -z >= _SERIES_BELOW else 0.0
    for q in range(m):
        lz, z, e2 = S[_at(LZ, q)], S[_at(HZ, q)], S[_at(E2Z, q)]
        hz = 0.5 * z
        series_half, _, _ = phi_series(hz)
        half = series_half if -hz < _SERIES_BELOW else S[_at(EMH, q)] / hz
        q1, q2, q3 = phi_series(z)
        c1 = S[_at(EMF, q)] / z
        c2 = (c1 - 1.0) / z
        c3 = (c2 - 0.5) / z
        closed = -z >= _SERIES_BELOW
        p1 = c1 if closed else q1
        p2 = c2 if closed else q2
        p3 = c3 if closed else q3
        zero = lz == 0.0
        S[_at(EZ, q)] = 1.0 if zero else e2 * e2
        S[_at(E2Z, q)] = 1.0 if zero else e2
        S[_at(P1Z, q)] = 0.5 * h if zero else 0.5 * h * half
        S[_at(FUZ, q)] = h / 6.0 if zero else h * (p1 - 3.0 * p2 + 4.0 * p3)
        S[_at(FABZ, q)] = h / 3.0 if zero else h * (2.0 * p2 - 4.0 * p3)
        S[_at(FCZ, q)] = h / 6.0 if zero else h * (4.0 * p3 - p2)
    _, e2c, p1c, _, _, _ = weights(0.0, h)  # θ and p do not relax: RK4's constants
    for q in range(m):
        lz = S[_at(LZ, q)]
        k0 = S[_at(F0, q)] + 0.0 * S[_at(Y0, q)]
        k1 = S[_at(F1, q)] + 0.0 * S[_at(Y1, q)]
        k2 = S[_at(F2, q)] + lz * S[_at(Y2, q)]
        S[_at(K10, q)], S[_at(K11, q)], S[_at(K12, q)] = k0, k1, k2
        a0 = e2c * S[_at(Y0, q)] + p1c * k0
        a1 = e2c * S[_at(Y1, q)] + p1c * k1
        a2 = S[_at(E2Z, q)] * S[_at(Y2, q)] + S[_at(P1Z, q)] * k2
        S[_at(A0, q)], S[_at(A1, q)], S[_at(A2, q)] = a0, a1, a2
        S[_at(S0, q)], S[_at(S1, q)], S[_at(S2, q)] = a0, a1, a2


@njit(cache=True, inline="always")
def _slopes(S, q):
    """Lane q's N at the stage state S[S0..S2] from the rates in S[F0..F2]: f + L0 y, with
    L0 = 0 for θ and p (:func:`etdrk4.slope`'s numbers)."""
    return (S[_at(F0, q)] + 0.0 * S[_at(S0, q)], S[_at(F1, q)] + 0.0 * S[_at(S1, q)],
            S[_at(F2, q)] + S[_at(LZ, q)] * S[_at(S2, q)])


@njit(cache=True, _nrt=False, error_model="numpy")
def stage_b(S, m, h):
    """After stage 2's rates: N(a), then the stage state b (:func:`etdrk4.stage`'s
    numbers). Stages 2, 3, 4 are three functions, not one with a branch per stage: each
    loop is branch-free, and each is compiled once."""
    _, e2, p1, _, _, _ = weights(0.0, h)
    for q in range(m):
        n0, n1, n2 = _slopes(S, q)
        S[_at(K20, q)], S[_at(K21, q)], S[_at(K22, q)] = n0, n1, n2
        S[_at(S0, q)] = e2 * S[_at(Y0, q)] + p1 * n0
        S[_at(S1, q)] = e2 * S[_at(Y1, q)] + p1 * n1
        S[_at(S2, q)] = S[_at(E2Z, q)] * S[_at(Y2, q)] + S[_at(P1Z, q)] * n2


@njit(cache=True, _nrt=False, error_model="numpy")
def stage_c(S, m, h):
    """After stage 3's rates: N(b), then the stage state c."""
    _, e2, p1, _, _, _ = weights(0.0, h)
    for q in range(m):
        n0, n1, n2 = _slopes(S, q)
        S[_at(K30, q)], S[_at(K31, q)], S[_at(K32, q)] = n0, n1, n2
        S[_at(S0, q)] = e2 * S[_at(A0, q)] + p1 * (2.0 * n0 - S[_at(K10, q)])
        S[_at(S1, q)] = e2 * S[_at(A1, q)] + p1 * (2.0 * n1 - S[_at(K11, q)])
        S[_at(S2, q)] = (S[_at(E2Z, q)] * S[_at(A2, q)]
                         + S[_at(P1Z, q)] * (2.0 * n2 - S[_at(K12, q)]))


@njit(cache=True, _nrt=False, error_model="numpy")
def stage_end(S, m, h):
    """After stage 4's rates: N(c), then the new (θ, ω, z)."""
    e, _, _, fu, fab, fc = weights(0.0, h)
    for q in range(m):
        n0, n1, n2 = _slopes(S, q)
        S[_at(TH, q)] = (e * S[_at(Y0, q)] + fu * S[_at(K10, q)]
                         + fab * (S[_at(K20, q)] + S[_at(K30, q)]) + fc * n0)
        p = (e * S[_at(Y1, q)] + fu * S[_at(K11, q)]
             + fab * (S[_at(K21, q)] + S[_at(K31, q)]) + fc * n1)
        z = (S[_at(EZ, q)] * S[_at(Y2, q)] + S[_at(FUZ, q)] * S[_at(K12, q)]
             + S[_at(FABZ, q)] * (S[_at(K22, q)] + S[_at(K32, q)]) + S[_at(FCZ, q)] * n2)
        S[_at(Z, q)] = z
        S[_at(OM, q)] = (p - S[_at(MU, q)] * S[_at(SIG1, q)] * z) / S[_at(J, q)]


@njit(cache=True, _nrt=False, error_model="numpy")
def failing(S, m):
    """How many of lanes 0..m−1 fail ``engine._check`` (branch-free: the rare drop-out is
    the caller's, :func:`status_of`)."""
    bad = 0
    for q in range(m):
        th, om, z = S[_at(TH, q)], S[_at(OM, q)], S[_at(Z, q)]
        ok = (math.isfinite(th) and math.isfinite(om) and math.isfinite(z)
              and abs(om) <= S[_at(MAXR, q)])
        bad += 0 if ok else 1
    return bad


@njit(cache=True, inline="always")
def status_of(S, q):
    """``engine._check`` of lane q: OK, NONFINITE or TOO_FAST."""
    if not (math.isfinite(S[_at(TH, q)]) and math.isfinite(S[_at(OM, q)])
            and math.isfinite(S[_at(Z, q)])):
        return NONFINITE
    if abs(S[_at(OM, q)]) > S[_at(MAXR, q)]:
        return TOO_FAST
    return OK


@njit(cache=True, _nrt=False, error_model="numpy")
def swap(S, q, r):
    """Exchange lanes q and r in every row."""
    for row in range(ROWS):
        S[_at(row, q)], S[_at(row, r)] = S[_at(row, r)], S[_at(row, q)]
