"""Tests that catch, by behaviour and not by golden numbers, three bugs a review planted:
a wrong gain in the rate estimator every rig preset uses, a removed anti-windup, and a
silently dropped projection (docs/model.md §3a.2, §3a.6; docs/baselines.md §1–2)."""

from __future__ import annotations

import math
import warnings

import numpy as np
import pytest

from eots import load_scenario, simulate
from eots.analysis.metrics import overshoot_pct
from eots.config.presets import scenario_names
from eots.config.scenario import Scenario
from eots.sim.packing import pack_rate_estimator
from eots.sim.rate_estimators import ESO, MEMORY, estimate_rate


def _rig_presets() -> list[str]:
    """The single-axis rig presets (two-axis scenarios carry a rig per axis)."""
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        loaded = {n: load_scenario(n) for n in scenario_names()}
    return [n for n, sc in loaded.items() if isinstance(sc, Scenario) and sc.rig.mode == "rig"]


RIG_PRESETS = _rig_presets()


def _scenario(name: str, controller: str = "nftsm", **overrides):
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        return load_scenario(name, controller, overrides=overrides or None)


def _signal(result, name: str) -> np.ndarray:
    frame = result.to_frame()
    (column,) = [c for c in frame.columns if c == name or c.startswith(f"{name} [")]
    return frame[column].to_numpy()


# --- the rate estimator of the rig presets ---------------------------------------------

def _eso(name: str, **estimator_changes):
    sc = _scenario(name)
    est = sc.rig.rate_estimator.model_copy(update=estimator_changes)
    rig = sc.rig.model_copy(update={"rate_estimator": est})
    kind, ep = pack_rate_estimator(rig, sc.controller_model)
    return est, kind, ep, rig.sample_period


def _linear_map(kind: int, ep: np.ndarray, ts: float) -> np.ndarray:
    """The estimator's state update x_{k+1} = A x_k at zero input, probed column by column
    (it is linear in its state (θ̂, ω̂, â), the measured angle and U)."""
    a = np.empty((3, 3))
    for j in range(3):
        memory = np.zeros(MEMORY)
        memory[j] = 1.0
        estimate_rate(kind, ep, memory, 1, 0.0, ts, 0.0)
        a[:, j] = memory[:3]
    return a


@pytest.mark.parametrize("name", RIG_PRESETS)
@pytest.mark.parametrize("damping", [1.0, 0.7])
def test_rig_rate_estimator_has_the_configured_bandwidth(name: str, damping: float) -> None:
    """The error polynomial of the model-free ESO is (s + ω_b)(s² + 2ζω_b s + ω_b²) with
    ω_b = 2π × the configured bandwidth: forward Euler maps it to A = I + Ts A_c."""
    est, kind, ep, ts = _eso(name, damping=damping, use_model=False)
    assert kind == ESO, f"{name}: the rig presets use the tracking observer"
    wb = 2 * math.pi * est.bandwidth
    continuous = (_linear_map(kind, ep, ts) - np.eye(3)) / ts
    expected = np.polymul([1.0, wb], [1.0, 2 * damping * wb, wb * wb])
    assert np.poly(continuous) == pytest.approx(expected, rel=1e-9)


@pytest.mark.parametrize("name", RIG_PRESETS)
@pytest.mark.parametrize("use_model", [True, False])
def test_rig_rate_estimator_tracks_a_ramp_without_steady_error(name: str,
                                                               use_model: bool) -> None:
    """A constant rate (a constant friction torque balanced by the drive) is estimated with
    no bias once the observer has settled (10/ω_b after start-up, checked at 1 s)."""
    est, kind, ep, ts = _eso(name, use_model=use_model)
    rate = 0.3
    memory = np.zeros(MEMORY)
    n = round(1.0 / ts)
    for k in range(n + 1):
        estimate = estimate_rate(kind, ep, memory, k, rate * k * ts, ts, 0.0)
    assert 2 * math.pi * est.bandwidth * n * ts > 10
    assert estimate == pytest.approx(rate, rel=1e-9)


