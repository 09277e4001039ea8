"""Shared fixtures: the paper's axis and small scenarios built in SI from Python; the
engine warmed once before any test runs."""

from __future__ import annotations

import fcntl
import math
import warnings

import pytest

from eots.config.plant import Axis, StribeckWarning
from eots.config.presets import load_axis

DEG = math.pi / 180


@pytest.fixture(scope="session")
def paper_axis() -> Axis:
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", StribeckWarning)
        return load_axis("paper-2019")


@pytest.fixture(scope="session")
def swapped_axis() -> Axis:
    return load_axis("paper-2019-swapped")


@pytest.fixture(scope="session", autouse=True)
def warm_engine() -> None:
    """Compile (or load) every kernel before the tests, one worker at a time: under
    ``pytest -n 2`` the first worker compiles each kernel once and the other loads it
    from the cache, instead of both compiling the same kernels side by side."""
    from eots._numba_cache import cache_folder
    from eots.sim.warm import warm

    folder = cache_folder()
    folder.mkdir(parents=True, exist_ok=True)
    with open(folder / ".warm.lock", "w") as lock:
        fcntl.flock(lock, fcntl.LOCK_EX)
        try:
            for _ in warm():
                pass
        finally:
            fcntl.flock(lock, fcntl.LOCK_UN)
