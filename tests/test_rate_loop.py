"""The rate-loop stabilizer (docs/rate_loop.md): its law against a plain-Python
transcription of eqs. R1–R6, its gains validation, its linear closed loop against the
closed forms of docs/rate_loop.md §4 on the frictionless axis, and a two-axis rig run."""

from __future__ import annotations

import math
import re
import warnings

import numpy as np
import pytest
from scipy import signal

from eots import load_scenario, simulate
from eots.analysis.freqresp import frequency_response
from eots.analysis.gimbal_metrics import gimbal_summary
from eots.config.controllers import RateLoopGains
from eots.config.plant import StribeckWarning
from eots.config.presets import ConfigError, load_axis
from eots.control.registry import controller_kind
from eots.control.stepper import DigitalController, Reference
from eots.sim import engine

KIND = controller_kind("rate-loop")
BASE = {"kind": "rate-loop", "kp_rate": 160.0, "ki_rate": 5120.0, "k_theta": 19.2,
        "ki_theta": 18.432}
FILTERS = {"lead": {"zero": "20 Hz", "pole": "60 Hz"},
           "notch": {"frequency": "70 Hz", "damping": 0.7, "depth": 0.1}}


def gains(**changes) -> RateLoopGains:
    return RateLoopGains.model_validate(BASE | changes)


def transcription(g: RateLoopGains, axis, umax, x, theta, omega, yd, yd1, yd2):
    """(U, e_ω, F̂, d/dt of the five states) written from docs/rate_loop.md §1; the notch
    output as its numerator (s² + 2ζz ωn s + ωn²) applied to q1 = w/(s² + 2ζp ωn s + ωn²)."""
    m, f = axis.motor, axis.friction
    chi_t, chi_w, xl, q1, q2 = x
    e_t = theta - yd
    w_cmd = yd1 - g.k_theta * e_t - g.ki_theta * chi_t
    e_w = omega - w_cmd
    v = -g.kp_rate * e_w - g.ki_rate * chi_w
    rates = [0.0] * 5
    if g.lead is not None:
        wz, wp = 2 * math.pi * g.lead.zero, 2 * math.pi * g.lead.pole
        rates[2] = wp * (v - xl)
        v = xl + rates[2] / wz  # Y = (s/ωz + 1) X_L with X_L = V/(s/ωp + 1)
    if g.notch is not None:
        wn, zp = 2 * math.pi * g.notch.frequency, g.notch.damping
        zz = g.notch.depth * zp
        rates[3] = q2
        rates[4] = v - wn**2 * q1 - 2 * zp * wn * q2
        v = rates[4] + 2 * zz * wn * q2 + wn**2 * q1
    ff = (f.coulomb * math.tanh(omega / g.ff_width) + f.sigma2 * omega) if g.friction_ff else 0.0
    tau = m.inertia * (yd2 + v) + m.torque_constant * m.back_emf_constant / m.resistance * omega
    u = (tau + ff) * m.resistance / m.torque_constant

    def frozen(e):  # anti-windup: no integration that deepens the saturation
        return 0.0 if (u > umax and e < 0) or (u < -umax and e > 0) else e

    rates[0] = frozen(e_t) if g.ki_theta else 0.0
    rates[1] = frozen(e_w) if g.ki_rate else 0.0
    return u, e_w, ff, rates


@pytest.mark.parametrize("changes", [{}, {"lead": FILTERS["lead"]},
                                     {"notch": FILTERS["notch"]},
                                     FILTERS | {"friction_ff": True, "ff_width": 1e-3}],
                         ids=["plain", "lead", "notch", "all"])
def test_law_matches_the_transcription(changes, paper_axis) -> None:
    """Random states and inputs (half of them with |U| beyond a 24 V limit): U, e_ω, F̂
    and every state rate within 1e-12 relative to the largest term."""
    g = gains(**changes)
    nominal = paper_axis.with_friction(mu=1.0, nu=1.0)
    rng = np.random.default_rng(21)
    for _ in range(200):
        x = rng.normal(size=5) * np.array([1e-4, 1e-3, 10.0, 1e-3, 0.1])
        theta, omega, yd, yd1, yd2 = rng.normal(size=5) * [1e-3, 0.05, 1e-3, 0.05, 0.5]
        umax = 24.0 if rng.random() < 0.5 else math.inf
        dx, relax = np.zeros(5), np.zeros(5)
        u, u_raw, s, f_hat = engine.evaluate(KIND.inputs(g, nominal, umax), x, theta, omega,
                                             yd, yd1, yd2, dx, relax)
        want_u, want_s, want_f, want_dx = transcription(g, nominal, umax, x, theta, omega,
                                                        yd, yd1, yd2)
        assert u_raw == pytest.approx(want_u, rel=1e-12, abs=1e-12)
        assert u == pytest.approx(max(-umax, min(umax, want_u)), rel=1e-12, abs=1e-12)
        assert s == pytest.approx(want_s, rel=1e-12, abs=1e-15)
        assert f_hat == pytest.approx(want_f, rel=1e-12, abs=1e-15)
        np.testing.assert_allclose(dx, want_dx, rtol=1e-12, atol=1e-12 * np.abs(want_dx).max())


