"""The closed-loop engine (docs/model.md §1 "Numerics"): accuracy against an independent solver,
stability at slew speed, the rig's sampling, and divergence reporting."""

from __future__ import annotations

import math

import numpy as np
import pytest
from scipy import integrate

from eots import SimulationDiverged, simulate
from eots.config.controllers import PIDGains
from eots.config.plant import Axis
from eots.config.scenario import Scenario
from eots.model.friction import steady_state_friction, stribeck_g

PD_TANH = PIDGains(kp=900.0, ki=0.0, kd=60.0, coulomb_ff=1.5, viscous_ff=0.14, ff_width=0.01)
DISTURBANCE = {"constant": 0.3, "sines": [{"amplitude": 0.2, "frequency": 0.5}]}
AMPLITUDE, FREQUENCY = math.radians(1.0), 0.3


def reference_signals(kind: str):
    """(config, yd(t) -> (yd, yd', yd'')) of the two smooth-loop references."""
    if kind == "ramp":
        return {"kind": "ramp", "rate": 0.05}, lambda t: (0.05 * t, 0.05, 0.0)
    w = 2 * math.pi * FREQUENCY
    return ({"kind": "sine", "components": [{"amplitude": AMPLITUDE, "frequency": FREQUENCY}]},
            lambda t: (AMPLITUDE * math.sin(w * t), AMPLITUDE * w * math.cos(w * t),
                       -AMPLITUDE * w * w * math.sin(w * t)))


def closed_loop_rhs(axis: Axis, gains: PIDGains, yd):
    """docs/model.md §1 plant + docs/baselines.md §2 PD with tanh feed-forward, in plain
    Python floats, written from the equations without any package kernel."""
    m, f = axis.motor, axis.friction
    J, Kt, Ke, R = m.inertia, m.torque_constant, m.back_emf_constant, m.resistance

    def rhs(t, x):
        theta, omega, z = x
        y, y1, y2 = yd(t)
        torque = (J * (y2 - gains.kp * (theta - y) - gains.kd * (omega - y1)) + Kt * Ke / R * omega
                  + gains.coulomb_ff * math.tanh(omega / gains.ff_width)
                  + gains.viscous_ff * omega)
        u = torque * R / Kt
        g = (f.coulomb + (f.stiction - f.coulomb) * math.exp(-(omega / f.stribeck_velocity) ** 2)
             ) / f.sigma0
        zdot = omega - abs(omega) * z / g
        friction = f.mu * (f.sigma0 * z + f.sigma1 * zdot) + f.nu * f.sigma2 * omega
        delta = 0.3 + 0.2 * math.sin(2 * math.pi * 0.5 * t)
        return [omega, (Kt * (u - Ke * omega) / R - friction - delta) / J, zdot]

    return rhs


@pytest.mark.parametrize(("kind", "step", "tolerance"), [("ramp", 2e-4, 1e-10),
                                                         ("sine", 1e-4, 1e-8)])
def test_smooth_loop_agrees_with_radau(swapped_axis: Axis, kind: str, step: float,
                                       tolerance: float) -> None:
    """PD + tanh feed-forward on ``paper-2019-swapped`` (μ = 1.2, ν = 0.8, Δ = 0.3 + 0.2
    sin) against ``solve_ivp(Radau, rtol=1e-10, atol=1e-14)`` of the same equations.

    ramp (ω > 0 throughout, a smooth problem): 1e-10 rad at h = 2e-4 s; measured 2e-12.
    A controller held over each step would be first order and miss by ~1e-6 rad, so this
    also checks that the ideal-mode law is evaluated at every RK stage.
    sine (a velocity reversal through the Stribeck band at t = 0.83 s): 1e-8 rad at
    h = 1e-4 s, the issue's bound; measured 6e-10.
    """
    axis = swapped_axis.with_friction(mu=1.2, nu=0.8)
    ref, yd = reference_signals(kind)
    duration = 1.5
    r = simulate(Scenario(axis=axis, controller=PD_TANH, reference=ref, disturbance=DISTURBANCE,
                          duration=duration, solver={"step": step, "log_period": 1e-3}))
    sol = integrate.solve_ivp(closed_loop_rhs(axis, PD_TANH, yd), (0.0, duration), [0.0] * 3,
                              method="Radau", rtol=1e-10, atol=1e-14, t_eval=r.t)
    assert sol.success
    assert np.abs(r.angle - sol.y[0]).max() < tolerance
    assert np.abs(r.bristle - sol.y[2]).max() < tolerance
    assert np.ptp(r.angle) > 1e3 * tolerance


