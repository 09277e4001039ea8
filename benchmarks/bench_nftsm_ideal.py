"""NFTSM ideal loop with ``[solver.refine]`` against its targets (issue 13 item 2).

Run: `python benchmarks/bench_nftsm_ideal.py [--check]`.

60 s of ``sim-sine`` (ideal loop) with NFTSM at the docs/model.md §3 starting gains
(``SPEC_NFTSM`` of bench_engine.py). Prints, for fixed steps and for refined runs
(docs/numerics.md "NFTSM ideal: refinement at e2 = 0"): the steps taken (base steps plus
the substeps of refined steps), the RMS and largest angle deviation from a fixed-step
reference of the same engine at h = 1e-5 s on the 1 ms log, and the wall time of
``simulate`` (median of ``--runs`` warm runs) against the target of ≤ 0.5 s at
≤ 1e-6 rad. The machine is shared: the load average is printed, and every time is also
given relative to the fixed h = 2.5e-5 s run measured in the same process (the step
that meets the deviation target without refinement). The PID + friction feed-forward
loop at h = 1 ms (target ≤ 20 ms at ≤ 1e-6 rad) is timed for comparison.
"""

from __future__ import annotations

import argparse
import os
import statistics
import sys
import time
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent))

from bench_engine import PID_FF, SPEC_NFTSM, rms, scenario

from eots import simulate

REFERENCE_STEP = 1e-5
TARGET_TIME, TARGET_DEVIATION = 0.5, 1e-6
PID_TARGET_TIME = 20e-3
BASELINE_STEP = 2.5e-5
# (step, rate_error_below [rad/s], substeps); None: fixed step
CASES = [
    (1e-4, None), (5e-5, None), (BASELINE_STEP, None),
    (1e-4, (1e-9, 4)), (1e-4, (3e-9, 4)), (1e-4, (3e-9, 5)),
    (2e-4, (3e-9, 8)), (2e-4, (1e-8, 8)), (2e-4, (1e-8, 10)),
]


def refined_scenario(gains, step: float, refine):
    sc = scenario(gains, step)
    if refine is None:
        return sc
    below, substeps = refine
    return sc.with_(solver={"step": step, "log_period": 1e-3,
                           "refine": {"rate_error_below": below, "substeps": substeps}})


def steps_taken(sc) -> int:
    """Base steps plus the extra substeps of refined steps (one run)."""
    n = round(sc.duration / sc.solver.step)
    if sc.solver.refine is None:
        return n
    return n + simulate(sc).meta["refined_steps"] * (sc.solver.refine.substeps - 1)


def wall(sc, runs: int) -> tuple[float, np.ndarray]:
    """Median wall time of ``simulate(sc)`` over ``runs`` runs, and the angle."""
    times = []
    for _ in range(runs):
        t0 = time.perf_counter()
        result = simulate(sc)
        times.append(time.perf_counter() - t0)
    return statistics.median(times), result.angle


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--runs", type=int, default=5, help="warm runs per timing")
    parser.add_argument("--check", action="store_true",
                        help="also compare the reference with h = 5e-6 s (12e6 steps)")
    args = parser.parse_args()
    print(f"load average at start: {os.getloadavg()[0]:.2f} ({os.cpu_count()} CPUs)")
    t0 = time.perf_counter()
    for gains in (SPEC_NFTSM, PID_FF):
        simulate(scenario(gains, 1e-3, 0.01))
    print(f"first calls (compile or load the numba cache): {time.perf_counter() - t0:.1f} s")

    t_ref, reference = wall(scenario(SPEC_NFTSM, REFERENCE_STEP), 1)
    print(f"reference: h = {REFERENCE_STEP:g} s, {round(60 / REFERENCE_STEP)} steps, "
          f"{t_ref:.2f} s")
    if args.check:
        _, finer = wall(scenario(SPEC_NFTSM, REFERENCE_STEP / 2), 1)
        print(f"  its own convergence: vs h = {REFERENCE_STEP / 2:g} s RMS "
              f"{rms(finer, reference):.2e} rad, max {np.abs(finer - reference).max():.2e} rad")

    print(f"\n{'method':34s} {'step [s]':>9s} {'steps taken':>12s} {'RMS dev [rad]':>14s} "
          f"{'max dev [rad]':>14s} {'time [s]':>9s} {'/ fixed 2.5e-5':>15s}  target")
    rows = []
    for step, refine in CASES:
        sc = refined_scenario(SPEC_NFTSM, step, refine)
        t, angle = wall(sc, args.runs if step >= 5e-5 or refine else 3)
        rows.append((step, refine, steps_taken(sc), rms(angle, reference),
                     float(np.abs(angle - reference).max()), t))
    baseline = next(r[5] for r in rows if r[0] == BASELINE_STEP and r[1] is None)
    for step, refine, n, dev, worst, t in rows:
        method = ("fixed step" if refine is None else
                  f"refine |e2| < {refine[0]:g} rad/s, m = {refine[1]}")
        ok = "met" if t <= TARGET_TIME and dev <= TARGET_DEVIATION else "-"
        print(f"{method:34s} {step:9.2g} {n:12d} {dev:14.2e} {worst:14.2e} {t:9.3f} "
              f"{t / baseline:15.2f}  {ok}")
    t_pid, _ = wall(scenario(PID_FF, 1e-3), 3 * args.runs)
    print(f"\npid + friction ff, fixed h = 1e-3 s: {t_pid * 1e3:.1f} ms "
          f"(target ≤ {PID_TARGET_TIME * 1e3:.0f} ms)")
    print(f"load average at end: {os.getloadavg()[0]:.2f}")


if __name__ == "__main__":
    main()