@pytest.mark.parametrize(("changes", "message"), [
    ({"notch": {"frequency": "0 Hz", "damping": 0.5}}, r"^notch\.frequency: .*greater than 0"),
    ({"notch": {"frequency": "50 Hz", "damping": 0.0}}, r"^notch\.damping: .*greater than 0"),
    ({"notch": {"frequency": "50 Hz", "damping": 1.5}}, r"^notch\.damping: .*less than or eq"),
    ({"notch": {"frequency": "50 Hz", "damping": 0.5, "depth": 1.0}}, r"^notch\.depth: "),
    ({"lead": {"zero": "-5 Hz", "pole": "50 Hz"}}, r"^lead\.zero: .*greater than 0"),
    ({"lead": {"zero": "20 Hz", "pole": "0 Hz"}}, r"^lead\.pole: .*greater than 0"),
    ({"lead": {"zero": "20 Hz", "pole": "20 Hz"}}, r"^lead: lead\.pole must differ from"),
    ({"kp_rate": 0.0}, r"^kp_rate: .*greater than 0"),
    ({"k_theta": -1.0}, r"^k_theta: .*greater than 0"),
    ({"ki_rate": -1.0}, r"^ki_rate: .*greater than or equal to 0"),
    ({"kp_rate": 10.0, "ki_rate": 500.0, "k_theta": 100.0},
     r"^k_theta: the nominal loop s⁴ .* is not Hurwitz"),
])
def test_bad_gains_are_one_line_errors_naming_the_field(changes, message) -> None:
    from pydantic import ValidationError

    from eots.config._base import first_error_line

    with pytest.raises(ValidationError) as info:
        gains(**changes)
    line = first_error_line(info.value)
    assert "\n" not in line
    assert re.search(message, line), line


@pytest.mark.parametrize(("notch", "message"), [
    ({"frequency": "600 Hz", "damping": 1.0},
     r"controller\.notch\.frequency: 600 Hz is at or above the Nyquist rate 500 Hz"),
    ({"frequency": "100 Hz", "damping": 0.5},
     r"controller\.notch\.frequency: 100 Hz is above 79\.6 Hz, the most a notch of damping "
     r"0\.5 runs at on a 1 ms sample"),
])
def test_the_rig_refuses_a_notch_its_sample_period_cannot_run(notch, message) -> None:
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", StribeckWarning)
        with pytest.raises(ConfigError, match=message):
            load_scenario("sine", "rate-loop", overrides={"controller": {"notch": notch}})
        ideal = load_scenario("sine-ideal", "rate-loop", overrides={"controller": {"notch": notch}})
    assert ideal.controller.notch.frequency == pytest.approx(float(notch["frequency"][:3]))


def test_rig_notch_bound_keeps_the_per_sample_update_stable() -> None:
    """At the bound ωn·Ts = ζp the notch pair's per-sample map (q1 forward Euler, q2
    exponential Euler) has spectral radius < 1 for ζp in (0, 1]; just beyond 2 ζp (the
    plain forward-Euler limit, which the exponential update of q2 does not move) it is > 1."""
    ts = 1e-3

    def radius(wn: float, zeta: float) -> float:
        lam = 2 * zeta * wn
        decay = math.exp(-lam * ts)
        phi = (1 - decay) / lam
        m = np.array([[1.0, ts], [-wn * wn * phi, decay]])
        return float(np.abs(np.linalg.eigvals(m)).max())

    for zeta in (0.05, 0.2, 0.5, 1.0):
        assert radius(zeta / ts, zeta) < 0.999
        assert radius(2.05 * zeta / ts, zeta) > 1.0


@pytest.fixture(scope="module")
def frictionless_ideal():
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", StribeckWarning)
        base = load_scenario("sine", "rate-loop")
    return base.with_(axis=load_axis("frictionless"), nominal=None, rig={"mode": "ideal"},
                      controller=gains(**FILTERS).model_dump(), disturbance={})


def loop_terms(g: RateLoopGains, s):
    """N(s) L(s) C(s) O(s) of docs/rate_loop.md §4."""
    wz, wp = 2 * np.pi * g.lead.zero, 2 * np.pi * g.lead.pole
    wn, zp = 2 * np.pi * g.notch.frequency, g.notch.damping
    zz = g.notch.depth * zp
    lead = (s / wz + 1) / (s / wp + 1)
    notch = (s**2 + 2 * zz * wn * s + wn**2) / (s**2 + 2 * zp * wn * s + wn**2)
    return notch * lead * (g.kp_rate + g.ki_rate / s) * (s + g.k_theta + g.ki_theta / s)


