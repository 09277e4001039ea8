"""Does a lockstep SIMD batch pay (issue 22 item 3)? `python benchmarks/bench_lockstep.py`.

The study that led to ``eots.sim.lockstep`` (the engine's lockstep batch, timed against
the per-run batch by ``bench_lockstep_batch.py``). A self-contained prototype of the
one-axis rig plant step (``etdrk4.plant_start``, ``etdrk4.plant_advance``,
``engine._check``: ETDRK4 in (θ, p, z) with z's relaxation exact, the same operations in
the same order) in two layouts:

- ``aos``: one run after another, each run a loop over its steps on scalars, the way
  ``simulate_batch(lockstep=False)`` runs (``engine`` is the engine's own functions inlined in
  the same loop, the reference for bits and time);
- ``soa``: lockstep, every run at the same step, one array of N runs per quantity and
  each stage an inner loop over the runs, split so that the arithmetic loops are
  branch-free (selects) and LLVM can vectorise them (AVX2: 4 doubles), the libm calls
  (exp, expm1, sin) in their own scalar loops with the engine's skips (the Stribeck exp
  where it underflows, expm1 where the φ series is used). Runs that diverge drop out
  (swapped behind the active ones) without stopping the others. Strict IEEE (no
  fastmath), bit-identical to ``aos`` and to the engine.

``soa-novec`` is ``soa`` compiled with LLVM's loop vectoriser off (lockstep without SIMD:
independent runs interleaved), ``soa-lanesin`` evaluates the disturbance's sin once per
lane, as runs whose sines differ would. Variants ``-noexp`` replace exp/expm1 by a
rational surrogate 1/(1 − y + y²/2 − y³/6 + y⁴/24) (vectorisable: no libm call,
different numbers) to show what the calls cost; ``soa-fast`` is ``soa`` compiled with
``fastmath=True`` (not bit-identical).

Inputs: the plant of the ``sine`` preset (``paper-2019``, μ = 1.2, ν = 0.8), h = 1 ms,
the voltage sequence of the preset's NFTSM rig run (so run 0 follows that run's plant
trajectory exactly), scaled by 1 + 0.002 i for run i, and the preset's disturbance
(0.3 N m + 0.2 sin(π t) + the 100 Hz noise table, rolled by 37 i rows for run i). In
lockstep every run is at the same t, so the stage times' sin(ω t) and table row are
found once for all runs, the interpolation is per run.

First checks the bits (engine = aos = soa after 2 000 steps of 9 runs; two runs made
to diverge drop out of lockstep, the others unchanged). Then prints CPU (thread) ns per
run-step for N = 1, 2, 4, 8, 16, 64 runs x ``--steps`` steps, the variants interleaved
``--rounds`` times (minimum / median), with the load average; ``--drive zero|slew``
times the presliding (Stribeck exp at every stage) or slewing (expm1 twice a step)
regime instead. Then the cost of whole 60 s ``sine`` rig runs (``engine.run_rig``
without logs, NFTSM and PID), of their laws alone (``engine.sample_update`` on the
run's logged measurements) and of the plant steps alone, and what a lockstep batch
could give the run (Amdahl). ``--report`` prints counts from the compiler's output
(``inspect_asm``, ``inspect_llvm``) of the kernels and LLVM's loop-vectorize remarks on
the lockstep kernel, per source line. Single-threaded; ~1 minute (mostly compiling).
"""

from __future__ import annotations

import argparse
import math
import os
import re
import statistics
import subprocess
import sys
import time
import warnings
from pathlib import Path

import numba
import numpy as np
from numba import njit

from eots import load_scenario
from eots.sim import engine
from eots.sim.engine import N_LOG, N_PLANT
from eots.sim.inputs import Signals
from eots.sim.packing import pack, pack_rig, pack_steps
from eots.sim.rig_sample import plant_over_sample
from eots.sim.running_metrics import NO_MEASURES
from eots.sim.waveforms import table_at

EXP_UNDERFLOW = 746.0  # as eots.model.friction._EXP_UNDERFLOW
SERIES_BELOW = 0.5  # as etdrk4._SERIES_BELOW
PHI3 = tuple(1.0 / math.factorial(j + 3) for j in range(13))  # etdrk4._PHI3_COEFFS
OK, NONFINITE, TOO_FAST = 0, 1, 2

# rows of the SoA work array S[row, run]
(TH, P, Z, OM, U, SC, DC, DA, DLT, EX, LZ, E2Z, P1Z, FUZ, FABZ, FCZ, EZ, HZ, FZ, EMH, EMF,
 Y0, Y1, Y2, F0, F1, F2, K10, K11, K12, K20, K21, K22, K30, K31, K32, A0, A1, A2,
 S0, S1, S2, SN, DW, DPH) = range(45)
S_ROWS = 45
G = 64  # lanes of one lockstep group (the work array's row stride, a compile-time constant)


@njit(inline="always")
def surrogate_exp(y):
    """1 / (1 − y + y²/2 − y³/6 + y⁴/24) for y ≤ 0: in (0, 1], no libm call."""
    m = -y
    return 1.0 / (1.0 + m * (1.0 + m * (0.5 + m * (1.0 / 6.0 + m * (1.0 / 24.0)))))


