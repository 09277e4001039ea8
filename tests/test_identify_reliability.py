"""Reliability verdicts of identified parameters (docs/identification.md, "Reliability").

A fit that the data do not support is marked unreliable with its reason, in the table, in
``--json`` and on the exit code (3), and is not written to ``identified.toml`` unless
``--accept-unreliable``.
"""

from __future__ import annotations

import json
import math
import re

import numpy as np
import pytest
from typer.testing import CliRunner

from eots.cli.main import app
from eots.config.presets import load_axis
from eots.config.rig import Rig
from eots.identify import IdentificationError, PreslidingFit, StaticFrictionFit
from eots.identify.io import PRESLIDING_SI, STATIC_SI, csv_bytes
from eots.identify.reliability import MISFIT, ill_conditioned, leaning_on, misfit
from eots.identify.static import stribeck_jacobian
from eots.identify.table import parameter_table
from eots.io.outputs import OutputError, read_manifest
from eots.model.friction import steady_state_friction

runner = CliRunner()
TRUTH = {"Fc": 1.52, "Fs": 4.78, "omega_s": 0.0175, "sigma2": 0.143}
SPEEDS = np.geomspace(0.1 * TRUTH["omega_s"], 2.0, 16)
#: The form of the README that identifies the unmodified paper-2019-swapped reliably.
README_FORM = ["--encoder-resolution", "1e-6 deg", "--loop-bandwidth", "150 rad/s",
               "--min-speed", "0.002 deg/s"]
ENTRY_KEYS = {"value", "stderr", "reliable", "reason"}


def static_data(*, collapse: bool = False, noise: float = 0.003, seed: int = 0):
    """Both directions; ``collapse`` scales the friction below 3 ωs down towards zero, the
    way dithered bristles do below the quantisation limit (docs/identification.md)."""
    velocity = np.concatenate([SPEEDS, -SPEEDS])
    torque = steady_state_friction(velocity, *TRUTH.values())
    if collapse:
        torque *= np.minimum(1.0, np.abs(velocity) / (3 * TRUTH["omega_s"]))
    return velocity, torque + np.random.default_rng(seed).normal(0.0, noise, velocity.size)


def write_static(path, velocity, torque):
    path.write_bytes(csv_bytes({"velocity": velocity, "torque": torque},
                               {"velocity": "rad/s", "torque": "N*m"}, STATIC_SI))
    return path


def identify(*args: str):
    return runner.invoke(app, ["identify", *args])


# --- the checks themselves -------------------------------------------------------------

def test_a_rank_deficient_jacobian_flags_exactly_the_parameters_it_cannot_separate() -> None:
    x = np.linspace(0.0, 1.0, 20)
    jacobian = np.column_stack([x, 2.0 * x, np.ones_like(x)])  # a and b only as a + 2b
    verdicts = ill_conditioned(("a", "b", "c"), jacobian, np.array([1.0, 1.0, 1.0]))
    assert verdicts["a"] and verdicts["b"] and not verdicts["c"]
    assert "ill-conditioned" in verdicts["a"][0]
    well = ill_conditioned(("a", "b", "c"), np.column_stack([x, x ** 2, np.ones_like(x)]),
                           np.ones(3))
    assert not any(well.values())


def test_parameters_resting_on_flagged_runs_are_the_low_speed_ones() -> None:
    velocity = np.concatenate([SPEEDS, -SPEEDS])
    values = np.array(list(TRUTH.values()))
    jacobian = stribeck_jacobian(velocity, *values)
    slow = np.abs(velocity) < 2 * TRUTH["omega_s"]
    verdicts = leaning_on(tuple(TRUTH), jacobian, values, slow, "below the limit")
    assert verdicts["Fs"] and verdicts["omega_s"]
    assert not verdicts["Fc"] and not verdicts["sigma2"]
    assert verdicts["Fs"][0] == f"rests on {slow.sum()} of 32 runs below the limit"
    few = np.abs(velocity) == SPEEDS[0]  # the slowest run only: the others still suffice
    assert not any(leaning_on(tuple(TRUTH), jacobian, values, few, "x").values())


