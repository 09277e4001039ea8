"""LOS metrics (issue 8 item 5, issue 21 item 1; docs/gimbal.md §7): RMS, peak, isolation."""

from __future__ import annotations

import math

import numpy as np
import pytest

from eots.analysis.los import EXCITED_FRACTION, isolation_db, los_peak_urad, los_rms_urad
from eots.config.gimbal import base_motion_table, load_base_motion
from eots.model.gimbal import los_rates


def test_rms_and_peak_in_microradians() -> None:
    t = np.linspace(0, 10, 100_001)
    el = 3e-6 * np.sin(2 * math.pi * t)
    xel = 4e-6 * np.cos(2 * math.pi * t)
    r = los_rms_urad(t, el, xel)
    assert r["el"] == pytest.approx(3 / math.sqrt(2), rel=1e-8)
    assert r["xel"] == pytest.approx(4 / math.sqrt(2), rel=1e-8)
    assert r["total"] == pytest.approx(5 / math.sqrt(2), rel=1e-8)
    p = los_peak_urad(el, xel)
    assert p["el"] == pytest.approx(3.0) and p["xel"] == pytest.approx(4.0)
    assert p["total"] == pytest.approx(4.0, rel=1e-6)  # √(9 sin² + 16 cos²) peaks at 4
    with pytest.raises(ValueError, match="1-D arrays of one length"):
        los_peak_urad(el, xel[:-1])


def sines(t, parts):
    return sum(a * np.sin(2 * math.pi * f * t + ph) for a, f, ph in parts)


def test_isolation_at_the_base_frequencies_by_least_squares() -> None:
    """LOS rate = base components attenuated 60 dB at 0.1 Hz and 40 dB at 0.15 Hz, phase
    shifted, plus an offset, a drift and 1 kHz noise: the fit recovers both within 0.05 dB;
    the headline is the power ratio over both, 10 log10((a1² + a2²) / (a1² 1e-6 + a2² 1e-4))
    = 44.02 dB for base amplitudes a1 = 0.05, a2 = 0.04."""
    rng = np.random.default_rng(1)
    t = np.arange(0, 60, 1e-3)
    base = sines(t, [(0.05, 0.10, 0.0), (0.04, 0.15, 1.0)])
    los = (sines(t, [(0.05e-3, 0.10, 0.7), (0.04e-2, 0.15, 2.0)]) + 1e-5 + 1e-7 * t
           + 1e-5 * rng.standard_normal(t.size))
    iso = isolation_db(t, base, los, frequencies=(0.10, 0.15))
    assert iso.by_frequency[0.10] == pytest.approx(60.0, abs=0.05)
    assert iso.by_frequency[0.15] == pytest.approx(40.0, abs=0.05)
    weighted = 10 * math.log10((0.05**2 + 0.04**2) / (0.05**2 * 1e-6 + 0.04**2 * 1e-4))
    assert iso.db == pytest.approx(weighted, abs=0.05) and iso.reason is None
    assert iso.share == pytest.approx({0.10: 1.0, 0.15: 0.8}, rel=1e-4)
    assert iso.not_excited == () and not iso.amplifies


def test_a_frequency_the_base_hardly_moves_is_not_excited() -> None:
    """The second sine moves the axis by 4 % of the first (below the 5 % threshold) and the
    LOS keeps all of it (0 dB there): it is reported not excited and the headline is the
    first frequency's 50 dB. At 6 % it counts, and the headline falls to
    10 log10((1 + 0.06²) / (1e-5 + 0.06²)) = 24.4 dB."""
    t = np.arange(0, 60, 1e-3)
    for share, headline in ((0.04, 50.0), (0.06, 10 * math.log10(1.0036 / (1e-5 + 0.0036)))):
        base = sines(t, [(0.05, 0.15, 0.0), (0.05 * share, 0.07, 0.5)])
        los = sines(t, [(0.05 * 10**-2.5, 0.15, 1.0), (0.05 * share, 0.07, 0.5)])
        iso = isolation_db(t, base, los, frequencies=(0.07, 0.15))
        assert iso.db == pytest.approx(headline, abs=0.01)
        assert iso.by_frequency[0.15] == pytest.approx(50.0, abs=0.01)
        assert iso.share[0.07] == pytest.approx(share, rel=1e-6)
        if share < EXCITED_FRACTION:
            assert iso.not_excited == (0.07,) and iso.by_frequency[0.07] is None
        else:
            assert iso.not_excited == () and iso.by_frequency[0.07] == pytest.approx(0, abs=1e-6)
    iso = isolation_db(t, base, los, frequencies=(0.07, 0.15), excited_fraction=0.1)
    assert iso.db == pytest.approx(50.0, abs=0.01) and iso.not_excited == (0.07,)
    with pytest.raises(ValueError, match="excited_fraction"):
        isolation_db(t, base, los, frequencies=(0.15,), excited_fraction=1.0)


