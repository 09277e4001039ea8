"""Bad input to configuration, units, CSV tables and CLI options (issue "Hardening").

Every case asserts the exception (library) or exit code 2 (CLI), a one-line message
naming the field, and that no file the user had was changed. Rules: docs/decisions.md
"Units: angle is a dimension", "Preset names", "Tables cover the run", "Observer step
limit", "Numbers".
"""

from __future__ import annotations

import copy
import json
import math
import re
import warnings
from pathlib import Path

import pytest
import tomli_w
from typer.testing import CliRunner

from eots.cli.main import app
from eots.config.presets import ConfigError, load_axis, load_scenario, scenario_data
from eots.units import UnitError, to_si


def snapshot(folder: Path) -> dict[str, tuple[bytes, int]]:
    """Every file under ``folder``: bytes and modification time."""
    return {str(p.relative_to(folder)): (p.read_bytes(), p.stat().st_mtime_ns)
            for p in sorted(folder.rglob("*")) if p.is_file()}


def one_line(text: str) -> str:
    text = text.strip()
    assert text and "\n" not in text, f"not one line: {text!r}"
    assert "Traceback" not in text
    return text


def error_line(output: str) -> str:
    """The CLI's one error line (warnings may precede it on their own lines)."""
    assert "Traceback" not in output
    errors = [line for line in output.splitlines() if line.startswith("error: ")]
    assert len(errors) == 1, output
    return errors[0]


def base_scenario(controller: str = "pid", gains: str | None = None) -> dict:
    """sim-sine as raw TOML data (unit strings), 1 s long."""
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        data = copy.deepcopy(scenario_data("sim-sine", controller, gains))
    data["duration"] = "1 s"
    return data


def write_csv(path: Path, rows: list[tuple], header: str) -> Path:
    path.write_text(header + "\n" + "\n".join(",".join(map(str, r)) for r in rows) + "\n")
    return path


def _set(path: str, value):
    def edit(data: dict, folder: Path) -> None:
        *parents, key = path.split(".")
        node = data
        for p in parents:
            node = node[int(p)] if isinstance(node, list) else node.setdefault(p, {})
        node[key] = value
    return edit


def _table_reference(span: tuple[float, float], hold_last: bool = False, **units):
    def edit(data: dict, folder: Path) -> None:
        t0, t1 = span
        rows = [(t0 + (t1 - t0) * i / 20, 0.001 * i) for i in range(21)]
        csv = write_csv(folder / "ref.csv", rows, "time,angle")
        data["reference"] = {"kind": "table", "file": str(csv), "hold_last": hold_last, **units}
    return edit


def _torque_table(rows: list[tuple], header: str = "time,torque", **extra):
    def edit(data: dict, folder: Path) -> None:
        csv = write_csv(folder / "torque.csv", rows, header)
        data["disturbance"] = {"table": {"file": str(csv), **extra}}
    return edit


RAMP = [(0.1 * i, 0.01 * i) for i in range(11)]  # 0 … 1 s

