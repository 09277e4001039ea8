"""The built-in controllers, each registered once (:mod:`eots.control.registry`).

NFTSM (the paper, docs/model.md §2–3) with its two ablations (docs/baselines.md §3), the
AIBSM baseline derived after [3] (docs/baselines.md §1) and PID with friction
feed-forward (docs/baselines.md §2). Each carries its tuning search space, inside the
ranges the theory allows:

- NFTSM: 1 < φ2 < 2 and φ1 > φ2 hold by construction (φ1 = φ2 + Δφ, Δφ > 0);
- PID: the feedback-linearised error obeys e''' + Kd e'' + Kp e' + Ki e = 0, Hurwitz iff
  Kd·Kp > Ki > 0, so Ki is drawn as a fraction r < 1 of Kd·Kp;
- NFTSM and AIBSM share the observer and adaptive gains γ, η1..η3 and their ranges
  (docs/model.md §3a.1: γ ≲ 1e-2 was needed at 1 kHz, so γ spans 1e-4..1).

Every gain is searched on a log scale except the exponents. Each space has a ``start``:
the hand-chosen point of docs/gains.md, enqueued as the first trial.
"""

from __future__ import annotations

from typing import Any

from eots.config.controllers import AIBSMGains, NFTSMGains, PIDGains
from eots.control.aibsm import aibsm_law
from eots.control.builtin_facts import (
    AIBSM_C,
    AIBSM_COLORS,
    NFTSM_C,
    NFTSM_COLORS,
    PID_C,
    PID_COLORS,
    aibsm_coupling,
    aibsm_lyapunov,
    nftsm_coupling,
    nftsm_lyapunov,
)
from eots.control.nftsm import nftsm_law
from eots.control.pid import pid_law
from eots.control.registry import ControllerKind, register
from eots.control.search_space import Param, SearchSpace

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


def _nftsm(point: dict[str, float], fixed: dict[str, Any], nominal) -> dict[str, Any]:
    return {"kind": "nftsm", "k1": point["k1"], "k2": point["k2"],
            "phi1": point["phi2"] + point["phi1_minus_phi2"], "phi2": point["phi2"],
            "k3": point["k3"], "k4": point["k4"],
            "boundary_layer": {"kind": fixed["boundary_layer"], "width": point["width"]},
            "estimation": _estimation(point, fixed)}


def _aibsm(point: dict[str, float], fixed: dict[str, Any], nominal) -> dict[str, Any]:
    return {"kind": "aibsm", "c1": point["c1"], "c2": point["c2"], "lam": point["lam"],
            "k": point["k"],
            "boundary_layer": {"kind": fixed["boundary_layer"], "width": point["width"]},
            "estimation": _estimation(point, fixed)}


def _pid(point: dict[str, float], fixed: dict[str, Any], nominal) -> dict[str, Any]:
    """Friction feed-forward from the nominal model (what NFTSM/AIBSM know too)."""
    return {"kind": "pid", "kp": point["kp"], "kd": point["kd"],
            "ki": point["ki_ratio"] * point["kp"] * point["kd"],
            "coulomb_ff": nominal.friction.coulomb, "viscous_ff": nominal.friction.sigma2,
            "ff_width": point["ff_width"]}


NFTSM = register(ControllerKind(
    name="nftsm", label="NFTSM (paper)", gains=NFTSMGains, law=nftsm_law,
    gain_fields=("k1", "k2", "phi1", "phi2", "k3", "k4"),
    colors=NFTSM_COLORS, sliding=True, lyapunov=nftsm_lyapunov,
    step_stability=nftsm_coupling, c_template=NFTSM_C,
    variants={"nftsm-nocomp": {"estimation": {"compensation": False}},
              "nftsm-fixed": {"estimation": {"adaptation": False}}},
    search_space=SearchSpace(
        params=(Param("k1", 0.1, 100.0), Param("k2", 1e-3, 3.0),
                Param("phi2", 1.05, 1.95, log=False),
                Param("phi1_minus_phi2", 0.05, 1.5, log=False),
                Param("k3", 1e-2, 100.0), Param("k4", 1.0, 1e4),
                Param("width", 1e-6, 1e-2), *ESTIMATION),
        # docs/model.md §3 feasible starting point, γ = 0.01 (docs/model.md §3a.1)
        start={"k1": 10.0, "k2": 0.3, "phi2": 1.5, "phi1_minus_phi2": 0.7, "k3": 5.0,
               "k4": 50.0, "width": 1e-4, **ESTIMATION_START},
        build=_nftsm)))

AIBSM = register(ControllerKind(
    name="aibsm", label="AIBSM (after [3])", gains=AIBSMGains, law=aibsm_law,
    gain_fields=("c1", "c2", "lam", "k"),
    colors=AIBSM_COLORS, sliding=True, lyapunov=aibsm_lyapunov,
    step_stability=aibsm_coupling, c_template=AIBSM_C,
    search_space=SearchSpace(
        params=(Param("c1", 1.0, 300.0), Param("c2", 1.0, 300.0), Param("lam", 1.0, 1e4),
                Param("k", 1e-3, 10.0), Param("width", 1e-5, 1e-1), *ESTIMATION),
        # c1 = c2 = 30 rad/s, λ = 100 rad²/s², the same γ, η as NFTSM
        start={"c1": 30.0, "c2": 30.0, "lam": 100.0, "k": 0.05, "width": 1e-3,
               **ESTIMATION_START},
        build=_aibsm)))

PID = register(ControllerKind(
    name="pid", label="PID + friction FF", gains=PIDGains, law=pid_law,
    gain_fields=("kp", "ki", "kd", "coulomb_ff", "viscous_ff", "ff_width"),
    colors=PID_COLORS, c_template=PID_C,
    search_space=SearchSpace(
        params=(Param("kp", 10.0, 1e5), Param("kd", 1.0, 1e3),
                Param("ki_ratio", 1e-3, 0.9), Param("ff_width", 1e-5, 1e-1)),
        # triple pole at 30 rad/s: Kp = 3·30², Ki = 30³, Kd = 3·30
        start={"kp": 2700.0, "kd": 90.0, "ki_ratio": 27000.0 / (2700.0 * 90.0),
               "ff_width": 1e-3},
        build=_pid)))

import eots.control.rate_loop_kind  # noqa: E402,F401  (registers rate-loop after the others)
