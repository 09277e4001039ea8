"""Reading CSV tables with named columns and units, with errors that name file, row, column."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pandas as pd

from eots.units import UnitError, has_dimension, to_si


class TableError(ValueError):
    """A malformed data file: the message names the file and the row or column."""


def read_columns(path: Path | str, units: dict[str, str], si_units: dict[str, str], *,
                 increasing: str | None = None, min_rows: int = 2) -> dict[str, np.ndarray]:
    """Read ``units.keys()`` from a CSV with a header row and convert each column to SI.

    ``units`` maps column → unit in the file; ``si_units`` column → SI unit.
    ``increasing`` names a column that must be strictly increasing (time).
    """
    path = Path(path)
    try:
        frame = pd.read_csv(path)
    except FileNotFoundError:
        raise TableError(f"{path}: no such file") from None
    except (pd.errors.ParserError, pd.errors.EmptyDataError, UnicodeDecodeError) as exc:
        raise TableError(f"{path}: not a readable CSV ({exc})") from None
    frame.columns = [str(c).strip() for c in frame.columns]
    missing = [c for c in units if c not in frame.columns]
    if missing:
        raise TableError(f"{path}: missing column(s) {missing}; found {list(frame.columns)}")
    if len(frame) < min_rows:
        raise TableError(f"{path}: {len(frame)} data rows; at least {min_rows} needed")
    out: dict[str, np.ndarray] = {}
    for col, unit in units.items():
        si = si_units[col]
        if not has_dimension(unit, si):
            raise TableError(f"{path}: column {col!r}: unit {unit!r} is unknown or not a {si} unit")
        values = pd.to_numeric(frame[col], errors="coerce").to_numpy(dtype=float)
        bad = np.flatnonzero(~np.isfinite(values))
        if bad.size:
            row = int(bad[0]) + 2  # 1-based, after the header line
            raise TableError(f"{path}: row {row}, column {col!r}: {frame[col].iloc[bad[0]]!r} is "
                             "not a finite number")
        try:
            out[col] = values * to_si(f"1 {unit}", si)
        except UnitError as exc:
            raise TableError(f"{path}: column {col!r}: {exc}") from None
    if increasing is not None:
        steps = np.diff(out[increasing])
        bad = np.flatnonzero(steps <= 0)
        if bad.size:
            raise TableError(f"{path}: row {int(bad[0]) + 3}, column {increasing!r}: values must "
                             "be strictly increasing")
    return out