@njit(inline="always")
def surrogate_expm1(y):
    return surrogate_exp(y) - 1.0


@njit(inline="always")
def libm_exp(y):
    return math.exp(y)


@njit(inline="always")
def libm_expm1(y):
    return math.expm1(y)


def make_kernels(exp, expm1, fastmath=False, lane_sin=False):
    """(aos, soa) batch kernels with these exp/expm1 (njit, inline="always"); with
    ``lane_sin`` the lockstep kernel evaluates the disturbance's sin once per lane (as
    for runs whose sines differ), not once for all."""

    @njit(inline="always", fastmath=fastmath)
    def series(z):
        """(φ1, φ2, φ3)(z) by the φ3 Taylor series (etdrk4.phi below |z| = 1/2)."""
        p3 = 0.0
        for j in range(len(PHI3) - 1, -1, -1):
            p3 = p3 * z + PHI3[j]
        p2 = 0.5 + z * p3
        return 1.0 + z * p2, p2, p3

    @njit(inline="always", fastmath=fastmath)
    def phi(z):
        if -z < SERIES_BELOW:
            return series(z)
        p1 = expm1(z) / z
        p2 = (p1 - 1.0) / z
        return p1, p2, (p2 - 0.5) / z

    @njit(inline="always", fastmath=fastmath)
    def weights(L0, h):
        if L0 == 0.0:
            return 1.0, 1.0, 0.5 * h, h / 6.0, h / 3.0, h / 6.0
        z = -L0 * h
        E2 = exp(0.5 * z)
        half, _, _ = phi(0.5 * z)
        p1, p2, p3 = phi(z)
        return (E2 * E2, E2, 0.5 * h * half, h * (p1 - 3.0 * p2 + 4.0 * p3),
                h * (2.0 * p2 - 4.0 * p3), h * (4.0 * p3 - p2))

    @njit(inline="always", fastmath=fastmath)
    def rates(p, z, u, delta, prm):
        """(ω, p', z', a) at (p, z): engine._plant_rates / axis.momentum_rates."""
        J, Kt, Ke, R, s0, s1, s2, fc, fs, ws, mu, nu = prm
        omega = (p - mu * s1 * z) / J
        r = omega / ws
        x = r * r
        dip = (fs - fc) * exp(-x) if x < EXP_UNDERFLOW else 0.0
        a = abs(omega) / ((fc + dip) / s0)
        zdot = omega - a * z
        pdot = Kt * (u - Ke * omega) / R - mu * s0 * z - nu * s2 * omega - delta
        return omega, pdot, zdot, a

    @njit(inline="always", fastmath=fastmath)
    def disturbance(dc, da, w, ph, tt, tv, t):
        """Δ(t) = dc + da sin(w t + ph) + table(t): waveforms.disturbance_at's operations."""
        d = dc
        d += da * math.sin(w * t + ph)
        j, between = table_at(tt, t)
        if between:
            slope = (tv[j + 1] - tv[j]) / (tt[j + 1, 0] - tt[j, 0])
            d += slope * (t - tt[j, 0]) + tv[j]
        else:
            d += tv[j]
        return d

    @njit(fastmath=fastmath, error_model="numpy")
    def aos(X, useq, scale, dc, da, w, ph, tt, tv, prm, h, n, max_rate, status):
        """Runs i = 0.. one after another, n steps each (X[i] = θ, ω, z; tv[i] run i's
        noise column)."""
        J, s1, mu = prm[0], prm[5], prm[10]
        e, e2, p1, fu, fab, fc = weights(0.0, h)  # θ and p
        for i in range(X.shape[0]):
            th, om, z = X[i, 0], X[i, 1], X[i, 2]
            col = tv[i]
            dt_cache, d_cache = math.nan, 0.0
            st = OK
            for k in range(n):
                t = k * h
                u = useq[k] * scale[i]
                # plant_start
                y0, y1, y2 = th, J * om + mu * s1 * z, z
                delta = d_cache if dt_cache == t else disturbance(dc[i], da[i], w, ph, tt,
                                                                      col, t)
                f0, f1, f2, lz = rates(y1, y2, u, delta, prm)
                # plant_advance
                ez, e2z, p1z, fuz, fabz, fcz = weights(lz, h)
                k10, k11, k12 = f0 + 0.0 * y0, f1 + 0.0 * y1, f2 + lz * y2
                a0, a1, a2 = e2 * y0 + p1 * k10, e2 * y1 + p1 * k11, e2z * y2 + p1z * k12
                s0, s1_, s2 = a0, a1, a2
                k20 = k21 = k22 = k30 = k31 = k32 = k40 = k41 = k42 = 0.0
                for stage in range(2, 5):
                    if stage != 3:
                        ts = t + 0.5 * h if stage == 2 else t + h
                        delta = disturbance(dc[i], da[i], w, ph, tt, col, ts)
                    if stage == 4:
                        dt_cache, d_cache = t + h, delta
                    g0, g1, g2, _ = rates(s1_, s2, u, delta, prm)
                    n0, n1, n2 = g0 + 0.0 * s0, g1 + 0.0 * s1_, g2 + lz * s2
                    if stage == 2:
                        k20, k21, k22 = n0, n1, n2
                        s0, s1_, s2 = e2 * y0 + p1 * n0, e2 * y1 + p1 * n1, e2z * y2 + p1z * n2
                    elif stage == 3:
                        k30, k31, k32 = n0, n1, n2
                        s0 = e2 * a0 + p1 * (2.0 * n0 - k10)
                        s1_ = e2 * a1 + p1 * (2.0 * n1 - k11)
                        s2 = e2z * a2 + p1z * (2.0 * n2 - k12)
                    else:
                        k40, k41, k42 = n0, n1, n2
                th = e * y0 + fu * k10 + fab * (k20 + k30) + fc * k40
                pn = e * y1 + fu * k11 + fab * (k21 + k31) + fc * k41
                z = ez * y2 + fuz * k12 + fabz * (k22 + k32) + fcz * k42
                om = (pn - mu * s1 * z) / J
                # _check
                if not (math.isfinite(th) and math.isfinite(om) and math.isfinite(z)):
                    st = NONFINITE
                elif abs(om) > max_rate:
                    st = TOO_FAST
                if st != OK:
                    break
            X[i, 0], X[i, 1], X[i, 2] = th, om, z
            status[i] = st

    @njit(inline="always", fastmath=fastmath)
    def soa_rates(S, m, sp, sz, prm):
        """The plant rates of lanes 0..m−1 at (S[sp], S[sz]) under S[U] and Δ in S[DLT],
        into S[F0..F2] and (the relaxation rate) S[FZ]: a vectorisable loop, the scalar
        exp loop, a vectorisable loop."""
        J, Kt, Ke, R, s0, s1, s2, fc, fs, ws, mu, nu = prm
        for i1 in range(m):
            om1 = (S[sp * G + i1] - mu * s1 * S[sz * G + i1]) / J
            r1 = om1 / ws
            S[F0 * G + i1] = om1
            S[EX * G + i1] = r1 * r1
        for i2 in range(m):  # scalar: libm exp, skipped where it underflows (as aos)
            x2 = S[EX * G + i2]
            S[EX * G + i2] = exp(-x2) if x2 < EXP_UNDERFLOW else 0.0
        for i3 in range(m):
            om3, z3 = S[F0 * G + i3], S[sz * G + i3]
            a3 = abs(om3) / ((fc + (fs - fc) * S[EX * G + i3]) / s0)
            S[F2 * G + i3] = om3 - a3 * z3
            S[F1 * G + i3] = Kt * (S[U * G + i3] - Ke * om3) / R - mu * s0 * z3 \
                - nu * s2 * om3 - S[DLT * G + i3]
            S[FZ * G + i3] = a3

    @njit(inline="always", fastmath=fastmath)
    def soa_delta(S, m, w, ph, tt, tv, t):
        """Δ(t) of lanes 0..m−1 into S[DLT]: sin and the row once, the rest per lane
        (tv[row * G + lane]: the lanes' noise columns)."""
        sn = math.sin(w * t + ph)
        if lane_sin:  # scalar loop: one libm sin per lane
            for i15 in range(m):
                S[SN * G + i15] = math.sin(S[DW * G + i15] * t + S[DPH * G + i15])
        j, between = table_at(tt, t)
        if between:
            dtt, t0 = tt[j + 1, 0] - tt[j, 0], t - tt[j, 0]
            for i4 in range(m):
                d4 = S[DC * G + i4]
                d4 += S[DA * G + i4] * (S[SN * G + i4] if lane_sin else sn)
                d4 += (tv[(j + 1) * G + i4] - tv[j * G + i4]) / dtt * t0 + tv[j * G + i4]
                S[DLT * G + i4] = d4
        else:
            for i5 in range(m):
                d5 = S[DC * G + i5]
                d5 += S[DA * G + i5] * (S[SN * G + i5] if lane_sin else sn)
                d5 += tv[j * G + i5]
                S[DLT * G + i5] = d5

    @njit(fastmath=fastmath, error_model="numpy")
    def soa(S, m, ids, useq, w, ph, tt, tv, prm, h, n, max_rate, X, status):
        """Lanes 0..m−1 (m ≤ G) of the flat work array S (row r of lane i at r * G + i;
        rows TH, OM, Z, SC, DC, DA set; run ids[i] in lane i) in lockstep for n steps.
        A lane that fails its check is swapped behind the active ones with its inputs
        and noise column. Final states into X[ids], status[ids]. G is a compile-time
        constant, so that LLVM sees the rows apart (no run-time alias checks)."""
        J, s1, mu = prm[0], prm[5], prm[10]
        e, e2, p1, fu, fab, fc = weights(0.0, h)
        dt_cache = math.nan
        for k in range(n):
            if m == 0:
                break
            t = k * h
            uk = useq[k]
            for i in range(m):  # plant_start: Y, U
                S[Y0 * G + i] = S[TH * G + i]
                S[Y1 * G + i] = J * S[OM * G + i] + mu * s1 * S[Z * G + i]
                S[Y2 * G + i] = S[Z * G + i]
                S[U * G + i] = uk * S[SC * G + i]
            if dt_cache != t:
                soa_delta(S, m, w, ph, tt, tv, t)
            soa_rates(S, m, Y1, Y2, prm)
            for i6 in range(m):  # the ETD weights' arguments
                lz6 = S[FZ * G + i6]
                S[LZ * G + i6] = lz6
                S[HZ * G + i6] = -lz6 * h
            for i7 in range(m):  # scalar: exp always (unless L0 = 0), expm1 where needed
                z7 = S[HZ * G + i7]
                S[E2Z * G + i7] = exp(0.5 * z7) if S[LZ * G + i7] != 0.0 else 1.0
                S[EMH * G + i7] = expm1(0.5 * z7) if -(0.5 * z7) >= SERIES_BELOW else 0.0
                S[EMF * G + i7] = expm1(z7) if -z7 >= SERIES_BELOW else 0.0
            for i8 in range(m):  # the weights, branch-free: both forms, then a select
                lz8, z8, E8 = S[LZ * G + i8], S[HZ * G + i8], S[E2Z * G + i8]
                hz8 = 0.5 * z8
                sh8, _, _ = series(hz8)
                half8 = sh8 if -hz8 < SERIES_BELOW else S[EMH * G + i8] / hz8
                q1, q2, q3 = series(z8)
                c1 = S[EMF * G + i8] / z8
                c2 = (c1 - 1.0) / z8
                c3 = (c2 - 0.5) / z8
                closed = -z8 >= SERIES_BELOW
                p1z = c1 if closed else q1
                p2z = c2 if closed else q2
                p3z = c3 if closed else q3
                zero = lz8 == 0.0
                S[EZ * G + i8] = 1.0 if zero else E8 * E8
                S[P1Z * G + i8] = 0.5 * h if zero else 0.5 * h * half8
                S[FUZ * G + i8] = h / 6.0 if zero else h * (p1z - 3.0 * p2z + 4.0 * p3z)
                S[FABZ * G + i8] = h / 3.0 if zero else h * (2.0 * p2z - 4.0 * p3z)
                S[FCZ * G + i8] = h / 6.0 if zero else h * (4.0 * p3z - p2z)
                S[E2Z * G + i8] = 1.0 if zero else E8
            for i9 in range(m):  # stage 1: N(Y) and a
                lz9 = S[LZ * G + i9]
                k10 = S[F0 * G + i9] + 0.0 * S[Y0 * G + i9]
                k11 = S[F1 * G + i9] + 0.0 * S[Y1 * G + i9]
                k12 = S[F2 * G + i9] + lz9 * S[Y2 * G + i9]
                S[K10 * G + i9], S[K11 * G + i9], S[K12 * G + i9] = k10, k11, k12
                a0 = e2 * S[Y0 * G + i9] + p1 * k10
                a1 = e2 * S[Y1 * G + i9] + p1 * k11
                a2 = S[E2Z * G + i9] * S[Y2 * G + i9] + S[P1Z * G + i9] * k12
                S[A0 * G + i9], S[A1 * G + i9], S[A2 * G + i9] = a0, a1, a2
                S[S0 * G + i9], S[S1 * G + i9], S[S2 * G + i9] = a0, a1, a2
            # stage 2: N(a) and b
            soa_delta(S, m, w, ph, tt, tv, t + 0.5 * h)
            soa_rates(S, m, S1, S2, prm)
            for i10 in range(m):
                n0 = S[F0 * G + i10] + 0.0 * S[S0 * G + i10]
                n1 = S[F1 * G + i10] + 0.0 * S[S1 * G + i10]
                n2 = S[F2 * G + i10] + S[LZ * G + i10] * S[S2 * G + i10]
                S[K20 * G + i10], S[K21 * G + i10], S[K22 * G + i10] = n0, n1, n2
                S[S0 * G + i10] = e2 * S[Y0 * G + i10] + p1 * n0
                S[S1 * G + i10] = e2 * S[Y1 * G + i10] + p1 * n1
                S[S2 * G + i10] = S[E2Z * G + i10] * S[Y2 * G + i10] + S[P1Z * G + i10] * n2
            # stage 3 (Δ of stage 2): N(b) and c
            soa_rates(S, m, S1, S2, prm)
            for i11 in range(m):
                n0 = S[F0 * G + i11] + 0.0 * S[S0 * G + i11]
                n1 = S[F1 * G + i11] + 0.0 * S[S1 * G + i11]
                n2 = S[F2 * G + i11] + S[LZ * G + i11] * S[S2 * G + i11]
                S[K30 * G + i11], S[K31 * G + i11], S[K32 * G + i11] = n0, n1, n2
                S[S0 * G + i11] = e2 * S[A0 * G + i11] + p1 * (2.0 * n0 - S[K10 * G + i11])
                S[S1 * G + i11] = e2 * S[A1 * G + i11] + p1 * (2.0 * n1 - S[K11 * G + i11])
                S[S2 * G + i11] = S[E2Z * G + i11] * S[A2 * G + i11] \
                    + S[P1Z * G + i11] * (2.0 * n2 - S[K12 * G + i11])
            # stage 4: N(c), the new state
            soa_delta(S, m, w, ph, tt, tv, t + h)
            dt_cache = t + h
            soa_rates(S, m, S1, S2, prm)
            for i12 in range(m):
                n0 = S[F0 * G + i12] + 0.0 * S[S0 * G + i12]
                n1 = S[F1 * G + i12] + 0.0 * S[S1 * G + i12]
                n2 = S[F2 * G + i12] + S[LZ * G + i12] * S[S2 * G + i12]
                S[TH * G + i12] = (e * S[Y0 * G + i12] + fu * S[K10 * G + i12]
                                   + fab * (S[K20 * G + i12] + S[K30 * G + i12]) + fc * n0)
                pn = (e * S[Y1 * G + i12] + fu * S[K11 * G + i12]
                      + fab * (S[K21 * G + i12] + S[K31 * G + i12]) + fc * n1)
                zn = (S[EZ * G + i12] * S[Y2 * G + i12] + S[FUZ * G + i12] * S[K12 * G + i12]
                      + S[FABZ * G + i12] * (S[K22 * G + i12] + S[K32 * G + i12])
                      + S[FCZ * G + i12] * n2)
                S[Z * G + i12] = zn
                S[OM * G + i12] = (pn - mu * s1 * zn) / J
            # _check, branch-free: count the failing lanes
            bad = 0
            for i13 in range(m):
                th13, om13, z13 = S[TH * G + i13], S[OM * G + i13], S[Z * G + i13]
                ok13 = (math.isfinite(th13) and math.isfinite(om13) and math.isfinite(z13)
                        and abs(om13) <= max_rate)
                bad += 0 if ok13 else 1
            if bad > 0:  # rare: drop the failing lanes out (scalar)
                q = 0
                while q < m:
                    thq, omq, zq = S[TH * G + q], S[OM * G + q], S[Z * G + q]
                    if math.isfinite(thq) and math.isfinite(omq) and math.isfinite(zq):
                        if abs(omq) <= max_rate:
                            q += 1
                            continue
                        st = TOO_FAST
                    else:
                        st = NONFINITE
                    r = ids[q]
                    X[r, 0], X[r, 1], X[r, 2] = thq, omq, zq
                    status[r] = st
                    m -= 1
                    for row in range(S_ROWS):
                        S[row * G + q], S[row * G + m] = S[row * G + m], S[row * G + q]
                    ids[q], ids[m] = ids[m], ids[q]
                    for jr in range(tt.shape[0]):
                        tv[jr * G + q], tv[jr * G + m] = tv[jr * G + m], tv[jr * G + q]
        for i14 in range(m):
            r14 = ids[i14]
            X[r14, 0], X[r14, 1], X[r14, 2] = S[TH * G + i14], S[OM * G + i14], S[Z * G + i14]
            status[r14] = OK

    return aos, soa


