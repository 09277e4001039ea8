"""LuGre friction model (docs/model.md §1, paper eq. 3–5, 7):
steady state, presliding, breakaway."""

from __future__ import annotations

import math
import warnings

import numpy as np
import pytest
from scipy import integrate, optimize

from eots import simulate
from eots.config.controllers import PIDGains
from eots.config.plant import Axis
from eots.config.scenario import Scenario
from eots.model.friction import (
    bristle_rate,
    friction_torque,
    relaxation_rate,
    steady_state_friction,
    stribeck_g,
)

SCALES = [(1.0, 1.0), (1.2, 0.8)]  # (μ, ν): nominal and the sim-sine "truth"


def eq7(omega, fc, fs, omega_s, sigma2, mu=1.0, nu=1.0):
    """Eq. 7 written out here, independently of the package; μ, ν scale it as in eq. 5."""
    omega = np.asarray(omega, dtype=float)
    return (mu * (fc + (fs - fc) * np.exp(-((omega / omega_s) ** 2))) * np.sign(omega)
            + nu * sigma2 * omega)


def speeds(omega_s: float) -> np.ndarray:
    """24 speeds: 12 magnitudes from ωs/100 to 10⁴ ωs, both directions."""
    mags = omega_s * np.logspace(-2, 4, 12)
    return np.concatenate([-mags[::-1], mags])


@pytest.fixture(params=["paper_axis", "swapped_axis"])
def axis(request) -> Axis:
    return request.getfixturevalue(request.param)


@pytest.mark.parametrize(("mu", "nu"), SCALES)
def test_settled_model_friction_equals_eq7(axis: Axis, mu: float, nu: float) -> None:
    """At each constant speed, z' of eq. 3 is integrated from z = 0 for 40 relaxation
    times; the friction torque of eq. 5 then equals eq. 7 (scaled by μ, ν) to 1e-9."""
    f = axis.friction
    args = (f.sigma0, f.coulomb, f.stiction, f.stribeck_velocity)
    for w in speeds(f.stribeck_velocity):
        settle = 40.0 / relaxation_rate(w, *args)
        sol = integrate.solve_ivp(lambda _t, z, w=w: [bristle_rate(z[0], w, *args)],
                                  (0.0, settle), [0.0], method="LSODA", rtol=1e-12, atol=1e-18)
        assert sol.success
        z = sol.y[0, -1]
        torque = friction_torque(z, w, f.sigma0, f.sigma1, f.sigma2, f.coulomb, f.stiction,
                                 f.stribeck_velocity, mu, nu)
        expected = eq7(w, f.coulomb, f.stiction, f.stribeck_velocity, f.sigma2, mu, nu)
        assert torque == pytest.approx(expected, rel=1e-9), f"omega = {w:g} rad/s"
        assert z == pytest.approx(math.copysign(stribeck_g(w, *args), w), rel=1e-9)


def test_steady_state_friction_kernel_is_eq7(axis: Axis) -> None:
    f = axis.friction
    w = np.concatenate([speeds(f.stribeck_velocity), [0.0]])
    got = steady_state_friction(w, f.coulomb, f.stiction, f.stribeck_velocity, f.sigma2)
    np.testing.assert_allclose(got, eq7(w, f.coulomb, f.stiction, f.stribeck_velocity,
                                        f.sigma2), rtol=1e-14, atol=0)
    assert got[-1] == 0.0  # sgn(0) = 0: no friction at rest in steady state


def test_stribeck_g_is_eq4_across_the_exp_underflow(paper_axis: Axis) -> None:
    """g(ω) skips exp() once it underflows (|ω/ωs| > √746); the values are unchanged."""
    f = paper_axis.friction
    r = np.array([0.0, 0.3, 1.0, 5.0, 27.29, 27.3, 27.32, 27.4, 40.0, 1e3])
    for w in f.stribeck_velocity * np.concatenate([-r, r]):
        expected = (f.coulomb + (f.stiction - f.coulomb) * math.exp(-(w / f.stribeck_velocity)
                                                                      ** 2)) / f.sigma0
        assert stribeck_g(w, f.sigma0, f.coulomb, f.stiction, f.stribeck_velocity) == expected


