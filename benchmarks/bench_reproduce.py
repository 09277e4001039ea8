"""Warm ``eots reproduce`` benchmark (issue 22 item 4: the 35-run reproduce ≤ 8 s warm).

Runs ``eots reproduce --out DIR --force`` once to warm numba's cache and the OS file
cache, then ``--runs`` more times as fresh processes, and prints each run's wall time and
CPU time (user + system of the command and its worker processes), their medians, the
phases ``metrics.json`` records (``meta.phases``), the target and the load average
before and after. On a shared machine the wall time moves with the load; the CPU time
moves less. Usage: ``python benchmarks/bench_reproduce.py [--runs N] [--jobs N]``.
"""

from __future__ import annotations

import argparse
import json
import os
import resource
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

TARGET_S = 8.0


def _child_cpu() -> float:
    usage = resource.getrusage(resource.RUSAGE_CHILDREN)
    return usage.ru_utime + usage.ru_stime


def _load() -> str:
    return " ".join(f"{x:.2f}" for x in os.getloadavg())


def run_once(out: Path, jobs: int | None) -> tuple[float, float, dict]:
    """(wall s, CPU s, meta.phases) of one ``eots reproduce`` in a fresh process."""
    command = [sys.executable, "-m", "eots.cli.main", "reproduce", "--out", str(out), "--force"]
    if jobs is not None:
        command += ["--jobs", str(jobs)]
    cpu = _child_cpu()
    start = time.perf_counter()
    subprocess.run(command, capture_output=True, check=True)
    wall = time.perf_counter() - start
    meta = json.loads((out / "metrics.json").read_text())["meta"]
    return wall, _child_cpu() - cpu, meta["phases"]


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--runs", type=int, default=3, help="timed runs after the warm-up")
    parser.add_argument("--jobs", type=int, default=None, help="eots reproduce --jobs")
    args = parser.parse_args()
    print(f"load average before: {_load()}")
    with tempfile.TemporaryDirectory() as tmp:
        out = Path(tmp) / "out"
        wall, cpu, _ = run_once(out, args.jobs)
        print(f"warm-up: wall {wall:.1f} s, CPU {cpu:.1f} s")
        walls, cpus = [], []
        for i in range(args.runs):
            wall, cpu, phases = run_once(out, args.jobs)
            walls.append(wall)
            cpus.append(cpu)
            print(f"run {i + 1}: wall {wall:.1f} s, CPU {cpu:.1f} s (user + sys, workers "
                  f"included), phases {phases}, load {_load()}")
    wall, cpu = statistics.median(walls), statistics.median(cpus)
    verdict = "met" if wall <= TARGET_S else "missed"
    print(f"median: wall {wall:.1f} s, CPU {cpu:.1f} s; target wall ≤ {TARGET_S:g} s: {verdict}")
    print(f"load average after: {_load()}")


if __name__ == "__main__":
    main()
