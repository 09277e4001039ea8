"""A campaign's finished runs, written one line each as they complete, for ``--resume``.

``eots campaign ... --out runs.csv`` keeps ``runs.csv.incomplete.jsonl`` beside the CSV
while it runs: a header line (the key of the cases, so a resume with other cases is
refused) and one JSON line per finished run, flushed to disk at once. The CSV itself
is written (atomically) only when every case has run, and the journal is then deleted:
a file named ``runs.csv`` is always a complete campaign; a journal is never mistaken
for one. A line cut short by a kill is ignored (that run is redone).
"""

from __future__ import annotations

import hashlib
import json
import os
from collections.abc import Sequence
from pathlib import Path
from typing import Any

from eots.campaigns.cases import Case
from eots.io.outputs import OutputError


def journal_path(out: Path) -> Path:
    return out.with_name(out.name + ".incomplete.jsonl")


def cases_key(cases: Sequence[Case]) -> str:
    """SHA-1 over every case's full scenario and parameters."""
    digest = hashlib.sha1(usedforsecurity=False)
    for case in cases:
        digest.update(json.dumps([case.params, case.scenario.model_dump(mode="json")],
                                 sort_keys=True, default=str).encode())
    return digest.hexdigest()


class Journal:
    """Append-only record of finished runs (see the module docstring)."""

    def __init__(self, out: Path, cases: Sequence[Case], command: str) -> None:
        self.path = journal_path(out)
        self.key = cases_key(cases)
        self.total = len(cases)
        self.command = command
        self._file = None

    def open(self, *, resume: bool, force: bool) -> dict[int, dict[str, Any]]:
        """Start or continue the journal; return the finished runs (case index -> run).

        An existing journal without ``resume`` is refused (unless ``force``: it is
        discarded); with ``resume`` its cases must be the same.
        """
        finished: dict[int, dict[str, Any]] = {}
        if self.path.exists():
            header, finished = self._read()
            if not resume and not force:
                raise OutputError(
                    f"an unfinished campaign is in {self.path} ({len(finished)} of "
                    f"{header.get('total', '?')} runs done); add --resume to finish it or "
                    "--force to start over")
            if resume and header.get("key") != self.key:
                raise OutputError(
                    f"{self.path} holds a campaign with other cases (started by "
                    f"{header.get('command', '?')!r}); rerun that command with --resume, or "
                    "--force to start over")
            if not resume:
                finished = {}
        try:
            if finished:
                self._file = self.path.open("a", encoding="utf-8")
            else:
                self._file = self.path.open("w", encoding="utf-8")
                self._line({"key": self.key, "total": self.total, "command": self.command})
        except OSError as exc:
            raise OutputError(f"cannot write {self.path}: {exc.strerror or exc}") from None
        return finished

    def add(self, index: int, run: dict[str, Any]) -> None:
        """Record one finished run, on disk before returning."""
        self._line({"case": index, "run": run})

    def close(self, *, complete: bool) -> None:
        if self._file is not None:
            self._file.close()
            self._file = None
        if complete:
            self.path.unlink(missing_ok=True)

    def _line(self, record: dict[str, Any]) -> None:
        assert self._file is not None
        self._file.write(json.dumps(record, default=_plain) + "\n")
        self._file.flush()
        os.fsync(self._file.fileno())

    def _read(self) -> tuple[dict[str, Any], dict[int, dict[str, Any]]]:
        header: dict[str, Any] = {}
        finished: dict[int, dict[str, Any]] = {}
        with self.path.open(encoding="utf-8") as fh:
            for number, line in enumerate(fh):
                try:
                    record = json.loads(line)
                except ValueError:
                    continue  # a line cut short by a kill: that run is redone
                if number == 0:
                    header = record
                elif isinstance(record, dict) and "case" in record:
                    finished[int(record["case"])] = record["run"]
        return header, {i: r for i, r in finished.items() if 0 <= i < self.total}


def _plain(value: Any) -> Any:
    """numpy scalars in a run dict as Python numbers."""
    try:
        return value.item()
    except AttributeError:
        return str(value)