def torque_scenario(axis: Axis, torque_csv, duration: float) -> Scenario:
    """The axis driven by an external torque only: a PID with zero gains and no
    feed-forward outputs U = Ke ω, which cancels the back-EMF exactly (docs/baselines.md §2), so
    the motor torque is 0 and J ω' = −F_f − Δ with Δ(t) from ``torque_csv``."""
    return Scenario(axis=axis, controller=PIDGains(kp=0.0, ki=0.0, kd=0.0),
                    reference={"kind": "ramp", "rate": 0.0},
                    disturbance={"table": {"file": torque_csv}}, duration=duration,
                    solver={"step": 1e-4, "log_period": 1e-3})


def write_torque(path, rows) -> str:
    """A disturbance table Δ(t) = −T(t) for the applied torque T(t) given as (t, T) rows."""
    lines = ["time,torque"] + [f"{t!r},{-torque!r}" for t, torque in rows]
    path.write_text("\n".join(lines) + "\n")
    return str(path)


@pytest.mark.parametrize("fraction", [0.1, 0.3])
def test_presliding_below_breakaway_is_elastic_and_does_not_drift(axis: Axis, tmp_path,
                                                                  fraction: float) -> None:
    """A torque ramped slowly to T = fraction·Fs and held (through the engine).

    Quasi-statically (|ω| ≪ ωs, so g(ω) ≈ g(0) = Fs/σ0), eq. 3 gives dz/dθ = 1 − z/g(0),
    so σ0 z = T is reached at θ = −g(0) ln(1 − T/Fs), which tends to T/σ0 for T ≪ Fs:
    within 5.4 % of T/σ0 at 0.1 Fs, 19 % at 0.3 Fs. Asserted: that angle to 1 % (the ramp
    runs at |ω| ≈ 0.05 ωs), z = T/σ0 to 1e-6, and no drift over the last second
    (|Δθ| < 1e-6 of θ).
    """
    f = axis.friction
    T = fraction * f.stiction
    csv = write_torque(tmp_path / "torque.csv", [(0.0, 0.0), (6.0, T), (8.0, T)])
    r = simulate(torque_scenario(axis, csv, 8.0))
    theta_qs = -(f.stiction / f.sigma0) * math.log(1.0 - T / f.stiction)
    assert r.angle[-1] == pytest.approx(theta_qs, rel=1e-2)
    assert r.angle[-1] == pytest.approx(T / f.sigma0, rel=0.2)
    assert r.bristle[-1] == pytest.approx(T / f.sigma0, rel=1e-6)
    last_second = r.angle[r.t >= 7.0]
    assert np.ptp(last_second) < 1e-6 * abs(r.angle[-1])
    assert abs(r.rate[-1]) < 1e-9


def test_torque_between_fs_and_fc_creeps_at_the_eq7_speed(paper_axis: Axis, tmp_path) -> None:
    """Table 1 has Fs < Fc. A held torque Fs < T < Fc does not stick: the axis creeps at
    the speed ω* where eq. 7 reaches T, inside the Stribeck band (breakaway is Fs)."""
    f = paper_axis.friction
    T = 0.5 * (f.stiction + f.coulomb)
    w_star = optimize.brentq(lambda w: eq7(w, f.coulomb, f.stiction, f.stribeck_velocity,
                                           f.sigma2) - T, 1e-12, 100 * f.stribeck_velocity,
                             xtol=1e-16)
    csv = write_torque(tmp_path / "torque.csv", [(0.0, T), (3.0, T)])
    r = simulate(torque_scenario(paper_axis, csv, 3.0))
    assert w_star < 2 * f.stribeck_velocity
    assert r.rate[-1] == pytest.approx(w_star, rel=1e-6)
    assert r.friction[-1] == pytest.approx(T, rel=1e-6)


def test_above_stiction_the_swapped_axis_slides(swapped_axis: Axis, tmp_path) -> None:
    f = swapped_axis.friction
    csv = write_torque(tmp_path / "torque.csv", [(0.0, 0.0), (0.5, 1.2 * f.stiction),
                                                 (1.0, 1.2 * f.stiction)])
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        r = simulate(torque_scenario(swapped_axis, csv, 1.0))
    assert r.angle[-1] > 100 * f.stiction / f.sigma0
    assert np.all(np.diff(r.rate[r.t > 0.6]) > 0)  # still accelerating: sliding
