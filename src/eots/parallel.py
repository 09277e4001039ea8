"""Process pools whose workers die with their parent (docs/decisions.md "Outputs").

A worker of :func:`process_pool` asks Linux to SIGKILL it when its parent dies
(``prctl(PR_SET_PDEATHSIG)``, immediate even while a compiled kernel holds the GIL) and
runs a daemon thread that exits the process when the parent's pid changes (any
platform, within :data:`POLL_S` once the interpreter can run it). A parent killed with
SIGKILL therefore leaves no worker running.
"""

from __future__ import annotations

import ctypes
import os
import signal
import sys
import threading
import time
from collections.abc import Callable
from concurrent.futures import ProcessPoolExecutor
from typing import Any

POLL_S = 0.5
PR_SET_PDEATHSIG = 1


def watch_parent(parent: int, then: Callable[[], Any] | None = None) -> None:
    """Pool initializer: die when process ``parent`` does; then run ``then``."""
    if sys.platform.startswith("linux"):
        try:
            libc = ctypes.CDLL(None, use_errno=True)
            libc.prctl(PR_SET_PDEATHSIG, signal.SIGKILL, 0, 0, 0)
        except (OSError, AttributeError):
            pass  # the polling thread below still works
    if os.getppid() != parent:  # the parent died before prctl took effect
        os._exit(1)

    def poll() -> None:
        while os.getppid() == parent:
            time.sleep(POLL_S)
        os._exit(1)

    threading.Thread(target=poll, name="eots-watch-parent", daemon=True).start()
    if then is not None:
        then()


def process_pool(max_workers: int, *, mp_context=None,
                 initializer: Callable[[], Any] | None = None) -> ProcessPoolExecutor:
    """A ``ProcessPoolExecutor`` whose workers watch this process (:func:`watch_parent`)."""
    return ProcessPoolExecutor(max_workers=max_workers, mp_context=mp_context,
                               initializer=watch_parent, initargs=(os.getpid(), initializer))
