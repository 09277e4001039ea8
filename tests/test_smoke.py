"""End-to-end smoke: every preset scenario loads and runs briefly for every controller."""

from __future__ import annotations

import warnings

import numpy as np
import pytest

from eots import load_scenario, simulate
from eots.config.plant import StribeckWarning
from eots.config.presets import CONTROLLER_IDS, scenario_names


@pytest.mark.parametrize("scenario", scenario_names())
@pytest.mark.parametrize("controller", CONTROLLER_IDS)
def test_preset_runs_and_tracks(scenario: str, controller: str) -> None:
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", StribeckWarning)
        warnings.simplefilter("ignore", UserWarning)
        sc = load_scenario(scenario, controller, overrides={"duration": "0.5 s"})
    r = simulate(sc)
    angles = ("angle_az", "angle_el") if r.meta.get("axes") == 2 else ("angle",)
    assert all(np.all(np.isfinite(r[name])) for name in angles)
    assert r.t[-1] == pytest.approx(0.5, abs=2e-3)
