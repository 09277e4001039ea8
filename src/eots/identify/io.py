"""CSV in and out for identification data, and the ``--out`` folder of the outputs.

Static files have the header ``velocity,torque``; presliding files ``time,torque,angle``.
The units of the columns are chosen by the caller (CLI flags such as
``--velocity-unit deg/s``) and converted by pint; inside, everything is SI radians.

The outputs go into a shared :class:`eots.io.outputs.OutputFolder` (docs/decisions.md
"Outputs"): all or none, listed in ``eots-manifest.json`` with the identify command that
wrote each; a rerun of a command removes the files its earlier run wrote and this one
does not (e.g. an ``identified.toml`` withheld as unreliable), and leaves the files of
the other identify commands alone.
"""

from __future__ import annotations

import io
from pathlib import Path

import numpy as np
import pandas as pd

from eots.identify.diagnostics import IdentificationError
from eots.identify.validation import Where, check_presliding, check_static
from eots.io.outputs import OutputError, OutputFolder, read_manifest
from eots.io.tables import read_columns
from eots.units import from_si, has_dimension

STATIC_SI = {"velocity": "rad/s", "torque": "N*m"}
PRESLIDING_SI = {"time": "s", "torque": "N*m", "angle": "rad"}
CSV_FIRST_ROW = 2  # the header is line 1
#: The manifest of an identify folder written by eots 0.1.0 and before this policy.
LEGACY_MANIFEST = "identify-manifest.json"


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


def output_folder(directory: Path | str, command: str, *, force: bool = False
                  ) -> OutputFolder:
    """The checked ``--out`` folder of ``eots identify <command>`` (check it before the
    work). A folder of an older eots (``identify-manifest.json``, no eots manifest) is
    refused unless ``force``; with it, the old manifest is removed by the write."""
    folder = OutputFolder(directory, f"eots identify {command}", force=force, shared=True)
    if _legacy(folder) and not force:
        raise OutputError(
            f"{folder.option} {folder.path} was written by an older eots identify "
            f"({LEGACY_MANIFEST}); give a new folder, or --force to write into it (files "
            f"of the same name are replaced, the others kept, {LEGACY_MANIFEST} removed)")
    folder.check()
    return folder


def _legacy(folder: OutputFolder) -> bool:
    return (folder.path / LEGACY_MANIFEST).is_file() and read_manifest(folder.path) is None


def write_outputs(folder: OutputFolder, files: dict[str, bytes]) -> tuple[list[Path], list[Path]]:
    """Write ``files`` (name → bytes) into ``folder``, all or none; returns the paths
    written and those of the command's earlier run that were removed."""
    legacy = _legacy(folder)
    with folder.staging() as tmp:
        try:
            for name, data in files.items():
                (tmp / name).write_bytes(data)
        except OSError as exc:
            raise OutputError(f"{folder.option} {folder.path}: cannot write "
                              f"({exc.strerror or exc})") from None
    if legacy:
        (folder.path / LEGACY_MANIFEST).unlink(missing_ok=True)
    return ([folder.path / name for name in files],
            [folder.path / name for name in folder.removed])
