"""``eots identify static|presliding|experiment`` end to end (issue 5, item 4)."""

from __future__ import annotations

import json
import math

import numpy as np
import pytest
from typer.testing import CliRunner

from eots.cli.main import app
from eots.config.presets import load_axis
from eots.config.rig import Rig
from eots.identify import PreslidingExcitation, run_presliding_experiment
from eots.identify.io import PRESLIDING_SI, csv_bytes
from eots.model.friction import steady_state_friction

runner = CliRunner()
TRUTH = {"Fc": 1.52, "Fs": 4.78, "omega_s": 0.0175, "sigma2": 0.143}


def _parameters(output: str, names: tuple[str, ...]) -> dict:
    data = json.loads(output)
    assert set(data) == set(names)
    for entry in data.values():
        assert set(entry) == {"value", "stderr", "reliable", "reason"}
        assert entry["reliable"] is True and entry["reason"] is None
    return data


def test_static_json_keys_values_and_outputs(tmp_path, swapped_axis) -> None:
    grid = np.geomspace(0.1 * TRUTH["omega_s"], 2.0, 12)
    velocity = np.concatenate([grid, -grid])
    torque = steady_state_friction(velocity, *TRUTH.values())
    torque += np.random.default_rng(1).normal(0, 0.003, velocity.size)
    data = tmp_path / "static.csv"
    data.write_bytes(csv_bytes({"velocity": velocity, "torque": torque},
                               {"velocity": "deg/s", "torque": "N*m"},
                               {"velocity": "rad/s", "torque": "N*m"}))
    args = ["identify", "static", str(data), "--velocity-unit", "deg/s"]
    result = runner.invoke(app, [*args, "--json"])
    assert result.exit_code == 0, result.output
    fit = _parameters(result.stdout, ("Fc", "Fs", "omega_s", "sigma2"))
    for name, true in TRUTH.items():
        assert fit[name]["value"] == pytest.approx(true, rel=0.02), name
    out = tmp_path / "out"
    result = runner.invoke(app, [*args, "--out", str(out), "--preset", "paper-2019-swapped",
                                 "--direction", "each", "--name", "gimbal-az"])
    assert result.exit_code == 0, result.output
    assert "positive side only:" in result.stdout
    assert {p.name for p in out.iterdir()} == {"static.json", "static.png", "identified.toml",
                                               "eots-manifest.json"}
    axis = load_axis(out / "identified.toml")
    assert axis.name == "gimbal-az"
    assert axis.friction.coulomb == pytest.approx(fit["Fc"]["value"], rel=1e-3)
    assert axis.friction.sigma0 == swapped_axis.friction.sigma0  # σ0, σ1 from the preset
    assert axis.motor == swapped_axis.motor
    summary = json.loads((out / "static.json").read_text())
    assert set(summary["parameters"]["directions"]) == {"positive", "negative"}


def test_presliding_json_and_axis_toml(tmp_path, swapped_axis) -> None:
    rig = Rig(mode="rig", sample_period=1e-3)
    design = PreslidingExcitation(ramp_time=2.0, chirp_time=2.0, steps=2)
    time, torque, angle = run_presliding_experiment(swapped_axis, rig, design)
    data = tmp_path / "presliding.csv"
    data.write_bytes(csv_bytes({"time": time, "torque": torque, "angle": angle},
                               {"time": "ms", "torque": "N*m", "angle": "deg"}, PRESLIDING_SI))
    out = tmp_path / "out"
    result = runner.invoke(app, ["identify", "presliding", str(data), "--preset",
                                 "paper-2019-swapped", "--time-unit", "ms", "--angle-unit",
                                 "deg", "--json", "--out", str(out)])
    assert result.exit_code == 0, result.output
    fit = _parameters(result.stdout, ("sigma0", "sigma1"))
    assert fit["sigma0"]["value"] == pytest.approx(swapped_axis.friction.sigma0, rel=2e-3)
    assert fit["sigma1"]["value"] == pytest.approx(swapped_axis.friction.sigma1, rel=2e-3)
    assert {p.name for p in out.iterdir()} == {"presliding.json", "presliding.png",
                                               "identified.toml", "eots-manifest.json"}
    assert load_axis(out / "identified.toml").friction.sigma1 == fit["sigma1"]["value"]


def test_experiment_compares_with_the_truth(tmp_path) -> None:
    out = tmp_path / "exp"
    result = runner.invoke(app, [
        "identify", "experiment", "--preset", "paper-2019-swapped", "--out", str(out),
        "--friction", "stribeck_velocity=1 deg/s", "--encoder-resolution", "0.001 deg",
        "--angle-noise", "0.0002 deg", "--speeds", "6", "--json"])
    assert result.exit_code == 0, result.output
    table = json.loads(result.stdout)
    assert table["omega_s"]["truth"] == pytest.approx(math.radians(1.0))
    assert abs(table["sigma1"]["relative_error"]) < 0.25
    assert abs(table["Fs"]["relative_error"]) < 0.02
    assert (out / "presliding.png").exists() and (out / "static.png").exists()


def test_experiment_with_the_paper_encoder_warns_and_flags_sigma(tmp_path) -> None:
    out = tmp_path / "exp"
    result = runner.invoke(app, ["identify", "experiment", "--preset", "paper-2019-swapped",
                                 "--out", str(out), "--speeds", "5",
                                 "--min-speed", "0.005 deg/s"])
    assert result.exit_code == 3, result.output
    stderr = " ".join(result.stderr.split())
    assert "presliding lies below the sensor resolution" in stderr
    assert "below the quantisation limit" in stderr
    summary = json.loads((out / "experiment.json").read_text())
    assert summary["presliding"] == {"identified": False}
    for name in ("sigma0", "sigma1"):
        row = summary["comparison"][name]
        assert row["value"] is None and row["reliable"] is False
        assert row["reason"].startswith("not identified")
    assert not (out / "presliding.png").exists()
    assert not (out / "identified.toml").exists()


@pytest.mark.parametrize(("option", "value", "expected"), [
    ("--friction", "stribeck_speed=1 deg/s", "stribeck_speed: unknown key"),
    ("--friction", "coulomb", "expected NAME=VALUE"),
    ("--encoder-resolution", "0.001 N*m", "--encoder-resolution"),
    ("--speeds", "1", "count"),
])
def test_experiment_rejects_bad_options(tmp_path, option, value, expected) -> None:
    out = tmp_path / "exp"
    result = runner.invoke(app, ["identify", "experiment", "--preset", "paper-2019-swapped",
                                 "--out", str(out), option, value])
    assert result.exit_code == 2, result.output
    assert expected in result.output
    assert not out.exists()
