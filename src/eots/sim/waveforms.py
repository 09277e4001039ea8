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


@njit(cache=True, inline="always")
def table_row(table: np.ndarray, t: float) -> int:
    """The row j with table[j, 0] <= t < table[j + 1, 0] (0 <= j < n − 1, n ≥ 2 rows,
    table[0, 0] <= t < table[n − 1, 0], column 0 nondecreasing).

    That j is unique, so this is ``np.searchsorted(table[:, 0], t, side="right") − 1``.
    On an evenly spaced column (the disturbance noise, docs/numerics.md "Cost of a plant
    step") the linear guess is it, inlined; elsewhere :func:`_search_row` looks further,
    a call: numba's inlining of a search at every look-up made most of the engines'
    compile time (docs/numerics.md "Compile time").
    """
    n = table.shape[0]
    j = min(n - 2, int((t - table[0, 0]) / (table[n - 1, 0] - table[0, 0]) * (n - 1)))
    if j >= 0 and table[j, 0] <= t < table[j + 1, 0]:
        return j
    return _search_row(table, t, j)


@njit(cache=True, error_model="numpy")
def _search_row(table: np.ndarray, t: float, j: int) -> int:
    """:func:`table_row` beyond its guess j: the guess's neighbours, then a bisection."""
    n = table.shape[0]
    if j >= 1 and table[j - 1, 0] <= t < table[j, 0]:
        return j - 1
    if 0 <= j + 1 < n - 1 and table[j + 1, 0] <= t < table[j + 2, 0]:
        return j + 1
    lo, hi = 0, n - 1  # table[lo, 0] <= t < table[hi, 0]
    while hi - lo > 1:
        mid = (lo + hi) // 2
        if table[mid, 0] <= t:
            lo = mid
        else:
            hi = mid
    return lo


@njit(cache=True, inline="always")
def table_at(table: np.ndarray, t: float) -> tuple[int, bool]:
    """(j, between): t is row j's time, or held at row j beyond an end (between False),
    or inside [table[j, 0], table[j + 1, 0]) (between True, :func:`table_row`'s j)."""
    n = table.shape[0]
    if t < table[0, 0]:
        return 0, False
    if not t < table[n - 1, 0]:  # beyond the end, or t = NaN (searchsorted puts it last)
        return n - 1, False
    j = table_row(table, t)
    return j, table[j, 0] != t


@njit(cache=True, inline="always")
def table_lerp(table: np.ndarray, j: int, col: int, t: float) -> float:
    """Column ``col`` interpolated linearly at t in [table[j, 0], table[j + 1, 0])."""
    slope = (table[j + 1, col] - table[j, col]) / (table[j + 1, 0] - table[j, 0])
    return slope * (t - table[j, 0]) + table[j, col]


@njit(cache=True, inline="always")
def table_value(table: np.ndarray, col: int, t: float) -> float:
    """Linear interpolation of column ``col`` against column 0 at t, held constant beyond
    the ends: the same numbers as ``np.interp(t, table[:, 0], table[:, col])``. The one
    table interpolation of the engines (the two-axis base motion reads six columns with
    one :func:`table_at`)."""
    j, between = table_at(table, t)
    return table_lerp(table, j, col, t) if between else table[j, col]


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
    j, between = table_at(table, t)  # table_value's numbers, one search for three columns
    if between:
        return table_lerp(table, j, 1, t), table_lerp(table, j, 2, t), table_lerp(table, j, 3, t)
    return table[j, 1], table[j, 2], table[j, 3]


@njit(cache=True, error_model="numpy")
def reference_sample(kind: int, rp: np.ndarray, table: np.ndarray, t: float):
    """:func:`reference_at` as a call, for the rig loops, which evaluate the reference
    once per sample and per logged row: inlined at each of those sites it cost compile
    time and no run time (docs/numerics.md "Compile time")."""
    return reference_at(kind, rp, table, t)


@njit(cache=True, inline="always")
def disturbance_at(dp: np.ndarray, table: np.ndarray, t: float) -> float:
    """Δ(t) = constant + Σ sines + table(t) (N m)."""
    d = dp[0]
    for i in range((dp.size - 1) // 3):
        d += dp[1 + 3 * i] * math.sin(dp[2 + 3 * i] * t + dp[3 + 3 * i])
    if table.shape[0] > 0:
        d += table_value(table, 1, t)
    return d


@njit(cache=True, _nrt=False, error_model="numpy")
def disturbance_sample(dp: np.ndarray, table: np.ndarray, t: float) -> float:
    """:func:`disturbance_at` as a call, for the gimbal's plant step, which evaluates it
    for two axes at three stage times: compiled once, not typed again at each inlined
    site (docs/numerics.md "Where a rig loop's compile goes"). The one-axis step keeps it
    inlined: there the call cost 4 % of a rig run."""
    return disturbance_at(dp, table, t)
