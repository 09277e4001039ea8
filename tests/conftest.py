"""Shared fixtures: the paper's axis and small scenarios built in SI from Python; the
engine warmed once before any test runs."""

from __future__ import annotations

import math
import os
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


@pytest.fixture
def quiet_tuning():
    """Optuna's per-trial log lines and the tuning's UserWarnings off (the tuning tests)."""
    import optuna

    optuna.logging.set_verbosity(optuna.logging.WARNING)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", UserWarning)
        yield


@pytest.fixture(scope="session", autouse=True)
def warm_engine() -> None:
    """Compile (or load) every kernel before the tests: under ``pytest -n 2`` the two
    workers take the parts of the warm-up from opposite ends, each part under its own
    lock (:func:`eots.sim.warm.warm`), so that the two cores compile different kernels
    side by side and no kernel is compiled twice."""
    from eots.sim.warm import warm_lane

    warm_lane(int(os.environ.get("PYTEST_XDIST_WORKER", "gw0").removeprefix("gw") or 0))
