"""Reading CSV tables with named columns and units, with errors that name file, row, column."""

from __future__ import annotations

from functools import lru_cache
from pathlib import Path

import numpy as np

from eots.io.paths import check_regular_file
from eots.units import UnitError, unit_scale

COVERAGE_TOLERANCE = 1e-9  # relative to the run's duration


class TableError(ValueError):
    """A malformed data file: the message names the file and the row or column."""


def read_columns(path: Path | str, units: dict[str, str], si_units: dict[str, str], *,
                 increasing: str | None = None, min_rows: int = 2) -> dict[str, np.ndarray]:
    """Read ``units.keys()`` from a CSV with a header row and convert each column to SI.

    ``units`` maps column → unit in the file; ``si_units`` column → SI unit.
    ``increasing`` names a column that must be strictly increasing (time).
    """
    import pandas as pd

    path = Path(path)
    scales = {}
    for col, unit in units.items():
        try:
            scales[col] = unit_scale(unit, si_units[col], what=f"{path}: column {col!r}")
        except UnitError as exc:
            raise TableError(str(exc)) from None
    check_regular_file(path, kind="a CSV file", error=TableError)
    try:
        frame = pd.read_csv(path)
    except (pd.errors.ParserError, pd.errors.EmptyDataError, UnicodeDecodeError,
            OSError) as exc:
        detail = " ".join(str(exc).split())
        raise TableError(f"{path}: not a readable CSV ({detail})") from None
    frame.columns = [str(c).strip() for c in frame.columns]
    missing = [c for c in units if c not in frame.columns]
    if missing:
        raise TableError(f"{path}: missing column(s) {missing}; found {list(frame.columns)}")
    if len(frame) < min_rows:
        raise TableError(f"{path}: {len(frame)} data rows; at least {min_rows} needed")
    out: dict[str, np.ndarray] = {}
    for col in units:
        values = pd.to_numeric(frame[col], errors="coerce").to_numpy(dtype=float)
        bad = np.flatnonzero(~np.isfinite(values))
        if bad.size:
            row = int(bad[0]) + 2  # 1-based, after the header line
            raise TableError(f"{path}: row {row}, column {col!r}: {frame[col].iloc[bad[0]]!r} is "
                             "not a finite number")
        out[col] = values * scales[col]
        if not np.all(np.isfinite(out[col])):
            raise TableError(f"{path}: column {col!r}: values overflow when converted to "
                             f"{si_units[col]}")
    if increasing is not None:
        steps = np.diff(out[increasing])
        bad = np.flatnonzero(steps <= 0)
        if bad.size:
            raise TableError(f"{path}: row {int(bad[0]) + 3}, column {increasing!r}: values must "
                             "be strictly increasing")
    return out


def check_coverage(path: Path | str, span: tuple[float, float], duration: float, *,
                   hold_last: bool, field: str) -> None:
    """A table must span the run [0, ``duration``] (s) unless ``hold_last`` accepts that
    its first and last values are held beyond its ends; else one line naming ``field``,
    the file and the span it covers."""
    if hold_last:
        return
    first, last = span
    slack = COVERAGE_TOLERANCE * duration
    if first > slack or last < duration - slack:
        raise TableError(
            f"{field}: {path} covers t = {first:g} … {last:g} s but the run spans 0 … "
            f"{duration:g} s; extend the table or set hold_last = true to hold its end values")


def time_span(path: Path | str, units: dict[str, str], si_units: dict[str, str]
              ) -> tuple[float, float]:
    """(first, last) time (s) of a validated table; read once per file version."""
    path = Path(path)
    try:
        stat = path.stat()
        version = (stat.st_mtime_ns, stat.st_size)
    except OSError:
        version = None  # read_columns gives the error
    return _time_span(str(path), version, tuple(units.items()), tuple(si_units.items()))


@lru_cache(maxsize=64)
def _time_span(path: str, version: tuple[int, int] | None, units: tuple, si_units: tuple
               ) -> tuple[float, float]:
    time = read_columns(path, dict(units), dict(si_units), increasing="time")["time"]
    return float(time[0]), float(time[-1])