def test_disturbance_response_matches_the_closed_form(frictionless_ideal) -> None:
    """Frictionless axis, ideal loop, lead and notch on: E/Δ = −1/(J (s² + N L C O))
    within 0.05 dB and 0.5° from 0.2 to 100 Hz (the sweep tolerances of test_freqresp)."""
    sc = frictionless_ideal
    f = np.array([0.2, 1.0, 5.0, 20.0, 70.0, 100.0])
    fr, = frequency_response(sc, input="disturbance", output="error", frequencies=f,
                             amplitudes=[0.1])
    assert fr.settled.all()
    s = 2j * np.pi * f
    exact = -1.0 / (sc.axis.motor.inertia * (s**2 + loop_terms(sc.controller, s)))
    db = np.abs(20 * np.log10(np.abs(fr.response) / np.abs(exact)))
    deg = np.abs(np.degrees(np.angle(fr.response / exact)))
    print(f"max gaps {db.max():.2g} dB, {deg.max():.2g}°")
    assert db.max() < 0.05 and deg.max() < 0.5
    assert fr.harmonic_distortion.max() < 1e-6


def test_rate_step_matches_the_designed_response(frictionless_ideal) -> None:
    """A 0.01 rad/s ramp (a rate step, no filters): ω − yd' = L⁻¹{−r s³/(s⁴ + (Kp s + Ki)
    (s² + Kθ s + Kiθ))}, the rate loop s² + Kp s + Ki inside the outer loop, within 1e-4 r
    over 0.5 s (ETDRK4 at 0.1 ms)."""
    g = gains()
    sc = frictionless_ideal.with_(controller=g.model_dump(), duration=0.5,
                                  reference={"kind": "ramp", "rate": 0.01})
    r = simulate(sc)
    den = np.polyadd([1, 0, 0, 0, 0], np.polymul([g.kp_rate, g.ki_rate],
                                                 [1, g.k_theta, g.ki_theta]))
    _, y = signal.impulse(([-0.01, 0, 0, 0], den), T=r.t)
    gap = np.abs((r.rate - r.yd_rate) - y)
    print(f"max |Δω| = {gap.max():.3g} rad/s, peak rate error {np.abs(y).max():.3g} rad/s")
    assert np.abs(y).max() > 0.5 * 0.01  # the transient is there to compare
    assert gap.max() < 1e-6


def test_digital_controller_holds_its_own_states(paper_axis) -> None:
    """One update at rest with a rate error: U = (R/Kt)(J(−Kp e_ω) + Kt Ke/R ω), χ_ω
    advanced by Ts e_ω, the lead by exponential Euler towards v."""
    g = gains(lead=FILTERS["lead"])
    nominal = paper_axis.with_friction(mu=1.0, nu=1.0)
    ctl = DigitalController(g, nominal, sample_period=1e-3, drive_limit=24.0)
    m = nominal.motor
    omega = 0.01
    u = ctl.update(0.0, 0.0, omega, Reference(0.0))
    v = -g.kp_rate * omega
    wz, wp = 2 * math.pi * 20, 2 * math.pi * 60
    want = (m.inertia * (wp / wz) * v + m.torque_constant * m.back_emf_constant
            / m.resistance * omega) * m.resistance / m.torque_constant
    assert u == pytest.approx(want, rel=1e-12)
    assert ctl.state["rate_integral"] == pytest.approx(1e-3 * omega, rel=1e-12)
    assert ctl.state["lead"] == pytest.approx(v * (1 - math.exp(-wp * 1e-3)), rel=1e-12)


def test_two_axis_rig_run_reports_its_jitter() -> None:
    """stab-ship on the rig for 10 s: the 10 ms exposure jitter per axis, finite and below
    10 µrad (the 60 s run measures 2.9 µrad el, 2.3 µrad xel; AIBSM 28.9 / 19.6)."""
    r = simulate(load_scenario("stab-ship", "rate-loop", overrides={"duration": "10 s"}))
    m = gimbal_summary(r)
    jitter = m["jitter_urad"]["exposure"]["10 ms"]
    print(f"rate-loop stab-ship 10 s: 10 ms jitter el {jitter['el']:.3g}, xel "
          f"{jitter['xel']:.3g} µrad; drift el {m['drift_urad']['el']:.3g} µrad")
    assert 0 < jitter["el"] < 10 and 0 < jitter["xel"] < 10


def test_two_axis_ideal_run_completes() -> None:
    sc = load_scenario("stab-ship", "rate-loop", overrides={
        "duration": "1 s", "rig": {"mode": "ideal", "encoder_resolution": "0 rad"}})
    r = simulate(sc)
    assert np.isfinite(r["angle_el"]).all() and r.t[-1] == pytest.approx(1.0, abs=2e-3)