# (edit of the sim-sine data, controller, regex the one-line message must match)
CONFIG_CASES = {
    "torque given per degree": (_set("axis.friction.coulomb", "4.78 N*m/deg"), "pid",
                                r"axis\.friction\.coulomb: '4\.78 N\*m/deg' .*\[angle\].*"
                                r"does not convert to N\*m"),
    "stiffness without its angle": (_set("axis.friction.sigma0", "473 N*m"), "pid",
                                    r"axis\.friction\.sigma0: '473 N\*m' .* does not convert "
                                    r"to N\*m/rad"),
    "rate in 1/s": (_set("axis.friction.stribeck_velocity", "0.01 1/s"), "pid",
                    r"axis\.friction\.stribeck_velocity: .* does not convert to rad/s"),
    "back-emf per volt-second": (_set("axis.motor.back_emf_constant", "0.1 V*s"), "pid",
                                 r"axis\.motor\.back_emf_constant: .* does not convert to "
                                 r"V\*s/rad"),
    "amplitude text without unit": (_set("reference.components.0.amplitude", "1"), "pid",
                                    r"reference\.sine\.components\.0\.amplitude: needs a unit, "
                                    r"e\.g\. \"1 rad\" \(got '1'"),
    "amplitude bare number": (_set("reference.components.0.amplitude", 1), "pid",
                              r"reference\.sine\.components\.0\.amplitude: needs a unit, "
                              r"e\.g\. \"1 rad\""),
    "frequency in rad/s": (_set("reference.components.0.frequency", "1 rad/s"), "pid",
                           r"frequency: '1 rad/s' .* does not convert to Hz"),
    "duration infinite": (_set("duration", "inf s"), "pid",
                          r"duration: 'inf s' is not a finite quantity in s"),
    "duration overflows": (_set("duration", "1e400 s"), "pid",
                           r"duration: '1e400 s' is not a finite quantity"),
    "duration nan": (_set("duration", "nan s"), "pid", r"duration: 'nan s' is not a finite"),
    "duration negative": (_set("duration", "-1 s"), "pid",
                          r"duration: Input should be greater than 0"),
    "duration exponent bomb": (_set("duration", "9**9**9 s"), "pid",
                               r"duration: cannot read '9\*\*9\*\*9 s': exponents must be "
                               r"plain numbers"),
    "duration empty": (_set("duration", ""), "pid", r"duration: empty text"),
    "duration in metres": (_set("duration", "1 m"), "pid", r"duration: '1 m' .*\[length\]"),
    "step in metres": (_set("solver.step", "1e-4 m"), "pid", r"solver\.step: .* to s "),
    "boolean stiffness": (_set("axis.friction.sigma0", True), "pid", r"axis\.friction\.sigma0"),
    "list stiffness": (_set("axis.friction.sigma0", [1, 2]), "pid", r"axis\.friction\.sigma0"),
    "unknown friction key": (_set("axis.friction.sigma3", "1 N*m"), "pid",
                             r"axis\.friction\.sigma3: unknown key"),
    "drive limit in metres": (_set("rig.drive_limit", "24 m"), "pid",
                              r"rig\.drive_limit: '24 m' .* does not convert to V"),
    "gamma beyond the observer's step limit": (
        _set("controller.estimation.gamma", 10.0), "aibsm",
        r"solver\.step = 0\.0001 s exceeds the aibsm friction observer's stability limit "
        r"3\.85e-05 s at t = 0 .*use solver\.step <= 3\.85e-05 s"),
    "reference table ends early": (_table_reference((0.0, 0.5)), "pid",
                                   r"reference\.file: .*ref\.csv covers t = 0 … 0\.5 s but the "
                                   r"run spans 0 … 1 s; .*hold_last = true"),
    "reference table starts late": (_table_reference((0.2, 1.0)), "pid",
                                    r"reference\.file: .*covers t = 0\.2 … 1 s"),
    "reference table in metres": (_table_reference((0.0, 1.0), time_unit="m"), "pid",
                                  r"reference\.table\.time_unit: unit 'm' is unknown or not a s "
                                  r"unit"),
    "reference table without angle unit": (_table_reference((0.0, 1.0), angle_unit=""), "pid",
                                           r"reference\.table\.angle_unit: no unit given"),
    "disturbance table ends at 0.1 s": (_torque_table(RAMP[:2]), "pid",
                                        r"disturbance\.table\.file: .*torque\.csv covers t = 0 "
                                        r"… 0\.1 s"),
    "disturbance table per degree": (_torque_table(RAMP, torque_unit="N*m/deg"), "pid",
                                     r"disturbance\.table\.torque_unit: unit 'N\*m/deg' is "
                                     r"unknown or not a N\*m unit"),
    "disturbance table bad cell": (_torque_table([*RAMP[:3], (0.3, "oops"), *RAMP[4:]]), "pid",
                                   r"disturbance\.table\.file: .*torque\.csv: row 5, column "
                                   r"'torque': 'oops' is not a finite number"),
    "disturbance table time not increasing": (_torque_table([*RAMP[:3], (0.1, 0.0), *RAMP[4:]]),
                                              "pid", r"row 5, column 'time': values must be "
                                                     r"strictly increasing"),
    "disturbance table missing column": (_torque_table(RAMP, header="time,tau"), "pid",
                                         r"missing column\(s\) \['torque'\]"),
    "disturbance table missing file": (
        lambda data, folder: data.update(disturbance={"table": {"file": str(folder / "no.csv")}}),
        "pid", r"disturbance\.table\.file: .*no\.csv: no such file"),
    "axis preset name with ../": (_set("axis", "../scenarios/step"), "pid",
                                  r"\.\./scenarios/step: no such file \(read as a path, not as "
                                  r"an axis preset name"),
    "unknown axis preset": (_set("axis", "paper-2020"), "pid",
                            r"unknown axis preset 'paper-2020'; valid: .*paper-2019, "
                            r"paper-2019-swapped"),
}


