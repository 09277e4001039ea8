"""Metrics on signals with known answers (issue 4 item 2)."""

from __future__ import annotations

import math

import numpy as np
import pytest

from eots.analysis import metrics as m
from eots.sim.result import Result

DEG = math.pi / 180


def _result(t, yd, angle, *, reference, controller=None, voltage=None, sliding=None):
    zeros = np.zeros_like(t)
    signals = {"t": t, "yd": yd, "angle": angle,
               "voltage": zeros if voltage is None else voltage,
               "sliding": zeros if sliding is None else sliding,
               "friction": zeros, "friction_est": zeros}
    return Result(signals, {"reference": reference, "controller": controller or {"kind": "pid"}})


def test_rms_of_a_sine_over_whole_periods_is_amplitude_over_sqrt2() -> None:
    t = np.linspace(0.0, 10.0, 100_001)
    x = 0.3 * np.sin(2 * np.pi * 0.5 * t)
    assert m.rms(t, x) == pytest.approx(0.3 / math.sqrt(2), rel=1e-8)


def test_rms_is_time_weighted_not_sample_weighted() -> None:
    t = np.concatenate([np.linspace(0.0, 1.0, 1001), np.linspace(1.001, 2.0, 10)])
    assert m.rms(t, np.ones_like(t) * 2.0) == pytest.approx(2.0, rel=1e-12)


def test_sine_error_summary() -> None:
    t = np.linspace(0.0, 100.0, 100_001)
    yd = 20 * DEG * np.sin(2 * np.pi * 0.01 * t)
    angle = yd + 0.5 * DEG * np.sin(2 * np.pi * 0.1 * t)
    out = m.summary(_result(t, yd, angle, reference={"kind": "sine"}))
    assert out["rms_error_deg"] == pytest.approx(0.5 / math.sqrt(2), rel=1e-6)
    assert out["max_error_deg"] == pytest.approx(0.5, rel=1e-6)
    assert out["peak_to_peak_error_deg"] == pytest.approx(1.0, rel=1e-6)
    assert out["reference_amplitude_deg"] == pytest.approx(20.0, rel=1e-6)
    assert out["max_error_pct"] == pytest.approx(2.5, rel=1e-6)
    for key in ("settling_time_s", "settling_time_001deg_s", "overshoot_pct",
                "steady_state_error_deg", "reaching_time_s"):
        assert out[key] is None
    assert set(m.SUMMARY_KEYS) <= out.keys()


def test_multisine_amplitude_is_its_true_peak_not_the_sum() -> None:
    t = np.linspace(0.0, 60.0, 600_001)
    yd = 20 * DEG * np.sin(2 * np.pi * 0.01 * t) + 10 * DEG * np.sin(2 * np.pi * 0.04 * t)
    assert math.degrees(m.reference_amplitude(yd)) == pytest.approx(28.64, abs=0.01)


def test_amplitude_of_a_partial_period_about_an_offset() -> None:
    t = np.linspace(0.0, 60.0, 60_001)  # 0.6 period of the 0.01 Hz sine
    yd = 5 * DEG + 20 * DEG * np.sin(2 * np.pi * 0.01 * t)
    assert math.degrees(m.reference_amplitude(yd, 5 * DEG)) == pytest.approx(20.0, rel=1e-6)


def test_first_order_step_response() -> None:
    tau, amp = 0.2, 20 * DEG
    t = np.linspace(0.0, 6.0, 600_001)
    y = amp * (1 - np.exp(-t / tau))
    out = m.summary(_result(t, np.full_like(t, amp), y,
                            reference={"kind": "step", "time": 0.0, "amplitude": amp}))
    assert out["settling_time_s"] == pytest.approx(tau * math.log(50), abs=2e-5)
    assert out["settling_time_001deg_s"] == pytest.approx(tau * math.log(20 / 0.01), abs=2e-5)
    assert out["overshoot_pct"] == 0.0
    assert out["settled"] is True
    # steady window = last 20 % of the run: starts at t = 4.8 s
    assert out["steady_state_error_deg"] == pytest.approx(20 * math.exp(-4.8 / tau), rel=1e-3)
    assert out["max_error_pct"] == pytest.approx(100.0, rel=1e-9)


def test_step_metrics_count_from_the_step_time() -> None:
    tau, amp, t0 = 0.1, -5 * DEG, 1.0
    t = np.linspace(0.0, 3.0, 300_001)
    yd = np.where(t >= t0, amp, 0.0)
    y = np.where(t >= t0, amp * (1 - np.exp(-(t - t0) / tau)), 0.0)
    out = m.summary(_result(t, yd, y, reference={"kind": "step", "time": t0, "amplitude": amp}))
    assert out["settling_time_s"] == pytest.approx(tau * math.log(50), abs=2e-5)
    assert out["reference_amplitude_deg"] == pytest.approx(5.0)