@pytest.mark.parametrize(("rms", "flagged"), [(0.99 * MISFIT, False), (1.01 * MISFIT, True)])
def test_misfit_flags_every_parameter_above_its_limit(rms, flagged) -> None:
    verdicts = misfit(("a", "b"), rms, 1.0, "N m", "stated")
    assert bool(verdicts["a"]) is flagged and bool(verdicts["b"]) is flagged


# --- static fit --------------------------------------------------------------------------

def test_good_static_data_are_reliable() -> None:
    fit = StaticFrictionFit("each").fit(*static_data())
    assert not any(fit.reliability_.values())
    assert not any(any(side.reliability_.values()) for side in fit.directions_.values())
    assert fit.rms_ < fit.noise_floor_


def test_a_collapsed_stribeck_region_is_a_misfit_and_a_stated_noise_floor_is_used() -> None:
    velocity, torque = static_data(collapse=True)
    fit = StaticFrictionFit().fit(velocity, torque)
    for name in TRUTH:
        assert any(r.startswith("misfit: RMS residual") for r in fit.reliability_[name]), name
    assert fit.noise_floor_ == pytest.approx(0.01 * np.median(np.abs(torque)))
    noisy = StaticFrictionFit(torque_noise=1.0).fit(velocity, torque)
    assert noisy.noise_floor_ == 1.0
    assert not any("misfit" in r for why in noisy.reliability_.values() for r in why)


def test_one_constant_speed_per_direction_is_refused() -> None:
    velocity = np.repeat([1.0, -1.0], 5)
    torque = np.sign(velocity) * 1.6
    with pytest.raises(IdentificationError, match=r"1 distinct speed\(s\) \|ω\| in 10 rows"):
        StaticFrictionFit().fit(velocity, torque)


@pytest.mark.filterwarnings("ignore::eots.config.plant.StribeckWarning")
def test_static_cli_exits_3_without_a_preset_and_writes_it_when_accepted(tmp_path) -> None:
    data = write_static(tmp_path / "bad.csv", *static_data(collapse=True))
    out = tmp_path / "out"
    result = identify("static", str(data), "--preset", "paper-2019-swapped", "--out", str(out),
                      "--json")
    assert result.exit_code == 3, result.output
    entries = json.loads(result.stdout)
    for name in TRUTH:
        assert set(entries[name]) == ENTRY_KEYS
        assert entries[name]["reliable"] is False and "misfit" in entries[name]["reason"]
    assert "identified.toml was not written" in result.stderr
    assert {p.name for p in out.iterdir()} == {"static.json", "static.png",
                                               "eots-manifest.json"}
    assert json.loads((out / "static.json").read_text())["preset_written"] is False
    result = identify("static", str(data), "--preset", "paper-2019-swapped", "--out", str(out),
                      "--accept-unreliable")
    assert result.exit_code == 0, result.output
    assert "UNRELIABLE [1]" in result.stdout
    description = load_axis(out / "identified.toml").description
    assert "UNRELIABLE (accepted by the user): Fc, Fs, omega_s, sigma2" in description


def test_static_cli_rejects_one_speed_per_direction_as_bad_input(tmp_path) -> None:
    velocity = np.repeat([1.0, -1.0], 5)
    data = write_static(tmp_path / "one.csv", velocity, np.sign(velocity) * 1.6)
    result = identify("static", str(data))
    assert result.exit_code == 2
    assert re.search(r"1 distinct speed\(s\) \|ω\| in 10 rows, fewer than 5", result.stderr)
    assert "Traceback" not in result.output


# --- presliding fit ----------------------------------------------------------------------

def test_presliding_spanning_few_counts_is_unreliable(swapped_axis) -> None:
    from eots.identify import PreslidingExcitation, run_presliding_experiment

    rig = Rig(mode="rig", sample_period=1e-3, encoder_resolution=math.radians(0.004))
    design = PreslidingExcitation(ramp_time=2.0, chirp_time=2.0, steps=2)
    with pytest.warns(UserWarning):
        fit = PreslidingFit(swapped_axis).fit(*run_presliding_experiment(swapped_axis, rig,
                                                                         design))
    assert fit.counts_ < 4
    for name in ("sigma0", "sigma1"):
        assert any("below the sensor resolution" in r for r in fit.reliability_[name])