def _load(path: Path, controller: str):
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        return load_scenario(str(path), controller)


@pytest.mark.parametrize("case", list(CONFIG_CASES))
def test_bad_scenario_file_is_a_one_line_error_naming_the_field(tmp_path, case) -> None:
    edit, controller, message = CONFIG_CASES[case]
    data = base_scenario(controller, "paper" if controller == "aibsm" else None)
    if isinstance(data.get("axis"), dict) and case.startswith(("axis preset", "unknown axis")):
        data.pop("axis")
    edit(data, tmp_path)
    path = tmp_path / "scenario.toml"
    path.write_text(tomli_w.dumps(data))
    before = snapshot(tmp_path)
    with pytest.raises(ConfigError) as e:
        _load(path, controller)
    text = one_line(str(e.value))
    assert str(path) in text.split(": ")[0]  # the file is named first
    assert re.search(message, text), text
    assert snapshot(tmp_path) == before


def test_tables_that_do_not_cover_the_run_load_with_hold_last(tmp_path) -> None:
    data = base_scenario()
    _table_reference((0.0, 0.5), hold_last=True)(data, tmp_path)
    _torque_table(RAMP[:2], hold_last=True)(data, tmp_path)
    path = tmp_path / "scenario.toml"
    path.write_text(tomli_w.dumps(data))
    scenario = _load(path, "pid")
    assert scenario.reference.hold_last and scenario.disturbance.table.hold_last


def test_a_step_within_the_observer_limit_is_accepted(tmp_path) -> None:
    data = base_scenario("aibsm", "paper")
    data["controller"]["estimation"]["gamma"] = 10.0
    data["solver"]["step"] = "2.5e-5 s"
    path = tmp_path / "scenario.toml"
    path.write_text(tomli_w.dumps(data))
    assert _load(path, "aibsm").solver.step == pytest.approx(2.5e-5)


# --- axis files and preset names ---------------------------------------------------------

AXIS_FILES = {
    "not TOML": (b"[motor\ninertia =", r"not valid TOML"),
    "not UTF-8": (b"\xff\xfe\x00garbage", r"not valid TOML \(not UTF-8 text\)"),
    "empty": (b"", r"motor: missing field"),
}


@pytest.mark.parametrize("case", list(AXIS_FILES))
def test_unreadable_axis_file_is_one_line(tmp_path, case) -> None:
    content, message = AXIS_FILES[case]
    path = tmp_path / "axis.toml"
    path.write_bytes(content)
    before = snapshot(tmp_path)
    with pytest.raises(ConfigError, match=message) as e:
        load_axis(path)
    one_line(str(e.value))
    assert snapshot(tmp_path) == before


def test_a_folder_is_not_an_axis_file(tmp_path) -> None:
    with pytest.raises(ConfigError, match=r"not a file \(read as a path"):
        load_axis(str(tmp_path) + "/")


@pytest.mark.parametrize("name", ["../scenarios/step", "..\\scenarios\\step", "step/../x"])
def test_preset_names_with_separators_are_paths(name) -> None:
    with pytest.raises(ConfigError, match=r"read as a path, not as an axis preset name") as e:
        load_axis(name)
    one_line(str(e.value))


