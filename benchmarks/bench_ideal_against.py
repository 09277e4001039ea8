"""One-axis ideal kernel against another commit's, in one process:
`python benchmarks/bench_ideal_against.py DIR [--controller pid]`.

DIR is another commit's ``src`` folder (``mkdir DIR && git archive COMMIT src | tar -x
--strip-components=1 -C DIR``) whose ``run_ideal`` takes the running-measures argument
(since the batch kernel, c68be5e included). Both engines are compiled into this process
from their own sources (see ``bench_azel_against.py`` for why), and ``sim-sine`` (60 s,
h = 1e-4 s) runs on each in alternating order. Printed: whether both end in the same
state (bit for bit), the minimum and 10th-percentile CPU time of each, their ratios,
and the load average.
"""

from __future__ import annotations

import argparse
import os
import warnings
from pathlib import Path

import numpy as np
from bench_azel_against import alternating_rounds

from eots import load_scenario
from eots.config.plant import StribeckWarning
from eots.sim import kernels
from eots.sim.engine import N_LOG, N_PLANT
from eots.sim.packing import pack, pack_steps
from eots.sim.running_metrics import NO_MEASURES


def runner(module, sc, k):
    """One 60 s ideal run of ``k`` (packed ``sc``) on ``module``'s kernel; returns X."""
    h = sc.solver.step
    n, every = round(sc.duration / h), round(sc.solver.log_period / h)
    logs = np.empty((N_LOG + k.state0.size, n // every + 1))

    def run() -> np.ndarray:
        X = np.zeros(N_PLANT + k.state0.size)
        X[N_PLANT:] = k.state0
        module.run_ideal(X, k.plant, k.controller, k.signals,
                         pack_steps(h, n, every, sc.solver.max_rate), logs, NO_MEASURES)
        return X

    return run


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("src", type=Path, help="another commit's src folder")
    parser.add_argument("--controller", default="pid", help="controller kind (default pid)")
    parser.add_argument("--rounds", type=int, default=12, help="rounds (≥ 4)")
    args = parser.parse_args()
    if args.rounds < 4:
        parser.error("--rounds must be at least 4")
    if not (args.src / "eots/sim/engine.py").is_file():
        parser.error(f"{args.src} holds no eots/sim/engine.py")
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", StribeckWarning)
        sc = load_scenario("sim-sine", args.controller)
    k = pack(sc)
    there = kernels._cached_module(k.kind, kernels._importable(k.kind.law), args.src)
    runs = {"here": runner(kernels.kernels_for(k.kind), sc, k),
            str(args.src): runner(there, sc, k)}
    print(f"load average at start {os.getloadavg()[0]:.2f}; compiling or loading 2 kernels")
    ends = [run() for run in runs.values()]
    print(f"same final state: {np.array_equal(*ends)}")
    low, p10 = alternating_rounds(runs, args.rounds)
    here, other = runs
    print(f"sim-sine ideal {args.controller} 60 s, h = {sc.solver.step:g} s, CPU ms over "
          f"{args.rounds} rounds: here {low[here] * 1e3:.1f} (p10 {p10[here] * 1e3:.1f}), "
          f"{other} {low[other] * 1e3:.1f} (p10 {p10[other] * 1e3:.1f})")
    print(f"here / {other}: {low[here] / low[other]:.3f} (min), {p10[here] / p10[other]:.3f} "
          f"(p10); load average at end {os.getloadavg()[0]:.2f}")


if __name__ == "__main__":
    main()
