"""Warnings recorded per thread.

``warnings.catch_warnings`` swaps process-wide state (the filters and the function that
shows a warning) and restores it on exit, so two threads recording at once lose or
swap each other's warnings (Python's documentation says it is not thread-safe). Here
the calling thread installs one hook for the duration of its worker threads
(:func:`thread_recording`), and each worker keeps what it raises in its own list
(:func:`recorded_here`).

The limit: code inside a worker that itself enters ``catch_warnings`` replaces the hook
for every thread until it leaves. numba's compiler does, while it types a kernel, so a
pool whose first task compiles should run that task alone first
(:func:`eots.analysis.freqresp.isolation.isolation_response` does).
"""

from __future__ import annotations

import threading
import warnings
from collections.abc import Iterator
from contextlib import contextmanager

_local = threading.local()
_installed = 0  # thread_recording contexts open


@contextmanager
def thread_recording() -> Iterator[None]:
    """Around a pool of threads: every warning is shown always (``simplefilter("always")``)
    and goes to the list of the thread that raised it inside :func:`recorded_here`, or,
    from any other thread, where it went before (an outer ``catch_warnings(record=True)``
    or stderr)."""
    global _installed
    with warnings.catch_warnings():
        warnings.simplefilter("always")
        before = warnings.showwarning

        def keep(message, category, filename, lineno, file=None, line=None) -> None:
            kept = getattr(_local, "kept", None)
            if kept is None:
                before(message, category, filename, lineno, file, line)
            else:
                kept.append(warnings.WarningMessage(message, category, filename, lineno, file,
                                                    line))

        warnings.showwarning = keep
        _installed += 1
        try:
            yield
        finally:
            _installed -= 1


@contextmanager
def recorded_here() -> Iterator[list[warnings.WarningMessage]]:
    """The warnings this thread raises inside, in order (under :func:`thread_recording`;
    RuntimeError without it, where nothing would be recorded). Nested, the inner list
    takes what is raised inside it and the outer one the rest."""
    if not _installed:
        raise RuntimeError("recorded_here() records only under thread_recording(), "
                           "entered by the thread that starts the pool")
    kept: list[warnings.WarningMessage] = []
    outer = getattr(_local, "kept", None)
    _local.kept = kept
    try:
        yield kept
    finally:
        _local.kept = outer