def test_second_order_overshoot_matches_the_closed_form() -> None:
    zeta, wn = 0.3, 10.0
    wd = wn * math.sqrt(1 - zeta**2)
    t = np.linspace(0.0, 5.0, 500_001)
    y = 1 - np.exp(-zeta * wn * t) * (np.cos(wd * t) + zeta / math.sqrt(1 - zeta**2)
                                       * np.sin(wd * t))
    expected = 100 * math.exp(-math.pi * zeta / math.sqrt(1 - zeta**2))
    assert m.overshoot_pct(t, y, 0.0, 1.0) == pytest.approx(expected, rel=1e-6)
    assert m.overshoot_pct(t, -y, 0.0, -1.0) == pytest.approx(expected, rel=1e-6)


def test_a_run_that_never_settles_reports_none() -> None:
    t = np.linspace(0.0, 2.0, 2001)
    y = 0.5 * (1 - np.exp(-t))  # reaches only ~43 % of the 1 rad travel
    assert m.settling_time(t, y, 1.0, 0.02) is None
    out = m.summary(_result(t, np.ones_like(t), y, reference={"kind": "step", "amplitude": 1.0}))
    assert out["settling_time_s"] is None and out["settled"] is False


def test_time_to_stay_within_ignores_early_entries() -> None:
    t = np.arange(0.0, 10.0, 0.01)
    x = np.where((t > 2.0) & (t < 3.0), 1.0, 0.0) + np.where(t < 1.0, 1.0, 0.0)
    assert m.time_to_stay_within(t, x, 0.5) == pytest.approx(3.0, abs=0.011)
    assert m.time_to_stay_within(t, np.zeros_like(t), 0.5) == 0.0
    late = np.where(t < 9.5, 1.0, 0.0)  # inside only for the last 0.5 s
    assert m.time_to_stay_within(t, late, 0.5) == pytest.approx(9.5, abs=0.011)
    assert m.time_to_stay_within(t, late, 0.5, min_stay=1.0) is None
    with pytest.raises(ValueError, match="band must be > 0"):
        m.time_to_stay_within(t, x, 0.0)


def test_total_variation_of_a_sine_period_is_four_amplitudes() -> None:
    t = np.linspace(0.0, 1.0, 10_001)
    assert m.total_variation(3.0 * np.sin(2 * np.pi * t)) == pytest.approx(12.0, rel=1e-6)
    assert m.total_variation(np.array([0.0, 1.0, -1.0, 1.0])) == pytest.approx(5.0)


def test_reaching_time_of_an_exponential_sliding_variable() -> None:
    t = np.linspace(0.0, 5.0, 500_001)
    s = 0.1 * np.exp(-2.0 * t)
    controller = {"kind": "nftsm", "boundary_layer": {"kind": "tanh", "width": 1e-3}}
    out = m.summary(_result(t, np.zeros_like(t), np.zeros_like(t), reference={"kind": "sine"},
                            controller=controller, sliding=s))
    assert out["reaching_threshold"] == 1e-3
    assert out["reaching_time_s"] == pytest.approx(math.log(100) / 2, abs=2e-5)
    out = m.summary(_result(t, np.zeros_like(t), np.zeros_like(t), reference={"kind": "sine"},
                            controller=controller, sliding=s), reaching_threshold=1e-2)
    assert out["reaching_time_s"] == pytest.approx(math.log(10) / 2, abs=2e-5)


def test_control_metrics() -> None:
    t = np.linspace(0.0, 2.0, 20_001)
    u = 6.0 * np.sign(np.sin(2 * np.pi * t + 0.1))
    out = m.summary(_result(t, np.zeros_like(t), np.zeros_like(t), reference={"kind": "sine"},
                            voltage=u))
    assert out["rms_control_V"] == pytest.approx(6.0, rel=1e-6)
    # the sign flips four times (plus the start): 4 jumps of 12 V
    assert out["control_total_variation_V"] == pytest.approx(48.0)
    assert out["max_error_pct"] is None  # a zero reference has no amplitude


def test_bad_inputs_are_rejected_with_a_reason() -> None:
    t = np.linspace(0.0, 1.0, 11)
    with pytest.raises(ValueError, match="nonzero travel"):
        m.overshoot_pct(t, t, 1.0, 1.0)
    with pytest.raises(ValueError, match="two distinct times"):
        m.rms(np.zeros(3), np.zeros(3))
    with pytest.raises(ValueError, match=r"fraction must lie in \(0, 1\]"):
        m.steady_window(t, 1.5)