def slew(axis: Axis, step: float) -> object:
    """10 rad/s ramp from an axis already slewing at 10 rad/s (z starts at 0), PD + tanh."""
    return simulate(Scenario(
        axis=axis, controller=PIDGains(kp=900.0, ki=0.0, kd=60.0, coulomb_ff=4.0,
                                       viscous_ff=0.1, ff_width=0.01),
        reference={"kind": "ramp", "rate": 10.0}, disturbance={"constant": 0.5},
        initial_rate=10.0, duration=0.5,
        solver={"step": step, "log_period": 1e-3, "max_rate": 100.0}))


@pytest.mark.parametrize("name", ["paper_axis", "swapped_axis"])
def test_stable_and_accurate_at_10_rad_per_s(request, name: str) -> None:
    """At 10 rad/s the bristles relax at |ω|/g = 5.7e4 s⁻¹ (paper-2019; 1.8e5 swapped),
    a h = 5.7 (18) at the default h = 1e-4 s and 57 (180) at 1e-3 s; the earlier Lawson
    scheme in (θ, ω, z) diverged here at both steps.

    Against the same engine at h = 1e-4/16 s: angle within 1e-6 rad at h = 1e-4 s and
    2e-5 rad at 1e-3 s (measured 1.9e-7 and 8.0e-6, all of it from the start, where z
    jumps from 0 to g(ω) within 20 µs). Once settled, the bristle deflection is g(ω)
    sgn(ω) and the friction eq. 7 (× μ, ν) to 1e-9.
    """
    axis = request.getfixturevalue(name).with_friction(mu=1.2, nu=0.8)
    f = axis.friction
    fine = slew(axis, 1e-4 / 16)
    for step, angle_tol, rate_tol in [(1e-4, 1e-6, 5e-5), (1e-3, 2e-5, 2e-3)]:
        r = slew(axis, step)
        assert np.abs(r.angle - fine.angle).max() < angle_tol, step
        assert np.abs(r.rate - fine.rate).max() < rate_tol, step
        w = r.rate[-1]
        assert w == pytest.approx(10.0, rel=1e-6)
        z_ss = math.copysign(stribeck_g(w, f.sigma0, f.coulomb, f.stiction,
                                        f.stribeck_velocity), w)
        assert r.bristle[-1] == pytest.approx(z_ss, rel=1e-9)
        expected = (f.mu * steady_state_friction(w, f.coulomb, f.stiction, f.stribeck_velocity,
                                                 0.0) + f.nu * f.sigma2 * w)
        assert r.friction[-1] == pytest.approx(expected, rel=1e-9)


def rig_scenario(paper_axis: Axis, **rig) -> Scenario:
    """Rig mode: 1 kHz, 4 plant steps per sample, every step logged, 0.01° encoder."""
    settings = {"mode": "rig", "sample_period": 1e-3, "encoder_resolution": math.radians(0.01),
                "drive_limit": 10.0, "rate_estimator": {"kind": "backward-difference"}} | rig
    return Scenario(axis=paper_axis, controller=PIDGains(kp=400.0, ki=0.0, kd=40.0),
                    reference={"kind": "sine", "components": [
                        {"amplitude": math.radians(2.0), "frequency": 1.0}]},
                    rig=settings, duration=0.6, solver={"step": 2.5e-4, "log_period": 2.5e-4})


def test_rig_quantises_and_holds_between_samples(paper_axis: Axis) -> None:
    sc = rig_scenario(paper_axis)
    r = simulate(sc)
    res, ts = sc.rig.encoder_resolution, sc.rig.sample_period
    assert len(r.t) == 2400 and np.allclose(np.diff(r.t), 2.5e-4)
    per_sample = {name: r[name].reshape(-1, 4) for name in
                  ("angle", "angle_meas", "rate_meas", "voltage")}
    # the sample at t_k reads the true angle at t_k, rounded to the encoder step, exactly
    sampled = per_sample["angle"][:, 0]
    np.testing.assert_array_equal(per_sample["angle_meas"][:, 0],
                                  res * np.floor(sampled / res + 0.5))
    counts = r.angle_meas / res
    np.testing.assert_allclose(counts, np.round(counts), rtol=0, atol=1e-9)
    assert np.ptp(counts) > 150  # the axis moved across hundreds of counts
    # zero-order hold: measurement, rate estimate and U are constant over each sample …
    for name, blocks in per_sample.items():
        if name != "angle":
            np.testing.assert_array_equal(blocks, blocks[:, :1].repeat(4, axis=1), err_msg=name)
    # … and change from sample to sample; the drive limit holds and is reached
    u = per_sample["voltage"][:, 0]
    assert np.count_nonzero(np.diff(u)) > 0.8 * (len(u) - 1)
    assert np.abs(u).max() == pytest.approx(sc.rig.drive_limit)
    # backward difference (window 1): ω̂_k = (θ_k − θ_k−1)/Ts, 0 at the first sample
    meas = per_sample["angle_meas"][:, 0]
    np.testing.assert_allclose(per_sample["rate_meas"][1:, 0], np.diff(meas) / ts, rtol=1e-12)
    assert per_sample["rate_meas"][0, 0] == 0.0


