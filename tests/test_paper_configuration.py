"""The printed law on a sampled rig (docs/model.md §3a.1–2), through the `paper` gains family.

sgn(s), observer gain γ = 1 and no projection: fine in the ideal loop, a full-drive
limit cycle with runaway estimates on the 1 kHz, 0.01° rig — the reason the rig
scenarios' tuned gains use γ < 1 and projection.
"""

from __future__ import annotations

import warnings

import numpy as np
import pytest

from eots import load_scenario, simulate


def run(scenario: str, controller: str, gains: str | None):
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", UserWarning)
        sc = load_scenario(scenario, controller, gains=gains, overrides={"duration": "5 s"})
    return sc, simulate(sc)


def saturated_fraction(sc, r) -> float:
    return float(np.mean(np.abs(r.voltage) >= sc.rig.drive_limit * (1 - 1e-9)))


@pytest.mark.parametrize("controller", ["nftsm", "aibsm"])
def test_printed_law_limit_cycles_on_the_rig(controller: str) -> None:
    sc, r = run("sine", controller, "paper")
    assert sc.controller.estimation.gamma == 1.0 and not sc.controller.estimation.projection
    assert saturated_fraction(sc, r) > 0.5  # measured 0.85 (nftsm), 1.00 (aibsm) over 10 s
    assert r.muhat.max() > sc.axis.friction.mu_bounds.high  # μ̂ leaves its bounds
    tuned_sc, tuned = run("sine", controller, None)
    assert saturated_fraction(tuned_sc, tuned) < 0.05


def test_printed_law_tracks_in_the_ideal_loop() -> None:
    _, r = run("sim-sine", "nftsm", "paper")
    assert np.degrees(np.sqrt(np.mean(r.error ** 2))) < 1e-3  # measured 3.9e-5° over 10 s
