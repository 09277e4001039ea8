"""A controller is one registration: a PD law defined here reaches simulate, the stepper,
the scenario validator and ``eots list`` with no other edit (issue 8, "Engine structure")."""

from __future__ import annotations

import json
import math
import os
import subprocess
import sys
from typing import Literal

import numpy as np
import pytest
from numba import njit
from pydantic import Field
from typer.testing import CliRunner

from eots import DigitalController, Reference, Scenario, simulate
from eots.cli.main import app
from eots.config._base import Model
from eots.config.presets import ConfigError, load_scenario
from eots.control.registry import (
    ControllerKind,
    controller_ids,
    controller_kind,
    register,
    resolve_id,
    unregister,
)


class PDGains(Model):
    """e'' + kd e' + kp e = 0 for the nominal, frictionless motor model."""

    kind: Literal["pd-test"] = "pd-test"
    kp: float = Field(gt=0)
    kd: float = Field(gt=0)


@njit(cache=True, inline="always")
def pd_law(p, x, theta, omega, yd, yd1, yd2, dx, relax):
    """Computed-torque PD; its one state integrates |e1| (to check state plumbing)."""
    e1 = theta - yd
    e2 = omega - yd1
    dx[0] = abs(e1)
    torque = p.inertia * (yd2 - p.kp * e1 - p.kd * e2)
    u = torque * p.resistance / p.torque_constant + p.back_emf_constant * omega
    return u, e1, 0.0


def _no_bounds(p):
    return np.array([-math.inf]), np.array([math.inf])


@pytest.fixture()
def pd_kind():
    kind = register(ControllerKind(
        name="pd-test", label="PD (test)", gains=PDGains, law=pd_law, gain_fields=("kp", "kd"),
        states=("abs_error_integral",), state_units={"abs_error_integral": "rad*s"},
        initial_state=lambda gains: np.zeros(1), state_bounds=_no_bounds,
        variants={"pd-test-soft": {"kp": 100.0}}))
    yield kind
    unregister("pd-test")


def _scenario(axis, mode: str) -> Scenario:
    rig = ({"mode": "rig", "sample_period": 1e-3, "encoder_resolution": 0.0,
            "rate_estimator": {"kind": "backward-difference", "window": 1}}
           if mode == "rig" else {})
    return Scenario(axis=axis, controller=PDGains(kp=900.0, kd=60.0),
                    reference={"kind": "sine", "components": [{"amplitude": 0.1,
                                                               "frequency": 0.5}]},
                    duration=2.0, rig=rig, solver={"step": 1e-4, "log_period": 1e-3})


def test_registered_controller_runs_through_simulate(pd_kind, paper_axis) -> None:
    assert {"pd-test", "pd-test-soft"} <= set(controller_ids())
    assert controller_kind("pd-test") is pd_kind
    r = simulate(_scenario(paper_axis, "ideal"))
    assert r.success and "abs_error_integral" in r.signals and "muhat" not in r.signals
    # the logged state is ∫|e1| dt of the logged error (trapezoid on the 1 ms log grid)
    integral = np.concatenate([[0.0], np.cumsum(0.5 * (np.abs(r.error[1:]) + np.abs(r.error[:-1]))
                                                * np.diff(r.t))])
    np.testing.assert_allclose(r.abs_error_integral, integral, rtol=2e-3, atol=1e-8)
    # friction (≈ 4.8 N m on the 1.32 kg m² axis) is this PD's only error source: the
    # steady error is about F/(J kp) = 4e-3 rad, and it tracks the 0.1 rad sine
    late = r.t > 1.0
    assert 1e-4 < np.abs(r.error[late]).max() < 1e-2


def test_registered_controller_runs_through_the_stepper(pd_kind, paper_axis) -> None:
    sc = _scenario(paper_axis, "rig")
    r = simulate(sc)
    ctl = DigitalController(sc.controller, sc.controller_model, sample_period=1e-3)
    assert ctl.state == {"abs_error_integral": 0.0}
    u = [ctl.update(t, a, w, Reference(y, y1, y2)) for t, a, w, y, y1, y2 in
         zip(r.t, r.angle_meas, r.rate_meas, r.yd, r.yd_rate, r.yd_accel, strict=True)]
    np.testing.assert_allclose(u, r.voltage, rtol=1e-12, atol=1e-12)