def test_rig_noise_is_repeatable_by_seed(paper_axis: Axis) -> None:
    noisy = {"angle_noise_std": math.radians(0.02)}
    a = simulate(rig_scenario(paper_axis, seed=5, **noisy))
    b = simulate(rig_scenario(paper_axis, seed=5, **noisy))
    c = simulate(rig_scenario(paper_axis, seed=6, **noisy))
    np.testing.assert_array_equal(a.angle_meas, b.angle_meas)
    np.testing.assert_array_equal(a.voltage, b.voltage)
    assert np.count_nonzero(a.angle_meas != c.angle_meas) > 0.5 * len(a.t)
    clean = simulate(rig_scenario(paper_axis, seed=5))
    step = math.radians(0.01)
    assert np.std(a.angle_meas - clean.angle_meas) > step  # the noise is really there


def test_ideal_logs_are_decimated_on_the_step_grid(paper_axis: Axis) -> None:
    r = simulate(Scenario(axis=paper_axis, controller=PD_TANH, reference={"kind": "ramp",
                                                                          "rate": 0.01},
                          duration=0.2, solver={"step": 1e-4, "log_period": 5e-4}))
    assert len(r.t) == 401
    np.testing.assert_allclose(r.t, np.arange(401) * 5e-4, rtol=0, atol=1e-15)
    assert "angle_meas" not in r.signals  # ideal mode measures the true state


def test_too_fast_raises_with_time_and_state(paper_axis: Axis) -> None:
    sc = Scenario(axis=paper_axis, controller=PD_TANH, reference={"kind": "ramp", "rate": 1.0},
                  duration=1.0, solver={"step": 1e-4, "log_period": 1e-3, "max_rate": 0.5})
    expected = r"diverged at t = .* s: \|rate\| exceeded solver.max_rate = 0.5 rad/s; state: angle="
    with pytest.raises(SimulationDiverged, match=expected) as e:
        simulate(sc)
    assert 0.0 < e.value.time < 1.0
    assert abs(e.value.state["rate"]) > 0.5
    assert set(e.value.state) == {"angle", "rate", "bristle", "zhat", "muhat", "nuhat",
                                  "deltahat", "integral"}


def test_non_finite_state_raises(paper_axis: Axis) -> None:
    """A gain far beyond the step's stability limit makes the state overflow to inf/NaN."""
    sc = Scenario(axis=paper_axis, controller=PIDGains(kp=1e12, ki=0.0, kd=0.0),
                  reference={"kind": "ramp", "rate": 1.0}, duration=1.0,
                  solver={"step": 1e-2, "log_period": 1e-2, "max_rate": 1e308})
    with pytest.raises(SimulationDiverged, match="the state became non-finite") as e:
        simulate(sc)
    assert 0.0 < e.value.time < 1.0
    assert not all(math.isfinite(v) for v in e.value.state.values())


def test_throw_false_returns_the_partial_run(paper_axis: Axis) -> None:
    """``simulate(..., throw=False)``: the rows up to the failure, success False, a message."""
    sc = Scenario(axis=paper_axis, controller=PD_TANH, reference={"kind": "ramp", "rate": 1.0},
                  duration=1.0, solver={"step": 1e-4, "log_period": 1e-3, "max_rate": 0.5})
    with pytest.raises(SimulationDiverged) as e:
        simulate(sc)
    r = simulate(sc, throw=False)
    assert not r.success and r.meta["status"] == "diverged"
    assert r.message == str(e.value)
    assert 0 < len(r.t) < 1001 and r.t[-1] <= e.value.time
    assert np.all(np.abs(r.rate) <= 0.5)  # the logged rows precede the failure
    ok = simulate(sc.with_(duration=0.1, solver={"step": 1e-4, "log_period": 1e-3}),
                  throw=False)
    assert ok.success and ok.message == "" and len(ok.t) == 101