def test_a_long_presliding_record_is_refused_with_the_row_count_it_takes(tmp_path) -> None:
    time = np.arange(200) * 1e-3
    torque = 0.5 * np.sin(2 * np.pi * time)
    data = tmp_path / "long.csv"
    data.write_bytes(csv_bytes({"time": time, "torque": torque, "angle": 1e-6 * torque},
                               {"time": "s", "torque": "N*m", "angle": "rad"}, PRESLIDING_SI))
    result = identify("presliding", str(data), "--preset", "paper-2019-swapped",
                      "--max-rows", "100")
    assert result.exit_code == 2
    assert "about 200 rows; the presliding fit takes at most 100 samples" in result.stderr


# --- the simulated experiment ------------------------------------------------------------

def test_the_default_experiment_is_flagged_and_a_rerun_removes_the_earlier_preset(
        tmp_path) -> None:
    out = tmp_path / "exp"
    out.mkdir()
    (out / "notes.txt").write_text("mine")
    refused = identify("experiment", "--preset", "paper-2019-swapped", "--out", str(out))
    assert refused.exit_code == 2 and "--force" in refused.stderr  # the user's folder
    result = identify("experiment", "--preset", "paper-2019-swapped", "--out", str(out),
                      *README_FORM, "--force")
    assert result.exit_code == 0, result.output
    assert result.stdout.count(" reliable") == 7  # six parameters, ω_s in two units
    assert (out / "identified.toml").exists()
    axis = load_axis(out / "identified.toml")
    assert axis.friction.stiction == pytest.approx(4.78, rel=0.02)
    assert axis.friction.stribeck_velocity == pytest.approx(math.radians(0.01), rel=0.05)
    # the README's former form: the paper's 0.01° encoder at 1 kHz
    result = identify("experiment", "--preset", "paper-2019-swapped", "--out", str(out),
                      "--json")
    assert result.exit_code == 3, result.output
    table = json.loads(result.stdout)
    for name in ("Fs", "omega_s", "sigma0", "sigma1"):
        assert table[name]["reliable"] is False, name
        assert set(table[name]) == ENTRY_KEYS | {"truth", "relative_error"}
    assert "below the quantisation limit" in table["omega_s"]["reason"]
    assert not (out / "identified.toml").exists()
    assert "removed the earlier run's" in result.stderr
    assert (out / "notes.txt").read_text() == "mine"
    manifest = read_manifest(out)
    assert "identified.toml" not in manifest["files"]
    assert "notes.txt" not in manifest["files"]
    assert set(manifest["written_by"].values()) == {"eots identify experiment"}


@pytest.mark.filterwarnings("ignore::eots.config.plant.StribeckWarning")
def test_accept_unreliable_writes_the_preset_and_exits_0(tmp_path) -> None:
    out = tmp_path / "exp"
    result = identify("experiment", "--preset", "paper-2019-swapped", "--out", str(out),
                      "--speeds", "6", "--accept-unreliable")
    assert result.exit_code == 0, result.output
    assert "UNRELIABLE" in result.stdout
    assert "accepted (--accept-unreliable)" in result.stderr
    assert "UNRELIABLE (accepted by the user)" in load_axis(out / "identified.toml").description


def test_a_presliding_run_keeps_the_static_runs_outputs(tmp_path, swapped_axis) -> None:
    from eots.identify import PreslidingExcitation, run_presliding_experiment

    out = tmp_path / "fit"
    static = write_static(tmp_path / "static.csv", *static_data())
    assert identify("static", str(static), "--preset", "paper-2019-swapped", "--out",
                    str(out)).exit_code == 0
    time, torque, angle = run_presliding_experiment(
        swapped_axis, Rig(mode="rig", sample_period=1e-3),
        PreslidingExcitation(ramp_time=2.0, chirp_time=2.0, steps=2))
    pre = tmp_path / "pre.csv"
    pre.write_bytes(csv_bytes({"time": time, "torque": torque, "angle": angle},
                              {"time": "s", "torque": "N*m", "angle": "rad"}, PRESLIDING_SI))
    result = identify("presliding", str(pre), "--preset", str(out / "identified.toml"),
                      "--out", str(out))
    assert result.exit_code == 0, result.output
    assert {p.name for p in out.iterdir()} == {"static.json", "static.png", "presliding.json",
                                               "presliding.png", "identified.toml",
                                               "eots-manifest.json"}


