"""Sine-stream frequency response against closed forms (issue 12, item 4a, 4c) and its
first-harmonic fit."""

from __future__ import annotations

import math
import warnings

import control
import numpy as np
import pytest

from eots import load_scenario
from eots.analysis.freqresp import (
    FrequencyResponseError,
    SettleRule,
    frequency_response,
)
from eots.analysis.freqresp.analytic import pid_disturbance_to_error
from eots.analysis.freqresp.excitation import excited
from eots.analysis.freqresp.harmonic import first_harmonic
from eots.config.plant import StribeckWarning
from eots.interop import OperatingPoint, linearize
from eots.report.frequency import check_pid, linear_check_scenarios

MAG_DB, PHASE_DEG, RIG_PHASE_DEG = 0.05, 0.5, 2.0


@pytest.fixture(scope="module")
def loops():
    """The frictionless PID loop (poles at −2π·10 rad/s, no feed-forward), ideal and rig."""
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", StribeckWarning)
        base = load_scenario("sine", "pid")
    return linear_check_scenarios(base)


def _gaps(measured: np.ndarray, exact: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    return (np.abs(20 * np.log10(np.abs(measured) / np.abs(exact))),
            np.abs(np.degrees(np.angle(measured / exact))))


def test_ideal_pid_matches_closed_form_and_linearization(loops) -> None:
    ideal, _ = loops
    f = np.geomspace(0.1, 100, 7)
    fr, = frequency_response(ideal, input="disturbance", output="error", frequencies=f,
                             amplitudes=[0.1])
    assert fr.settled.all()
    exact = pid_disturbance_to_error(check_pid(), ideal.axis, f)
    db, deg = _gaps(fr.response, exact)
    assert db.max() < MAG_DB and deg.max() < PHASE_DEG
    assert fr.harmonic_distortion.max() < 1e-6  # a linear loop
    lin = linearize(ideal, OperatingPoint())
    sub = lin[[lin.find_output("error")], [lin.find_input("disturbance")]]
    db, deg = _gaps(fr.response, control.frequency_response(sub, 2 * np.pi * f).complex)
    assert db.max() < MAG_DB and deg.max() < PHASE_DEG


def test_rig_pid_shows_zoh_and_delay_lag(loops) -> None:
    ideal, rig = loops
    f = np.array([10.0, 25.0, 50.0, 100.0])
    fr, = frequency_response(rig, input="disturbance", output="error", frequencies=f,
                             amplitudes=[0.1])
    sampled = pid_disturbance_to_error(check_pid(), rig.axis, f, rig.rig.sample_period,
                                       delay=True)
    _, deg = _gaps(fr.response, sampled)
    assert deg.max() < RIG_PHASE_DEG
    # the lag is really there: the ideal loop's phase is far off
    _, lag = _gaps(fr.response, pid_disturbance_to_error(check_pid(), ideal.axis, f))
    assert lag.max() > 5 * RIG_PHASE_DEG


def test_first_harmonic_phasor_drift_and_distortion() -> None:
    t = np.arange(0, 2.0, 1e-3)  # 10 whole periods at 5 Hz
    w = 2 * math.pi * 5.0
    fundamental = 2 * np.sin(w * t + 0.4)
    h = first_harmonic(t, 0.3 + 0.05 * t + fundamental, 5.0)  # bias and drift removed
    assert abs(h.phasor - 2 * np.exp(0.4j)) < 1e-12 and h.distortion < 1e-20
    h = first_harmonic(t, fundamental + 0.5 * np.sin(3 * w * t), 5.0)
    assert abs(h.phasor / (2 * np.exp(0.4j)) - 1) < 1e-3  # 3rd harmonic leaks via t − t̄
    assert h.distortion == pytest.approx(0.5**2 / (2**2 + 0.5**2), rel=1e-3)


def test_bad_inputs_are_one_line_errors(loops) -> None:
    ideal, rig = loops
    with pytest.raises(FrequencyResponseError, match="Nyquist rate 500 Hz"):
        frequency_response(rig, frequencies=[10, 500], amplitudes=[0.1])
    with pytest.raises(FrequencyResponseError, match="amplitudes must be > 0"):
        frequency_response(ideal, frequencies=[10], amplitudes=[0.0])
    with pytest.raises(FrequencyResponseError, match="needs a run of at least 80 s"):
        frequency_response(ideal, frequencies=[0.1, 1], amplitudes=[0.1],
                           rule=SettleRule(max_duration=60.0))
    with pytest.raises(FrequencyResponseError, match="unknown output 'rate'"):
        frequency_response(ideal, output="rate", frequencies=[1], amplitudes=[0.1])


def test_unsettled_point_is_flagged(loops) -> None:
    """A lightly damped loop (ζ = 0.001 at 10.5 Hz) still rings after the longest run
    allowed: the point is measured but flagged, with the run length reached."""
    ideal, _ = loops
    w, zeta, a = 2 * math.pi * 10.5, 1e-3, 1.0
    ringing = ideal.with_(controller=check_pid().model_copy(
        update={"kd": a + 2 * zeta * w, "kp": 2 * zeta * w * a + w * w, "ki": a * w * w}))
    fr, = frequency_response(ringing, input="disturbance", output="error",
                             frequencies=[10.0], amplitudes=[0.1],
                             rule=SettleRule(max_duration=5.0))
    assert not fr.points[0].settled
    assert fr.points[0].duration == pytest.approx(4.6)
    fr, = frequency_response(ideal, input="disturbance", output="error",
                             frequencies=[10.0], amplitudes=[0.1],
                             rule=SettleRule(max_duration=5.0))
    assert fr.points[0].settled and fr.points[0].duration == pytest.approx(1.6)


def test_excited_scenarios_quiet_and_scenario_backgrounds() -> None:
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        base = load_scenario("sine", "nftsm")
    quiet = excited(base, "disturbance", 7.0, 0.2, 2.00049)
    assert quiet.reference.kind == "ramp" and quiet.reference.rate == 0.0
    assert quiet.disturbance.constant == base.disturbance.constant
    assert quiet.disturbance.noise is None
    assert [(s.amplitude, s.frequency) for s in quiet.disturbance.sines] == [(0.2, 7.0)]
    assert quiet.duration == pytest.approx(2.001)  # whole 1 ms samples
    assert quiet.rig == base.rig
    kept = excited(base, "reference", 7.0, 0.01, 2.0, background="scenario")
    assert kept.disturbance == base.disturbance
    assert [c.frequency for c in kept.reference.components] == [0.01, 7.0]
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        step = load_scenario("step", "pid")
    with pytest.raises(FrequencyResponseError, match="has a step reference"):
        excited(step, "reference", 7.0, 0.01, 2.0, background="scenario")
