"""Small numba helpers shared by the laws: switching functions, saturation, anti-windup."""

from __future__ import annotations

import math

from numba import njit


@njit(cache=True, inline="always")
def switch(x: float, kind: float, width: float) -> float:
    """sgn(x) (kind 0), sat(x/width) (1) or tanh(x/width) (2) (docs/model.md §3 options)."""
    if kind == 0.0:
        if x > 0.0:
            return 1.0
        if x < 0.0:
            return -1.0
        return 0.0
    if kind == 1.0:
        return min(1.0, max(-1.0, x / width))
    return math.tanh(x / width)


@njit(cache=True, inline="always")
def saturate(u: float, umax: float) -> float:
    """|U| ≤ Umax (drive limit)."""
    return min(umax, max(-umax, u))


@njit(cache=True, inline="always")
def integrator_rate(e1: float, u_raw: float, umax: float) -> float:
    """χ' = e1, frozen while the drive saturates and e1 would deepen it (anti-windup).

    U decreases with χ in both AIBSM and PID, so χ' = e1 < 0 pushes U up.
    """
    if u_raw > umax and e1 < 0.0:
        return 0.0
    if u_raw < -umax and e1 > 0.0:
        return 0.0
    return e1
