"""Lyapunov functions of the adaptive laws along a run (docs/model.md §3, docs/baselines.md §1).

With true μ, ν and a constant Δ, and z̃ = z − ẑ, μ̃ = μ − μ̂, ν̃ = ν − ν̂, Δ̃ = Δ − Δ̂:

    NFTSM:  V = s²/2 + (μ/(2γ)) z̃² + Δ̃²/(2η1) + μ̃²/(2η2) + ν̃²/(2η3)
    AIBSM:  V = e1²/2 + λχ²/2 + e2²/2 + (the same estimation terms),  e2 = e1' + c1 e1 + λχ

Both satisfy V' ≤ 0 along the continuous closed loop when the controller's nominal
friction has the plant's structure (same σ's, Fc, Fs, ωs), sgn(·) has no boundary layer,
and neither projection nor drive saturation is active. They are evaluated on the true
states (angle, rate, bristle), so they are meaningful in ideal mode.
"""

from __future__ import annotations

from typing import Any

import numpy as np

from eots.sim.result import Result


def _truth(scenario: dict[str, Any], mu: float | None, nu: float | None,
           delta: float | None) -> tuple[float, float, float]:
    """True μ, ν, Δ: given, or read from the run's scenario (Δ must then be constant)."""
    friction = scenario["axis"]["friction"]
    if delta is None:
        dist = scenario.get("disturbance", {})
        if dist.get("sines") or dist.get("noise") or dist.get("table"):
            raise ValueError("V needs a constant disturbance Δ; this run's has sines, noise "
                             "or a table (pass delta= to override)")
        delta = float(dist.get("constant", 0.0))
    return (friction["mu"] if mu is None else mu, friction["nu"] if nu is None else nu,
            delta)


def _sliding_variable(gains: dict[str, Any], signals: dict[str, np.ndarray]) -> np.ndarray:
    """s of eq. 24 (docs/model.md §2) from the true errors e1 = y − yd, e2 = ω − yd'."""
    e1 = signals["angle"] - signals["yd"]
    e2 = signals["rate"] - signals["yd_rate"]
    return (e1 + gains["k1"] * np.abs(e1) ** gains["phi1"] * np.sign(e1)
            + gains["k2"] * np.abs(e2) ** gains["phi2"] * np.sign(e2))


def lyapunov_terms(result: Result, *, mu: float | None = None, nu: float | None = None,
                   delta: float | None = None) -> dict[str, np.ndarray]:
    """Each term of V(t) by name; true μ, ν, Δ default to the run's scenario."""
    gains = result.scenario["controller"]
    kind = gains["kind"]
    if kind not in ("nftsm", "aibsm"):
        raise ValueError(f"V is defined for nftsm and aibsm runs; this run is {kind!r}")
    est = gains["estimation"]
    if not est["compensation"]:
        raise ValueError("V needs the friction observer (estimation.compensation = true)")
    mu, nu, delta = _truth(result.scenario, mu, nu, delta)
    sig = result.signals
    terms: dict[str, np.ndarray] = {}
    if kind == "nftsm":
        terms["s"] = 0.5 * _sliding_variable(gains, sig) ** 2
    else:
        e1 = sig["angle"] - sig["yd"]
        chi = sig["integral"]
        e2 = sig["rate"] - sig["yd_rate"] + gains["c1"] * e1 + gains["lam"] * chi
        terms["e1"] = 0.5 * e1**2
        terms["integral"] = 0.5 * gains["lam"] * chi**2
        terms["e2"] = 0.5 * e2**2
    terms["zhat"] = mu / (2.0 * est["gamma"]) * (sig["bristle"] - sig["zhat"]) ** 2
    terms["deltahat"] = (delta - sig["deltahat"]) ** 2 / (2.0 * est["eta1"])
    terms["muhat"] = (mu - sig["muhat"]) ** 2 / (2.0 * est["eta2"])
    terms["nuhat"] = (nu - sig["nuhat"]) ** 2 / (2.0 * est["eta3"])
    return terms


def lyapunov(result: Result, *, mu: float | None = None, nu: float | None = None,
             delta: float | None = None) -> np.ndarray:
    """V(t) of docs/model.md §3 (NFTSM) or docs/baselines.md §1 (AIBSM) along ``result``."""
    return sum(lyapunov_terms(result, mu=mu, nu=nu, delta=delta).values())


def largest_rise(v: np.ndarray) -> float:
    """max over t of V(t) − min_{τ≤t} V(τ): how far a sequence comes from non-increasing."""
    v = np.asarray(v, dtype=float)
    return float(np.max(v - np.minimum.accumulate(v)))