def test_a_scenario_preset_name_is_not_an_axis() -> None:
    with pytest.raises(ConfigError, match=r"unknown axis preset 'sim-sine'; valid: "):
        load_axis("sim-sine")


# --- units, directly -------------------------------------------------------------------

UNIT_CASES = {
    ("4.78 N*m/deg", "N*m"): r"does not convert to N\*m \(\[mass\]",
    ("1 Hz", "rad/s"): r"1 / \[time\].*\[angle\] / \[time\]",
    ("0.5", "rad"): r"needs a unit, e\.g\. \"0\.5 rad\"",
    ("1 parsec/fortnight**", "m/s"): r"cannot read|exponents",
    ("x" * 300, "s"): r"300 characters is too long",
    ("(1+2j) s", "s"): r"unknown unit in",
    ("1e-320 s", "s"): None,  # a denormal is a finite number: accepted
}


@pytest.mark.parametrize(("text", "si"), list(UNIT_CASES))
def test_unit_errors_are_one_line(text, si) -> None:
    message = UNIT_CASES[(text, si)]
    if message is None:
        assert math.isfinite(to_si(text, si, what="field"))
        return
    with pytest.raises(UnitError, match=message) as e:
        to_si(text, si, what="field")
    assert one_line(str(e.value)).startswith("field: ")


# --- CLI: eots bounds --------------------------------------------------------------------

SURFACE = ["bounds", "--k1", "2", "--k2", "0.05", "--phi1", "2.2", "--phi2", "1.6"]
REACHING = ["--k3", "5", "--k4", "50", "--s0", "0.1 rad", "--rho-min", "0.2"]

BOUNDS_CASES = {
    "e1 without unit": (["--e1", "1e300"], r"--e1: needs a unit, e\.g\. \"1e300 rad\""),
    "e1 overflows": (["--e1", "1e300 rad"], r"the sliding time is not a finite number .*"
                                            r"e1_0 = 1e\+300"),
    "e1 in metres": (["--e1", "0.3 m"], r"--e1: '0.3 m' .* does not convert to rad"),
    "e1 infinite": (["--e1", "inf rad"], r"--e1: 'inf rad' is not a finite quantity"),
    "k1 nan": (["--e1", "0.3 rad", "--k1", "nan"], r"k1 must be a finite number > 0"),
    "phi2 infinite": (["--e1", "0.3 rad", "--phi2", "inf"], r"phi2 must lie in \(1, 2\)"),
    "k4 denormal with rho_min denormal": (
        ["--e1", "0.3 rad", *REACHING[:6], "--rho-min", "1e-320", "--json"],
        r"the reaching-time bound is not a finite number"),
    "k3 denormal": (["--e1", "0.3 rad", "--k3", "1e-320", *REACHING[2:], "--json"],
                    r"the reaching-time bound is not a finite number .*k3 = "),
    "s0 without unit": (["--e1", "0.3 rad", *REACHING[:4], "--s0", "0.1", *REACHING[6:]],
                        r"--s0: needs a unit, e\.g\. \"0\.1 rad\""),
}


@pytest.mark.parametrize("case", list(BOUNDS_CASES))
def test_bounds_cli_bad_numbers_exit_2_with_one_line(tmp_path, monkeypatch, case) -> None:
    args, message = BOUNDS_CASES[case]
    monkeypatch.chdir(tmp_path)
    (tmp_path / "keep.txt").write_text("user data")
    before = snapshot(tmp_path)
    result = CliRunner().invoke(app, [*SURFACE, *args])
    assert result.exit_code == 2, result.output
    text = one_line(result.output)
    assert text.startswith("error: ") and re.search(message, text), text
    assert snapshot(tmp_path) == before


