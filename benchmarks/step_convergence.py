"""Step-size convergence of the engine (docs/model.md §3a.5):
`python benchmarks/step_convergence.py`.

For each scenario, runs the same engine at decreasing steps and prints the largest and
RMS angle deviation from a run at a much finer step, on a common 1 ms log, and the RMS
tracking error of each run. In the ideal loop the trajectory converges (velocity
reversals and the infinite slope of ρ at e2 = 0 limit the order, docs/model.md §3a.5). On the
rig the step only refines the plant between samples, and the quantiser makes the loop
a discontinuous map: a change of one encoder count moves the trajectory, so only the
metrics converge, not the trajectory.
"""

from __future__ import annotations

import warnings

import numpy as np

from eots import load_scenario, simulate

CASES = [
    ("sim-sine", "nftsm", 10.0, [1e-3, 5e-4, 2e-4, 1e-4, 5e-5], 1e-5),
    ("multisine-ideal", "aibsm", 10.0, [1e-3, 5e-4, 2e-4, 1e-4, 5e-5], 1e-5),
    ("step", "nftsm", 2.0, [1e-3, 5e-4, 2.5e-4, 1e-4, 5e-5], 1e-5),
]


def run(scenario: str, controller: str, duration: float, step: float):
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        sc = load_scenario(scenario, controller, overrides={
            "duration": f"{duration} s", "solver": {"step": f"{step} s",
                                                    "log_period": "1e-3 s"}})
        r = simulate(sc)
    return r.angle, np.degrees(np.sqrt(np.mean(r.error ** 2)))


def main() -> None:
    print(f"{'scenario':18s} {'controller':10s} {'step [s]':>9s} {'max |Δθ| [rad]':>15s} "
          f"{'RMS Δθ [rad]':>13s} {'RMS e [deg]':>12s}")
    for scenario, controller, duration, steps, fine in CASES:
        reference, _ = run(scenario, controller, duration, fine)
        for step in [*steps, fine]:
            angle, rms = run(scenario, controller, duration, step)
            d = angle - reference
            print(f"{scenario:18s} {controller:10s} {step:9.1e} {np.abs(d).max():15.3e} "
                  f"{np.sqrt(np.mean(d * d)):13.3e} {rms:12.4e}")


if __name__ == "__main__":
    main()
