"""The friction observer's explicit step limit against where runs diverge
(docs/decisions.md "Observer step limit"): `python benchmarks/observer_step_limit.py`.

sim-sine, AIBSM with the paper's gains, 0.1 s, ideal loop: for each solver step, γ is
swept upward and each run reports ok or the time it diverged. The table compares the
first γ that diverged with the γ at RK4's imaginary-axis bound ω_n h = 2√2 and at the
limit eots enforces, ω_n h = 2.5 (ω_n = σ0 √(γ μ̂0)/J at rest, eots.config.stability).
Scenarios are copied without validation so that γ beyond the limit can be run at all.
"""

from __future__ import annotations

import math
import warnings

import numpy as np

from eots import load_scenario, simulate
from eots.config.stability import RK4_MARGIN
from eots.sim.simulate import SimulationDiverged

SWEEPS = {1e-4: np.arange(1.2, 2.25, 0.1), 5e-5: np.arange(4.5, 8.6, 0.5),
          2e-5: np.arange(30.0, 50.1, 2.5)}


def run(step: float, gamma: float) -> float | None:
    """Divergence time (s), or None when the 0.1 s run finishes."""
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        sc = load_scenario("sim-sine", "aibsm", gains="paper",
                           overrides={"duration": "0.1 s", "solver": {"step": f"{step} s"}})
    est = sc.controller.estimation.model_copy(update={"gamma": float(gamma)})
    sc = sc.model_copy(update={"controller": sc.controller.model_copy(
        update={"estimation": est})})
    try:
        simulate(sc)
    except SimulationDiverged as exc:
        return exc.time
    return None


def main() -> None:
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        model = load_scenario("sim-sine", "aibsm", gains="paper").controller_model
    rate = model.friction.sigma0 / model.motor.inertia  # ω_n / √γ at rest, μ̂0 = 1
    print("| h | γ at 2√2 (RK4) | γ at 2.5 (limit) | first γ that diverged |")
    print("|---|---|---|---|")
    for step, gammas in SWEEPS.items():
        first = next((g for g in gammas if run(step, g) is not None), math.nan)
        rk4 = (2 * math.sqrt(2) / (rate * step)) ** 2
        limit = (RK4_MARGIN / (rate * step)) ** 2
        print(f"| {step:g} s | {rk4:.3g} | {limit:.3g} | {first:.3g} |")


if __name__ == "__main__":
    main()
