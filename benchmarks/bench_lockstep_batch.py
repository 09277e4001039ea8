"""The engine's lockstep rig batch against the same runs one by one (issue 22 item 3):
`python benchmarks/bench_lockstep_batch.py [--runs 64] [--rounds 7]`.

A Monte Carlo family of the ``sine`` preset (60 s, one plant step per 1 ms sample; drawn
μ, ν, J, disturbance amplitudes and noise seeds) through ``simulate_batch`` without traces,
with ``lockstep=True`` (groups of up to ``LANES`` runs, eots.sim.lockstep) and
``lockstep=False`` (each run alone, the batch before lockstep), interleaved ``--rounds``
times, on 1 and 2 threads, for NFTSM (two pow, an exp and a tanh a sample) and PID. Prints
the wall time per run (minimum and median over the rounds, packing included: the same
for both), the ratio per-run / lockstep of the medians, and the load average; checks
that both give the same measures (``==``) for every run.
"""

from __future__ import annotations

import argparse
import os
import statistics
import time
import warnings

from eots import load_scenario
from eots.campaigns import monte_carlo
from eots.sim.batch import simulate_batch


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--runs", type=int, default=64)
    parser.add_argument("--rounds", type=int, default=7)
    args = parser.parse_args()
    warnings.simplefilter("ignore")
    print(f"load average at start {os.getloadavg()[0]:.2f}; {os.cpu_count()} cores; "
          f"{args.runs} runs of 60 s, {args.rounds} rounds")
    print(f"{'controller':10s} {'threads':>7s} {'per run: min / median':>24s} "
          f"{'lockstep: min / median':>24s} {'ratio':>6s}")
    for controller in ("nftsm", "pid"):
        cases = [c.scenario for c in monte_carlo(load_scenario("sine", controller),
                                                 args.runs, seed=3)]
        for threads in (1, 2):
            times: dict[bool, list[float]] = {True: [], False: []}
            simulate_batch(cases[:4], threads=threads)  # load the kernel
            for _ in range(args.rounds):
                measures = {}
                for lockstep in (False, True):
                    start = time.perf_counter()
                    runs = simulate_batch(cases, threads=threads, lockstep=lockstep)
                    times[lockstep].append((time.perf_counter() - start) / args.runs * 1e3)
                    measures[lockstep] = [r.measures for r in runs]
                if measures[True] != measures[False]:
                    raise SystemExit("lockstep and per-run measures differ")
            alone, lock = (statistics.median(times[k]) for k in (False, True))
            print(f"{controller:10s} {threads:7d} {min(times[False]):10.2f} / {alone:6.2f} ms"
                  f" {min(times[True]):10.2f} / {lock:6.2f} ms {alone / lock:6.2f}")
    print(f"load average at end {os.getloadavg()[0]:.2f}")


if __name__ == "__main__":
    main()
