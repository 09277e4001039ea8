"""Jitter, drift, exposure jitter, LOS PSD and the isolation headline (issue 21 items 1, 2,
8; docs/gimbal.md §7), each against a computation written here independently: on
synthetic signals, and on the 60 s `stab-ship` AIBSM run with the tracking gains (rig, 1 kHz
logs; the issue's trace)."""

from __future__ import annotations

import json
import math

import numpy as np
import pytest
from scipy import signal
from typer.testing import CliRunner

import eots
from eots.analysis.gimbal_metrics import TRANSIENT_S, gimbal_summary, jitter_metrics
from eots.analysis.jitter import (
    check_exposures,
    decimate_psd,
    drift_jitter_urad,
    exposure_jitter_urad,
    los_psd,
)
from eots.analysis.los import EXCITED_FRACTION
from eots.cli.main import app

SHIP_HZ = (0.07, 0.10, 0.15)  # the ship preset's yaw, roll and pitch frequencies


def windows_by_loop(e: np.ndarray, n: int) -> float:
    """Exposure jitter, plainly: each whole window of n samples, its mean removed."""
    total, count = 0.0, 0
    for start in range(0, len(e) - n + 1, n):
        window = [float(x) for x in e[start:start + n]]
        mean = sum(window) / n
        total += sum((x - mean) ** 2 for x in window)
        count += n
    return math.sqrt(total / count) * 1e6