def test_a_los_that_moves_more_than_the_locked_gimbal_is_negative() -> None:
    """LOS rate twice the base rate at the one excited frequency: −6.02 dB, amplifies."""
    t = np.arange(0, 60, 1e-3)
    base = sines(t, [(0.05, 0.15, 0.0)])
    iso = isolation_db(t, base, 2 * base, frequencies=(0.15,))
    assert iso.db == pytest.approx(-20 * math.log10(2), abs=1e-9) and iso.amplifies


def test_locked_gimbal_isolates_nothing() -> None:
    """θ' = 0: the LOS rate is the base rate about the axis, 0 dB at every frequency."""
    table = base_motion_table(load_base_motion("ship"), 60.0)
    t, w = table[:, 0], table[:, 1:4]
    rates = np.array([los_rates(0.5, 0.3, 0.0, 0.0, *row) for row in w])
    for axis in (0, 1):
        iso = isolation_db(t, rates[:, axis], rates[:, axis], frequencies=(0.07, 0.10, 0.15))
        assert iso.db == pytest.approx(0.0, abs=1e-9)


def test_isolation_edge_cases_are_none_with_a_reason() -> None:
    t = np.arange(0, 20, 1e-2)
    base = sines(t, [(0.05, 0.2, 0.0)])
    iso = isolation_db(t, base, 0 * t, frequencies=())
    assert iso.db is None and "no base-motion frequencies" in iso.reason
    iso = isolation_db(t, 0 * t, 0 * t, frequencies=(0.2,))
    assert iso.db is None and iso.reason == "no base motion at the base frequencies"
    iso = isolation_db(t, base, 0 * t, frequencies=(0.2,))
    assert iso.db is None and "numerical floor" in iso.reason
    iso = isolation_db(t[:200], base[:200], base[:200], frequencies=(0.2,))
    assert iso.db is None and "shorter than one period" in iso.reason
    iso = isolation_db(t, base, base, frequencies=(0.2, 0.21))
    assert iso.db is None and "cannot be separated" in iso.reason
    iso = isolation_db(t, base, base, frequencies=(60.0,))
    assert iso.db is None and "Nyquist" in iso.reason
    with pytest.raises(ValueError, match="exactly one of"):
        isolation_db(t, base, base)
    with pytest.raises(ValueError, match="exactly one of"):
        isolation_db(t, base, base, frequencies=(0.2,), band=(0.1, 1.0))


def test_one_absent_frequency_is_skipped() -> None:
    t = np.arange(0, 60, 1e-2)
    base = sines(t, [(0.05, 0.1, 0.0)])
    iso = isolation_db(t, base, 0.1 * base, frequencies=(0.1, 0.3))
    assert iso.by_frequency[0.3] is None and iso.db == pytest.approx(20.0, abs=1e-9)


def test_isolation_over_a_band_by_welch() -> None:
    """Random base motion (vehicle preset), LOS rate = base × 0.01 delayed 2 ms plus
    uncorrelated noise of the same size: the coherent isolation is 40 dB within 0.3 dB."""
    table = base_motion_table(load_base_motion("vehicle"), 30.0)
    t, base = table[:, 0], table[:, 1]
    rng = np.random.default_rng(2)
    los = 0.01 * np.roll(base, 8) + 0.01 * base.std() * rng.standard_normal(t.size)
    iso = isolation_db(t, base, los, band=(0.5, 20.0))
    assert iso.db == pytest.approx(40.0, abs=0.3)
    quiet = isolation_db(t, 0 * base, los, band=(0.5, 20.0))
    assert quiet.db is None and "no base motion in the band" in quiet.reason
