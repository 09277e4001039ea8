"""Campaign throughput (issue 13): `python benchmarks/bench_campaign.py`, run by `make bench`.

Measured in one run, on one machine, for the Monte Carlo of the ``sine`` preset (rig,
NFTSM, 60 s, 1 kHz, 600 000 plant steps per run):

- the whole command ``eots campaign montecarlo sine --runs N --processes 2`` in a fresh
  process (wall time including start-up, import and numba's cache load): runs/s against
  the target of 100 runs/s for N = 1000;
- in this process, the same cases three ways: one ``simulate`` + measures after another
  (the baseline, ratio 1.00), the batch kernel on one thread, and on two threads; the
  batch's measures are checked equal (``==``) to the baseline's.
"""

from __future__ import annotations

import argparse
import os
import subprocess
import sys
import time
import warnings
from pathlib import Path

from eots import load_scenario
from eots.campaigns import evaluate, monte_carlo
from eots.campaigns.objective import evaluate_batch

TARGET_RUNS_PER_S = 100.0
EOTS = str(Path(sys.executable).with_name("eots"))


def command_wall(runs: int, duration: str, processes: int) -> float:
    """Wall time of the whole campaign command in a fresh process (start-up included)."""
    start = time.perf_counter()
    subprocess.run([EOTS, "-q", "campaign", "montecarlo", "sine", "--runs", str(runs),
                    "--duration", duration, "--processes", str(processes)],
                   check=True, stdout=subprocess.DEVNULL)
    return time.perf_counter() - start


def in_process(runs: int, duration: str) -> list[tuple[str, float]]:
    """Seconds for the same cases: serial simulate, batch on 1 and on 2 threads."""
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        base = load_scenario("sine", "nftsm", overrides={"duration": duration})
        cases = [c.scenario for c in monte_carlo(base, runs, seed=0)]
        evaluate_batch(cases[:2], threads=2)  # compile / load the kernels
        evaluate(cases[0])
        timings = []
        start = time.perf_counter()
        serial = [evaluate(c) for c in cases]
        timings.append(("simulate + measures, one after another", time.perf_counter() - start))
        for threads in (1, 2):
            start = time.perf_counter()
            batch = evaluate_batch(cases, threads=threads)
            timings.append((f"batch kernel, {threads} thread(s)", time.perf_counter() - start))
            if batch != serial:
                raise SystemExit("the batch's measures differ from the single runs'")
    return timings


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--runs", type=int, default=200,
                        help="runs of the campaign command (bench_targets.py times 1000)")
    parser.add_argument("--in-process-runs", type=int, default=40)
    parser.add_argument("--duration", default="60 s")
    args = parser.parse_args()
    print(f"load average {os.getloadavg()[0]:.2f}; cores {os.cpu_count()}")
    rows = in_process(args.in_process_runs, args.duration)
    base = rows[0][1]
    print(f"\n{args.in_process_runs} runs of sine ({args.duration}), in this process:")
    for name, seconds in rows:
        print(f"  {name:42s} {seconds:8.3f} s  {args.in_process_runs / seconds:7.1f} runs/s"
              f"  ratio {seconds / base:5.2f}")
    wall = command_wall(args.runs, args.duration, 2)
    rate = args.runs / wall
    verdict = "met" if rate >= TARGET_RUNS_PER_S else f"missed by {TARGET_RUNS_PER_S / rate:.1f}x"
    print(f"\neots campaign montecarlo sine --runs {args.runs} --processes 2: {wall:.1f} s wall, "
          f"{rate:.1f} runs/s (target ≥ {TARGET_RUNS_PER_S:g}: {verdict})")
    print(f"load average {os.getloadavg()[0]:.2f}")


if __name__ == "__main__":
    main()