@njit(error_model="numpy")
def engine_batch(X, P, useq, scale, dps, tables, h, n, max_rate, status):
    """The engine's own plant step (rig_sample.plant_over_sample with the one-axis plant
    and no record), one run after another."""
    rp = np.zeros(1)
    rt = np.zeros((0, 2))
    for i in range(X.shape[0]):
        sig = Signals(0, rp, rt, dps[i], tables[i])
        ctx = (P, sig)
        t_sig, inputs = math.nan, engine._axis_inputs(ctx, 0.0)
        x = X[i]
        st = engine.OK
        for k in range(n):
            t = k * h
            u = useq[k] * scale[i]
            st, _, _, t_sig, inputs, _, _ = plant_over_sample(
                engine._axis_inputs, engine._axis_load, engine._axis_prepare,
                engine._axis_rates, engine._axis_store, engine._no_record, engine._axis_check,
                ctx, x, 0.0, t, h, 1, u, t_sig, inputs, 0, 0, 0, max_rate)
            if st != engine.OK:
                break
        status[i] = st


_STRICT = make_kernels(libm_exp, libm_expm1)
_NOEXP = make_kernels(surrogate_exp, surrogate_expm1)
KERNELS = {
    "aos": _STRICT[0],
    "soa": _STRICT[1],
    "soa-novec": make_kernels(libm_exp, libm_expm1)[1],  # compiled without loop vectoriser
    "soa-lanesin": make_kernels(libm_exp, libm_expm1, lane_sin=True)[1],
    "aos-noexp": _NOEXP[0],
    "soa-noexp": _NOEXP[1],
    "soa-fast": make_kernels(libm_exp, libm_expm1, fastmath=True)[1],
}
VARIANTS = ("engine", "aos", "soa", "soa-novec", "soa-lanesin", "aos-noexp", "soa-noexp",
            "soa-fast")


