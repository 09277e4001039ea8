"""Tuning search spaces, one per controller, inside the ranges the theory allows.

NFTSM (docs/model.md §2): 1 < φ2 < 2 and φ1 > φ2 hold by construction (φ1 = φ2 + Δφ, Δφ > 0).
PID (docs/baselines.md §2): the feedback-linearised error obeys e''' + Kd e'' + Kp e' + Ki e = 0,
Hurwitz iff Kd·Kp > Ki > 0, so Ki is drawn as a fraction r < 1 of Kd·Kp. NFTSM and
AIBSM share the observer and adaptive gains γ, η1..η3 and their ranges (docs/model.md §3a.1:
γ ≲ 1e-2 was needed at 1 kHz, so γ spans 1e-4..1). Every gain is searched on a log
scale except the exponents. Each space has a ``start``: the hand-chosen point of
docs/gains.md, enqueued as the first trial so every controller starts from its own
informed guess.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from typing import Any

import optuna

from eots.config.plant import Axis


@dataclass(frozen=True)
class Param:
    """One searched parameter: Optuna name, range, log scale."""

    name: str
    low: float
    high: float
    log: bool = True


@dataclass(frozen=True)
class Space:
    """The searched parameters of one controller, its start point and how a point
    becomes a gains table (``build(point, fixed, nominal)``)."""

    params: tuple[Param, ...]
    start: dict[str, float]
    build: Callable[[dict[str, float], dict[str, Any], Axis], dict[str, Any]]

    def suggest(self, trial: optuna.Trial) -> dict[str, float]:
        return {p.name: trial.suggest_float(p.name, p.low, p.high, log=p.log)
                for p in self.params}


ESTIMATION = (
    Param("gamma", 1e-4, 1.0),
    Param("eta1", 1.0, 1e5),
    Param("eta2", 1.0, 1e4),
    Param("eta3", 1.0, 1e4),
)
ESTIMATION_START = {"gamma": 0.01, "eta1": 1000.0, "eta2": 100.0, "eta3": 100.0}


def _estimation(point: dict[str, float], fixed: dict[str, Any]) -> dict[str, Any]:
    return {"gamma": point["gamma"], "eta1": point["eta1"], "eta2": point["eta2"],
            "eta3": point["eta3"], "projection": bool(fixed["projection"])}


def _nftsm(point: dict[str, float], fixed: dict[str, Any], nominal: Axis) -> dict[str, Any]:
    return {"kind": "nftsm", "k1": point["k1"], "k2": point["k2"],
            "phi1": point["phi2"] + point["phi1_minus_phi2"], "phi2": point["phi2"],
            "k3": point["k3"], "k4": point["k4"],
            "boundary_layer": {"kind": fixed["boundary_layer"], "width": point["width"]},
            "estimation": _estimation(point, fixed)}


def _aibsm(point: dict[str, float], fixed: dict[str, Any], nominal: Axis) -> dict[str, Any]:
    return {"kind": "aibsm", "c1": point["c1"], "c2": point["c2"], "lam": point["lam"],
            "k": point["k"],
            "boundary_layer": {"kind": fixed["boundary_layer"], "width": point["width"]},
            "estimation": _estimation(point, fixed)}


def _pid(point: dict[str, float], fixed: dict[str, Any], nominal: Axis) -> dict[str, Any]:
    """Friction feed-forward from the nominal model (what NFTSM/AIBSM know too)."""
    return {"kind": "pid", "kp": point["kp"], "kd": point["kd"],
            "ki": point["ki_ratio"] * point["kp"] * point["kd"],
            "coulomb_ff": nominal.friction.coulomb, "viscous_ff": nominal.friction.sigma2,
            "ff_width": point["ff_width"]}


SPACES: dict[str, Space] = {
    "nftsm": Space(
        params=(Param("k1", 0.1, 100.0), Param("k2", 1e-3, 3.0),
                Param("phi2", 1.05, 1.95, log=False),
                Param("phi1_minus_phi2", 0.05, 1.5, log=False),
                Param("k3", 1e-2, 100.0), Param("k4", 1.0, 1e4),
                Param("width", 1e-6, 1e-2), *ESTIMATION),
        # docs/model.md §3 feasible starting point, γ = 0.01 (docs/model.md §3a.1)
        start={"k1": 10.0, "k2": 0.3, "phi2": 1.5, "phi1_minus_phi2": 0.7, "k3": 5.0,
               "k4": 50.0, "width": 1e-4, **ESTIMATION_START},
        build=_nftsm),
    "aibsm": Space(
        params=(Param("c1", 1.0, 300.0), Param("c2", 1.0, 300.0), Param("lam", 1.0, 1e4),
                Param("k", 1e-3, 10.0), Param("width", 1e-5, 1e-1), *ESTIMATION),
        # c1 = c2 = 30 rad/s, λ = 100 rad²/s², the same γ, η as NFTSM
        start={"c1": 30.0, "c2": 30.0, "lam": 100.0, "k": 0.05, "width": 1e-3,
               **ESTIMATION_START},
        build=_aibsm),
    "pid": Space(
        params=(Param("kp", 10.0, 1e5), Param("kd", 1.0, 1e3),
                Param("ki_ratio", 1e-3, 0.9), Param("ff_width", 1e-5, 1e-1)),
        # triple pole at 30 rad/s: Kp = 3·30², Ki = 30³, Kd = 3·30
        start={"kp": 2700.0, "kd": 90.0, "ki_ratio": 27000.0 / (2700.0 * 90.0),
               "ff_width": 1e-3},
        build=_pid),
}
