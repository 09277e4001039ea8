"""python-control interoperability: to_nlsys against eots.simulate, linearize
(issue 12, items 3 and 4b)."""

from __future__ import annotations

import math
import warnings

import control
import numpy as np
import pytest

from eots import load_axis, load_scenario, simulate
from eots.interop import (
    INPUTS,
    OUTPUTS,
    NotStationaryWarning,
    OperatingPoint,
    ProjectionIgnoredWarning,
    initial_state,
    linearize,
    steady_bristle,
    to_nlsys,
)

ANGLE_TOL = 1e-6  # rad


@pytest.fixture(scope="module")
def sliding_move():
    """AIBSM (tanh layer, no projection) on paper-2019 at constant speed 0.05 rad/s with a
    2 Hz disturbance: smooth, since ω never crosses 0 (|ω| in eq. 3 is not smooth there)."""
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        sc = load_scenario("sine-ideal", "aibsm")
    est = sc.controller.estimation.model_copy(update={"projection": False})
    return sc.with_(reference={"kind": "ramp", "rate": 0.05}, initial_rate=0.05,
                    duration=1.0, controller=sc.controller.model_copy(
                        update={"estimation": est}),
                    disturbance={"constant": 0.3,
                                 "sines": [{"amplitude": 0.2, "frequency": 2.0}]})


def test_to_nlsys_matches_simulate(sliding_move) -> None:
    result = simulate(sliding_move)
    assert result.rate.min() > 0.04  # no velocity reversal: the smooth case
    sys = to_nlsys(sliding_move)
    assert tuple(sys.input_labels) == INPUTS and tuple(sys.output_labels) == OUTPUTS
    inputs = np.vstack([result.yd, result.yd_rate, result.yd_accel, result.disturbance])
    response = control.input_output_response(
        sys, result.t, inputs, initial_state(sliding_move), solve_ivp_method="Radau",
        solve_ivp_kwargs={"rtol": 1e-10, "atol": 1e-12})
    assert response.success
    angle, voltage, error = (response.outputs[OUTPUTS.index(n)]
                             for n in ("angle", "voltage", "error"))
    assert np.abs(angle - result.angle).max() < ANGLE_TOL
    assert np.abs(error - result.error).max() < ANGLE_TOL
    assert np.abs(voltage - result.voltage).max() < 1e-3 * np.abs(result.voltage).max()


def test_linearize_frictionless_pid_is_the_closed_form() -> None:
    """At rest on the frictionless axis the PID loop is linear: its linearisation's
    error/disturbance response is −s / (J (s³ + Kd s² + Kp s + Ki))."""
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        sc = load_scenario("sine-ideal", "pid")
    sc = sc.with_(axis=load_axis("frictionless"), nominal=None, controller={
        "kind": "pid", "kp": 3000.0, "kd": 100.0, "ki": 20000.0})
    lin = linearize(sc)
    assert tuple(lin.state_labels[:3]) == ("angle", "rate", "bristle")
    sub = lin[[lin.find_output("error")], [lin.find_input("disturbance")]]
    f = np.array([0.3, 3.0, 30.0])
    s = 2j * np.pi * f
    exact = -s / (sc.axis.motor.inertia * (s**3 + 100 * s**2 + 3000 * s + 20000))
    measured = control.frequency_response(sub, 2 * np.pi * f).complex
    assert np.abs(measured / exact - 1).max() < 1e-6


def test_operating_point_checks(sliding_move) -> None:
    point = OperatingPoint(rate=0.05, controller={"zhat": steady_bristle(sliding_move.axis,
                                                                          0.05)})
    x, u = point.vectors(sliding_move)
    assert x[2] == pytest.approx(sliding_move.axis.friction.coulomb
                                 / sliding_move.axis.friction.sigma0, rel=1e-9)
    assert u[1] == 0.05
    with pytest.raises(ValueError, match="unknown controller states"):
        OperatingPoint(controller={"chi": 0.0}).vectors(sliding_move)
    with pytest.warns(NotStationaryWarning, match="not stationary"):
        linearize(sliding_move, OperatingPoint(rate=0.05, disturbance=3.0))


def test_projection_is_announced() -> None:
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        sc = load_scenario("sine-ideal", "nftsm")
    assert sc.controller.estimation.projection
    with pytest.warns(ProjectionIgnoredWarning):
        to_nlsys(sc)


def test_frictionless_preset_and_validation(paper_axis) -> None:
    axis = load_axis("frictionless")
    f = axis.friction
    assert (f.sigma0, f.sigma1, f.sigma2, f.coulomb, f.stiction) == (0, 0, 0, 0, 0)
    assert axis.motor == paper_axis.motor
    assert f.bristle_bound == 0.0
    with pytest.raises(ValueError, match="LuGre needs sigma0, coulomb, stiction > 0"):
        paper_axis.with_friction(sigma0=0.0)
    assert math.isfinite(steady_bristle(axis, 1.0))
