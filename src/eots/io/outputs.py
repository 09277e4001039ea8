"""Atomic, non-destructive outputs (docs/decisions.md "Outputs").

- :func:`check_file_target` refuses, before any work, a file output that cannot be
  written (a directory, a missing or read-only folder).
- :func:`atomic_write` yields a temporary path in the target's folder and renames it
  onto the target only when the block succeeds, so a failed or killed command never
  leaves a half-written file under the name the user gave; :func:`atomic_write_all`
  does it for files that belong together (a trace and its sidecar): all are renamed
  only once all are written. A rename replaces a symlink; it never writes through one.
- :class:`OutputFolder` stages a command's files in a hidden folder inside the output
  folder, then moves them into place and writes ``eots-manifest.json`` (what was
  written, by which command and version, complete or not). It refuses a non-empty
  folder that has no eots manifest unless ``force``, and removes the files of an
  earlier eots run in the same folder that the new run does not write again (with
  ``shared``, only those its own command wrote: ``eots identify static`` then
  ``presliding`` into one folder). A file whose folder inside the output folder is a
  symlink leading out of it, or whose name there is a directory, is refused.

Every failure is an :class:`OutputError` with a one-line message.
"""

from __future__ import annotations

import datetime as dt
import json
import os
import secrets
import shutil
from collections.abc import Iterator
from contextlib import contextmanager
from pathlib import Path
from typing import Any

from eots.io.jsonout import dumps_finite
from eots.io.paths import check_replaceable

MANIFEST = "eots-manifest.json"
STAGING_PREFIX = ".eots-staging-"
TEMP_MARK = ".eots-tmp-"


class OutputError(ValueError):
    """An output that cannot be written, in one line."""


def _version() -> str:
    from importlib.metadata import PackageNotFoundError, version

    try:
        return version("eots")
    except PackageNotFoundError:
        return "unknown"


def _now() -> str:
    return dt.datetime.now(dt.UTC).isoformat(timespec="seconds")


def _reason(exc: OSError) -> str:
    return exc.strerror or str(exc)


def unwritable(folder: Path) -> str | None:
    """Why files cannot be created in ``folder`` (by trying, which ``os.access`` cannot
    tell for root or read-only mounts), or ``None`` if they can."""
    probe = folder / f".eots-probe-{secrets.token_hex(4)}"
    try:
        probe.touch(exist_ok=False)
    except OSError as exc:
        return _reason(exc)
    probe.unlink(missing_ok=True)
    return None


def check_file_target(path: Path, option: str) -> None:
    """Refuse a file output ``path`` that cannot be written (before the work starts)."""
    if path.is_dir():
        raise OutputError(f"{option} {path}: is a directory; give a file name")
    folder = path.parent
    if not folder.is_dir():
        raise OutputError(f"{option} {path}: folder {folder} does not exist")
    reason = unwritable(folder)
    if reason:
        raise OutputError(f"{option} {path}: cannot write in folder {folder} ({reason})")
    check_replaceable(path, option, OutputError)
    if path.exists() and not os.access(path, os.W_OK):  # replacing it would bypass that
        raise OutputError(f"{option} {path}: the file exists and is read-only")


def temporary_name(path: Path) -> Path:
    """A hidden sibling of ``path`` with the same extension (matplotlib and pandas pick
    the format from it): ``dir/.trace.eots-tmp-1a2b3c.csv``."""
    return path.with_name(f".{path.stem}{TEMP_MARK}{secrets.token_hex(3)}{path.suffix}")


@contextmanager
def atomic_write(path: str | Path) -> Iterator[Path]:
    """Yield a temporary path to write; rename it onto ``path`` if the block succeeds.

    On an exception the temporary file is removed and ``path`` is left as it was. An
    ``OSError`` (read-only folder, disk full) becomes an :class:`OutputError`.
    """
    with atomic_write_all([path]) as (tmp,):
        yield tmp


@contextmanager
def atomic_write_all(paths: list[str | Path]) -> Iterator[list[Path]]:
    """:func:`atomic_write` for several files: yield one temporary path each; rename
    them onto ``paths`` (in order) only when the block has written every one of them."""
    targets = [Path(p) for p in paths]
    for path in targets:
        check_replaceable(path, "cannot write", OutputError)
    temps = [temporary_name(path) for path in targets]
    try:
        yield temps
        for tmp, path in zip(temps, targets, strict=True):
            os.replace(tmp, path)
    except OSError as exc:
        raise OutputError(f"cannot write {targets[0]}: {_reason(exc)}") from None
    finally:
        for tmp in temps:
            tmp.unlink(missing_ok=True)


def read_manifest(folder: Path) -> dict[str, Any] | None:
    """The manifest of an eots output folder, or ``None`` if it has none (or not ours)."""
    try:
        data = json.loads((folder / MANIFEST).read_text())
    except (OSError, ValueError):
        return None
    return data if isinstance(data, dict) and data.get("eots_manifest") == 1 else None


def _write_manifest(folder: Path, manifest: dict[str, Any]) -> None:
    with atomic_write(folder / MANIFEST) as tmp:
        tmp.write_text(dumps_finite(manifest, indent=2) + "\n")


