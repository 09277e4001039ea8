"""Shared fixtures: the paper's axis and small scenarios built in SI from Python."""

from __future__ import annotations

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
