"""Gimbal, base-motion and gyro configuration (issue 8 items 3, 4, 8; docs/gimbal.md §5–6)."""

from __future__ import annotations

import math

import numpy as np
import pytest
from pydantic import TypeAdapter, ValidationError
from scipy import signal

from eots.config.gimbal import (
    BaseMotion,
    BaseMotionError,
    Gimbal,
    Gyro,
    _BaseMotionFile,
    base_motion_table,
    check_gyro,
    load_base_motion,
    load_gimbal,
)
from eots.config.presets import ConfigError, validate

DEG = math.pi / 180
BASE = TypeAdapter(BaseMotion)


def motion(data: dict):
    return validate(_BaseMotionFile, {"base_motion": data}, "test.toml").base_motion


def test_presets_load_with_the_stated_values() -> None:
    g = load_gimbal("eots-2axis")
    assert g.azimuth_inertia(0.0) == pytest.approx(1.32) and g.elevation.y == pytest.approx(1.32)
    assert g.azimuth_inertia(math.pi / 2) == pytest.approx(1.12)
    ship = load_base_motion("ship")
    assert ship.frequencies == (0.07, 0.10, 0.15)
    roll = ship.roll[0]
    assert roll.amplitude / (2 * math.pi * roll.frequency) == pytest.approx(5 * DEG, rel=1e-4)
    vehicle = load_base_motion("vehicle")
    assert vehicle.kind == "random" and vehicle.high == 20.0


@pytest.mark.parametrize(("data", "message"), [
    ({"kind": "wobble"}, "base_motion: kind must be one of constant, sines, random, table"),
    ({}, "base_motion: kind must be one of"),
    ({"kind": "constant", "roll": 0.1}, "base_motion.constant.roll: needs a unit"),
    ({"kind": "sines", "roll": [{"amplitude": "1 deg", "frequency": "1 Hz"}]},
     "base_motion.sines.roll.0.amplitude: '1 deg'"),
    ({"kind": "random", "roll": "1 (deg/s)**2/Hz", "low": "5 Hz", "high": "2 Hz"},
     "base_motion.random: low (5 Hz) must be below high (2 Hz)"),
    ({"kind": "random", "roll": "1 deg/s", "high": "2 Hz"},
     "base_motion.random.roll: '1 deg/s': a PSD level is a squared rate per Hz"),
    ({"kind": "random", "roll": "1 (deg/s)**2", "high": "2 Hz"}, "base_motion.random.roll"),
    ({"kind": "constant", "spin": "1 deg/s"}, "base_motion.constant.spin: unknown key"),
])
def test_bad_base_motion_is_a_one_line_error_naming_the_field(data: dict, message: str) -> None:
    with pytest.raises(ConfigError) as err:
        motion(data)
    text = str(err.value)
    assert "\n" not in text and message in text, text


def test_bad_gimbal_inertias_are_one_line_errors() -> None:
    good = {"x": "0.8 kg*m**2", "y": "1.32 kg*m**2", "z": "1 kg*m**2"}
    with pytest.raises(ConfigError, match=r"^g: azimuth: inertia z = 3 kg m² exceeds the sum"):
        validate(Gimbal, {"azimuth": {"x": "1 kg*m**2", "y": "1 kg*m**2", "z": "3 kg*m**2"},
                          "elevation": good}, "g")
    with pytest.raises(ConfigError, match=r"^g: elevation.y: Input should be greater than 0"):
        validate(Gimbal, {"azimuth": good, "elevation": good | {"y": "0 kg*m**2"}}, "g")
    with pytest.raises(ConfigError, match=r"imbalance.offset_x: .*wrong dimension"):
        validate(Gimbal, {"azimuth": good, "elevation": good,
                          "imbalance": {"mass": "3 kg", "offset_x": "2 kg"}}, "g")


