"""Checks on identification data, shared by the estimators and the CSV readers.

``source`` names where the data came from (a file path, or ``"data"`` for arrays);
``first_row`` is the row number of element 0 (2 for a CSV with a header line, so that
messages quote the line a user sees in an editor; 0 for arrays, quoted as "index").
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Literal

import numpy as np

from eots.identify.diagnostics import IdentificationError

Direction = Literal["both", "positive", "negative", "each"]
DIRECTIONS: tuple[str, ...] = ("both", "positive", "negative", "each")
STATIC_PARAMETERS = 4  # Fc, Fs, ωs, σ2 (eq. 8)
PRESLIDING_PARAMETERS = 2  # σ0, σ1 (eq. 13)


@dataclass(frozen=True)
class Where:
    """Formats the location of element ``i`` of the data for error messages."""

    source: str = "data"
    first_row: int = 0

    def row(self, i: int, column: str) -> str:
        label = "index" if self.first_row == 0 else "row"
        return f"{self.source}: {label} {i + self.first_row}, column {column!r}"

    def column(self, column: str) -> str:
        return f"{self.source}: column {column!r}"


ARRAYS = Where()  # data passed from Python: messages quote the element index


def as_column(values, column: str, where: Where, length: int | None = None) -> np.ndarray:
    """A 1-D float array of finite values, else an error naming the first bad element."""
    try:
        array = np.asarray(values, dtype=float)
    except (TypeError, ValueError):
        raise IdentificationError(f"{where.column(column)}: not numbers") from None
    if array.ndim != 1:
        raise IdentificationError(f"{where.column(column)}: expected one column of values, "
                                  f"got an array of shape {array.shape}")
    if length is not None and array.size != length:
        raise IdentificationError(f"{where.column(column)}: {array.size} values, but the other "
                                  f"column has {length}")
    bad = np.flatnonzero(~np.isfinite(array))
    if bad.size:
        raise IdentificationError(f"{where.row(int(bad[0]), column)}: {array[bad[0]]} is not a "
                                  "finite number")
    return array


def check_static(velocity, torque, direction: str, where: Where = ARRAYS
                 ) -> tuple[np.ndarray, np.ndarray]:
    """Validated (velocity, torque) for a static fit in ``direction`` (see ``DIRECTIONS``).

    Every speed must be nonzero (eq. 7 is a sliding curve); a two-sided fit ("both",
    "each") needs both signs; each fitted set needs more distinct speeds |ω| than the four
    parameters (a two-sided fit counts +ω and −ω as one speed).
    """
    if direction not in DIRECTIONS:
        raise IdentificationError(f"direction must be one of {', '.join(DIRECTIONS)}; "
                                  f"got {direction!r}")
    velocity = as_column(velocity, "velocity", where)
    torque = as_column(torque, "torque", where, length=velocity.size)
    zero = np.flatnonzero(velocity == 0.0)
    if zero.size:
        raise IdentificationError(f"{where.row(int(zero[0]), 'velocity')}: speed 0; a "
                                  "constant-speed test needs a nonzero speed")
    n_pos, n_neg = int(np.sum(velocity > 0)), int(np.sum(velocity < 0))
    if direction in ("both", "each") and (n_pos == 0 or n_neg == 0):
        sign = "positive" if n_neg == 0 else "negative"
        raise IdentificationError(
            f"{where.column('velocity')}: all {velocity.size} speeds are {sign}; a two-sided "
            f"fit needs both directions (fit one side with direction '{sign}')")
    need = STATIC_PARAMETERS + 1
    positive, negative = velocity[velocity > 0], -velocity[velocity < 0]
    sets = {"both": [("", np.abs(velocity))], "positive": [("positive ", positive)],
            "negative": [("negative ", negative)],
            "each": [("positive ", positive), ("negative ", negative)]}[direction]
    for label, speeds in sets:
        distinct = np.unique(speeds).size
        if distinct < need:
            raise IdentificationError(
                f"{where.column('velocity')}: {distinct} distinct {label}speed(s) |ω| in "
                f"{speeds.size} rows, fewer than {need}: the {STATIC_PARAMETERS} parameters "
                "Fc, Fs, ωs, σ2 of eq. 7 need at least one more distinct speed than "
                "parameters (repeated runs at one speed are replicates, not new speeds)")
    return velocity, torque


def check_presliding(time, torque, angle, where: Where = ARRAYS
                     ) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Validated (time, torque, angle): finite, time strictly increasing, the torque varying."""
    time = as_column(time, "time", where)
    torque = as_column(torque, "torque", where, length=time.size)
    angle = as_column(angle, "angle", where, length=time.size)
    need = PRESLIDING_PARAMETERS + 1
    if time.size < need:
        raise IdentificationError(f"{where.column('time')}: {time.size} samples, fewer than "
                                  f"{need} (more than the parameters σ0, σ1)")
    bad = np.flatnonzero(np.diff(time) <= 0)
    if bad.size:
        raise IdentificationError(f"{where.row(int(bad[0]) + 1, 'time')}: time must be strictly "
                                  f"increasing ({time[bad[0] + 1]:.9g} follows {time[bad[0]]:.9g})")
    if np.ptp(torque) == 0.0:
        raise IdentificationError(f"{where.column('torque')}: the torque never changes; a "
                                  "presliding test needs a varying torque")
    return time, torque, angle
