"""Two-axis engine benchmark (issue 8 item 7), run by ``make bench``.

A 60 s two-axis rig run (``stab-ship``, NFTSM on both axes: 1 kHz sampling, gyros, ship
motion) against a 60 s single-axis rig run (``sine``, NFTSM, the same rig), both through
the public ``simulate``, each at its preset's plant step (``sine`` 1e-4 s, ``stab-ship``
2e-4 s, chosen by the step-convergence study of docs/numerics.md). A third row runs
``stab-ship`` at ``sine``'s step: the engine's cost per plant step, two axes against
one. Compilation is excluded: one short run of each first loads or compiles the kernels.
Printed: the median wall time and CPU time of ``--runs`` warm runs each, the time of the
compiled kernel alone (``simulate`` minus packing and building the Result), their
ratios, and the load average.
The two runs alternate, and the verdict takes the median of each round's CPU-time ratio:
on a shared machine the load drifts between rounds, and a ratio of two medians taken one
after the other carries that drift. The issue's target is a ratio of at most 2.5.
"""

from __future__ import annotations

import argparse
import math
import os
import statistics
import time
import warnings

import numpy as np

from eots import load_scenario, simulate
from eots.config.plant import StribeckWarning
from eots.sim import engine, engine_azel
from eots.sim.engine import N_LOG, N_PLANT
from eots.sim.engine_azel import AXIS_COLUMNS, AZEL_SHARED_COLUMNS, N_AZEL
from eots.sim.packing import pack, pack_rig, pack_steps
from eots.sim.packing_azel import pack_azel, pack_azel_rig
from eots.sim.running_metrics import NO_MEASURES
from eots.sim.simulate import CoarseEncoderWarning

TARGET_RATIO = 2.5


def scenarios(duration: float):
    """(single-axis sine, two-axis stab-ship, stab-ship at sine's step), NFTSM, rig mode,
    ``duration`` seconds."""
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", StribeckWarning)
        single = load_scenario("sine", "nftsm").with_(duration=duration)
        double = load_scenario("stab-ship", "nftsm")
    double = double.model_copy(update={"duration": duration})
    equal = double.model_copy(update={"solver": double.solver.model_copy(
        update={"step": single.solver.step})})
    return single, double, equal


def timed(fn) -> tuple[float, float]:
    """Wall and CPU seconds of one call."""
    w0, c0 = time.perf_counter(), time.process_time()
    fn()
    return time.perf_counter() - w0, time.process_time() - c0


def alternated(one, two, runs: int) -> tuple[float, float, float, float, float]:
    """``runs`` rounds of one(), two(): median wall and CPU seconds of each, and the median
    of the rounds' CPU-time ratios two / one."""
    rounds = [(*timed(one), *timed(two)) for _ in range(runs)]
    w1, c1, w2, c2 = (statistics.median(r[i] for r in rounds) for i in range(4))
    return w1, c1, w2, c2, statistics.median(r[3] / r[1] for r in rounds)


def single_kernel(sc):
    """The single-axis rig kernel alone, inputs packed once."""
    k = pack(sc)
    ts = sc.rig.sample_period
    substeps = max(1, math.ceil(ts / sc.solver.step - 1e-9))
    n = round(sc.duration / ts)
    h = ts / substeps
    every = round(sc.solver.log_period / h)
    steps = pack_steps(h, n, every, sc.solver.max_rate)
    rig = pack_rig(sc.rig, sc.controller_model, substeps, n)
    logs = np.empty((N_LOG + len(k.kind.states), n * substeps // every + 1))
    def run():
        X = np.zeros(N_PLANT + len(k.kind.states))
        X[N_PLANT:] = k.state0
        engine.run_rig(X, k.plant, k.controller, k.signals, steps, rig, logs, NO_MEASURES)

    return run


def double_kernel(sc):
    """The two-axis rig kernel alone, inputs packed once."""
    k = pack_azel(sc)
    n_c = len(k.kind.states)
    ts = sc.rig.sample_period
    substeps = max(1, math.ceil(ts / sc.solver.step - 1e-9))
    n = round(sc.duration / ts)
    h = ts / substeps
    every = round(sc.solver.log_period / h)
    steps = pack_steps(h, n, every, sc.solver.max_rate)
    rig_a, rig_e, sensors = pack_azel_rig(sc, substeps, n)
    rows = len(AZEL_SHARED_COLUMNS) + 2 * (len(AXIS_COLUMNS) + n_c)
    logs = np.empty((rows, n * substeps // every + 1))
    def run():
        X = np.zeros(N_AZEL + 2 * n_c)
        X[8] = 1.0
        X[N_AZEL:] = k.state0
        engine_azel.run_azel_rig(X, k.plant, k.controllers, k.signals, steps, rig_a, rig_e,
                                 sensors, logs)

    return run


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--runs", type=int, default=5, help="warm runs per timing (≥ 3)")
    parser.add_argument("--duration", type=float, default=60.0, help="simulated seconds")
    args = parser.parse_args()
    if args.runs < 3:
        parser.error("--runs must be at least 3")
    warnings.simplefilter("ignore", CoarseEncoderWarning)

    print(f"two-axis engine benchmark — {os.cpu_count()} CPUs; load average at start "
          f"{os.getloadavg()[0]:.2f} (other work on the machine inflates wall times)")
    t0 = time.perf_counter()
    for sc in scenarios(0.01):
        simulate(sc)
    print(f"first call (compile or load the numba cache): {time.perf_counter() - t0:.1f} s")

    single, double, equal = scenarios(args.duration)
    rows = []
    for what, one, two in (
            ("simulate", lambda: simulate(single), lambda: simulate(double)),
            ("kernel alone", single_kernel(single), double_kernel(double)),
            ("equal steps", lambda: simulate(single), lambda: simulate(equal))):
        rows.append((what, *alternated(one, two, args.runs)))

    print(f"\n{args.duration:g} s rig runs, NFTSM, medians of {args.runs} warm runs; plant "
          f"steps {single.solver.step:g} s (sine) and {double.solver.step:g} s (stab-ship), "
          f"'equal steps': stab-ship at {equal.solver.step:g} s:")
    print(f"{'':14s} {'sine (1 axis)':>22s} {'stab-ship (2 axes)':>22s} {'ratio':>14s}")
    print(f"{'':14s} {'wall ms':>10s} {'cpu ms':>11s} {'wall ms':>10s} {'cpu ms':>11s} "
          f"{'wall':>6s} {'cpu':>7s} {'rounds':>7s}")
    for what, w1, c1, w2, c2, ratio in rows:
        print(f"{what:14s} {w1 * 1e3:10.1f} {c1 * 1e3:11.1f} {w2 * 1e3:10.1f} {c2 * 1e3:11.1f} "
              f"{w2 / w1:6.2f} {c2 / c1:7.2f} {ratio:7.2f}")
    ratio = rows[0][-1]
    verdict = "met" if ratio <= TARGET_RATIO else "NOT met"
    print(f"\ntwo-axis / single-axis (simulate, preset steps, median of the rounds' CPU-time "
          f"ratios): {ratio:.2f}x; target ≤ {TARGET_RATIO:g}x: {verdict}")
    print(f"per plant step (equal steps): {rows[2][-1]:.2f}x")
    print(f"load average at end: {os.getloadavg()[0]:.2f}")


if __name__ == "__main__":
    main()
