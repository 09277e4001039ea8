"""Property-based tests (hypothesis) of the pure helpers: units, metrics, waveforms,
friction curve, finite-time bounds. Each property is a fact the helper must satisfy for
every input drawn, not a golden value."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import assume, given, settings
from hypothesis import strategies as st

from eots.analysis import bounds, metrics
from eots.model import friction
from eots.sim import waveforms
from eots.units import UnitError, from_si, to_si, unit_scale

settings.register_profile("eots", max_examples=60, deadline=None)
settings.load_profile("eots")

finite = st.floats(min_value=-1e6, max_value=1e6, allow_nan=False, allow_infinity=False)
positive = st.floats(min_value=1e-6, max_value=1e6)

ANGLE_UNITS = ["rad", "deg", "mrad", "arcmin", "arcsec", "turn", "urad"]
TORQUE_PER_ANGLE = ["N*m/deg", "N*m/rad", "kN*m/deg", "mN*m/arcmin"]
DIMENSIONAL_SI = ["rad", "rad/s", "N*m", "N*m/rad", "s", "V", "Hz", "kg*m**2"]


# --- units -----------------------------------------------------------------------------

@given(finite, st.sampled_from(ANGLE_UNITS))
def test_angle_text_converts_by_the_unit_scale(x: float, unit: str) -> None:
    assert to_si(f"{x!r} {unit}", "rad") == pytest.approx(x * unit_scale(unit, "rad"),
                                                          rel=1e-12, abs=1e-300)


@given(finite)
def test_degrees_round_trip(x: float) -> None:
    rad = to_si(f"{x!r} deg", "rad")
    assert rad == pytest.approx(math.radians(x), rel=1e-12, abs=1e-300)
    assert from_si(rad, "rad", "deg") == pytest.approx(x, rel=1e-12, abs=1e-300)


@given(finite, st.sampled_from(TORQUE_PER_ANGLE))
def test_angle_is_a_dimension_torque_per_angle_is_not_a_torque(x: float, unit: str) -> None:
    with pytest.raises(UnitError, match=r"^coulomb: .* does not convert to N\*m") as e:
        to_si(f"{x!r} {unit}", "N*m", what="coulomb")
    assert "\n" not in str(e.value)
    # and a stiffness needs its angle
    assert to_si(f"{x!r} {unit}", "N*m/rad") == pytest.approx(
        x * unit_scale(unit, "N*m/rad"), rel=1e-12, abs=1e-300)


@given(finite, st.sampled_from(DIMENSIONAL_SI))
def test_text_without_a_unit_is_refused_for_a_dimensional_field(x: float, si: str) -> None:
    with pytest.raises(UnitError, match=r"^f: needs a unit"):
        to_si(repr(x), si, what="f")


@given(st.text(max_size=40), st.sampled_from(DIMENSIONAL_SI))
def test_any_text_gives_a_float_or_a_one_line_unit_error(text: str, si: str) -> None:
    try:
        value = to_si(text, si, what="f")
    except UnitError as exc:
        assert str(exc).startswith("f: ") and "\n" not in str(exc)
    else:
        assert math.isfinite(value)


# --- metrics ---------------------------------------------------------------------------

times = st.lists(st.floats(min_value=1e-3, max_value=10.0), min_size=2, max_size=40).map(
    lambda steps: np.cumsum(steps))
samples = st.lists(finite, min_size=2, max_size=40)


# |a| ≥ 1e-6: rms squares its samples, so scaling by 1e-246 underflows (found by hypothesis;
# errors in rad and voltages never come near that)
scales = st.one_of(st.just(0.0), st.floats(min_value=1e-6, max_value=100),
                   st.floats(min_value=-100, max_value=-1e-6))


@given(times, samples, scales)
def test_rms_is_homogeneous_and_bounded_by_the_peak(t, x, a: float) -> None:
    n = min(len(t), len(x))
    t, x = np.asarray(t[:n]), np.asarray(x[:n])
    r = metrics.rms(t, x)
    assert 0.0 <= r <= np.max(np.abs(x)) * (1 + 1e-12) + 1e-300
    assert metrics.rms(t, a * x) == pytest.approx(abs(a) * r, rel=1e-9, abs=1e-300)


@given(times, finite)
def test_rms_of_a_constant_is_its_magnitude(t, c: float) -> None:
    assert metrics.rms(t, np.full(len(t), c)) == pytest.approx(abs(c), rel=1e-12)


@given(samples, finite)
def test_peak_to_peak_and_total_variation_ignore_an_offset(x, c: float) -> None:
    x = np.asarray(x)
    assert metrics.peak_to_peak(x + c) == pytest.approx(metrics.peak_to_peak(x), abs=1e-6)
    tv = metrics.total_variation(x)
    assert tv >= metrics.peak_to_peak(x) * (1 - 1e-12) >= 0.0
    assert tv >= abs(x[-1] - x[0]) * (1 - 1e-12)


@given(times, samples, st.floats(min_value=1e-3, max_value=1e5))
def test_after_the_stay_time_the_signal_stays_in_the_band(t, x, band: float) -> None:
    n = min(len(t), len(x))
    t, x = np.asarray(t[:n]), np.asarray(x[:n])
    stay = metrics.time_to_stay_within(t, x, band)
    if stay is None:
        assert abs(x[-1]) > band  # min_stay = 0: None only when the run ends outside
    else:
        assert np.all(np.abs(x[t >= stay]) <= band)  # start = 0
        if stay > 0:  # the sample just before entry was outside
            assert np.abs(x[t < stay]).max() > band


@given(st.lists(st.floats(min_value=0, max_value=1), min_size=2, max_size=30),
       st.floats(min_value=-10, max_value=10), st.floats(min_value=0.1, max_value=10))
def test_a_monotone_approach_has_no_overshoot(fractions, initial: float, travel: float) -> None:
    y = initial + travel * np.sort(np.asarray(fractions))
    t = np.arange(y.size, dtype=float)
    assert metrics.overshoot_pct(t, y, initial, initial + travel) == 0.0
    assert metrics.overshoot_pct(t, -y, -initial, -initial - travel) == 0.0


# --- waveforms -------------------------------------------------------------------------

@given(st.floats(min_value=-2, max_value=2), st.floats(min_value=0.01, max_value=5),
       st.floats(min_value=-3, max_value=3), st.floats(min_value=0, max_value=20))
def test_sine_reference_derivatives_are_consistent(a, f, phase, t) -> None:
    rp = np.array([0.1, a, 2 * math.pi * f, phase])
    table = np.zeros((0, 4))
    y, y1, y2 = waveforms.reference_at(waveforms.REF_SINE, rp, table, t)
    h = 1e-5 / f
    yp, y1p, _ = waveforms.reference_at(waveforms.REF_SINE, rp, table, t + h)
    ym, y1m, _ = waveforms.reference_at(waveforms.REF_SINE, rp, table, t - h)
    scale = abs(a) * (2 * math.pi * f) ** 2 + 1e-12
    rounding = 1e-15 / h  # of the difference quotient of values near the 0.1 offset
    assert (yp - ym) / (2 * h) == pytest.approx(y1, abs=1e-6 * scale + rounding)
    assert (y1p - y1m) / (2 * h) == pytest.approx(y2, abs=1e-5 * scale * 2 * math.pi * f)
    assert abs(y - 0.1) <= abs(a) + 1e-15


@given(st.floats(min_value=-1, max_value=1).filter(lambda a: abs(a) > 1e-6),
       st.floats(min_value=0.01, max_value=5), st.floats(min_value=0, max_value=1))
def test_minimum_jerk_step_is_monotone_with_the_stated_peak_rate(amp, rise, t0) -> None:
    rp = np.array([t0, amp, 0.2, rise])
    t = np.linspace(t0 - 0.1, t0 + rise + 0.1, 401)
    out = np.array([waveforms.reference_at(waveforms.REF_STEP, rp, np.zeros((0, 4)), x)
                    for x in t])
    y, y1 = out[:, 0], out[:, 1]
    assert np.all(np.diff(y) * math.copysign(1, amp) >= -1e-15)
    assert y[0] == 0.2 and y[-1] == pytest.approx(0.2 + amp, rel=1e-12)
    assert np.max(np.abs(y1)) <= 1.875 * abs(amp) / rise * (1 + 1e-12)
    assert np.max(np.abs(y1)) >= 1.875 * abs(amp) / rise * (1 - 1e-4)


@given(st.lists(st.floats(min_value=1e-3, max_value=1), min_size=2, max_size=20),
       st.lists(finite, min_size=2, max_size=20), st.floats(min_value=-5, max_value=30))
def test_table_value_is_np_interp(steps, values, t) -> None:
    n = min(len(steps), len(values))
    grid = np.cumsum(steps[:n])
    table = np.column_stack([grid, np.asarray(values[:n])])
    assert waveforms.table_value(table, 1, t) == pytest.approx(
        float(np.interp(t, table[:, 0], table[:, 1])), rel=1e-12, abs=1e-9)


@given(finite, st.lists(st.tuples(st.floats(-5, 5), st.floats(0.1, 50), st.floats(-3, 3)),
                        max_size=3), st.floats(min_value=0, max_value=100))
def test_disturbance_is_the_sum_of_its_parts(constant, sines, t) -> None:
    dp = np.array([constant] + [v for s in sines for v in s])
    expected = constant + sum(a * math.sin(w * t + ph) for a, w, ph in sines)
    assert waveforms.disturbance_at(dp, np.zeros((0, 2)), t) == pytest.approx(
        expected, rel=1e-12, abs=1e-9)


# --- friction curve --------------------------------------------------------------------

friction_params = st.tuples(
    st.floats(min_value=1e2, max_value=1e6),   # σ0
    st.floats(min_value=0.01, max_value=20),   # Fc
    st.floats(min_value=0.01, max_value=20),   # Fs
    st.floats(min_value=1e-5, max_value=1.0),  # ωs
    st.floats(min_value=0.0, max_value=5.0),   # σ2
)


@given(friction_params, st.floats(min_value=-100, max_value=100))
def test_steady_state_friction_is_odd_and_between_coulomb_and_stiction(params, w) -> None:
    sigma0, fc, fs, ws, s2 = params
    f = friction.steady_state_friction(w, fc, fs, ws, s2)
    assert f == pytest.approx(-friction.steady_state_friction(-w, fc, fs, ws, s2), rel=1e-12)
    if w != 0:
        level = abs(f - s2 * w)
        assert min(fc, fs) * (1 - 1e-12) <= level <= max(fc, fs) * (1 + 1e-12)
    g = friction.stribeck_g(w, sigma0, fc, fs, ws)
    assert min(fc, fs) / sigma0 * (1 - 1e-12) <= g <= max(fc, fs) / sigma0 * (1 + 1e-12)


@given(friction_params, st.floats(min_value=-100, max_value=100).filter(lambda w: w != 0),
       st.floats(min_value=0.1, max_value=3), st.floats(min_value=0.1, max_value=3))
def test_lugre_at_its_steady_deflection_gives_the_stribeck_curve(params, w, mu, nu) -> None:
    sigma0, fc, fs, ws, s2 = params
    g = friction.stribeck_g(w, sigma0, fc, fs, ws)
    z = math.copysign(g, w)
    assert abs(friction.bristle_rate(z, w, sigma0, fc, fs, ws)) <= 1e-12 * abs(w) + 1e-300
    torque = friction.friction_torque(z, w, sigma0, 1.0, s2, fc, fs, ws, mu, nu)
    expected = mu * (friction.steady_state_friction(w, fc, fs, ws, 0.0)) + nu * s2 * w
    assert torque == pytest.approx(expected, rel=1e-9, abs=1e-9)


# --- finite-time bounds ----------------------------------------------------------------

surface = st.tuples(st.floats(0.01, 50), st.floats(0.001, 5), st.floats(1.05, 1.95),
                    st.floats(0.05, 3)).map(lambda p: (p[0], p[1], p[2] + p[3], p[2]))


@pytest.mark.filterwarnings("ignore::scipy.integrate.IntegrationWarning")
@given(surface, st.floats(min_value=1e-6, max_value=10), st.floats(0, 1))
def test_sliding_time_is_positive_monotone_additive_and_matches_quadrature(p, e, frac):
    k1, k2, phi1, phi2 = p
    total = bounds.sliding_time(k1, k2, phi1, phi2, e)
    part = bounds.sliding_time(k1, k2, phi1, phi2, e, frac * e)
    rest = bounds.sliding_time(k1, k2, phi1, phi2, frac * e)
    # part is a difference of two primitives: at frac → 1 it is exact only to a few ulps
    # of them (a run gave -4.4e-16 s), hence the absolute slack of 1e-12 of the total
    assert total > 0 and -1e-12 * total <= part <= total * (1 + 1e-9)
    assert part + rest == pytest.approx(total, rel=1e-9)
    assert bounds.sliding_time(k1, k2, phi1, phi2, -e) == total
    assert bounds.sliding_time_quadrature(k1, k2, phi1, phi2, e) == pytest.approx(total, rel=1e-6)


@given(st.floats(1e-3, 1e3), st.floats(1e-3, 1e3), st.floats(1e-6, 10), st.floats(1e-3, 10),
       st.floats(1.01, 10))
def test_reaching_bound_grows_with_s0_and_falls_with_the_gains(k3, k4, s0, rho, factor):
    b = bounds.reaching_time_bound(k3, k4, s0, rho)
    assert b > 0
    assert bounds.reaching_time_bound(k3, k4, factor * s0, rho) > b
    assert bounds.reaching_time_bound(factor * k3, k4, s0, rho) < b
    assert bounds.reaching_time_bound(k3, factor * k4, s0, rho) < b
    # never beyond the k4 → 0 limit, the sgn term alone: √2 |s0| / (√2 k3 ρ)
    assert b <= abs(s0) / (k3 * rho) * (1 + 1e-12)


extreme = st.floats(min_value=1e-320, max_value=1e308, allow_nan=False, allow_infinity=False)


@given(extreme, extreme, extreme, extreme)
def test_reaching_bound_is_finite_or_a_one_line_error(k3, k4, s0, rho) -> None:
    try:
        b = bounds.reaching_time_bound(k3, k4, s0, rho)
    except ValueError as exc:
        assert "\n" not in str(exc)
    else:
        assert math.isfinite(b) and b >= 0


@given(surface, extreme)
def test_sliding_time_is_finite_or_a_one_line_error(p, e) -> None:
    assume(e > 0)
    try:
        t = bounds.sliding_time(*p, e)
    except ValueError as exc:
        assert "\n" not in str(exc)
    else:
        assert math.isfinite(t) and t >= 0