def sine_inputs():
    """The sine preset's plant record, its NFTSM rig run's voltage per sample, and the
    packed run (for whole-run timings)."""
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        sc = load_scenario("sine", "nftsm")
        k = pack(sc)
    logs, _, run = rig_run(sc, k, log=True)
    run()
    return sc, k, logs[7, :-1].copy(), np.array([sc.initial_angle, sc.initial_rate, 0.0])


def rig_run(sc, k, log):
    """A closure running the scenario's kernel (engine.run_rig) once, logging every
    sample or (as a campaign's batch does without traces) nothing."""
    ts = sc.rig.sample_period
    n = round(sc.duration / ts)
    steps = pack_steps(ts, n, 1, sc.solver.max_rate)
    rig = pack_rig(sc.rig, sc.controller_model, 1, n)
    logs = np.empty((N_LOG + k.state0.size, n + 1 if log else 0))
    X = np.zeros(N_PLANT + k.state0.size)

    def run():
        X[:] = 0.0
        X[0], X[1] = sc.initial_angle, sc.initial_rate
        X[N_PLANT:] = k.state0
        return engine.run_rig(X, k.plant, k.controller, k.signals, steps, rig, logs,
                              NO_MEASURES)

    return logs, X, run


with warnings.catch_warnings():
    warnings.simplefilter("ignore")
    _SC, _K, USEQ, X_INIT = sine_inputs()
