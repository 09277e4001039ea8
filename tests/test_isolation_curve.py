"""The base-motion rejection curve (issue 21 item 6; docs/frequency.md §8): checked against
the closed form of a linear case, and its one-line refusals."""

from __future__ import annotations

import json

import numpy as np
import pytest
from typer.testing import CliRunner

import eots
from eots.analysis.freqresp import FrequencyResponseError
from eots.analysis.freqresp.isolation import isolation_response
from eots.cli.main import app
from eots.config.error_sources import SOURCES, without
from eots.config.gimbal_scenario import GimbalScenario

DEG_S = np.radians(1.0)
FREQUENCIES = (0.3, 3.0, 30.0)


def linear_gimbal() -> GimbalScenario:
    """stab-ship with every error source off and the ideal loop: a frictionless, balanced
    gimbal at zero elevation under the linear rate-loop law (no filters, no feed-forward)."""
    data = without(eots.load_scenario("stab-ship", "rate-loop"), *SOURCES).model_dump()
    data["rig"] = {"mode": "ideal"}
    data["solver"] = data["solver"] | {"step": 1e-4}
    return GimbalScenario.model_validate(data)


def closed_form(scenario: GimbalScenario, f: np.ndarray) -> np.ndarray:
    """LOS rate over base pitch rate, a s³ / D(s) (docs/frequency.md §8): the law cancels
    the back-EMF of the inertial rate, so the base rate enters as the back-EMF torque
    (Kt Ke / R) ω_B, and D is the loop's characteristic polynomial (docs/rate_loop.md §2)."""
    g = scenario.elevation.controller
    m = scenario.elevation.axis.motor
    a = m.torque_constant * m.back_emf_constant / (m.resistance * m.inertia)
    s = 2j * np.pi * f
    d = (s**4 + g.kp_rate * s**3 + (g.kp_rate * g.k_theta + g.ki_rate) * s**2
         + (g.kp_rate * g.ki_theta + g.ki_rate * g.k_theta) * s + g.ki_rate * g.ki_theta)
    return a * s**3 / d


def test_linear_case_matches_the_closed_form() -> None:
    sc = linear_gimbal()
    assert sc.elevation.controller.lead is None and sc.elevation.controller.notch is None
    r = isolation_response(sc, input="base-pitch", output="los-el", frequencies=FREQUENCIES,
                           amplitudes=[DEG_S], jobs=2)[0]
    want = closed_form(sc, np.array(FREQUENCIES))
    assert r.settled.all()
    # the ideal loop evaluates the law once per 0.1 ms step: 0.05 dB and 0.5° at 30 Hz
    np.testing.assert_allclose(r.isolation_db, -20 * np.log10(np.abs(want)), atol=0.05)
    np.testing.assert_allclose(np.angle(r.response / want, deg=True), 0.0, atol=0.5)
    # a linear loop: what is not first harmonic is the outer loop's slow transient left in
    # the windows (largest at the lowest frequency)
    assert (r.harmonic_distortion < 0.05).all()


def test_refusals_name_what_is_wrong() -> None:
    sc = linear_gimbal()
    with pytest.raises(FrequencyResponseError, match=r"does not move the LOS el axis .* it "
                                                     r"moves neither LOS axis there"):
        isolation_response(sc, input="base-roll", output="los-el", frequencies=[1.0],
                           amplitudes=[DEG_S])
    with pytest.raises(FrequencyResponseError, match="valid: los-el, los-xel"):
        isolation_response(sc, input="base-yaw", output="error", frequencies=[1.0],
                           amplitudes=[DEG_S])
    with pytest.raises(FrequencyResponseError, match="needs a two-axis scenario"):
        isolation_response(eots.load_scenario("sine"), input="base-yaw", output="los-xel",
                           frequencies=[1.0], amplitudes=[DEG_S])
    rig = eots.load_scenario("stab-ship", "rate-loop")
    with pytest.raises(FrequencyResponseError, match="Nyquist"):
        isolation_response(rig, input="base-yaw", output="los-xel", frequencies=[600.0],
                           amplitudes=[DEG_S])


def test_cli_prints_the_isolation_and_refuses_a_one_axis_scenario() -> None:
    runner = CliRunner()
    done = runner.invoke(app, ["freqresp", "stab-ship", "--controller", "rate-loop",
                               "--input", "base-yaw", "--output", "los-xel",
                               "--frequencies", "5,20", "--json"])
    assert done.exit_code == 0, done.output
    doc = json.loads(done.stdout)
    assert doc["input"] == "base-yaw" and doc["units"]["amplitude"] == "rad/s"
    assert doc["amplitude"] == pytest.approx(DEG_S)
    assert doc["isolation_db"] == pytest.approx([-m for m in doc["magnitude_db"]])
    one = runner.invoke(app, ["freqresp", "sine", "--input", "base-pitch"])
    assert one.exit_code == 2
    errors = [ln for ln in one.stderr.splitlines() if ln.startswith("error:")]
    assert len(errors) == 1 and "needs a two-axis scenario" in errors[0]
