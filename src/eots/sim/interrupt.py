"""Ctrl-C during a compiled run (issue 10 "Resumable long work").

A numba kernel does not return to the interpreter until it is done, so the signal would
wait for the end of the run. :func:`run_interruptibly` runs the kernel (compiled with
``nogil=True``) in a worker thread while the main thread waits in short slices; on
Ctrl-C it sets the ``stop`` flag the kernel polls (every 4096 plant steps or 256
samples: well under a millisecond of wall time) and waits for the kernel to return what
it has computed.
"""

from __future__ import annotations

import threading
from collections.abc import Callable
from typing import Any

import numpy as np

POLL_S = 0.05


class SimulationInterrupted(KeyboardInterrupt):
    """Ctrl-C stopped a run; ``result`` holds the signals computed until then."""

    def __init__(self, message: str, result: Any) -> None:
        super().__init__(message)
        self.result = result


def run_interruptibly(kernel: Callable, args: tuple, stop: np.ndarray) -> tuple[Any, bool]:
    """(kernel(*args), interrupted): the kernel's return value, and whether Ctrl-C came."""
    values, interrupted = run_all_interruptibly([(kernel, args)], stop)
    return values[0], interrupted


def run_all_interruptibly(calls: list[tuple[Callable, tuple]], stop: np.ndarray
                          ) -> tuple[list[Any], bool]:
    """Each ``kernel(*args)`` of ``calls`` in its own thread, at once (nogil kernels run in
    parallel); their return values, and whether Ctrl-C came (all share ``stop``)."""
    outcomes: list[dict[str, Any]] = [{} for _ in calls]
    events = [threading.Event() for _ in calls]

    def work(index: int) -> None:
        kernel, args = calls[index]
        try:
            outcomes[index]["value"] = kernel(*args)
        except BaseException as exc:  # re-raised in the caller's thread
            outcomes[index]["error"] = exc
        finally:
            events[index].set()

    # Events, not Thread.join: a join interrupted by Ctrl-C can report the thread dead
    for index in range(len(calls)):
        threading.Thread(target=work, args=(index,), name=f"eots-kernel-{index}",
                         daemon=True).start()
    interrupted = False
    for done in events:
        while not done.is_set():
            try:
                done.wait(POLL_S)
            except KeyboardInterrupt:
                interrupted = True
                stop[0] = 1
    for outcome in outcomes:
        if "error" in outcome:
            raise outcome["error"]
    return [outcome["value"] for outcome in outcomes], interrupted
