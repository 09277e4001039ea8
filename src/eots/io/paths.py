"""Paths that must be regular files (docs/decisions.md "Regular files only").

Opening a FIFO blocks until something writes to it, a device reads forever or
(``/dev/full``) fails every write, a directory or a socket cannot be opened at all.
Every input a command reads as a file (TOML, CSV tables, journals, storages, traces)
and every file output it would replace is checked here first, with ``os.stat``
(a symlink counts as what it points to), before it is opened.
"""

from __future__ import annotations

import os
import stat
from pathlib import Path

_KINDS = ((stat.S_ISDIR, "is a folder"), (stat.S_ISFIFO, "is a FIFO (named pipe)"),
          (stat.S_ISCHR, "is a character device"), (stat.S_ISBLK, "is a block device"),
          (stat.S_ISSOCK, "is a socket"))


class NotARegularFile(ValueError):
    """A path that should be a regular file and is not, in one line."""


def not_regular(path: Path | str) -> str | None:
    """Why ``path`` is not a regular file (``"no such file"``, ``"is a FIFO (named
    pipe)"``, ...), or ``None`` if it is one."""
    try:
        mode = os.stat(path).st_mode
    except FileNotFoundError:
        return "no such file"
    except OSError as exc:
        return f"cannot be read ({exc.strerror or exc})"
    if stat.S_ISREG(mode):
        return None
    return next((text for test, text in _KINDS if test(mode)), "is not a regular file")


def check_regular_file(path: Path | str, what: str = "", kind: str = "a regular file",
                       error: type[ValueError] = NotARegularFile) -> Path:
    """``path`` if it is a regular file, else ``error`` with one line:
    ``"<what> <path>: is a FIFO (named pipe), not <kind>"`` or ``"...: no such file"``."""
    reason = not_regular(path)
    if reason is None:
        return Path(path)
    where = f"{what} {path}" if what else str(path)
    raise error(f"{where}: {reason}" + ("" if reason == "no such file" else f", not {kind}"))


def check_replaceable(path: Path | str, what: str = "",
                      error: type[ValueError] = NotARegularFile) -> None:
    """An output ``path`` may be created or replace a regular file (or a symlink, which
    is replaced, never followed); anything else existing there is refused."""
    path = Path(path)
    if path.is_symlink() or not path.exists():
        return
    check_regular_file(path, what, "a file an output may replace", error)