def test_bounds_json_with_a_vanishing_k4_is_finite() -> None:
    """k4 → 0 has a finite limit (the sgn term alone); it is printed, not infinity."""
    result = CliRunner().invoke(app, [*SURFACE, "--e1", "0.3 rad", "--k3", "5", "--k4",
                                      "1e-320", "--s0", "0.1 rad", "--rho-min", "0.2",
                                      "--json"])
    assert result.exit_code == 0, result.output
    data = json.loads(result.output)
    assert data["reaching_time_bound_s"] == pytest.approx(0.1 / (5 * 0.2), rel=1e-9)


# --- CLI: eots run --config, identify ------------------------------------------------------

RUN_CONFIGS = {
    "torque per degree": ({"axis": {"friction": {"coulomb": "4.78 N*m/deg"}}},
                          r"axis\.friction\.coulomb: .* does not convert to N\*m"),
    "bare duration": ({"duration": 2}, r"duration: needs a unit, e\.g\. \"2 s\""),
    "huge exponent": ({"duration": "10**10**10 s"}, r"duration: cannot read"),
    "disturbance table too short": (None, r"disturbance\.table\.file: .*covers t = 0 … 0\.1 s"),
}


@pytest.mark.parametrize("case", list(RUN_CONFIGS))
def test_run_with_a_bad_config_exits_2(tmp_path, case) -> None:
    override, message = RUN_CONFIGS[case]
    if override is None:
        csv = write_csv(tmp_path / "torque.csv", RAMP[:2], "time,torque")
        override = {"duration": "1 s", "disturbance": {"table": {"file": str(csv)}}}
    config = tmp_path / "over.toml"
    config.write_text(tomli_w.dumps(override))
    before = snapshot(tmp_path)
    result = CliRunner().invoke(app, ["run", "sim-sine", "--controller", "pid", "--config",
                                      str(config)])
    assert result.exit_code == 2, result.output
    text = one_line(result.output)
    assert re.search(message, text), text
    assert snapshot(tmp_path) == before


@pytest.mark.parametrize(("args", "message"), [
    (["--config", "missing.toml"], r"missing\.toml: no such file"),
    (["--config", "."], r"is a folder, not a TOML file"),
])
def test_run_config_that_is_not_a_file(tmp_path, monkeypatch, args, message) -> None:
    monkeypatch.chdir(tmp_path)
    result = CliRunner().invoke(app, ["run", "sim-sine", "--controller", "pid", *args])
    assert result.exit_code == 2
    assert re.search(message, one_line(result.output))


def test_run_scenario_name_with_a_separator_is_read_as_a_path(tmp_path, monkeypatch) -> None:
    monkeypatch.chdir(tmp_path)
    result = CliRunner().invoke(app, ["run", "../scenarios/step", "--controller", "pid"])
    assert result.exit_code == 2
    assert "read as a path, not as a scenario preset name" in one_line(result.output)


def test_identify_resolution_must_be_positive(tmp_path) -> None:
    csv = write_csv(tmp_path / "pre.csv", [(0.001 * i, 0.1 * i, 1e-5 * i) for i in range(50)],
                    "time,torque,angle")
    before = snapshot(tmp_path)
    result = CliRunner().invoke(app, ["identify", "presliding", str(csv), "--preset",
                                      "paper-2019", "--resolution", "-1 deg"])
    assert result.exit_code == 2
    assert "resolution must be > 0 rad; got -0.01745" in error_line(result.output)
    assert snapshot(tmp_path) == before


def test_identify_friction_change_needs_a_unit(tmp_path) -> None:
    result = CliRunner().invoke(app, ["identify", "experiment", "--preset", "paper-2019",
                                      "--out", str(tmp_path / "out"), "--friction",
                                      "coulomb=1.5"])
    assert result.exit_code == 2
    assert "coulomb: needs a unit, e.g. \"1.5 N*m\"" in error_line(result.output)
    assert not (tmp_path / "out").exists()


# --- JSON, run size, observer warnings -----------------------------------------------------