PRM = tuple(float(_K.plant[name]) for name in (
    "inertia", "torque_constant", "back_emf_constant", "resistance", "sigma0", "sigma1",
    "sigma2", "coulomb", "stiction", "stribeck_velocity", "mu", "nu"))
H = _SC.solver.step
MAX_RATE = _SC.solver.max_rate


def batch_inputs(N):
    """Per-run inputs of N runs: scale, disturbance parameters, noise columns."""
    dp = _K.signals.dist_params
    table = _K.signals.dist_table
    scale = 1.0 + 0.002 * np.arange(N)
    dps = np.tile(dp, (N, 1))
    tables = np.empty((N, *table.shape))
    for i in range(N):
        tables[i, :, 0] = table[:, 0]
        tables[i, :, 1] = np.roll(table[:, 1], 37 * i)
    tv = np.zeros((table.shape[0], G))  # tv[row, lane], flattened
    tv[:, :N] = tables[:, :, 1].T
    return scale, dps, tables, tv.ravel()


def compile_novec():
    """Compile ``soa-novec`` now, with LLVM's loop vectoriser off: the lockstep layout's
    gain without SIMD, from interleaving independent runs alone. numba re-reads its
    NUMBA_* environment variables when they change (at each compilation) and builds its
    pass managers from config.LOOP_VECTORIZE, so both are set for this one compilation."""
    saved = os.environ.get("NUMBA_LOOP_VECTORIZE")
    os.environ["NUMBA_LOOP_VECTORIZE"] = "0"
    numba.config.reload_config()
    try:
        run_variant("soa-novec", 2, 2, batch_inputs(2))
    finally:
        if saved is None:
            del os.environ["NUMBA_LOOP_VECTORIZE"]
        else:
            os.environ["NUMBA_LOOP_VECTORIZE"] = saved
        numba.config.reload_config()
    assert "<4 x double>" not in "".join(KERNELS["soa-novec"].inspect_llvm().values())