@pytest.mark.parametrize("name", RIG_PRESETS)
def test_rig_rate_estimator_tracks_constant_acceleration(name: str) -> None:
    """Third order: a constant acceleration (a step of torque) leaves no growing rate
    error. Advanced by forward Euler, the value returned at sample k is the prediction
    for sample k + 1 of an angle integrated by the rectangle rule, so in steady state it
    leads the true rate by exactly 1.5 samples of acceleration, at every sample."""
    _, kind, ep, ts = _eso(name, use_model=False)
    accel = 2.0
    memory = np.zeros(MEMORY)
    n = round(1.0 / ts)
    errors = []
    for k in range(n + 1):
        estimate = estimate_rate(kind, ep, memory, k, 0.5 * accel * (k * ts) ** 2, ts, 0.0)
        errors.append(estimate - accel * k * ts)
    settled = np.asarray(errors[n // 2:])
    assert settled == pytest.approx(np.full(settled.size, 1.5 * accel * ts), rel=1e-6)


# --- anti-windup -------------------------------------------------------------------------

@pytest.mark.parametrize("controller", ["pid", "aibsm"])
def test_integrator_does_not_wind_up_during_a_saturated_step(controller: str) -> None:
    """A 20° step with a 12 V drive saturates for about half a second. Conditional
    integration (docs/decisions.md "Anti-windup") freezes χ = ∫e1 while the drive is
    saturated and e1 would deepen the saturation, so χ is still 0 when the drive leaves
    saturation and the step overshoots little. Without it χ would reach ≈ ∫e1 dt over the
    rise (about −0.1 rad s) and the overshoot would be tens of percent."""
    sc = _scenario("step-ideal", controller, duration="3 s", rig={"drive_limit": "12 V"},
                   disturbance={"constant": "0 N*m", "sines": [], "noise": None})
    r = simulate(sc)
    t, e1, u, chi = (_signal(r, "t"), _signal(r, "angle") - _signal(r, "yd"),
                     _signal(r, "voltage"), _signal(r, "integral"))
    limit = sc.rig.drive_limit
    saturated = (u >= limit * (1 - 1e-12)) & (e1 < 0)
    first_exit = int(np.argmin(saturated[1:])) + 1  # the first sample out of saturation
    assert t[first_exit] > 0.2, "the step must saturate the drive to test anti-windup"
    assert np.all(chi[:first_exit] == 0.0)
    assert overshoot_pct(t, _signal(r, "angle"), 0.0, sc.reference.amplitude) < 5.0


# --- projection -------------------------------------------------------------------------

@pytest.mark.parametrize("controller", ["nftsm", "aibsm"])
def test_projection_keeps_every_estimate_in_its_bounds(controller: str) -> None:
    """A 20° step on the rig with a 12 V drive: with projection on, μ̂, ν̂, |Δ̂| and |ẑ|
    stay in their bounds throughout (docs/model.md §3a.2) and reach them (so the run
    exercises the projection); with it off, the same run leaves them."""
    sc = _scenario("step", controller, duration="1 s", rig={"drive_limit": "12 V"})
    fr, est = sc.controller_model.friction, sc.controller.estimation
    assert est.projection, "the rig step preset uses projection"
    off = sc.model_copy(update={"controller": sc.controller.model_copy(
        update={"estimation": est.model_copy(update={"projection": False})})})

    def excursions(result) -> dict[str, float]:
        mu, nu = _signal(result, "muhat"), _signal(result, "nuhat")
        return {
            "muhat": max(mu.max() - fr.mu_bounds.high, fr.mu_bounds.low - mu.min()),
            "nuhat": max(nu.max() - fr.nu_bounds.high, fr.nu_bounds.low - nu.min()),
            "deltahat": np.abs(_signal(result, "deltahat")).max() - est.delta_bound,
            "zhat": np.abs(_signal(result, "zhat")).max() - fr.bristle_bound,
        }

    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        on, without = excursions(simulate(sc)), excursions(simulate(off))
    scale = {"muhat": 1.0, "nuhat": 1.0, "deltahat": est.delta_bound, "zhat": fr.bristle_bound}
    for name, beyond in on.items():
        assert beyond <= 1e-12 * scale[name], f"{name} left its bound by {beyond:g}"
    assert on["muhat"] == pytest.approx(0.0, abs=1e-12)       # μ̂ reached its bound
    assert on["deltahat"] == pytest.approx(0.0, abs=1e-12)    # |Δ̂| reached δ
    assert without["muhat"] > 1.0 and without["deltahat"] > est.delta_bound
