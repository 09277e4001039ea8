"""A campaign's finished runs, written one line each as they complete, for ``--resume``.

``eots campaign ... --out runs.csv`` keeps ``runs.csv.incomplete.jsonl`` beside the CSV
while it runs: a header line (the key of the cases, so a resume with other cases is
refused) and one JSON line per finished run, flushed to disk at once. The CSV itself
is written (atomically) only when every case has run, and the journal is then deleted:
a file named ``runs.csv`` is always a complete campaign; a journal is never mistaken
for one. A last line cut short by a kill is ignored (that run is redone); a journal that
is not a regular file, not UTF-8 JSON lines, has no header, or a malformed line before
the last is refused with the line number (``--force`` starts over).
"""

from __future__ import annotations

import hashlib
import json
import os
from collections.abc import Sequence
from pathlib import Path
from typing import Any

from eots.campaigns.cases import Case
from eots.io.jsonout import dumps_finite
from eots.io.outputs import OutputError, atomic_write
from eots.io.paths import check_regular_file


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
        if self.path.is_symlink():
            raise OutputError(f"campaign journal {self.path}: is a symlink; eots keeps its "
                              "journal as a regular file beside --out (remove the link)")
        if self.path.exists():
            check_regular_file(self.path, "campaign journal", "a campaign journal", OutputError)
            try:
                header, finished = self._read()
            except OutputError:
                if not force:
                    raise
                header = {}  # --force: a journal that is not one is started over
            if not resume and not force:
                raise OutputError(
                    f"an unfinished campaign is in {self.path} ({len(finished)} of "
                    f"{header.get('total', '?')} runs done); add --resume to finish it or "
                    "--force to start over")
            if resume and header and header.get("key") != self.key:
                raise OutputError(
                    f"{self.path} holds a campaign with other cases (started by "
                    f"{header.get('command', '?')!r}); rerun that command with --resume, or "
                    "--force to start over")
            if not resume or not header:
                finished = {}
        try:
            if not finished:  # a new journal: its header written whole, then appended to
                head = {"key": self.key, "total": self.total, "command": self.command}
                with atomic_write(self.path) as tmp:
                    tmp.write_text(dumps_finite(head) + "\n", encoding="utf-8")
            self._file = self.path.open("a", encoding="utf-8")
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
        try:
            self._file.write(dumps_finite(record, non_finite="null") + "\n")
            self._file.flush()
            os.fsync(self._file.fileno())
        except OSError as exc:
            raise OutputError(f"cannot write {self.path}: {exc.strerror or exc}; the runs "
                              "recorded before are kept, add --resume to finish") from None

    def _read(self) -> tuple[dict[str, Any], dict[int, dict[str, Any]]]:
        """(header, finished runs); :class:`OutputError` naming the line for a journal
        that is not one (a cut-short last line is a killed write, and ignored)."""
        try:
            lines = self.path.read_bytes().decode("utf-8").splitlines()
        except UnicodeDecodeError:
            raise self._corrupt("not UTF-8 text") from None
        except OSError as exc:
            raise OutputError(f"cannot read {self.path}: {exc.strerror or exc}") from None
        records = []
        for number, line in enumerate(lines, start=1):
            try:
                records.append(json.loads(line))
            except ValueError:
                if number < len(lines) or number == 1:
                    raise self._corrupt(f"line {number} is not JSON") from None
        if not records or not isinstance(records[0], dict) or "key" not in records[0]:
            raise self._corrupt("line 1 is not a campaign header")
        finished: dict[int, dict[str, Any]] = {}
        for number, record in enumerate(records[1:], start=2):
            if not (isinstance(record, dict) and isinstance(record.get("case"), int)
                    and isinstance(record.get("run"), dict)):
                raise self._corrupt(f"line {number} is not a finished run")
            finished[record["case"]] = record["run"]
        return records[0], {i: r for i, r in finished.items() if 0 <= i < self.total}

    def _corrupt(self, why: str) -> OutputError:
        return OutputError(f"campaign journal {self.path}: {why}; it is not a journal eots "
                           "wrote (left unchanged): --force starts the campaign over")


