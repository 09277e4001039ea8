"""Identification input and output: bad data errors, all-or-nothing writes, preset TOML."""

from __future__ import annotations

import re

import numpy as np
import pytest
from typer.testing import CliRunner

from eots.cli.main import app
from eots.config.presets import load_axis
from eots.identify.io import csv_bytes, output_folder, read_static_csv, write_outputs
from eots.identify.outputs import axis_toml
from eots.io.outputs import OutputError
from eots.model.friction import steady_state_friction

runner = CliRunner()


def static_rows(speeds) -> str:
    torque = steady_state_friction(np.asarray(speeds, float), 1.52, 4.78, 0.0175, 0.143)
    return "".join(f"{float(w)!r},{float(t)!r}\n" for w, t in zip(speeds, torque, strict=True))


GRID = list(np.geomspace(0.002, 2.0, 8))
GOOD = "velocity,torque\n" + static_rows(GRID + [-w for w in GRID])


@pytest.mark.parametrize(("text", "options", "expected"), [
    ("speed,torque\n1,2\n", [], r"missing column\(s\) \['velocity'\]"),
    ("velocity,torque\n0.1,1.5\nnan,1.6\n" + static_rows(GRID), [],
     r"row 3, column 'velocity'.*not a finite number"),
    ("velocity,torque\n" + static_rows([0.01, 0.1, -0.01, -0.1]), [],
     r"column 'velocity': 2 distinct speed\(s\) \|ω\| in 4 rows, fewer than 5"),
    ("velocity,torque\n" + static_rows(GRID), [],
     r"column 'velocity': all 8 speeds are positive; a two-sided fit needs both directions"),
    ("velocity,torque\n" + static_rows(GRID[:3] + [-w for w in GRID]), ["--direction", "each"],
     r"column 'velocity': 3 distinct positive speed\(s\) \|ω\| in 3 rows, fewer than 5"),
    (GOOD, ["--velocity-unit", "bogus/s"], r"column 'velocity': unit 'bogus/s' is unknown"),
    (GOOD, ["--torque-unit", "deg"], r"column 'torque': unit 'deg' is unknown or not a N\*m"),
    ("velocity,torque\n0.1,1.5\n0,1.6\n" + static_rows(GRID), [],
     r"row 3, column 'velocity': speed 0"),
])
def test_bad_static_files_name_file_and_row_or_column_and_write_nothing(
        tmp_path, text, options, expected) -> None:
    data = tmp_path / "static.csv"
    data.write_text(text)
    out = tmp_path / "out"
    result = runner.invoke(app, ["identify", "static", str(data), "--out", str(out), *options])
    assert result.exit_code == 2, result.output
    assert str(data) in result.output
    assert re.search(expected, " ".join(result.output.split())), result.output
    assert not out.exists()


@pytest.mark.parametrize(("text", "expected"), [
    ("time,torque,angle\n0,0,0\n0.001,1,1e-5\n0.001,1,2e-5\n0.003,0,1e-5\n",
     r"row 4, column 'time': values must be strictly increasing"),
    ("time,angle\n0,0\n0.001,1e-5\n", r"missing column\(s\) \['torque'\]"),
    ("time,torque,angle\n0,0,0\n0.001,1,\n0.002,0,1e-5\n", r"row 3, column 'angle'"),
    ("time,torque,angle\n0,0,0\n0.001,1,1e-5\n", r"column 'time': 2 samples, fewer than 3"),
])
def test_bad_presliding_files_name_file_and_row_or_column(tmp_path, text, expected) -> None:
    data = tmp_path / "presliding.csv"
    data.write_text(text)
    out = tmp_path / "out"
    result = runner.invoke(app, ["identify", "presliding", str(data), "--preset",
                                 "paper-2019-swapped", "--out", str(out)])
    assert result.exit_code == 2, result.output
    assert str(data) in result.output
    assert re.search(expected, " ".join(result.output.split())), result.output
    assert not out.exists()


def test_units_convert_on_the_way_in_and_out(tmp_path) -> None:
    speeds = np.array([0.01, 0.03, 0.1, 0.3, 1.0])
    velocity = np.concatenate([speeds, -speeds])
    torque = steady_state_friction(velocity, 1.52, 4.78, 0.0175, 0.143)
    text = csv_bytes({"velocity": velocity, "torque": torque},
                     {"velocity": "deg/s", "torque": "mN*m"},
                     {"velocity": "rad/s", "torque": "N*m"}).decode()
    header, first = text.splitlines()[:2]
    assert header == "velocity,torque"
    assert float(first.split(",")[0]) == pytest.approx(np.degrees(0.01))
    assert float(first.split(",")[1]) == pytest.approx(1000 * torque[0])
    path = tmp_path / "s.csv"
    path.write_text(text)
    back_velocity, back_torque = read_static_csv(path, velocity_unit="deg/s",
                                                 torque_unit="mN*m")
    assert back_velocity == pytest.approx(velocity, rel=1e-15)
    assert back_torque == pytest.approx(torque, rel=1e-15)


def test_write_outputs_is_all_or_nothing(tmp_path) -> None:
    out = tmp_path / "fit"
    write_outputs(output_folder(out, "static"), {"a.json": b"{}"})
    (out / "b.json").mkdir()
    with pytest.raises(OutputError, match=r"b\.json is a directory"):
        write_outputs(output_folder(out, "static"), {"a.json": b"1", "b.json": b"{}"})
    assert (out / "a.json").read_bytes() == b"{}"
    assert sorted(p.name for p in out.iterdir()) == ["a.json", "b.json", "eots-manifest.json"]
    written, removed = write_outputs(output_folder(tmp_path / "new", "static"),
                                     {"a.json": b"1", "c.txt": b"2"})
    assert [p.read_bytes() for p in written] == [b"1", b"2"] and removed == []
    assert sorted(p.name for p in (tmp_path / "new").iterdir()) == [
        "a.json", "c.txt", "eots-manifest.json"]


def test_axis_toml_loads_back_as_the_same_axis(tmp_path, swapped_axis) -> None:
    axis = swapped_axis.with_friction(sigma0=12345.678901234567, stribeck_velocity=0.0175)
    path = tmp_path / "axis.toml"
    path.write_bytes(axis_toml(axis))
    assert '"12345.678901234567 N*m/rad"' in path.read_text()
    assert load_axis(path) == axis
