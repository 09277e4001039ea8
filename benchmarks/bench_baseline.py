"""Single-axis speed now vs an older commit, in one run: `python benchmarks/bench_baseline.py`.

Issue 8 item 7: the single-axis benchmarks must not slow down by more than 5 % with the
registry/records/two-axis engine. The older commit's ``src`` is extracted with
``git archive`` into a temporary folder and timed in a subprocess of this same Python
(same numba, same machine, same minute), through the public ``load_scenario`` /
``simulate`` both commits have. Prints the median wall time of each case at both
commits and their ratio, and the load average; a two-axis 60 s rig run is timed too,
as a ratio to the single-axis rig run (target ≤ 2.5×).
"""

from __future__ import annotations

import argparse
import json
import os
import subprocess
import sys
import tarfile
import tempfile
from io import BytesIO
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
CASES = {"sim-sine ideal nftsm 60 s": ("sim-sine", "nftsm"),
         "sim-sine ideal pid 60 s": ("sim-sine", "pid"),
         "sine rig nftsm 60 s": ("sine", "nftsm"),
         "multisine rig aibsm 60 s": ("multisine", "aibsm")}
TIMER = r"""
import json, statistics, sys, time, warnings
warnings.simplefilter("ignore")
from eots import load_scenario, simulate
runs, cases = int(sys.argv[1]), json.loads(sys.argv[2])
out = {}
for name, (scenario, controller) in cases.items():
    sc = load_scenario(scenario, controller)
    simulate(sc)  # compile or load from cache
    times = []
    for _ in range(runs):
        t = time.perf_counter(); simulate(sc); times.append(time.perf_counter() - t)
    out[name] = statistics.median(times)
print(json.dumps(out))
"""


def timings(src: Path, runs: int, cases: dict) -> dict[str, float]:
    env = dict(os.environ, PYTHONPATH=str(src))
    env.pop("NUMBA_CACHE_DIR", None)
    done = subprocess.run([sys.executable, "-c", TIMER, str(runs), json.dumps(cases)],
                          env=env, capture_output=True, text=True, check=True)
    return json.loads(done.stdout.strip().splitlines()[-1])


def extract(commit: str, folder: Path) -> Path:
    blob = subprocess.run(["git", "-C", str(ROOT), "archive", commit, "src"],
                          capture_output=True, check=True).stdout
    with tarfile.open(fileobj=BytesIO(blob)) as tar:
        tar.extractall(folder, filter="data")
    return folder / "src"


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--commit", default="d96ddee", help="the older commit (default d96ddee)")
    parser.add_argument("--runs", type=int, default=7)
    args = parser.parse_args()
    print(f"load average {os.getloadavg()[0]:.2f} {os.getloadavg()[1]:.2f}; "
          f"{args.runs} warm runs per case, medians")
    with tempfile.TemporaryDirectory() as tmp:
        old = timings(extract(args.commit, Path(tmp)), args.runs, CASES)
    new = timings(ROOT / "src", args.runs,
                  {**CASES, "stab-ship rig nftsm 60 s (two axes)": ("stab-ship", "nftsm")})
    print(f"{'case':40s} {args.commit:>10s} {'now':>10s} {'now/old':>8s}")
    for name in CASES:
        print(f"{name:40s} {old[name] * 1e3:8.1f}ms {new[name] * 1e3:8.1f}ms "
              f"{new[name] / old[name]:8.3f}")
    two = new["stab-ship rig nftsm 60 s (two axes)"]
    print(f"two-axis stab-ship rig 60 s: {two * 1e3:.1f} ms = "
          f"{two / new['sine rig nftsm 60 s']:.2f}x the single-axis sine rig run "
          "(target <= 2.5x)")
    print(f"load average {os.getloadavg()[0]:.2f} at the end")


if __name__ == "__main__":
    main()
