"""The gyro-held angle (``sensors.angle_source = "gyro"``, issue 21 item 2): the angle the
controllers read is the sum of the measured gyro rates times Ts from the true angle at
t = 0, checked on the logged samples; its drift floor is N √(T/4) and |b| T/√3."""

from __future__ import annotations

import math
import warnings

import numpy as np
import pytest

from eots import load_scenario, simulate
from eots.analysis.metrics import summary
from eots.config.presets import ConfigError

SHORT = {"duration": "2 s", "sensors": {"angle_source": "gyro"}}


@pytest.fixture(scope="module")
def held():
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        return simulate(load_scenario("stab-ship", "aibsm", overrides=SHORT))


def test_the_held_angle_integrates_the_measured_gyro_rate(held) -> None:
    s, ts = held.signals, 1e-3
    assert np.allclose(np.diff(s["t"]), ts)  # one logged row per sample
    for axis in ("az", "el"):
        angle, rate = s[f"angle_meas_{axis}"], s[f"rate_meas_{axis}"]
        assert angle[0] == s[f"inertial_angle_{axis}"][0]
        summed = angle[0] + ts * np.concatenate([[0.0], np.cumsum(rate[:-1])])
        assert np.max(np.abs(angle - summed)) < 1e-12
        # it drifts from the true inertial angle: the gyro's bias alone is 1.7e-5 rad/s
        assert np.max(np.abs(angle - s[f"inertial_angle_{axis}"])) > 1e-6


def test_the_drift_floor_is_stated(held) -> None:
    floor = summary(held)["gyro_drift_floor_urad"]
    density, bias, T = 0.002 * math.pi / 180, 0.001 * math.pi / 180, 2.0
    for axis in ("el", "xel"):
        assert floor[axis]["random_walk"] == pytest.approx(density * math.sqrt(T / 4) * 1e6,
                                                           rel=1e-12)
        assert floor[axis]["bias"] == pytest.approx(bias * T / math.sqrt(3) * 1e6, rel=1e-12)


def test_navigation_runs_state_no_floor() -> None:
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        r = simulate(load_scenario("stab-ship", "aibsm", overrides={"duration": "0.5 s"}))
    assert "gyro_drift_floor_urad" not in summary(r)


@pytest.mark.parametrize(("extra", "message"), [
    ({"sensors": {"angle_source": "gyro", "rate_source": "encoder"}},
     "sensors.rate_source must be 'gyro' or 'blend'"),
    ({"sensors": {"angle_source": "gyro"},
      "rig": {"mode": "ideal", "encoder_resolution": "0 deg"}}, "is a rig sensor"),
])
def test_a_gyro_angle_without_a_gyro_is_refused(extra, message) -> None:
    with pytest.raises(ConfigError, match=message):
        load_scenario("stab-ship", "aibsm", overrides={"duration": "1 s", **extra})
