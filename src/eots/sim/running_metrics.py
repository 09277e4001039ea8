"""A campaign run's measures, accumulated row by row (docs/numerics.md "Batch runs").

The measures of :mod:`eots.campaigns.objective` (RMS and ITAE of e, max |e|, RMS of U,
total variation of U, and the same over the second half of the run) are sums over the
logged rows. :func:`accumulate` adds one row to a record of ``ACC_DTYPE``; the batch
kernels call it at every logged time, so a campaign keeps O(1) numbers per run instead
of its traces, and :func:`accumulate_series` runs the same function over the rows of a
logged :class:`~eots.sim.result.Result`. Both therefore give the same bits, and
:func:`finish` turns the sums into the measures in degrees, volts and seconds.

Integrals are the trapezoid rule over the logged rows (as ``eots.analysis.metrics.rms``,
which sums pairwise: the two agree to rounding, ~1e-15 relative). "Late" rows are those
at t ≥ ``t_mid`` = (t_first + t_last)/2; their integrals start at the first late row.
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit

from eots.model.records import float_dtype

SATURATION_MARGIN = 0.98  # |U| ≥ 98 % of the drive limit counts as saturated
ACC_DTYPE = float_dtype((
    "t_mid", "u_saturated",  # inputs: the late rows' start, |U| counted as saturated
    "rows", "t_first", "t_last", "e_last", "u_last",
    "e2", "tau_abs_e", "tau", "max_abs_e", "u2", "u_variation",
    "late_rows", "late_first", "late_e2", "late_u_variation", "late_saturated",
))

NO_MEASURES = np.zeros(0, dtype=ACC_DTYPE)  # what a single run passes: nothing accumulated


def new_accumulators(count: int, t_mid: float, drive_limit: float | None) -> np.ndarray:
    """``count`` empty accumulators for runs whose late half starts at ``t_mid``."""
    acc = np.zeros(count, dtype=ACC_DTYPE)
    acc["t_mid"] = t_mid
    acc["u_saturated"] = math.inf if drive_limit is None else SATURATION_MARGIN * drive_limit
    return acc


@njit(cache=True, _nrt=False)
def accumulate(acc, t: float, e: float, u: float) -> None:
    """Add the row (t, e = θ − yd, U) to the record ``acc``."""
    abs_e = abs(e)
    if acc.rows == 0.0:
        acc.t_first = t
    else:
        dt = t - acc.t_last
        tau0, tau1 = acc.t_last - acc.t_first, t - acc.t_first
        acc.e2 += 0.5 * (acc.e_last * acc.e_last + e * e) * dt
        acc.tau_abs_e += 0.5 * (tau0 * abs(acc.e_last) + tau1 * abs_e) * dt
        acc.tau += 0.5 * (tau0 + tau1) * dt
        acc.u2 += 0.5 * (acc.u_last * acc.u_last + u * u) * dt
        acc.u_variation += abs(u - acc.u_last)
        if acc.late_rows > 0.0:
            acc.late_e2 += 0.5 * (acc.e_last * acc.e_last + e * e) * dt
            acc.late_u_variation += abs(u - acc.u_last)
    if t >= acc.t_mid:
        if acc.late_rows == 0.0:
            acc.late_first = t
        acc.late_rows += 1.0
        if abs(u) >= acc.u_saturated:
            acc.late_saturated += 1.0
    acc.max_abs_e = max(acc.max_abs_e, abs_e)
    acc.rows += 1.0
    acc.t_last, acc.e_last, acc.u_last = t, e, u


@njit(cache=True)
def accumulate_series(acc, t: np.ndarray, e: np.ndarray, u: np.ndarray) -> None:
    """:func:`accumulate` over logged rows, in order."""
    for k in range(t.size):
        accumulate(acc, t[k], e[k], u[k])


def finish(record: np.void) -> dict[str, float]:
    """The measures of :mod:`eots.campaigns.objective` from a filled accumulator."""
    acc = {name: float(record[name]) for name in ACC_DTYPE.names}
    span = acc["t_last"] - acc["t_first"]
    late_span = acc["t_last"] - acc["late_first"]
    if span <= 0 or late_span <= 0:
        raise ValueError("the measures need at least two logged rows in each half of the run")
    return {
        "rms_error_deg": math.degrees(math.sqrt(acc["e2"] / span)),
        "itae_deg": math.degrees(acc["tau_abs_e"] / acc["tau"]),
        "max_error_deg": math.degrees(acc["max_abs_e"]),
        "late_rms_error_deg": math.degrees(math.sqrt(acc["late_e2"] / late_span)),
        "rms_control_V": math.sqrt(acc["u2"] / span),
        "control_variation_V_per_s": acc["u_variation"] / span,
        "late_control_variation_V_per_s": acc["late_u_variation"] / late_span,
        "late_saturation_fraction": acc["late_saturated"] / acc["late_rows"],
    }


def series_measures(t: np.ndarray, e: np.ndarray, u: np.ndarray,
                    drive_limit: float | None) -> dict[str, float]:
    """The measures of logged rows (late half from the midpoint of t's first and last)."""
    acc = new_accumulators(1, 0.5 * (float(t[0]) + float(t[-1])), drive_limit)
    accumulate_series(acc[0], np.ascontiguousarray(t), np.ascontiguousarray(e),
                      np.ascontiguousarray(u))
    return finish(acc[0])
