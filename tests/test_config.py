"""Parameters with units (issue 2 item 2): Table 1 in SI, preset warnings, one-line errors."""

from __future__ import annotations

import copy
import math
import warnings

import pytest
import tomli_w

from eots.config.plant import StribeckWarning
from eots.config.presets import ConfigError, axis_data, load_axis, load_scenario

DEG = math.pi / 180


def test_paper_preset_is_table_1_in_si() -> None:
    """docs/model.md §1 Table 1, converted once with pint (degrees → radians)."""
    with pytest.warns(StribeckWarning):
        axis = load_axis("paper-2019")
    m, f = axis.motor, axis.friction
    assert (m.inertia, m.torque_constant, m.resistance) == (1.32, 4.65, 4.62)
    assert m.back_emf_constant == pytest.approx(0.1 / DEG, rel=1e-12)  # 5.7296 V s/rad
    assert f.sigma0 == pytest.approx(473 / DEG, rel=1e-12)  # 27 100.9 N m/rad
    assert f.sigma1 == pytest.approx(0.87 / DEG, rel=1e-12)  # 49.847 N m s/rad
    assert f.sigma2 == pytest.approx(0.0025 / DEG, rel=1e-12)  # 0.143 24 N m s/rad
    assert (f.coulomb, f.stiction) == (4.78, 1.52)
    assert f.stribeck_velocity == pytest.approx(0.01 * DEG, rel=1e-12)  # 1.7453e-4 rad/s
    assert (f.mu, f.nu) == (1.0, 1.0)


def test_paper_preset_warns_and_swapped_does_not() -> None:
    with pytest.warns(StribeckWarning, match=r"Fs = 1\.52 N m is below Coulomb Fc = 4\.78 N m"):
        load_axis("paper-2019")
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        swapped = load_axis("paper-2019-swapped")
    assert (swapped.friction.stiction, swapped.friction.coulomb) == (4.78, 1.52)


def write_axis(tmp_path, edit) -> str:
    """The paper-2019 TOML with ``edit(data)`` applied, written to a file."""
    data = copy.deepcopy(axis_data("paper-2019"))
    edit(data)
    path = tmp_path / "axis.toml"
    path.write_text(tomli_w.dumps(data))
    return str(path)


def setter(table: str, key: str, value):
    def edit(data):
        data[table][key] = value
    return edit


def deleter(table: str, key: str):
    def edit(data):
        del data[table][key]
    return edit


BAD_AXES = {
    "zero inertia": (setter("motor", "inertia", "0 kg*m**2"),
                     r"motor\.inertia: Input should be greater than 0"),
    "negative inertia": (setter("motor", "inertia", "-1.32 kg*m**2"),
                         r"motor\.inertia: Input should be greater than 0"),
    "unknown unit": (setter("friction", "sigma0", "473 N*m/degre"),
                     r"friction\.sigma0: unknown unit in '473 N\*m/degre'"),
    "wrong dimension": (setter("friction", "sigma0", "473 N*m/s"),
                        r"friction\.sigma0: '473 N\*m/s' has the wrong dimension: .* is \[mass\] "
                        r".*, which does not convert to N\*m/rad \([^)]*\[angle\]\)"),
    "bare number": (setter("friction", "sigma0", 473.0),
                    r"friction\.sigma0: needs a unit, e\.g\. \"473\.0 N\*m/rad\""),
    "bare integer": (setter("motor", "resistance", 5),
                     r"motor\.resistance: needs a unit, e\.g\. \"5 ohm\""),
    "missing field": (deleter("friction", "sigma1"), r"friction\.sigma1: missing field"),
    "unknown key": (setter("friction", "sigma3", "1 N*m"), r"friction\.sigma3: unknown key"),
    "unknown table": (lambda data: data.update(motors={}), r": motors: unknown key"),
}


@pytest.mark.parametrize("case", list(BAD_AXES))
def test_bad_axis_gives_a_one_line_error_naming_the_field(tmp_path, case: str) -> None:
    edit, message = BAD_AXES[case]
    path = write_axis(tmp_path, edit)
    with pytest.raises(ConfigError, match=message) as e:
        load_axis(path)
    text = str(e.value)
    assert "\n" not in text
    assert text.startswith(path)  # the file is named too


def test_bad_scenario_override_names_the_field() -> None:
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", StribeckWarning)
        with pytest.raises(ConfigError, match=r"^scenario sim-sine: rig\.drive_limit: '24 m' "
                                              r"has the wrong dimension: m is \[length\], "
                                              r"which does not convert to V "):
            load_scenario("sim-sine", overrides={"rig": {"drive_limit": "24 m"}})
        with pytest.raises(ConfigError, match=r"rig: encoder_resolution and angle_noise_std "
                                              "apply to mode = 'rig' only"):
            load_scenario("sim-sine", overrides={"rig": {"encoder_resolution": "0.01 deg"}})


def test_unreadable_files_are_named(tmp_path) -> None:
    broken = tmp_path / "broken.toml"
    broken.write_text("[motor\ninertia =")
    with pytest.raises(ConfigError, match=r"broken\.toml: not valid TOML"):
        load_axis(broken)
    with pytest.raises(ConfigError, match=r"nope\.toml: no such file"):
        load_axis(tmp_path / "nope.toml")
    with pytest.raises(ConfigError, match=r"preset 'paper-2020'; valid: frictionless, paper-2019, "
                                          "paper-2019-swapped"):
        load_axis("paper-2020")


def test_units_convert_from_any_equivalent_spelling(tmp_path) -> None:
    """The same σ0 and ωs written in other units load to the same SI values."""
    def edit(data):
        data["friction"]["sigma0"] = f"{473 / 1000} kN*m/deg"
        data["friction"]["stribeck_velocity"] = "0.6 deg/min"
    with pytest.warns(StribeckWarning):
        axis = load_axis(write_axis(tmp_path, edit))
    assert axis.friction.sigma0 == pytest.approx(473 / DEG, rel=1e-12)
    assert axis.friction.stribeck_velocity == pytest.approx(0.01 * DEG, rel=1e-12)
