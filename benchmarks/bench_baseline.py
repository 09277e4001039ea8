"""Speed now vs an older commit, in one run: `python benchmarks/bench_baseline.py --commit C`.

The run time of these cases must stay within 5 % of the commit before each engine
restructuring (issue 8: d96ddee; the one-engine rework: 3d259e0, the default). The ideal
PID run at h = 1 ms is the case most sensitive to a per-step overhead such as the law's
indirect call. The older commit's ``src`` is extracted with
``git archive`` into ``build/bench-COMMIT`` (kept, so that its numba cache survives
between runs) and timed in a subprocess of this same Python (same numba, same machine),
through the public ``load_scenario`` / ``simulate`` both commits have; the current
``src`` in another. On this shared machine the speed drifts by up to ±30 % within
seconds, inside one process as much as between processes (a 30 s series of one run gave
82-149 ms), so the two processes stay up and take turns run by run: each round times
every case once on each commit, the order alternating between rounds, and the verdict
is the median over the rounds of each case's ratio now / old, with its interquartile
range; the ratio of the two commits' fastest runs is printed beside it (the machine's slow
phases leave the minima alone). A two-axis 60 s rig run (``stab-ship`` at its preset step)
is timed by the same rounds, as a ratio to the single-axis ``sine`` rig run (target ≤ 2.5×).
"""

from __future__ import annotations

import argparse
import json
import os
import statistics
import subprocess
import sys
import tarfile
from io import BytesIO
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
CASES = {"sim-sine ideal nftsm 60 s": ("sim-sine", "nftsm", {}),
         "sim-sine ideal pid 60 s": ("sim-sine", "pid", {}),
         "sim-sine ideal pid h = 1 ms 60 s": ("sim-sine", "pid", {"solver": {"step": "1 ms"}}),
         "sine rig nftsm 60 s": ("sine", "nftsm", {}),
         "multisine rig aibsm 60 s": ("multisine", "aibsm", {}),
         "stab-ship rig aibsm 60 s (two axes)": ("stab-ship", "aibsm", {})}
SINGLE_RIG = "sine rig nftsm 60 s"
TWO_AXIS = "stab-ship rig nftsm 60 s (two axes)"
MAX_SLOWDOWN = 1.05
TARGET_RATIO = 2.5
# A timing server: loads (compiles) every case, says "ready", then answers each case
# name read from stdin with the CPU seconds of one simulate() of it.
SERVER = r"""
import json, sys, time, warnings
warnings.simplefilter("ignore")
from eots import load_scenario, simulate
cases = {name: load_scenario(s, c, overrides=o)
         for name, (s, c, o) in json.loads(sys.argv[1]).items()}
for sc in cases.values():
    simulate(sc)
print("ready", flush=True)
for line in sys.stdin:
    t = time.process_time(); simulate(cases[line.strip()])
    print(time.process_time() - t, flush=True)
"""


class Timer:
    """A timing server on ``src``'s eots."""

    def __init__(self, src: Path, cases: dict) -> None:
        env = dict(os.environ, PYTHONPATH=str(src))
        env.pop("NUMBA_CACHE_DIR", None)
        self.process = subprocess.Popen([sys.executable, "-c", SERVER, json.dumps(cases)],
                                        env=env, stdin=subprocess.PIPE,
                                        stdout=subprocess.PIPE, text=True)
        if self.process.stdout.readline().strip() != "ready":
            raise SystemExit(f"the timing server on {src} failed to start")

    def time(self, case: str) -> float:
        """CPU seconds of one run of ``case``."""
        self.process.stdin.write(case + "\n")
        self.process.stdin.flush()
        return float(self.process.stdout.readline())

    def close(self) -> None:
        self.process.stdin.close()
        self.process.wait()


def extract(commit: str) -> Path:
    """``commit``'s ``src`` under ``build/bench-COMMIT`` (extracted once)."""
    folder = ROOT / "build" / f"bench-{commit}"
    if not (folder / "src").is_dir():
        blob = subprocess.run(["git", "-C", str(ROOT), "archive", commit, "src"],
                              capture_output=True, check=True).stdout
        with tarfile.open(fileobj=BytesIO(blob)) as tar:
            tar.extractall(folder, filter="data")
    return folder / "src"


def rounds(old: Timer, new: Timer, count: int) -> list[dict[str, tuple[float, float]]]:
    """``count`` rounds of (old, new) CPU seconds per case, the order alternating."""
    out = []
    for k in range(count):
        row = {}
        for case in CASES:
            if k % 2:
                n, o = new.time(case), old.time(case)
            else:
                o, n = old.time(case), new.time(case)
            row[case] = (o, n)
        row[TWO_AXIS] = (new.time(SINGLE_RIG), new.time(TWO_AXIS))
        out.append(row)
    return out


def quartiles(values: list[float]) -> tuple[float, float, float]:
    q1, q2, q3 = statistics.quantiles(values, n=4)
    return q1, q2, q3


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--commit", default="3d259e0", help="the older commit (default 3d259e0)")
    parser.add_argument("--rounds", type=int, default=15, help="rounds (≥ 4, default 15)")
    args = parser.parse_args()
    if args.rounds < 4:
        parser.error("--rounds must be at least 4")
    print(f"load average {os.getloadavg()[0]:.2f} {os.getloadavg()[1]:.2f}; starting the "
          f"timing servers ({args.commit} and now; a first start compiles)")
    old = Timer(extract(args.commit), CASES)
    new = Timer(ROOT / "src", {**CASES, TWO_AXIS: ("stab-ship", "nftsm", {})})
    try:
        table = rounds(old, new, args.rounds)
    finally:
        old.close()
        new.close()
    print(f"\n{args.rounds} rounds, CPU time of one run; ratio now / {args.commit}: median over "
          f"the rounds and its quartiles (target ≤ {MAX_SLOWDOWN:g})")
    print(f"{'case':40s} {args.commit:>10s} {'now':>10s} {'ratio':>7s} {'q1-q3':>13s} "
          f"{'ratio of the minima':>20s}")
    for case in CASES:
        o = statistics.median(r[case][0] for r in table)
        n = statistics.median(r[case][1] for r in table)
        q1, q2, q3 = quartiles([r[case][1] / r[case][0] for r in table])
        fastest = min(r[case][1] for r in table) / min(r[case][0] for r in table)
        flag = "" if q2 <= MAX_SLOWDOWN else "  SLOWER"
        print(f"{case:40s} {o * 1e3:8.1f}ms {n * 1e3:8.1f}ms {q2:7.3f} {q1:6.3f}-{q3:.3f} "
              f"{fastest:20.3f}{flag}")
    q1, q2, q3 = quartiles([r[TWO_AXIS][1] / r[TWO_AXIS][0] for r in table])
    print(f"\ntwo-axis stab-ship rig 60 s (preset step) / single-axis sine rig 60 s, now: "
          f"{q2:.2f}x (q1-q3 {q1:.2f}-{q3:.2f}; target ≤ {TARGET_RATIO:g}x)")
    print(f"load average {os.getloadavg()[0]:.2f} at the end")


if __name__ == "__main__":
    main()