def test_registered_variant_and_listing(pd_kind) -> None:
    assert CliRunner().invoke(app, ["list"]).output.count("pd-test") == 2
    assert resolve_id("pd-test-soft") == (pd_kind, {"kp": 100.0})
    # a gains family without the new controller's table says so
    with pytest.raises(ConfigError, match=r"gains family 'sim' has no \[pd-test\] table"):
        load_scenario("sim-sine", "pd-test-soft")


def test_unregistered_kind_is_refused(paper_axis) -> None:
    with pytest.raises(ValueError, match="pd-test"):
        _scenario(paper_axis, "ideal")
    with pytest.raises(ValueError, match="unknown controller kind 'pd-test'"):
        controller_kind("pd-test")


def test_registered_controller_runs_on_two_axes(pd_kind, tmp_path) -> None:
    """A kind registered after the scenario models were built reaches GimbalAxis too."""
    family = tmp_path / "pd.toml"
    family.write_text('[pd-test]\nkind = "pd-test"\nkp = 900.0\nkd = 60.0\n')
    sc = load_scenario("stab-ship", "pd-test", gains=str(family),
                       overrides={"duration": "0.5 s"})
    assert sc.controller_id == "pd-test" and {a.controller.kind for a in sc.axes} == {"pd-test"}
    r = simulate(sc)
    assert r.success
    for suffix in ("az", "el"):
        integral = r.signals[f"abs_error_integral_{suffix}"]
        assert integral[0] == 0.0 and np.all(np.diff(integral) >= 0) and integral[-1] > 0


PLUGIN = '''
from typing import Literal

import numpy as np
from numba import njit

from eots.config._base import Model
from eots.control.registry import ControllerKind, register


class PlainPD(Model):
    kind: Literal["pd-plugin"] = "pd-plugin"
    kp: float
    kd: float


@njit(cache=True, inline="always")
def law(p, x, theta, omega, yd, yd1, yd2, dx, relax):
    e1 = theta - yd
    torque = p.inertia * (yd2 - p.kp * e1 - p.kd * (omega - yd1))
    return torque * p.resistance / p.torque_constant + p.back_emf_constant * omega, e1, 0.0


register(ControllerKind(
    name="pd-plugin", label="PD (plugin)", gains=PlainPD, law=law, gain_fields=("kp", "kd"),
    states=("unused",), state_units={"unused": "-"}, initial_state=lambda g: np.zeros(1),
    state_bounds=lambda p: (np.full(1, -np.inf), np.full(1, np.inf))))
'''


def test_a_plugin_installed_through_an_entry_point_runs_from_the_cli(tmp_path) -> None:
    """A distribution declaring an ``eots.controllers`` entry point is seen by a fresh
    ``eots list`` and ``eots run`` with no import of it anywhere."""
    (tmp_path / "eots_pd_plugin.py").write_text(PLUGIN)
    info = tmp_path / "eots_pd_plugin-0.1.dist-info"
    info.mkdir()
    (info / "METADATA").write_text("Metadata-Version: 2.1\nName: eots-pd-plugin\nVersion: 0.1\n")
    (info / "entry_points.txt").write_text("[eots.controllers]\npd-plugin = eots_pd_plugin\n")
    (tmp_path / "gains.toml").write_text('duration = "2 s"\n[controller]\n'
                                         'kind = "pd-plugin"\nkp = 900.0\nkd = 60.0\n')
    env = os.environ | {"PYTHONPATH": os.pathsep.join([str(tmp_path), *sys.path])}

    def eots(*args: str) -> subprocess.CompletedProcess:
        return subprocess.run([sys.executable, "-m", "eots.cli.main", *args], env=env,
                              cwd=tmp_path, capture_output=True, text=True, timeout=600)

    listing = eots("list")
    assert listing.returncode == 0, listing.stderr
    assert "pd-plugin" in listing.stdout.split("controllers:", 1)[1].splitlines()[0]
    run = eots("run", "sine-ideal", "--controller", "pd-plugin", "--config", "gains.toml",
               "--json")
    assert run.returncode == 0, run.stderr
    metrics = json.loads(run.stdout)
    assert 0 < metrics["rms_error_deg"] < 1 and metrics["reaching_time_s"] is None