def run_variant(name, N, steps, inputs):
    """(CPU seconds, final X, status) of one variant on N runs."""
    scale, dps, tables, tv = inputs
    X = np.tile(X_INIT, (N, 1))
    status = np.full(N, -1, dtype=np.int64)
    w, ph = dps[0, 2], dps[0, 3]
    tt = tables[0]
    if name == "engine":
        c = time.thread_time()
        engine_batch(X, _K.plant, USEQ, scale, dps, tables, H, steps, MAX_RATE, status)
    elif name.startswith("aos"):
        tvc = np.ascontiguousarray(tables[:, :, 1])  # tvc[run, row]
        c = time.thread_time()
        KERNELS[name](X, USEQ, scale, dps[:, 0].copy(), dps[:, 1].copy(), w, ph, tt, tvc, PRM,
                      H, steps, MAX_RATE, status)
    else:
        S2 = np.zeros((S_ROWS, G))
        S2[TH, :N], S2[OM, :N], S2[Z, :N] = X[:, 0], X[:, 1], X[:, 2]
        S2[SC, :N], S2[DC, :N], S2[DA, :N] = scale, dps[:, 0], dps[:, 1]
        S2[DW, :N], S2[DPH, :N] = dps[:, 2], dps[:, 3]
        S = S2.ravel()
        ids = np.arange(N)
        tvc = tv.copy()
        c = time.thread_time()
        KERNELS[name](S, N, ids, USEQ, w, ph, tt, tvc, PRM, H, steps, MAX_RATE, X, status)
    return time.thread_time() - c, X, status


def check_bits(steps):
    """The prototype against the engine, and lockstep against per run, bit for bit;
    then a lane that diverges mid-run drops out of lockstep without changing the rest."""
    N = 9
    inputs = batch_inputs(N)
    strict = ("engine", "aos", "soa", "soa-novec", "soa-lanesin")
    res = {v: run_variant(v, N, steps, inputs)[1:] for v in strict}
    same = all(np.array_equal(res[v][0], res["engine"][0]) and
               np.array_equal(res[v][1], res["engine"][1]) for v in strict)
    print(f"bits: {' = '.join(strict)} after {steps} steps of {N} runs: {same}")
    fast = run_variant("soa-fast", N, steps, inputs)[1]
    d = np.max(np.abs(fast - res["engine"][0]) / np.maximum(np.abs(res["engine"][0]), 1e-300))
    print(f"      soa-fast (fastmath) differs from strict by up to {d:.1e} (relative)")
    scale = inputs[0].copy()
    scale[3] = 1e306  # run 3 diverges at once, run 5 a little later
    scale[5] = 400.0
    bad = (scale, *inputs[1:])
    out = {v: run_variant(v, N, steps, bad)[1:] for v in ("aos", "soa")}
    keep = [i for i in range(N) if i not in (3, 5)]
    print(f"      dropout: statuses aos {out['aos'][1].tolist()} soa {out['soa'][1].tolist()}; "
          f"others unchanged: {np.array_equal(out['soa'][0][keep], res['engine'][0][keep])}")


