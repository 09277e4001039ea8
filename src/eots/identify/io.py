"""CSV in and out for identification data, and all-or-nothing writing of outputs.

Static files have the header ``velocity,torque``; presliding files ``time,torque,angle``.
The units of the columns are chosen by the caller (CLI flags such as
``--velocity-unit deg/s``) and converted by pint; inside, everything is SI radians.

``write_outputs`` keeps a manifest in the output folder (``MANIFEST``: which identify
command wrote each file), so that a rerun of a command removes the files its earlier run
wrote and this one does not (e.g. an ``identified.toml`` withheld as unreliable), and
leaves the files of the other commands and of the user alone.
"""

from __future__ import annotations

import contextlib
import io
import json
from pathlib import Path

import numpy as np
import pandas as pd

from eots.identify.diagnostics import IdentificationError
from eots.identify.validation import Where, check_presliding, check_static
from eots.io.jsonout import dumps_finite
from eots.io.outputs import temporary_name
from eots.io.tables import read_columns
from eots.units import from_si, has_dimension

STATIC_SI = {"velocity": "rad/s", "torque": "N*m"}
PRESLIDING_SI = {"time": "s", "torque": "N*m", "angle": "rad"}
CSV_FIRST_ROW = 2  # the header is line 1
#: The manifest of an output folder: {"tool": MANIFEST_TOOL, "files": {name: command}}.
MANIFEST = "identify-manifest.json"
MANIFEST_TOOL = "eots identify"


def check_units(units: dict[str, str], si_units: dict[str, str]) -> None:
    """Every unit converts to its column's SI unit, else an error naming the column."""
    for column, unit in units.items():
        if not has_dimension(unit, si_units[column]):
            raise IdentificationError(f"{column} unit {unit!r} is unknown or not a "
                                      f"{si_units[column]} unit")


def read_static_csv(path: Path | str, *, velocity_unit: str = "rad/s", torque_unit: str = "N*m",
                    direction: str = "both") -> tuple[np.ndarray, np.ndarray]:
    """(velocity rad/s, torque N m) from a static-test CSV, validated for ``direction``."""
    cols = read_columns(path, {"velocity": velocity_unit, "torque": torque_unit}, STATIC_SI,
                        min_rows=1)
    return check_static(cols["velocity"], cols["torque"], direction,
                        Where(str(path), CSV_FIRST_ROW))


def _data_rows(path: Path | str) -> int:
    """Lines after the header, counted without parsing (a file that cannot be read is
    left to the CSV reader's error)."""
    try:
        with open(path, "rb") as fh:
            lines = sum(chunk.count(b"\n") for chunk in iter(lambda: fh.read(1 << 20), b""))
    except OSError:
        return 0
    return max(lines - 1, 0)


def read_presliding_csv(path: Path | str, *, time_unit: str = "s", torque_unit: str = "N*m",
                        angle_unit: str = "rad", max_rows: int | None = None
                        ) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """(time s, torque N m, angle rad) from a presliding-test CSV, validated; a file of more
    than ``max_rows`` data lines is refused before it is parsed."""
    if max_rows is not None and (rows := _data_rows(path)) > max_rows + 1:
        raise IdentificationError(f"{path}: about {rows} rows; {too_long(max_rows)}")
    cols = read_columns(path, {"time": time_unit, "torque": torque_unit, "angle": angle_unit},
                        PRESLIDING_SI, increasing="time", min_rows=1)
    return check_presliding(cols["time"], cols["torque"], cols["angle"],
                            Where(str(path), CSV_FIRST_ROW))


def too_long(max_rows: int) -> str:
    """Why a presliding record is refused, and what to do."""
    return (f"the presliding fit takes at most {max_rows} samples (about 20 s per 100 000 on "
            "two cores): cut or decimate the record, or raise the limit (--max-rows)")


def csv_bytes(columns: dict[str, np.ndarray], units: dict[str, str],
              si_units: dict[str, str]) -> bytes:
    """CSV text (header = column names) with each SI column converted to ``units``."""
    check_units(units, si_units)
    frame = pd.DataFrame({name: np.asarray(values) * from_si(1.0, si_units[name], units[name])
                          for name, values in columns.items()})
    return frame.to_csv(index=False, float_format="%.17g").encode()


def figure_bytes(figure) -> bytes:
    """A matplotlib figure as PNG bytes."""
    buffer = io.BytesIO()
    figure.savefig(buffer, format="png", dpi=120)
    return buffer.getvalue()


def write_files(directory: Path | str, files: dict[str, bytes]) -> list[Path]:
    """Write every file or none: each goes to a temporary file in ``directory`` first (a
    hidden sibling, :func:`eots.io.outputs.temporary_name`), and only when all are written
    are they renamed into place."""
    directory = Path(directory)
    if directory.exists() and not directory.is_dir():
        raise NotADirectoryError(f"{directory} exists and is not a directory")
    blocked = [name for name in files if (directory / name).is_dir()]
    if blocked:
        raise IsADirectoryError(f"{directory / blocked[0]} is a directory; nothing was written")
    directory.mkdir(parents=True, exist_ok=True)
    staged: list[tuple[str, Path]] = []
    try:
        for name, data in files.items():
            tmp = temporary_name(directory / name)
            staged.append((name, tmp))
            with tmp.open("xb") as fh:
                fh.write(data)
        placed = []
        for name, tmp in staged:
            tmp.replace(directory / name)
            placed.append(directory / name)
        return placed
    finally:
        for _, tmp in staged:
            with contextlib.suppress(FileNotFoundError):
                tmp.unlink()


def _manifest(directory: Path) -> dict[str, str]:
    """The {file: command} record of the folder's earlier identify runs ({} if none)."""
    path = directory / MANIFEST
    if not path.is_file():
        return {}
    try:
        data = json.loads(path.read_text())
        files = data["files"] if data.get("tool") == MANIFEST_TOOL else None
    except (ValueError, KeyError, AttributeError, TypeError):
        files = None
    if not isinstance(files, dict):
        raise ValueError(f"{path} is not an eots identify manifest; remove it or choose "
                         "another folder")
    return {str(k): str(v) for k, v in files.items()}


def write_outputs(directory: Path | str, files: dict[str, bytes], command: str, *,
                  force: bool = False) -> tuple[list[Path], list[Path]]:
    """Write ``files`` (all or none) with the folder's manifest, then remove the files an
    earlier run of ``command`` wrote there that this run did not; returns (written, removed).
    A file of the same name that no eots identify wrote is not replaced unless ``force``.
    """
    directory = Path(directory)
    earlier = _manifest(directory) if directory.is_dir() else {}
    foreign = sorted(name for name in (*files, MANIFEST)
                     if (directory / name).exists() and name not in earlier
                     and not (name == MANIFEST and earlier))
    if foreign and not force:
        raise FileExistsError(f"{', '.join(foreign)} already there and not written by eots "
                              "identify; nothing was written (--force replaces them)")
    stale = [name for name, by in earlier.items() if by == command and name not in files]
    record = {name: by for name, by in earlier.items() if name not in stale}
    record |= dict.fromkeys(files, command)
    manifest = dumps_finite({"tool": MANIFEST_TOOL, "files": record}, indent=2) + "\n"
    written = write_files(directory, files | {MANIFEST: manifest.encode()})
    removed = []
    for name in stale:
        path = directory / name
        if path.is_file():
            path.unlink()
            removed.append(path)
    return written[:-1], removed
