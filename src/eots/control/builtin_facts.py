"""What the built-in kinds declare besides their laws: their Lyapunov functions
(docs/model.md §3, docs/baselines.md §1), their friction observer's step-stability
coupling (docs/model.md §3a.1), their plot colours and their C generator.

With true μ, ν and a constant Δ, and z̃ = z − ẑ, μ̃ = μ − μ̂, ν̃ = ν − ν̂, Δ̃ = Δ − Δ̂:

    NFTSM:  V = s²/2 + (μ/(2γ)) z̃² + Δ̃²/(2η1) + μ̃²/(2η2) + ν̃²/(2η3)
    AIBSM:  V = e1²/2 + λχ²/2 + e2²/2 + (the same estimation terms),  e2 = e1' + c1 e1 + λχ
"""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any

import numpy as np

from eots.control.registry import CTemplate

Signals = Mapping[str, np.ndarray]


def _estimation_terms(gains: Mapping[str, Any], sig: Signals,
                      truth: tuple[float, float, float]) -> dict[str, np.ndarray]:
    """The observer and adaptive laws' terms of V, shared by NFTSM and AIBSM."""
    est = gains["estimation"]
    if not est["compensation"]:
        raise ValueError("V needs the friction observer (estimation.compensation = true)")
    mu, nu, delta = truth
    return {"zhat": mu / (2.0 * est["gamma"]) * (sig["bristle"] - sig["zhat"]) ** 2,
            "deltahat": (delta - sig["deltahat"]) ** 2 / (2.0 * est["eta1"]),
            "muhat": (mu - sig["muhat"]) ** 2 / (2.0 * est["eta2"]),
            "nuhat": (nu - sig["nuhat"]) ** 2 / (2.0 * est["eta3"])}


def nftsm_sliding(gains: Mapping[str, Any], sig: Signals) -> np.ndarray:
    """s of eq. 24 (docs/model.md §2) from the true errors e1 = y − yd, e2 = ω − yd'."""
    e1 = sig["angle"] - sig["yd"]
    e2 = sig["rate"] - sig["yd_rate"]
    return (e1 + gains["k1"] * np.abs(e1) ** gains["phi1"] * np.sign(e1)
            + gains["k2"] * np.abs(e2) ** gains["phi2"] * np.sign(e2))


def nftsm_lyapunov(gains: Mapping[str, Any], sig: Signals,
                   truth: tuple[float, float, float]) -> dict[str, np.ndarray]:
    """The terms of NFTSM's V (docs/model.md §3)."""
    estimation = _estimation_terms(gains, sig, truth)
    return {"s": 0.5 * nftsm_sliding(gains, sig) ** 2, **estimation}


def aibsm_lyapunov(gains: Mapping[str, Any], sig: Signals,
                   truth: tuple[float, float, float]) -> dict[str, np.ndarray]:
    """The terms of AIBSM's V (docs/baselines.md §1)."""
    estimation = _estimation_terms(gains, sig, truth)
    e1 = sig["angle"] - sig["yd"]
    chi = sig["integral"]
    e2 = sig["rate"] - sig["yd_rate"] + gains["c1"] * e1 + gains["lam"] * chi
    return {"e1": 0.5 * e1**2, "integral": 0.5 * gains["lam"] * chi**2, "e2": 0.5 * e2**2,
            **estimation}


def nftsm_coupling(gains, e2: float) -> float | None:
    """The observer correction acts through s' = ρ e2' + …: ρ = k2 φ2 |e2|^(φ2−1)."""
    if not gains.estimation.compensation:
        return None
    return gains.k2 * gains.phi2 * abs(e2) ** (gains.phi2 - 1.0)


def aibsm_coupling(gains, e2: float) -> float | None:
    """The observer correction acts on e2 directly (s = e2)."""
    return 1.0 if gains.estimation.compensation else None


C_TEMPLATES = "eots.codegen.templates"
NFTSM_COLORS = {"nftsm": "C0", "nftsm-nocomp": "C3", "nftsm-fixed": "C4"}
AIBSM_COLORS = {"aibsm": "C1"}
PID_COLORS = {"pid": "C2"}

NFTSM_C = CTemplate(C_TEMPLATES, {
    "nftsm": "robust adaptive NFTSM controller (docs/model.md §2-3)",
    "nftsm-nocomp": "NFTSM without friction compensation (ablation, docs/baselines.md §3)",
    "nftsm-fixed": "NFTSM with fixed estimates (ablation, docs/baselines.md §3)"})
AIBSM_C = CTemplate(C_TEMPLATES, {
    "aibsm": "AIBSM baseline derived after [3] (docs/baselines.md §1)"})
PID_C = CTemplate(C_TEMPLATES, {
    "pid": "PID with friction feed-forward and anti-windup (docs/baselines.md §2)"})