def timings(ns, steps, rounds):
    inputs = {N: batch_inputs(N) for N in ns}
    for N in ns:  # compile and warm
        for v in VARIANTS:
            run_variant(v, N, 10, inputs[N])
    per = {(v, N): [] for v in VARIANTS for N in ns}
    load0 = os.getloadavg()
    for _ in range(rounds):
        for N in ns:
            for v in VARIANTS:
                cpu = run_variant(v, N, steps, inputs[N])[0]
                per[v, N].append(cpu / (N * steps) * 1e9)
    print(f"\nCPU ns per run-step, {steps} steps of h = {H * 1e3:g} ms, min / median of "
          f"{rounds} interleaved rounds; load {load0} -> {os.getloadavg()}")
    print("| N | " + " | ".join(VARIANTS) + " | aos/soa (min) | noexp aos/soa |")
    print("|---|" + "---|" * (len(VARIANTS) + 2))
    for N in ns:
        cells = [f"{min(per[v, N]):.0f} / {statistics.median(per[v, N]):.0f}" for v in VARIANTS]
        r = min(per["aos", N]) / min(per["soa", N])
        r2 = min(per["aos-noexp", N]) / min(per["soa-noexp", N])
        print(f"| {N} | " + " | ".join(cells) + f" | {r:.2f} | {r2:.2f} |")
    return per


@njit(error_model="numpy")
def law_loop(cp, x, angle, rate, yd, yd1, yd2, ts, dx, relax):
    """engine.sample_update (the law through its address, ẑ's update, the clamp) at each
    sample of a logged run."""
    acc = 0.0
    for k in range(angle.size):
        acc += engine.sample_update(cp, x, angle[k], rate[k], yd[k], yd1[k], yd2[k], ts, dx,
                                    relax)[0]
    return acc


def whole_runs(rounds):
    """CPU ms of the 60 s sine rig kernel (engine.run_rig without logs, as in a campaign)
    for NFTSM and PID, of its laws alone (law_loop on the run's logged measurements) and
    of the plant steps alone on the NFTSM run's voltages, per run and in lockstep; then
    what a lockstep batch could give the run (Amdahl)."""
    n = USEQ.size
    runs, laws = {}, {}
    for ctrl in ("nftsm", "pid"):
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")
            sc = load_scenario("sine", ctrl)
            k = pack(sc)
        logs, _, logged = rig_run(sc, k, log=True)
        logged()
        meas = tuple(np.ascontiguousarray(logs[r, :n]) for r in (10, 11, 1, 2, 3))
        runs[ctrl] = rig_run(sc, k, log=False)[2]
        nc = k.state0.size
        laws[ctrl] = (lambda k=k, meas=meas, nc=nc, ts=sc.rig.sample_period: law_loop(
            k.controller, k.state0.copy(), *meas, ts, np.zeros(nc), np.zeros(nc)))
        runs[ctrl]()
        laws[ctrl]()
    inputs = {N: batch_inputs(N) for N in (1, 8, 16)}
    t = {f"run {c}": [] for c in runs} | {f"law {c}": [] for c in laws}
    t |= {"plant aos (engine)": [], "plant soa N=8": [], "plant soa N=16": []}
    load0 = os.getloadavg()
    for _ in range(rounds):
        for ctrl in runs:
            for key, fn in ((f"run {ctrl}", runs[ctrl]), (f"law {ctrl}", laws[ctrl])):
                c = time.thread_time()
                fn()
                t[key].append((time.thread_time() - c) * 1e3)
        t["plant aos (engine)"].append(run_variant("engine", 1, n, inputs[1])[0] * 1e3)
        for N in (8, 16):
            t[f"plant soa N={N}"].append(run_variant("soa", N, n, inputs[N])[0] * 1e3 / N)
    print(f"\n60 s sine rig run (60 000 samples, one plant step each), CPU ms per run, "
          f"min / median of {rounds}; load {load0} -> {os.getloadavg()}")
    for name, v in t.items():
        print(f"  {name:20s} {min(v):7.2f} / {statistics.median(v):7.2f} ms "
              f"= {min(v) / n * 1e6:5.0f} ns per sample")
    best = {key: min(v) for key, v in t.items()}
    plant = best["plant aos (engine)"]
    print("| law | run | plant | law | rest | plant share | lockstep plant N=8 / N=16 "
          "| + rest free (law and lockstep plant only) |")
    print("|---|---|---|---|---|---|---|---|")
    for ctrl in runs:
        run, law = best[f"run {ctrl}"], best[f"law {ctrl}"]
        rest = run - plant - law
        x8 = run / (run - plant + best["plant soa N=8"])
        x16 = run / (run - plant + best["plant soa N=16"])
        free = run / (law + best["plant soa N=16"])
        print(f"| {ctrl} | {run:.1f} | {plant:.1f} | {law:.1f} | {rest:.1f} | "
              f"{plant / run:.2f} | x {x8:.2f} / x {x16:.2f} | x {free:.2f} |")


