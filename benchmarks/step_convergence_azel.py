"""Step-size convergence of the two-axis scenarios (docs/numerics.md, "Step convergence"):
`python benchmarks/step_convergence_azel.py`.

For ``stab-ship``, ``stab-vehicle`` and ``track-ship`` (rig mode, as the presets run, with
the tracking gains docs/numerics.md measured them with, before the presets took the
stabilization family) with AIBSM and PID, runs the preset at decreasing plant steps and
prints the LOS metrics of each run next to a 1e-5 s run, then the spread of the same
metrics over six noise seeds (disturbance noise, gyros and the rig's seed moved together)
at the preset's step. As on
the single-axis rig the quantiser makes the loop a discontinuous map, so the trajectory
does not converge pointwise: a step is good enough when its metrics sit within the seed
spread of the fine run's. About a minute once numba's cache is warm.

``--controllers nftsm --scenarios stab-ship`` gives the NFTSM spread docs/numerics.md
quotes; ``--ideal`` runs each scenario for 10 s in ideal mode (no drive limit) instead and
prints the largest LOS deviation from the fine run, where the trajectory does converge.
"""

from __future__ import annotations

import argparse
import math
import warnings

import numpy as np

from eots import load_scenario, simulate
from eots.analysis.gimbal_metrics import gimbal_summary
from eots.config.gimbal_scenario import GimbalScenario

SCENARIOS = ("stab-ship", "stab-vehicle", "track-ship")
GAINS = "tracking"
CONTROLLERS = ("aibsm", "pid")
IDEAL_DURATION = 10.0  # s
STEPS = [1e-3, 5e-4, 2.5e-4, 2e-4, 1e-4, 5e-5]
STEPS_QUICK = [1e-3, 2e-4]
FINE = 1e-5
SEEDS = 6


def scenario(name: str, controller: str, step: float, shift: int = 0,
             ideal: bool = False) -> GimbalScenario:
    """The preset at plant step ``step``, every noise seed moved by ``shift``; with
    ``ideal``, in ideal mode for :data:`IDEAL_DURATION`."""
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        d = load_scenario(name, controller, gains=GAINS).model_dump()
    d["solver"]["step"] = step
    d["rig"]["seed"] += shift
    if ideal:
        d["rig"] = {"mode": "ideal", "drive_limit": None}
        d["duration"] = IDEAL_DURATION
    for axis in d["axes"]:
        if axis["gyro"] is not None:
            axis["gyro"]["seed"] += 100 * shift
        if axis["disturbance"].get("noise"):
            axis["disturbance"]["noise"]["seed"] += 100 * shift
    return GimbalScenario.model_validate(d)


def run(sc: GimbalScenario):
    """(Result, LOS RMS el, xel, total and peak total [µrad], isolation el, xel [dB],
    10 ms exposure jitter and drift below 1 Hz, totals [µrad])."""
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        result = simulate(sc)
    m = gimbal_summary(result)
    rms, iso = m["los_rms_urad"], m["isolation_db"]
    return result, (rms["el"], rms["xel"], rms["total"], m["los_peak_urad"]["total"],
                    _nan(iso["el"]), _nan(iso["xel"]),
                    m["jitter_urad"]["exposure"]["10 ms"]["total"], m["drift_urad"]["total"])


def _nan(value: float | None) -> float:
    return math.nan if value is None else value


def rig_study(name: str, controller: str) -> None:
    """Metrics at each step and the seed spread at the preset's step."""
    preset_step = load_step(name)
    print(f"\n{name} {controller} (rig, preset step {preset_step:g} s)")
    print(f"{'step [s]':>9s} {HEAD}")
    for step in [*STEPS, FINE]:
        print(f"{step:9.1e} " + row(run(scenario(name, controller, step))[1]))
    spread = np.array([run(scenario(name, controller, preset_step, k))[1]
                       for k in range(SEEDS)])
    print(f"{'seeds min':>9s} " + row(spread.min(axis=0)))
    print(f"{'seeds max':>9s} " + row(spread.max(axis=0)))
    print(f"{'seeds sd':>9s} " + row(spread.std(axis=0, ddof=1)))


def ideal_study(name: str, controller: str) -> None:
    """Metrics and the largest LOS deviation from the fine run, at each step."""
    print(f"\n{name} {controller} (ideal, {IDEAL_DURATION:g} s)")
    print(f"{'step [s]':>9s} {HEAD} {'max |dLOS|':>11s}")
    fine = run(scenario(name, controller, FINE, ideal=True))[0].signals
    for step in [*STEPS, FINE]:
        result, values = run(scenario(name, controller, step, ideal=True))
        s = result.signals
        dev = max(np.abs(s[k] - fine[k]).max() for k in ("los_el", "los_xel")) * 1e6
        print(f"{step:9.1e} " + row(values) + f" {dev:11.3g}")


HEAD = (f"{'RMS el':>9s} {'RMS xel':>9s} {'RMS total':>10s} {'peak':>9s} "
        f"{'iso el':>7s} {'iso xel':>7s} {'jit 10ms':>9s} {'drift':>8s}  [µrad, dB]")


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--scenarios", default=",".join(SCENARIOS),
                        help=f"comma-separated (default {','.join(SCENARIOS)})")
    parser.add_argument("--controllers", default=",".join(CONTROLLERS),
                        help=f"comma-separated (default {','.join(CONTROLLERS)})")
    parser.add_argument("--quick", action="store_true",
                        help=f"steps {STEPS_QUICK} only (and the fine run)")
    parser.add_argument("--ideal", action="store_true",
                        help=f"ideal mode, {IDEAL_DURATION:g} s, with the trace's deviation")
    args = parser.parse_args()
    if args.quick:
        STEPS[:] = STEPS_QUICK
    study = ideal_study if args.ideal else rig_study
    for name in args.scenarios.split(","):
        for controller in args.controllers.split(","):
            study(name, controller)


def load_step(name: str) -> float:
    """The preset's plant step [s]."""
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        return load_scenario(name).solver.step


def row(values) -> str:
    """One table row of the six metrics."""
    el, xel, total, peak, iso_el, iso_xel, jitter, drift = values
    return (f"{el:9.2f} {xel:9.2f} {total:10.2f} {peak:9.1f} {iso_el:7.2f} {iso_xel:7.2f} "
            f"{jitter:9.3f} {drift:8.2f}")


if __name__ == "__main__":
    main()