def test_gyro_units_and_nyquist_check() -> None:
    gyro = Gyro(bandwidth="200 Hz", noise_density="0.01 deg/s/sqrt(Hz)", bias="10 deg/h",
                quantisation="0.001 deg/s")
    assert gyro.noise_density == pytest.approx(0.01 * DEG)
    assert gyro.bias == pytest.approx(10 * DEG / 3600)
    assert gyro.noise_std(1e-3) == pytest.approx(0.01 * DEG * math.sqrt(500))
    check_gyro(gyro, 1e-3)  # 200 Hz < 500 Hz
    with pytest.raises(ValueError, match=r"^gyro.bandwidth: 500 Hz is at or above the Nyquist rate "
                                         r"500 Hz of the 1 ms sample period"):
        check_gyro(gyro.model_copy(update={"bandwidth": 500.0}), 1e-3)
    with pytest.raises(ValidationError, match="angle random walk"):
        Gyro(bandwidth="100 Hz", noise_density="0.1 deg/sqrt(h)")


def test_constant_and_sine_tables_have_exact_derivatives_and_the_stated_spacing() -> None:
    const = base_motion_table(BASE.validate_python({"kind": "constant", "yaw": 0.1}), 5.0)
    np.testing.assert_array_equal(const, [[0, 0, 0, 0.1, 0, 0, 0], [5, 0, 0, 0.1, 0, 0, 0]])
    ship = load_base_motion("ship")
    table = base_motion_table(ship, 30.0)
    t = table[:, 0]
    assert t[0] == 0 and t[-1] >= 30.0
    np.testing.assert_allclose(np.diff(t), 0.01)  # max(200 × 0.15 Hz, 100 Hz) = 100 Hz rows
    roll = ship.roll[0]
    w = 2 * math.pi * roll.frequency
    np.testing.assert_allclose(table[:, 1], roll.amplitude * np.sin(w * t), atol=1e-15)
    np.testing.assert_allclose(table[:, 4], roll.amplitude * w * np.cos(w * t), atol=1e-15)
    fast = BASE.validate_python({"kind": "sines", "pitch": [{"amplitude": 0.01,
                                                             "frequency": 10.0}]})
    assert np.diff(base_motion_table(fast, 1.0)[:, 0]).max() == pytest.approx(1 / 2000)


def test_random_base_motion_is_seeded_and_has_the_configured_psd() -> None:
    """Welch PSD (4 s segments) averaged over 2–15 Hz is the configured level within 5 %
    (seeded; 60 s of data, ~800 averaged periodogram values, 1σ ≈ 2 %); above 40 Hz
    (twice the band edge) the PSD is below 1 % of the level."""
    data = {"kind": "random", "roll": "0.2 (deg/s)**2/Hz", "pitch": "0.4 (deg/s)**2/Hz",
            "low": "0.5 Hz", "high": "20 Hz", "seed": 3}
    table = base_motion_table(motion(data), 60.0)
    again = base_motion_table(motion(data), 60.0)
    other = base_motion_table(motion(data | {"seed": 4}), 60.0)
    np.testing.assert_array_equal(table, again)
    assert not np.allclose(table[:, 1], other[:, 1])
    fs = 1 / (table[1, 0] - table[0, 0])
    assert fs == pytest.approx(4000)
    for col, level in ((1, 0.2 * DEG**2), (2, 0.4 * DEG**2)):
        f, psd = signal.welch(table[:, col], fs=fs, nperseg=int(4 * fs))
        band = (f >= 2) & (f <= 15)
        assert psd[band].mean() == pytest.approx(level, rel=0.05)
        assert psd[f > 40].max() < 0.01 * level
        assert psd[f <= 0.25].max() < 0.05 * level  # an octave below the band's low edge
    assert np.all(table[:, 3] == 0) and np.all(table[:, 6] == 0)  # yaw level 0


def test_random_derivative_integrates_back_to_the_rate() -> None:
    """The spline derivative is consistent with the linearly interpolated rate: trapezoid
    ∫ω' dt reproduces ω to 3e-4 of its RMS over 20 s. The error of the trapezoid on a cubic
    spline's derivative telescopes to h²/12 · (ω''(t) − ω''(0)): bounded, no drift."""
    from scipy.integrate import cumulative_trapezoid

    table = base_motion_table(load_base_motion("vehicle"), 20.0)
    t, w, wd = table[:, 0], table[:, 2], table[:, 5]
    rebuilt = w[0] + cumulative_trapezoid(wd, t, initial=0)
    assert np.abs(rebuilt - w).max() < 3e-4 * w.std()