def asm_counts(disp):
    """Counts in the compiled machine code and optimised LLVM IR of a dispatcher."""
    asm = "\n".join(disp.inspect_asm().values())
    ll = "\n".join(disp.inspect_llvm().values())
    body = [x for x in asm.splitlines() if x.startswith("\t") and not x.startswith("\t.")]
    return {
        "instructions": len(body),
        "ymm packed-double ops (v...pd %ymm)": sum(
            bool(re.search(r"\bv\w+pd\b.*%ymm", x)) for x in body),
        "  of which vmulpd/vaddpd/vsubpd/vdivpd ymm": sum(
            bool(re.search(r"\bv(mul|add|sub|div)pd\b.*%ymm", x)) for x in body),
        "scalar vmulsd/vaddsd/vsubsd/vdivsd": sum(
            bool(re.search(r"\bv(mul|add|sub|div)sd\b", x)) for x in body),
        "FMA (vfmadd/vfmsub/vfnm...)": sum(bool(re.search(r"\bvf(n?m)(add|sub)", x))
                                           for x in body),
        "calls (callq)": sum(bool(re.search(r"\bcall", x)) for x in body),
        "IR '<4 x double>'": ll.count("<4 x double>"),
        "IR fmul/fadd/fsub/fdiv on <4 x double>": len(re.findall(
            r"= f(?:mul|add|sub|div)(?: \w+)* <4 x double>", ll)),
        "IR fmul/fadd/fsub/fdiv on double": len(re.findall(
            r"= f(?:mul|add|sub|div)(?: \w+)* double ", ll)),
        "IR calls exp (llvm.exp.f64)": len(re.findall(r"call[^@\n]*@llvm\.exp\.f64", ll)),
        "IR calls exp on vectors (llvm.exp.v4f64)": len(re.findall(
            r"call[^@\n]*@llvm\.exp\.v4f64", ll)),
        "IR calls expm1": len(re.findall(r"call[^@\n]*@\"?\w*expm1", ll)),
        "IR calls sin (llvm.sin.f64)": len(re.findall(r"call[^@\n]*@llvm\.sin\.f64", ll)),
        "vectorised loop bodies (vector.body)": len(re.findall(
            r"^vector\.body\d*:", ll, flags=re.M)),
    }


def report():
    """What the compiler made of the lockstep kernel (strict, fastmath, no vectoriser)
    and of the per-run kernel; then LLVM's loop-vectorize remarks on the lockstep kernel
    per source line (a child process with NUMBA_DEBUGINFO=1 for the line numbers)."""
    inputs = batch_inputs(4)
    for name in ("soa", "aos", "soa-fast", "soa-novec"):
        run_variant(name, 4, 2, inputs)
        print(f"\ncompiler report, kernel {name}:")
        for key, v in asm_counts(KERNELS[name]).items():
            print(f"  {key:46s} {v}")
    env = dict(os.environ, NUMBA_DEBUGINFO="1")
    done = subprocess.run([sys.executable, __file__, "--remarks-child"], env=env,
                          capture_output=True, text=True, check=True)
    src = Path(__file__).read_text().splitlines()
    seen = {}
    for line in done.stderr.splitlines():
        hit = re.search(r"bench_lockstep\.py:(\d+):\d+: (.*)", line)
        if hit and "interleaving is not beneficial" not in hit[2]:
            key = (int(hit[1]), hit[2])
            seen[key] = seen.get(key, 0) + 1
    first = int(done.stdout.split()[0])
    print("\nLLVM loop-vectorize remarks on the lockstep kernel (line: count x remark | code)")
    for (ln, msg), count in sorted(seen.items()):
        if ln >= first:
            print(f"  {ln}: {count} x {msg} | {src[ln - 1].strip()[:60]}")


def remarks_child():
    """Compile the lockstep kernel with LLVM's loop-vectorize remarks on (to stderr)."""
    import llvmlite.binding as llvm

    for kind in ("pass-remarks", "pass-remarks-missed", "pass-remarks-analysis"):
        llvm.set_option("", f"-{kind}=loop-vectorize")
    run_variant("soa", 4, 2, batch_inputs(4))
    print(make_kernels.__code__.co_firstlineno)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--steps", type=int, default=10_000)
    parser.add_argument("--rounds", type=int, default=5)
    parser.add_argument("--runs", type=int, nargs="+", default=[1, 2, 4, 8, 16, 64])
    parser.add_argument("--report", action="store_true", help="compiler report only")
    parser.add_argument("--no-whole", action="store_true", help="skip the whole-run timings")
    parser.add_argument("--drive", choices=("sine-run", "zero", "slew"), default="sine-run",
                        help="the voltage of the plant-step timings: the sine run's (default), "
                        "0 V (presliding: the Stribeck exp at every stage) or 12 V (slewing at "
                        "1.3 rad/s: a h ≈ 7, expm1 twice a step)")
    parser.add_argument("--remarks-child", action="store_true", help=argparse.SUPPRESS)
    args = parser.parse_args()
    if args.remarks_child:
        remarks_child()
        return
    print(f"load average {os.getloadavg()}; one thread")
    global USEQ
    if args.drive != "sine-run":
        USEQ = np.full(USEQ.size, 0.0 if args.drive == "zero" else 12.0)
        print(f"drive: {args.drive} ({USEQ[0]:g} V)")
    compile_novec()
    check_bits(2_000)
    if args.report:
        report()
        return
    timings(args.runs, args.steps, args.rounds)
    if not args.no_whole:
        whole_runs(args.rounds)


if __name__ == "__main__":
    main()
