"""Reference yd(t), yd', yd'' and disturbance Δ(t) evaluated inside the kernels.

Packed forms (built by ``eots.sim.packing``):
- sine reference: rp = [offset, A1, w1, φ1, A2, w2, φ2, …], w = 2πf;
- step reference: rp = [t0, A, initial, rise_time] (rise_time 0: raw step, else the
  minimum-jerk quintic);
- ramp reference: rp = [t0, rate, initial];
- table reference: rows [t, yd, yd', yd''] linearly interpolated;
- disturbance: dp = [constant, A1, w1, φ1, …] plus a table [t, Δ] (may be empty).

Both are inlined into the engine's stepping kernels, which run without the Numba
runtime (no allocation): hence ``table_value`` instead of ``np.interp``, which allocates.
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit

REF_SINE, REF_STEP, REF_TABLE, REF_RAMP = 0, 1, 2, 3


@njit(cache=True, error_model="numpy")
def table_row(table: np.ndarray, t: float) -> int:
    """The row j with table[j, 0] <= t < table[j + 1, 0] (0 <= j < n − 1, n ≥ 2 rows,
    table[0, 0] <= t < table[n − 1, 0], column 0 nondecreasing).

    That j is unique, so this is ``np.searchsorted(table[:, 0], t, side="right") − 1``;
    on an evenly spaced column (the disturbance noise, docs/numerics.md "Cost of a plant
    step") the linear guess and its neighbours find it without the binary search.
    """
    n = table.shape[0]
    t0, span = table[0, 0], table[n - 1, 0] - table[0, 0]
    j = min(n - 2, int((t - t0) / span * (n - 1)))
    for guess in (j, j - 1, j + 1):
        if 0 <= guess < n - 1 and table[guess, 0] <= t < table[guess + 1, 0]:
            return guess
    return _search(table, t)


@njit(cache=True, error_model="numpy")
def _search(table: np.ndarray, t: float) -> int:
    """:func:`table_row` by binary search; a call, not inlined: numba's inlining of
    ``np.searchsorted`` at every table look-up was most of the engines' compile time
    (docs/numerics.md "Compile time")."""
    return np.searchsorted(table[:, 0], t, side="right") - 1


@njit(cache=True, error_model="numpy")
def table_value(table: np.ndarray, col: int, t: float) -> float:
    """Linear interpolation of column ``col`` against column 0 at t, held constant beyond
    the ends: the same numbers as ``np.interp(t, table[:, 0], table[:, col])``."""
    n = table.shape[0]
    if t < table[0, 0]:
        return table[0, col]
    if not t < table[n - 1, 0]:  # beyond the end, or t = NaN (searchsorted puts it last)
        return table[n - 1, col]
    j = table_row(table, t)
    if table[j, 0] == t:
        return table[j, col]
    slope = (table[j + 1, col] - table[j, col]) / (table[j + 1, 0] - table[j, 0])
    return slope * (t - table[j, 0]) + table[j, col]


@njit(cache=True, inline="always")
def reference_at(kind: int, rp: np.ndarray, table: np.ndarray, t: float):
    """(yd, yd', yd'') at time t."""
    if kind == REF_SINE:
        y, y1, y2 = rp[0], 0.0, 0.0
        for i in range((rp.size - 1) // 3):
            a, w, ph = rp[1 + 3 * i], rp[2 + 3 * i], rp[3 + 3 * i]
            sn, cs = math.sin(w * t + ph), math.cos(w * t + ph)
            y += a * sn
            y1 += a * w * cs
            y2 -= a * w * w * sn
        return y, y1, y2
    if kind == REF_STEP:
        t0, amp, init, rise = rp[0], rp[1], rp[2], rp[3]
        if t < t0:
            return init, 0.0, 0.0
        if rise <= 0.0 or t >= t0 + rise:
            return init + amp, 0.0, 0.0
        tau = (t - t0) / rise
        t2 = tau * tau
        y = init + amp * t2 * tau * (10.0 - 15.0 * tau + 6.0 * t2)
        y1 = amp * t2 * (30.0 - 60.0 * tau + 30.0 * t2) / rise
        y2 = amp * tau * (60.0 - 180.0 * tau + 120.0 * t2) / (rise * rise)
        return y, y1, y2
    if kind == REF_RAMP:
        t0, rate, init = rp[0], rp[1], rp[2]
        if t < t0:
            return init, 0.0, 0.0
        return init + rate * (t - t0), rate, 0.0
    return table_value(table, 1, t), table_value(table, 2, t), table_value(table, 3, t)


@njit(cache=True, inline="always")
def disturbance_at(dp: np.ndarray, table: np.ndarray, t: float) -> float:
    """Δ(t) = constant + Σ sines + table(t) (N m)."""
    d = dp[0]
    for i in range((dp.size - 1) // 3):
        d += dp[1 + 3 * i] * math.sin(dp[2 + 3 * i] * t + dp[3 + 3 * i])
    if table.shape[0] > 0:
        d += table_value(table, 1, t)
    return d