def write(tmp_path, text: str):
    path = tmp_path / "base.csv"
    path.write_text(text)
    return path


def table_motion(path, **units):
    return BASE.validate_python({"kind": "table", "file": path, **units})


def test_csv_table_is_read_with_units_and_spline_derivatives(tmp_path) -> None:
    t = np.arange(0, 10.001, 0.01)
    roll = 3.0 * np.sin(2 * math.pi * 0.2 * t)
    rows = "\n".join(f"{a:.2f},{b:.12f},0,{0.5 * b:.12f}" for a, b in zip(t, roll, strict=True))
    path = write(tmp_path, "time,roll,pitch,yaw\n" + rows + "\n")
    table = base_motion_table(table_motion(path, rate_unit="deg/s"), 10.0)
    np.testing.assert_allclose(table[:, 1], roll * DEG, atol=1e-12)
    expected = 3.0 * DEG * 2 * math.pi * 0.2 * np.cos(2 * math.pi * 0.2 * t)
    np.testing.assert_allclose(table[5:-5, 4], expected[5:-5], atol=1e-6 * expected.max())
    np.testing.assert_allclose(table[:, 6], 0.5 * table[:, 4], atol=1e-15)


@pytest.mark.parametrize(("text", "message"), [
    ("time,roll,pitch\n0,0,0\n1,0,0\n2,0,0\n3,0,0\n",
     r"^base_motion.file: .*missing column\(s\) \['yaw'\]"),
    ("time,roll,pitch,yaw\n0,0,0,0\n2,0,0,0\n1,0,0,0\n3,0,0,0\n",
     r"^base_motion.file: .*row 4, column 'time': values must be strictly increasing"),
    ("time,roll,pitch,yaw\n0,0,0,0\n1,0,0,0\n2,0,0,0\n5,0,0,0\n6,0,0,0\n",
     r"^base_motion.file: .*gap between rows 4 and 5 \(t = 2 s to 5 s"),
    ("time,roll,pitch,yaw\n0,0,0,0\n1,0,x,0\n2,0,0,0\n3,0,0,0\n",
     r"^base_motion.file: .*row 3, column 'pitch': 'x' is not a finite number"),
    ("time,roll,pitch,yaw\n0,0,0,0\n1,0,0,0\n2,0,0,0\n3,0,0,0\n",
     r"^base_motion.file: .*covers t = 0 … 3 s; the run needs 0 … 10 s"),
])
def test_bad_tables_are_one_line_errors(tmp_path, text: str, message: str) -> None:
    with pytest.raises(BaseMotionError, match=message) as err:
        base_motion_table(table_motion(write(tmp_path, text)), 10.0)
    assert "\n" not in str(err.value)


def test_table_with_a_wrong_unit_is_an_error(tmp_path) -> None:
    path = write(tmp_path, "time,roll,pitch,yaw\n0,0,0,0\n1,0,0,0\n2,0,0,0\n3,0,0,0\n")
    with pytest.raises(BaseMotionError, match=r"column 'roll': unit 'deg' is unknown or not a "
                                              r"rad/s unit"):
        base_motion_table(table_motion(path, rate_unit="deg"), 3.0)


def test_random_band_above_nyquist_cannot_happen_and_duration_is_checked() -> None:
    m = BASE.validate_python({"kind": "random", "roll": 1e-4, "high": 5.0})
    with pytest.raises(BaseMotionError, match="duration must be a positive number"):
        base_motion_table(m, 0.0)
    assert base_motion_table(m, 1.0).shape[1] == 7


def test_a_two_axis_scenario_copies_with_validated_changes() -> None:
    """``with_`` (on every configuration model) for a two-axis scenario as for a one-axis
    one: the copy is validated, the original unchanged."""
    from eots import load_scenario

    base = load_scenario("stab-ship")
    short = base.with_(duration=2.0)
    assert (short.duration, base.duration) == (2.0, 60.0)
    assert type(short) is type(base) and short.azimuth == base.azimuth
    with pytest.raises(ValidationError, match="log_period exceeds the duration"):
        base.with_(duration=1e-4)
