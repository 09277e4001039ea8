"""A controller is one registration: a PD law defined here reaches simulate, the stepper,
the scenario validator and ``eots list`` with no other edit (issue 8, "Engine structure")."""

from __future__ import annotations

import math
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
