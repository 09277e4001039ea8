"""Lyapunov functions of the adaptive laws along a run (docs/model.md §3, docs/baselines.md §1).

A kind declares its V (:attr:`eots.control.registry.ControllerKind.lyapunov`; the
built-ins' in :mod:`eots.control.builtin_facts`). NFTSM's and AIBSM's both satisfy V' ≤
0 along the continuous closed loop when the controller's nominal friction has the
plant's structure (same σ's, Fc, Fs, ωs), sgn(·) has no boundary layer, and neither
projection nor drive saturation is active. They are evaluated on the true states (angle,
rate, bristle), so they are meaningful in ideal mode.
"""

from __future__ import annotations

from typing import Any

import numpy as np

from eots.control.registry import controller_kind, kinds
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


def lyapunov_terms(result: Result, *, mu: float | None = None, nu: float | None = None,
                   delta: float | None = None) -> dict[str, np.ndarray]:
    """Each term of V(t) by name (the kind's :attr:`~ControllerKind.lyapunov`); true μ,
    ν, Δ default to the run's scenario."""
    gains = result.scenario["controller"]
    function = controller_kind(gains["kind"]).lyapunov
    if function is None:
        having = [k.name for k in kinds() if k.lyapunov is not None]
        raise ValueError(f"V is defined for {', '.join(having)} runs; this run is "
                         f"{gains['kind']!r}")
    return function(gains, result.signals, _truth(result.scenario, mu, nu, delta))


def lyapunov(result: Result, *, mu: float | None = None, nu: float | None = None,
             delta: float | None = None) -> np.ndarray:
    """V(t) of docs/model.md §3 (NFTSM) or docs/baselines.md §1 (AIBSM) along ``result``."""
    return sum(lyapunov_terms(result, mu=mu, nu=nu, delta=delta).values())


def largest_rise(v: np.ndarray) -> float:
    """max over t of V(t) − min_{τ≤t} V(τ): how far a sequence comes from non-increasing."""
    v = np.asarray(v, dtype=float)
    return float(np.max(v - np.minimum.accumulate(v)))