class OutputFolder:
    """A folder written by one command, atomically file by file, with a manifest.

    Usage::

        folder = OutputFolder(out, "eots reproduce --quick", force=False)
        folder.check()                      # before the work: refuse early
        with folder.staging() as tmp:       # write everything below ``tmp``
            ...
        # here the files are in ``out`` and the manifest says complete

    While the files move into place the manifest says ``"complete": false``; a command
    killed at any point leaves either the previous complete set or a manifest saying
    the folder is incomplete, never a mix that looks complete. The manifest's
    ``written_by`` names the command of each file; with ``shared`` the files of other
    commands stay (and stay listed), otherwise a run replaces the whole earlier set.
    """

    def __init__(self, path: str | Path, command: str, *, force: bool = False,
                 option: str = "--out", shared: bool = False) -> None:
        self.path = Path(path)
        self.command = command
        self.force = force
        self.option = option
        self.shared = shared
        #: after the commit: the files this run wrote, and the earlier ones it removed
        self.files: list[str] = []
        self.removed: list[str] = []

    def check(self) -> None:
        """Refuse a target that is a file, not writable, or a foreign non-empty folder."""
        where = f"{self.option} {self.path}"
        if self.path.exists() and not self.path.is_dir():
            raise OutputError(f"{where} exists and is not a directory; give a folder")
        if self.path.is_dir():
            reason = unwritable(self.path)
            if reason:
                raise OutputError(f"{where}: cannot write in the folder ({reason})")
            foreign = [p.name for p in self.path.iterdir()
                       if not p.name.startswith(STAGING_PREFIX)]
            if foreign and read_manifest(self.path) is None and not self.force:
                raise OutputError(
                    f"{where} is a non-empty folder that eots did not create (no {MANIFEST}); "
                    "give a new or empty folder, or --force to write into it")
        else:
            parent = existing_parent(self.path)
            reason = unwritable(parent) if parent.is_dir() else "not a directory"
            if reason:
                raise OutputError(f"{where}: cannot create it in {parent} ({reason})")

    @contextmanager
    def staging(self) -> Iterator[Path]:
        """Yield an empty staging folder; on success move its files into place."""
        self.check()
        try:
            self.path.mkdir(parents=True, exist_ok=True)
            for old in self.path.glob(STAGING_PREFIX + "*"):  # left by a killed run
                shutil.rmtree(old, ignore_errors=True)
            tmp = self.path / f"{STAGING_PREFIX}{secrets.token_hex(4)}"
            tmp.mkdir()
        except OSError as exc:
            raise OutputError(f"{self.option} {self.path}: {_reason(exc)}") from None
        try:
            yield tmp
            self._commit(tmp)
        finally:
            shutil.rmtree(tmp, ignore_errors=True)

    def _commit(self, tmp: Path) -> None:
        earlier = _written_by(read_manifest(self.path))
        new = sorted(p.relative_to(tmp).as_posix() for p in tmp.rglob("*") if p.is_file())
        for name in new:
            self._check_target(name)
        kept = {name: by for name, by in earlier.items() if self.shared and by != self.command
                and name not in new and (self.path / name).is_file()}
        written_by = dict(sorted((kept | dict.fromkeys(new, self.command)).items()))
        stale = [name for name in earlier if name not in written_by
                 and _inside(self.path, name) and (self.path / name).is_file()]
        manifest = {"eots_manifest": 1, "command": self.command, "version": _version(),
                    "started": _now(), "finished": None, "complete": False,
                    "files": list(written_by), "written_by": written_by}
        try:
            _write_manifest(self.path, manifest)
            for name in new:
                target = self.path / name
                target.parent.mkdir(parents=True, exist_ok=True)
                os.replace(tmp / name, target)
            for name in stale:  # results of a run before that this one does not replace
                (self.path / name).unlink(missing_ok=True)
            _write_manifest(self.path, manifest | {"finished": _now(), "complete": True})
        except OSError as exc:
            raise OutputError(f"{self.option} {self.path}: {_reason(exc)}") from None
        self.files, self.removed = new, stale

    def _check_target(self, name: str) -> None:
        """Refuse, before anything moves, a file that cannot land at ``name``."""
        where = f"{self.option} {self.path}"
        if not _inside(self.path, str(Path(name).parent)):
            raise OutputError(f"{where}: {Path(name).parent} is a symlink leading out of the "
                              "folder; remove it (eots writes only inside the output folder)")
        if (self.path / name).is_dir():
            raise OutputError(f"{where}: {name} is a directory; remove it (nothing was written)")


def _written_by(manifest: dict[str, Any] | None) -> dict[str, str]:
    """{file: command} of an earlier manifest (files without an entry: its command)."""
    if manifest is None or not isinstance(manifest.get("files"), list):
        return {}
    owners = manifest.get("written_by")
    owners = owners if isinstance(owners, dict) else {}
    return {str(name): str(owners.get(name, manifest.get("command"))) for name in manifest["files"]}


def existing_parent(path: Path) -> Path:
    parent = path.absolute().parent
    while not parent.exists():
        parent = parent.parent
    return parent


def _inside(folder: Path, name: str) -> bool:
    """A manifest entry names a file below ``folder`` (not ``../x`` or ``/x``)."""
    return (folder / name).resolve().is_relative_to(folder.resolve())
