"""Frequency-response benchmark (issue 12, "Speed"): 30 frequencies of the rig NFTSM loop.

Scenario ``sine`` (paper-2019 axis, true μ = 1.2, ν = 0.8, 1 kHz sampling, 0.01° encoder,
tracking observer, 24 V drive, one-sample delay) with its ``tracking`` NFTSM gains;
disturbance → error at 0.1 N m, 30 log-spaced frequencies from 0.1 to 200 Hz, the default
settle rule (docs/frequency.md §1), on ``--jobs`` worker processes. A one-point warm-up
loads the compiled kernels first, so the time is the sweep's, not numba's.

Prints the wall time, the simulated time, the runs that needed a longer settle, and
writes the Bode plot (the benchmark's figure) to ``--figure``.
The target of the issue is < 20 s on 2 cores with ``--jobs 2``.

    python benchmarks/bench_freqresp.py [--jobs 2] [--figure out/bench_freqresp.png]
"""

from __future__ import annotations

import argparse
import os
import platform
import resource
import time
import warnings
from pathlib import Path

from eots import load_scenario
from eots.analysis.freqresp import DEFAULT_RULE, frequency_response, log_frequencies
from eots.analysis.freqresp.plot import bode

TARGET_S = 20.0


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--jobs", type=int, default=min(2, os.cpu_count() or 1))
    parser.add_argument("--points", type=int, default=30)
    parser.add_argument("--figure", type=Path, default=Path("out/bench_freqresp.png"))
    args = parser.parse_args()
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        scenario = load_scenario("sine", "nftsm")
    frequencies = log_frequencies(0.1, 200.0, args.points)
    frequency_response(scenario, frequencies=[50.0], amplitudes=[0.1])  # warm-up
    start, cpu0 = time.perf_counter(), _cpu()
    (fr,) = frequency_response(scenario, input="disturbance", output="error",
                               frequencies=frequencies, amplitudes=[0.1], jobs=args.jobs)
    wall, cpu = time.perf_counter() - start, _cpu() - cpu0
    simulated = sum(p.duration for p in fr.points)
    longer = [p for p in fr.points
              if p.duration > DEFAULT_RULE.shortest_run(p.frequency) + 1e-3]
    print(f"machine: {platform.processor() or platform.machine()}, {os.cpu_count()} CPUs, "
          f"python {platform.python_version()}")
    print(f"sweep: {args.points} frequencies 0.1–200 Hz, rig NFTSM ('sine'), disturbance → "
          f"error at 0.1 N m, --jobs {args.jobs}")
    print(f"wall time {wall:.2f} s (target < {TARGET_S:g} s: "
          f"{'met' if wall < TARGET_S else 'NOT met'}); CPU {cpu:.2f} s in all processes; "
          f"{simulated:.0f} s simulated; "
          f"{len(longer)} points needed a longer settle; "
          f"{int((~fr.settled).sum())} not settled")
    args.figure.parent.mkdir(parents=True, exist_ok=True)
    bode([fr], title=f"bench_freqresp: rig NFTSM, {args.points} frequencies in {wall:.1f} s "
                     f"(--jobs {args.jobs})").savefig(args.figure, dpi=110)
    print(f"figure: {args.figure}")


def _cpu() -> float:
    """CPU seconds of this process and of its finished children (the pool's workers)."""
    own, kids = resource.getrusage(resource.RUSAGE_SELF), \
        resource.getrusage(resource.RUSAGE_CHILDREN)
    return own.ru_utime + own.ru_stime + kids.ru_utime + kids.ru_stime


if __name__ == "__main__":
    main()
