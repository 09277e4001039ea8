"""The sliding time measured in closed loop matches docs/model.md §4's closed form within 2 %.

Each run starts on s = 0 (yd ≡ 0, e2(0) = −((e1 + k1 e1^φ1)/k2)^(1/φ2)), with the docs/model.md
§4 example surface (k1 = 2, k2 = 0.05, φ1 = 2.2, φ2 = 1.6), k3 = 5, k4 = 50, sgn(s),
the paper's adaptive law, and a plant the controller does not know exactly (μ = 1.2,
ν = 0.8, Δ = 0.5 N m): the sgn term keeps s at 0, so e1 follows the sliding dynamics.
Ideal loop, h = 1e-5 s. |e1| → 0 only asymptotically in a sampled log, so the time to
reach |e1| = ε is compared with the closed form taken from |e1(0)| to ε.
"""

from __future__ import annotations

import numpy as np
import pytest

from eots.analysis.bounds import first_time_within, sliding_time
from eots.config.controllers import NFTSMGains
from eots.config.rig import Rig, Solver
from eots.config.scenario import Scenario
from eots.config.signals import Disturbance, StepReference
from eots.sim.simulate import simulate

K1, K2, PHI1, PHI2 = 2.0, 0.05, 2.2, 1.6
STEP = 1e-5


def on_surface_run(axis, e1_0: float):
    e2_0 = -(((e1_0 + K1 * e1_0**PHI1) / K2) ** (1 / PHI2))
    duration = round(1.2 * sliding_time(K1, K2, PHI1, PHI2, e1_0), 3) + 1e-3
    sc = Scenario(axis=axis.with_friction(mu=1.2, nu=0.8),
                  controller=NFTSMGains(k1=K1, k2=K2, phi1=PHI1, phi2=PHI2, k3=5.0, k4=50.0),
                  reference=StepReference(amplitude=0.0), disturbance=Disturbance(constant=0.5),
                  rig=Rig(mode="ideal"), solver=Solver(step=STEP, log_period=STEP),
                  duration=duration, initial_angle=e1_0, initial_rate=e2_0)
    return simulate(sc)


@pytest.mark.parametrize("e1_0", [0.3, 0.01])
def test_measured_sliding_time_matches_closed_form(paper_axis, e1_0: float) -> None:
    r = on_surface_run(paper_axis, e1_0)
    assert abs(r.sliding[0]) < 1e-12
    assert np.abs(r.sliding).max() < 1e-3 * e1_0  # stays on s = 0 (sgn chatter ~ ρ k3 h)
    total = sliding_time(K1, K2, PHI1, PHI2, e1_0)
    for fraction in (1e-2, 1e-4):
        eps = fraction * e1_0
        measured = first_time_within(r.t, r.error, eps)
        predicted = sliding_time(K1, K2, PHI1, PHI2, e1_0, e1_end=eps)
        print(f"e1(0) = {e1_0} rad to {eps:.2g} rad: measured {measured:.6f} s, closed form "
              f"{predicted:.6f} s ({measured / predicted - 1:+.2e}); to rest {total:.6f} s")
        assert measured == pytest.approx(predicted, rel=0.02)