# --- what is printed ---------------------------------------------------------------------

def test_every_table_row_carries_its_unit() -> None:
    entries = {name: {"value": 1.0, "stderr": 0.1, "reliable": True, "reason": None}
               for name in ("Fc", "Fs", "omega_s", "sigma2", "sigma0", "sigma1")}
    entries["Fs"] |= {"reliable": False, "reason": "r1; r2"}
    lines = parameter_table(entries, {"Fs": ["r1", "r2"]})
    assert lines[0].split() == ["parameter", "unit", "estimate", "stderr", "verdict"]
    units = {line.split()[0] + " " + line[11:21].strip() for line in lines[1:8]}
    assert units == {"Fc N m", "Fs N m", "omega_s rad/s", "omega_s deg/s", "sigma2 N m s/rad",
                     "sigma0 N m/rad", "sigma1 N m s/rad"}
    deg = next(line for line in lines if "deg/s" in line)
    assert float(deg.split()[2]) == pytest.approx(math.degrees(1.0), rel=1e-5)
    assert "UNRELIABLE [1, 2]" in lines[2]
    assert lines[-2:] == ["[1] Fs: r1", "[2] Fs: r2"]


@pytest.mark.parametrize("command", ["static", "presliding", "experiment"])
def test_help_states_the_exit_codes(command) -> None:
    text = " ".join(identify(command, "--help").stdout.split())
    assert "3 a parameter is unreliable" in text and "2 bad input" in text
    assert "--accept-unreliable" in text


@pytest.mark.parametrize(("args", "expected"), [
    (["presliding", "PRE", "--preset", "paper-2019-swapped", "--resolution", "-1 deg"],
     "resolution must be > 0 rad"),
    (["presliding", "PRE", "--preset", "paper-2019-swapped", "--angle-noise", "-1 deg"],
     "angle_noise must be ≥ 0 rad"),
    (["static", "STATIC", "--torque-noise", "0 N*m"], "torque_noise must be > 0 N m"),
    (["static", "STATIC", "--torque-noise", "1 deg"], "--torque-noise: '1 deg'"),
])
def test_bad_noise_and_resolution_options_are_one_line_errors(tmp_path, args, expected) -> None:
    static = write_static(tmp_path / "s.csv", *static_data())
    time = np.arange(50) * 1e-3
    pre = tmp_path / "p.csv"
    pre.write_bytes(csv_bytes({"time": time, "torque": np.sin(time), "angle": 1e-5 * time},
                              {"time": "s", "torque": "N*m", "angle": "rad"}, PRESLIDING_SI))
    args = [{"PRE": str(pre), "STATIC": str(static)}.get(a, a) for a in args]
    result = identify(*args)
    assert result.exit_code == 2, result.output
    assert expected in result.stderr and len(result.stderr.strip().splitlines()) == 1


def test_a_file_identify_did_not_write_is_not_replaced(tmp_path) -> None:
    """issue 10 item 2: a user's own file named like an output survives unless --force."""
    from eots.identify.io import output_folder, write_outputs

    mine = tmp_path / "identified.toml"
    mine.write_text("# the user's own\n")
    with pytest.raises(OutputError, match=r"did not create .*--force"):
        output_folder(tmp_path, "static")
    assert mine.read_text() == "# the user's own\n"
    write_outputs(output_folder(tmp_path, "static", force=True), {"identified.toml": b"x"})
    assert mine.read_text() == "x"
    write_outputs(output_folder(tmp_path, "static"), {"identified.toml": b"y"})  # its own now
    assert mine.read_text() == "y"
