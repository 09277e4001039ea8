"""The Optuna SQLite storage of ``eots tune``, checked before use (Optuna's RDB storage).

A storage that cannot be used is a :class:`StorageError` with one line, and a file that
is not an SQLite database is never opened (so never changed). Trials record a heartbeat;
a trial left running by a killed process is marked failed by the next run on the
storage after :data:`GRACE_S` (Optuna's ``fail_stale_trials``). SQLite waits up to
:data:`LOCK_TIMEOUT_S` for another process's write, so two runs can share one file.
"""

from __future__ import annotations

import time
import warnings
from pathlib import Path

import optuna

from eots.io.outputs import existing_parent, unwritable
from eots.io.paths import check_regular_file

SQLITE_MAGIC = b"SQLite format 3\x00"
HEARTBEAT_S = 30
GRACE_S = 90
LOCK_TIMEOUT_S = 60
#: tries to open a storage that a concurrent run is creating (its tables appear meanwhile)
SCHEMA_RACE_ATTEMPTS = 5


class StorageError(ValueError):
    """A ``--storage`` that cannot be used, in one line."""


def check_storage_file(path: Path) -> None:
    """Refuse a directory, a non-SQLite file, or a folder that cannot hold the file."""
    where = f"--storage {path}"
    if path.is_dir():
        raise StorageError(f"{where} is a directory; give an SQLite file name, e.g. tuning.db")
    if path.exists():
        check_regular_file(path, "--storage", "an SQLite file", StorageError)
        with path.open("rb") as fh:
            head = fh.read(len(SQLITE_MAGIC))
        if head and head != SQLITE_MAGIC:
            raise StorageError(f"{where} is not an SQLite database (left unchanged); give a "
                               "new file name or an Optuna SQLite storage")
    folder = existing_parent(path)
    reason = unwritable(folder) if folder.is_dir() else "not a directory"
    if reason:  # SQLite writes a journal beside the file
        raise StorageError(f"{where}: cannot write in folder {folder} ({reason})")


def open_storage(path: Path) -> optuna.storages.RDBStorage:
    """The checked storage, created (with its folder) if needed."""
    import sqlalchemy.exc

    check_storage_file(path)
    attempt = 0
    while True:
        try:
            path.parent.mkdir(parents=True, exist_ok=True)
            with warnings.catch_warnings():  # heartbeats are "experimental" since Optuna 2.9
                warnings.simplefilter("ignore", optuna.exceptions.ExperimentalWarning)
                return optuna.storages.RDBStorage(
                    f"sqlite:///{path.resolve()}", heartbeat_interval=HEARTBEAT_S,
                    grace_period=GRACE_S,
                    engine_kwargs={"connect_args": {"timeout": LOCK_TIMEOUT_S}})
        except (OSError, sqlalchemy.exc.SQLAlchemyError) as exc:
            # two runs creating one new storage at once: the other one made the tables
            attempt += 1
            reason = storage_reason(exc)
            racing = "already exists" in reason or "UNIQUE constraint failed" in reason
            if racing and attempt < SCHEMA_RACE_ATTEMPTS:
                time.sleep(0.2 * attempt)
                continue
            raise StorageError(f"--storage {path}: cannot be used as an Optuna storage "
                               f"({reason})") from None


def storage_reason(exc: BaseException) -> str:
    """The first line of a database error, without SQLAlchemy's background link."""
    orig = getattr(exc, "orig", None)
    text = str(orig if orig is not None else exc)
    return text.splitlines()[0][:200] if text else type(exc).__name__
