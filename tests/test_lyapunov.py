"""V(t) of docs/model.md §3 (NFTSM) and docs/baselines.md §1 (AIBSM) is non-increasing along a run.

Conditions of the proof: ideal (continuous) loop, the controller's nominal friction has
the plant's structure (same σ's, Fc, Fs, ωs; true μ = 1.2, ν = 0.8 unknown to it),
constant Δ = 0.5 N m, sgn(·) without boundary layer, no projection, no drive limit.
Fixed-step engine (ETDRK4) at h = 1e-4 s, then 5e-5 s: any rise of V must be integration
error, so it must shrink with the step. The observer gain is the paper's γ = 1 for NFTSM;
AIBSM uses γ = 0.01 (docs/model.md §3a.1), because with γ = 1 its (e2, ẑ) loop is outside the
fixed step's stability region at 1e-4 s from this initial error (it needs h ≤ 1e-5 s).
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from eots.analysis.lyapunov import largest_rise, lyapunov, lyapunov_terms
from eots.config.controllers import AIBSMGains, Estimation, NFTSMGains
from eots.config.rig import Rig, Solver
from eots.config.scenario import Scenario
from eots.config.signals import Disturbance, Sine, SineReference, TorqueSine
from eots.sim.result import Result
from eots.sim.simulate import simulate

STEPS = (1e-4, 5e-5)
RISE_TOL = 5e-6  # of V(0), at the coarser step (measured: 7e-7 NFTSM, 0 AIBSM)


def gains(controller: str):
    if controller == "nftsm":
        return NFTSMGains(k1=10.0, k2=0.3, phi1=2.2, phi2=1.5, k3=5.0, k4=50.0,
                          estimation=Estimation(gamma=1.0, eta1=1000.0, eta2=100.0, eta3=100.0))
    return AIBSMGains(c1=30.0, c2=30.0, lam=100.0, k=0.05,
                      estimation=Estimation(gamma=0.01, eta1=1000.0, eta2=100.0, eta3=100.0))


def nominal_run(paper_axis, controller: str, step: float, duration: float = 5.0) -> Result:
    """sim-sine reference (1°, 0.3 Hz) from a 0.01 rad initial error."""
    sc = Scenario(axis=paper_axis.with_friction(mu=1.2, nu=0.8), controller=gains(controller),
                  reference=SineReference(components=(Sine(amplitude=math.radians(1.0),
                                                           frequency=0.3),)),
                  disturbance=Disturbance(constant=0.5), rig=Rig(mode="ideal"),
                  solver=Solver(step=step, log_period=step), duration=duration,
                  initial_angle=0.01)
    return simulate(sc)


@pytest.mark.parametrize("controller", ["nftsm", "aibsm"])
def test_lyapunov_function_is_non_increasing(paper_axis, controller: str) -> None:
    rises = []
    for step in STEPS:
        r = nominal_run(paper_axis, controller, step)
        v = lyapunov(r)
        rise = largest_rise(v)
        rises.append(rise)
        print(f"{controller} h = {step:g} s: V(0) = {v[0]:.4g}, V(end) = {v[-1]:.4g}, "
              f"largest rise = {rise:.3g} = {rise / v[0]:.3g} V(0) "
              f"= {rise / (v[0] - v[-1]):.3g} of the total decrease")
        assert v[-1] < v[0]
        assert rise <= RISE_TOL * v[0]
    assert rises[1] <= 0.5 * rises[0] or rises[1] == 0.0  # shrinks with the step


def test_sliding_term_matches_the_logged_surface(paper_axis) -> None:
    r = nominal_run(paper_axis, "nftsm", 1e-4, duration=0.5)
    s_half_squared = lyapunov_terms(r)["s"]
    np.testing.assert_allclose(np.sqrt(2 * s_half_squared), np.abs(r.sliding), rtol=1e-12,
                               atol=1e-15)


def test_adaptive_gain_error_is_detected(paper_axis) -> None:
    """V built with the wrong η2 is not a Lyapunov function: the check can fail."""
    r = nominal_run(paper_axis, "nftsm", 1e-4, duration=1.0)
    terms = lyapunov_terms(r)
    wrong = sum(terms.values()) - terms["muhat"] + terms["muhat"] * 100.0
    right = lyapunov(r)
    assert largest_rise(wrong) > 10 * max(largest_rise(right), 1e-14)


def result_for(controller: dict, disturbance: dict | None = None) -> Result:
    scenario = {"controller": controller, "axis": {"friction": {"mu": 1.0, "nu": 1.0}},
                "disturbance": disturbance or {"constant": 0.0, "sines": [], "noise": None,
                                               "table": None}}
    return Result({}, scenario)


def test_undefined_cases_raise() -> None:
    with pytest.raises(ValueError, match="V is defined for nftsm, aibsm runs"):
        lyapunov(result_for({"kind": "pid"}))
    nocomp = {"kind": "nftsm", "estimation": Estimation(compensation=False).model_dump()}
    with pytest.raises(ValueError, match="compensation"):
        lyapunov(result_for(nocomp))
    comp = {"kind": "nftsm", "estimation": Estimation().model_dump()}
    sines = {"constant": 0.1, "sines": [TorqueSine(amplitude=0.1, frequency=1.0).model_dump()]}
    with pytest.raises(ValueError, match="constant disturbance"):
        lyapunov(result_for(comp, sines))