def split_by_fft(e: np.ndarray, dt: float, corner: float) -> tuple[float, float]:
    """(drift, jitter) in µrad from the periodogram of the plain FFT (one-sided)."""
    spectrum = np.abs(np.fft.rfft(e)) ** 2 / e.size**2
    spectrum[1:(e.size + 1) // 2] *= 2
    f = np.fft.rfftfreq(e.size, dt)
    return (math.sqrt(spectrum[f < corner].sum()) * 1e6,
            math.sqrt(spectrum[f >= corner].sum()) * 1e6)


def test_two_cosines_split_at_the_corner() -> None:
    """30 µrad at 0.2 Hz and 4 µrad at 20 Hz plus a 5 µrad offset, each one of the DCT's
    cosines (cos(π k (n + ½) / N)): drift √(5² + 30²/2), jitter 4/√2 µrad within 1e-9.
    Shifted off the DCT's grid (a phase of 1 rad), the slow one leaks a little across the
    corner through the record's ends: within 1 %. Exposure jitter equals the window loop,
    and the 20 Hz cosine's over 50 ms windows (one period) is its RMS."""
    dt = 1e-3
    t = np.arange(0, 50, dt)
    tc = t + dt / 2
    for phase, tol in ((0.0, 1e-9), (1.0, 0.01)):
        e = 1e-6 * (5 + 30 * np.cos(2 * math.pi * 0.2 * tc + phase)
                    + 4 * np.cos(2 * math.pi * 20 * tc + phase))
        drift, jitter = drift_jitter_urad(t, e)
        assert drift == pytest.approx(math.sqrt(25 + 450), rel=tol)
        assert jitter == pytest.approx(4 / math.sqrt(2), rel=tol)
        for exposure in (0.01, 0.033, 0.05):
            assert exposure_jitter_urad(t, e, exposure) == pytest.approx(
                windows_by_loop(e, round(exposure / dt)), rel=1e-9)
    fast = 4e-6 * np.cos(2 * math.pi * 20 * t + 1)
    assert exposure_jitter_urad(t, fast, 0.05) == pytest.approx(4 / math.sqrt(2), rel=1e-9)


def test_white_noise_psd_is_flat_at_its_level() -> None:
    """White noise of σ at fs: one-sided density 2σ²/fs; the decimated bands lie within
    10 % of it above 30 Hz (at least 60 Welch bins of 13 segments each), and ∫ PSD df is σ²
    within 2 %."""
    rng = np.random.default_rng(5)
    t = np.arange(0, 60, 1e-3)
    e = 10e-6 * rng.standard_normal(t.size)
    f, p = los_psd(t, e)
    assert f[1] == pytest.approx(1000 / 8192)
    assert np.trapezoid(p, f) == pytest.approx(100.0, rel=0.02)
    centres, mean = decimate_psd(f, p)
    assert np.all(np.diff(centres) > 0) and centres[0] >= f[1] / 1.3
    assert mean[centres > 30] == pytest.approx(np.full((centres > 30).sum(), 0.2), rel=0.1)


def test_bad_exposures_name_the_field() -> None:
    with pytest.raises(ValueError, match=r"^exposure = 0.001 s is shorter than two samples"):
        check_exposures((0.001,), 10.0, 1e-3)
    with pytest.raises(ValueError, match=r"^exposure = 11 s is longer than the measured"):
        check_exposures((0.01, 11.0), 10.0, 1e-3)
    with pytest.raises(ValueError, match="at least one"):
        check_exposures((), 10.0, 1e-3)
    assert check_exposures((0.033, 0.01, 0.01), 10.0, 1e-3) == (0.01, 0.033)


def test_a_short_record_keeps_the_default_exposures_that_fit() -> None:
    """A 20 ms record: the 10 ms default is measured, the 33 ms one is named in a note;
    asked for explicitly, 33 ms is an error."""
    t = np.arange(0, 0.02, 1e-3)
    e = 1e-6 * np.sin(2 * math.pi * 50 * t)
    m = jitter_metrics(t, e, e)
    assert list(m["jitter_urad"]["exposure"]) == ["10 ms"]
    assert m["jitter_note"] == ("no exposure jitter at 33 ms: the measured record is 0.02 s "
                                "at 0.001 s samples")
    with pytest.raises(ValueError, match=r"^exposure = 0.033 s is longer"):
        jitter_metrics(t, e, e, exposures=(0.033,))


ISSUE_STEP = "2e-4 s"
"""The plant step of the issue's trace (the preset's until issue 22)."""


@pytest.fixture(scope="module")
def ship():
    """The 60 s stab-ship AIBSM run the issue's numbers were measured on: the tracking
    gains (the preset runs the tuned stabilization gains since) at the 0.2 ms plant step
    (the preset steps at 1 ms since issue 22: docs/numerics.md)."""
    return eots.simulate(eots.load_scenario("stab-ship", "aibsm", gains="tracking",
                                            overrides={"solver": {"step": ISSUE_STEP}}))


@pytest.fixture(scope="module")
def record(ship):
    s = ship.signals
    keep = s["t"] >= TRANSIENT_S
    return {k: s[k][keep] for k in ("t", "los_el", "los_xel", "locked_rate_el", "los_rate_el",
                                    "locked_rate_xel", "los_rate_xel")}


@pytest.fixture(scope="module")
def metrics(ship):
    return gimbal_summary(ship)


def test_drift_and_jitter_of_the_ship_run(record, metrics) -> None:
    """Parseval: drift² + jitter² = total² (the trapezoid RMS) within 1e-3; the plain FFT's
    split agrees within 1 % (its wrap-around leaks a little above 1 Hz); a 4th-order
    Butterworth high-pass run forwards and backwards (−6 dB at 1 Hz: the issue's
    53.6 µrad) within 1.5 %."""
    dt = float(np.median(np.diff(record["t"])))
    for axis in ("el", "xel"):
        e = record[f"los_{axis}"]
        drift, jitter = metrics["drift_urad"][axis], metrics["jitter_urad"][axis]
        total = metrics["los_rms_urad"][axis]
        assert drift**2 + jitter**2 == pytest.approx(total**2, rel=1e-3)
        fft_drift, fft_jitter = split_by_fft(e, dt, 1.0)
        assert jitter == pytest.approx(fft_jitter, rel=0.01)
        assert drift == pytest.approx(fft_drift, rel=0.01)
        sos = signal.butter(4, 1.0, "highpass", fs=1 / dt, output="sos")
        assert jitter == pytest.approx(np.sqrt(np.mean(signal.sosfiltfilt(sos, e) ** 2)) * 1e6,
                                       rel=0.015)
    assert metrics["los_rms_urad"]["el"] == pytest.approx(79.6, abs=0.05)
    assert metrics["jitter_urad"]["total"] == pytest.approx(
        math.hypot(metrics["jitter_urad"]["el"], metrics["jitter_urad"]["xel"]), rel=1e-12)


def test_exposure_jitter_of_the_ship_run(record, metrics) -> None:
    """Each exposure and axis equals the window loop; the issue's numbers (28.9 / 19.6 µrad
    at 10 ms, 50.9 / 30.8 at 33 ms, measured on 3d259e0's trace) within 1 %: the base
    motion's interpolation has rounded as ``waveforms.table_value`` since, which moves the
    quantised rig's trajectory by a few tenths of a percent (docs/numerics.md "One
    engine")."""
    expected = {"10 ms": (28.9, 19.6), "33 ms": (50.9, 30.8)}
    for label, n in (("10 ms", 10), ("33 ms", 33)):
        got = metrics["jitter_urad"]["exposure"][label]
        for axis, issue in zip(("el", "xel"), expected[label], strict=True):
            assert got[axis] == pytest.approx(windows_by_loop(record[f"los_{axis}"], n),
                                              rel=1e-9)
            assert got[axis] == pytest.approx(issue, rel=0.01)


def test_psd_of_the_ship_run(record, metrics) -> None:
    """∫ Welch PSD df above 1 Hz is the jitter² within 5 % (below 1 Hz Welch is no check:
    its 8.2 s segments, each with its mean removed, hold about one period of the 0.15 Hz
    drift and lose part of it); the JSON's decimated PSD are band means of that PSD."""
    psd = metrics["los_psd"]
    for axis in ("el", "xel"):
        f, p = signal.welch(record[f"los_{axis}"] * 1e6, fs=1000.0, nperseg=8192)
        assert np.sum(p[f >= 1]) * f[1] == pytest.approx(metrics["jitter_urad"][axis] ** 2,
                                                         rel=0.05)
        centres, values = np.array(psd["frequency_hz"]), np.array(psd[f"{axis}_urad2_per_hz"])
        assert np.all(np.diff(centres) > 0) and centres[-1] <= 500
        assert values.min() <= p[f > 0].max() and values.max() >= p[f > 0].min()
        band = (f >= 10 ** 1.0) & (f < 10 ** 1.1)  # the band centred on 11.2 Hz
        at = np.argmin(np.abs(centres - 10 ** 1.05))
        assert values[at] == pytest.approx(p[band].mean(), rel=1e-3)


def fitted_amplitudes(t: np.ndarray, y: np.ndarray) -> dict[float, float]:
    """Amplitude of y at each ship frequency: least squares of an offset, a trend and
    sin/cos pairs, written out here apart from eots.analysis.los."""
    columns = [np.ones_like(t), t - t.mean()]
    for f in SHIP_HZ:
        columns += [np.sin(2 * math.pi * f * t), np.cos(2 * math.pi * f * t)]
    coef = np.linalg.lstsq(np.column_stack(columns), y, rcond=None)[0]
    return {f: math.hypot(coef[2 + 2 * i], coef[3 + 2 * i]) for i, f in enumerate(SHIP_HZ)}


def test_isolation_headline_against_a_sine_fit(record, metrics) -> None:
    """Elevation: the base moves that axis at 0.15 Hz (pitch); 0.07 and 0.10 Hz move it by
    under 5 % and are not excited; the headline is within 1 dB of the fitted 0.15 Hz
    isolation (the issue: 57 dB; the worst-frequency value was 17.3 dB). Cross-elevation:
    0.15 Hz is the one not excited, and the headline is the power ratio over 0.07 and 0.10
    Hz of the fit, within 0.1 dB. Both are positive: the LOS moves less than the locked
    gimbal would."""
    for axis, quiet in (("el", (0.07, 0.10)), ("xel", (0.15,))):
        base = fitted_amplitudes(record["t"], record[f"locked_rate_{axis}"])
        los = fitted_amplitudes(record["t"], record[f"los_rate_{axis}"])
        largest = max(base.values())
        excited = [f for f in SHIP_HZ if base[f] >= EXCITED_FRACTION * largest]
        assert tuple(f for f in SHIP_HZ if f not in excited) == quiet
        rows = {r["frequency_hz"]: r for r in metrics["isolation_by_frequency"][axis]}
        assert [f for f, r in rows.items() if not r["excited"]] == list(quiet)
        weighted = 10 * math.log10(sum(base[f] ** 2 for f in excited)
                                   / sum(los[f] ** 2 for f in excited))
        headline = metrics["isolation_db"][axis]
        assert headline == pytest.approx(weighted, abs=0.1) and headline > 0
        for f in excited:
            assert rows[f]["db"] == pytest.approx(20 * math.log10(base[f] / los[f]), abs=0.1)
    base = fitted_amplitudes(record["t"], record["locked_rate_el"])
    los = fitted_amplitudes(record["t"], record["los_rate_el"])
    assert metrics["isolation_db"]["el"] == pytest.approx(20 * math.log10(base[0.15] / los[0.15]),
                                                         abs=1.0)


def test_api_refuses_an_exposure_the_run_cannot_hold(ship) -> None:
    with pytest.raises(ValueError, match=r"^exposure = 0.0015 s is shorter than two samples"):
        gimbal_summary(ship, exposures=(0.0015,))
    with pytest.raises(ValueError, match=r"^exposure = 60 s is longer than the measured record"):
        gimbal_summary(ship, exposures=(0.01, 60.0))


def test_run_json_carries_jitter_and_drift() -> None:
    """``eots run --json --exposure``: the new fields, for exposures given on the line."""
    done = CliRunner().invoke(app, ["run", "stab-ship", "--controller", "aibsm", "--json",
                                    "--gains", "tracking", "--exposure", "5ms, 10 ms"])
    assert done.exit_code == 0, done.output
    out = json.loads(done.stdout[done.stdout.index("{"):])
    assert set(out["jitter_urad"]["exposure"]) == {"5 ms", "10 ms"}
    # the preset at 1 ms: the issue's 28.9 µrad (0.2 ms) within the seed spread (0.1 µrad
    # sd of the total, docs/numerics.md "Step convergence")
    assert out["jitter_urad"]["exposure"]["10 ms"]["el"] == pytest.approx(28.9, abs=0.5)
    assert set(out["drift_urad"]) == {"el", "xel", "total"} and out["jitter_corner_hz"] == 1.0
    assert len(out["los_psd"]["frequency_hz"]) == len(out["los_psd"]["el_urad2_per_hz"])


@pytest.mark.parametrize(("args", "message"), [
    (["stab-ship", "--exposure", "1ms"], "--exposure = 0.001 s is shorter than two samples"),
    (["stab-ship", "--exposure", "10ms,2min"], "--exposure = 120 s is longer than the measured"),
    (["stab-ship", "--exposure", "10"], "--exposure: needs a unit"),
    (["sine", "--exposure", "10ms"], "--exposure: the exposure jitter is a metric of two-axis"),
])
def test_run_refuses_bad_exposures_in_one_line(args, message) -> None:
    done = CliRunner().invoke(app, ["run", *args], catch_exceptions=False)
    assert done.exit_code == 2
    errors = [ln for ln in done.stderr.splitlines() if ln.startswith("error:")]
    assert len(errors) == 1 and message in errors[0], done.stderr
