"""With true μ = 1.2, ν = 0.8 and constant Δ the error converges and the estimates stay
bounded (issue 3, item 4), for NFTSM and AIBSM.

Scenario: ``sim-sine`` (paper-2019 axis, 1° at 0.3 Hz, Δ = 0.5 N m, ideal loop, h = 1e-4
s), started 0.01 rad off the reference, 10 s. Gains are fixed here, not read from the
presets (which the tuning rewrites): NFTSM is docs/model.md §3's feasible starting point, AIBSM
pole placement at 30 rad/s (c1 = c2 = 30, λ = 100, k = 0.05), both with tanh boundary
layers (1e-4 in s, 1e-3 rad/s in e2) and γ = 0.01 (docs/model.md §3a.1; with γ = 1 AIBSM's
fixed-step loop diverges from this initial error at 1e-4 s).

"Bounded" is checked against the bound the proof gives: V(t) ≤ V(0) (with any odd
switching function, s·sw(s) ≥ 0, so boundary layers keep V' ≤ 0), hence
|μ − μ̂| ≤ √(2 η2 V(0)), |ν − ν̂| ≤ √(2 η3 V(0)), |Δ − Δ̂| ≤ √(2 η1 V(0)),
|z − ẑ| ≤ √(2 γ V(0)/μ).
"""

from __future__ import annotations

import math
import warnings

import numpy as np
import pytest

from eots.analysis.lyapunov import lyapunov
from eots.config.plant import StribeckWarning
from eots.config.presets import load_scenario
from eots.sim.simulate import simulate

ESTIMATION = {"gamma": 0.01, "eta1": 1000.0, "eta2": 100.0, "eta3": 100.0,
              "projection": False}
GAINS = {
    "nftsm": {"kind": "nftsm", "k1": 10.0, "k2": 0.3, "phi1": 2.2, "phi2": 1.5, "k3": 5.0,
              "k4": 50.0, "boundary_layer": {"kind": "tanh", "width": 1e-4},
              "estimation": ESTIMATION},
    "aibsm": {"kind": "aibsm", "c1": 30.0, "c2": 30.0, "lam": 100.0, "k": 0.05,
              "boundary_layer": {"kind": "tanh", "width": 1e-3}, "estimation": ESTIMATION},
}

INITIAL_ERROR = 0.01  # rad
PERIOD = 1 / 0.3  # of the reference, s
DURATION = "10 s"  # three periods


@pytest.fixture(scope="module", params=["nftsm", "aibsm"])
def run(request):
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", StribeckWarning)
        sc = load_scenario("sim-sine", request.param, overrides={
            "duration": DURATION, "initial_angle": f"{INITIAL_ERROR} rad"})
    sc = sc.with_(controller=GAINS[request.param])
    truth = sc.axis.friction
    assert (truth.mu, truth.nu, sc.disturbance.constant) == (1.2, 0.8, 0.5)
    assert not sc.disturbance.sines and sc.disturbance.noise is None
    return sc, simulate(sc)


def test_tracking_error_converges(run) -> None:
    sc, r = run
    err = np.abs(r.error)
    assert err[0] == pytest.approx(INITIAL_ERROR, rel=1e-12)
    second = (r.t >= PERIOD) & (r.t < 2 * PERIOD)
    third = r.t >= 2 * PERIOD
    print(f"{sc.controller.kind}: max |e| over the reference's 2nd period = "
          f"{math.degrees(err[second].max()):.3g}°, 3rd period = "
          f"{math.degrees(err[third].max()):.3g}°")
    assert err[third].max() <= 1e-2 * INITIAL_ERROR
    assert err[third].max() <= 1.05 * err[second].max()  # settled, not growing


def test_estimates_stay_in_the_lyapunov_ball(run) -> None:
    sc, r = run
    est = sc.controller.estimation
    mu, nu, delta = sc.axis.friction.mu, sc.axis.friction.nu, sc.disturbance.constant
    v0 = lyapunov(r)[0]
    balls = {
        "muhat": (mu - r.muhat, math.sqrt(2 * est.eta2 * v0)),
        "nuhat": (nu - r.nuhat, math.sqrt(2 * est.eta3 * v0)),
        "deltahat": (delta - r.deltahat, math.sqrt(2 * est.eta1 * v0)),
        "zhat": (r.bristle - r.zhat, math.sqrt(2 * est.gamma * v0 / mu)),
    }
    for name, (error, radius) in balls.items():
        assert np.all(np.isfinite(error)), name
        print(f"{sc.controller.kind}: max |{name} error| = {np.abs(error).max():.3g} "
              f"≤ {radius:.3g}")
        assert np.abs(error).max() <= radius * (1 + 1e-6), name