@pytest.mark.parametrize(("value", "path"), [
    ({"a": {"b": [1.0, math.inf]}}, r"a\.b\[1\] is inf"),
    ({"rms": math.nan}, r"rms is nan"),
    ({"x": __import__("numpy").float64("-inf")}, r"x is -inf"),
])
def test_json_output_refuses_non_finite_numbers(value, path) -> None:
    from eots.io.jsonout import NonFiniteError, dumps_finite

    with pytest.raises(NonFiniteError, match=path + r", not a finite number; refusing") as e:
        dumps_finite(value)
    one_line(str(e.value))


def test_json_output_converts_numpy_and_keeps_null() -> None:
    import numpy as np

    from eots.io.jsonout import dumps_finite

    text = dumps_finite({"a": np.float64(1.5), "b": np.arange(2), "c": None})
    assert json.loads(text) == {"a": 1.5, "b": [0, 1], "c": None}


def test_a_million_second_run_is_refused_with_its_size(tmp_path) -> None:
    from eots.config.budget import RunTooLarge, check_run_size

    data = base_scenario()
    data["duration"] = "1e6 s"
    path = tmp_path / "scenario.toml"
    path.write_text(tomli_w.dumps(data))
    scenario = _load(path, "pid")
    with pytest.raises(RunTooLarge, match=r"duration = 1e\+06 s with solver\.step = 0\.0001 s "
                                          r"and solver\.log_period = 0\.001 s needs 1e\+10 "
                                          r"steps and 142 GiB of logs") as e:
        check_run_size(scenario, log_columns=19)
    one_line(str(e.value))
    assert check_run_size(scenario, log_columns=19, allow_large=True).steps == pytest.approx(1e10)


def test_observer_warnings_before_a_run() -> None:
    from eots.config.stability import StepStabilityWarning, check_scenario

    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        paper_rig = load_scenario("sine", "aibsm", gains="paper")
        tuned = [load_scenario(n, c) for n in ("sine", "step-ideal", "sim-sine")
                 for c in ("nftsm", "aibsm")]
    with pytest.warns(StepStabilityWarning, match=r"rig\.sample_period = 0\.001 s exceeds the "
                                                  r"aibsm friction observer's stability limit"):
        assert len(check_scenario(paper_rig)) == 1
    with warnings.catch_warnings():
        warnings.simplefilter("error", StepStabilityWarning)
        assert all(check_scenario(sc) == [] for sc in tuned)


def test_a_failed_item_is_reported_once(tmp_path) -> None:
    """pydantic also reports the tuple as too short when its only item fails: that second
    error is dropped, so the line names the one field that is wrong."""
    data = base_scenario()
    data["reference"]["components"][0]["amplitude"] = "1"
    path = tmp_path / "scenario.toml"
    path.write_text(tomli_w.dumps(data))
    with pytest.raises(ConfigError) as e:
        _load(path, "pid")
    assert one_line(str(e.value)).count(": ") == 2  # "scenario …: field: message"
    data["reference"]["components"] = []
    path.write_text(tomli_w.dumps(data))
    with pytest.raises(ConfigError, match=r"reference\.sine\.components: Tuple should have at "
                                          r"least 1 item"):
        _load(path, "pid")


@pytest.mark.parametrize(("option", "message"), [
    (["--velocity-unit", "1"], r"column 'velocity': unit '1' is unknown or not a rad/s unit "
                               r"\(it is dimensionless, not \[angle\] / \[time\]\)"),
    (["--torque-unit", "N*m/deg"], r"column 'torque': unit 'N\*m/deg' is unknown or not a N\*m "
                                   r"unit \(it is .*\[angle\], not "),
])
def test_identify_csv_unit_arguments(tmp_path, option, message) -> None:
    csv = write_csv(tmp_path / "static.csv", [(0.1, 5), (0.2, 5.1), (-0.1, -5), (-0.2, -5.1)],
                    "velocity,torque")
    before = snapshot(tmp_path)
    result = CliRunner().invoke(app, ["identify", "static", str(csv), *option])
    assert result.exit_code == 2
    assert re.search(message, error_line(result.output))
    assert snapshot(tmp_path) == before
