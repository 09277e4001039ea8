"""Step-size convergence of the two-axis scenarios (docs/numerics.md, "Step convergence"):
`python benchmarks/step_convergence_azel.py`.

For ``stab-ship``, ``stab-vehicle`` and ``track-ship`` (rig mode, as the presets run) with
AIBSM and PID, runs the preset at decreasing plant steps and prints the LOS metrics of
each run next to a 1e-5 s run, then the spread of the same metrics over six noise seeds
(disturbance noise, gyros and the rig's seed moved together) at the preset's step. As on
the single-axis rig the quantiser makes the loop a discontinuous map, so the trajectory
does not converge pointwise: a step is good enough when its metrics sit within the seed
spread of the fine run's. About a minute once numba's cache is warm.
"""

from __future__ import annotations

import argparse
import warnings

import numpy as np

from eots import load_scenario, simulate
from eots.analysis.gimbal_metrics import gimbal_summary
from eots.config.gimbal_scenario import GimbalScenario

CASES = [("stab-ship", "aibsm"), ("stab-ship", "pid"), ("stab-vehicle", "aibsm"),
         ("stab-vehicle", "pid"), ("track-ship", "aibsm"), ("track-ship", "pid")]
STEPS = [1e-3, 5e-4, 2.5e-4, 2e-4, 1e-4, 5e-5]
FINE = 1e-5
SEEDS = 6


def scenario(name: str, controller: str, step: float, shift: int = 0) -> GimbalScenario:
    """The preset at plant step ``step``, every noise seed moved by ``shift``."""
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        d = load_scenario(name, controller).model_dump()
    d["solver"]["step"] = step
    d["rig"]["seed"] += shift
    for axis in d["axes"]:
        axis["gyro"]["seed"] += 100 * shift
        if axis["disturbance"].get("noise"):
            axis["disturbance"]["noise"]["seed"] += 100 * shift
    return GimbalScenario.model_validate(d)


def metrics(sc: GimbalScenario) -> tuple[float, float, float, float]:
    """LOS RMS el, xel, total and peak total [µrad]."""
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        m = gimbal_summary(simulate(sc))
    rms = m["los_rms_urad"]
    return rms["el"], rms["xel"], rms["total"], m["los_peak_urad"]["total"]


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.parse_args()
    head = f"{'RMS el':>9s} {'RMS xel':>9s} {'RMS total':>10s} {'peak':>9s}  [µrad]"
    for name, controller in CASES:
        preset_step = load_step(name)
        print(f"\n{name} {controller} (preset step {preset_step:g} s)")
        print(f"{'step [s]':>9s} {head}")
        for step in [*STEPS, FINE]:
            print(f"{step:9.1e} " + row(metrics(scenario(name, controller, step))))
        spread = np.array([metrics(scenario(name, controller, preset_step, k))
                           for k in range(SEEDS)])
        print(f"{'seeds sd':>9s} " + row(spread.std(axis=0, ddof=1)))


def load_step(name: str) -> float:
    """The preset's plant step [s]."""
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        return load_scenario(name).solver.step


def row(values) -> str:
    """One table row of the four metrics."""
    el, xel, total, peak = values
    return f"{el:9.2f} {xel:9.2f} {total:10.2f} {peak:9.1f}"


if __name__ == "__main__":
    main()
