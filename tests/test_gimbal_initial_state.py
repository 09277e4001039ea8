"""Two-axis initial state (issue 20): per-axis initial angle and rate, validated like
the one-axis ones; the run starts there and φ(0) = θ(0) (docs/gimbal.md §10)."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest

from eots import simulate
from eots.catalog import preset_root
from eots.config.gimbal_scenario import GimbalScenario
from eots.config.presets import ConfigError, load_scenario


def _started(tmp_path: Path, **elevation: str) -> GimbalScenario:
    """stab-ship (0.3 s, PID) with ``elevation``'s keys added to its elevation table."""
    text = (preset_root() / "scenarios" / "stab-ship.toml").read_text()
    lines = "".join(f'{k} = "{v}"\n' for k, v in elevation.items())
    text = text.replace('name = "elevation"\n', 'name = "elevation"\n' + lines)
    path = tmp_path / "started.toml"
    path.write_text(text)
    return load_scenario(path, "pid", overrides={"duration": "0.3 s"})


def test_a_run_starts_from_the_initial_elevation_and_rate(tmp_path) -> None:
    sc = _started(tmp_path, initial_angle="10 deg", initial_rate="2 deg/s")
    assert sc.elevation.initial_angle == pytest.approx(math.radians(10))
    r = simulate(sc)
    assert r.angle_el[0] == pytest.approx(math.radians(10), abs=1e-12)
    assert r.rate_el[0] == pytest.approx(math.radians(2), abs=1e-12)
    assert r.inertial_angle_el[0] == pytest.approx(math.radians(10), abs=1e-12)
    assert r.angle_az[0] == 0.0
    # the loop holds φ = 0: the elevation comes back from 10° towards the reference
    assert abs(r.inertial_angle_el[-1]) < 0.5 * math.radians(10)
    assert np.all(np.isfinite(r.angle_el))


@pytest.mark.parametrize(("field", "value", "message"), [
    ("initial_angle", "10 m", r"axes\.1\.initial_angle: .*"),
    ("initial_rate", "1 deg", r"axes\.1\.initial_rate: .*"),
    ("initial_angle", "95 deg", r"axes\.1: .*initial_angle: the elevation must start within"),
])
def test_a_bad_initial_value_names_its_field(tmp_path, field, value, message) -> None:
    with pytest.raises(ConfigError, match=message) as info:
        _started(tmp_path, **{field: value})
    assert "\n" not in str(info.value)


def test_an_override_changes_one_axis_by_name() -> None:
    """`--config` with `[[axes]]` merges each table into the scenario's axis of the same
    name (docs/configuration.md): one axis's gains and gyro change, the rest stays."""
    base = load_scenario("stab-ship", "rate-loop")
    sc = load_scenario("stab-ship", "rate-loop", overrides={"axes": [
        {"name": "elevation", "controller": {"kp_rate": 200.0},
         "gyro": {"bandwidth": "150 Hz"}}]})
    assert sc.elevation.controller.kp_rate == 200.0
    assert sc.elevation.controller.ki_rate == base.elevation.controller.ki_rate
    assert sc.elevation.gyro.bandwidth == 150.0
    assert sc.elevation.gyro.noise_density == base.elevation.gyro.noise_density
    assert sc.azimuth == base.azimuth and sc.elevation.axis == base.elevation.axis
    with pytest.raises(ConfigError, match=r"axes\[0\]: an override's axis names the axis it "
                                          r"changes; name = 'roll' is not one of"):
        load_scenario("stab-ship", "rate-loop", overrides={"axes": [{"name": "roll"}]})
