"""Start-up benchmark (issue 9 part 5), run by ``make bench`` after the engine benchmark.

Each command is started ``--runs`` times as a fresh process; the median wall time is
reported in seconds and as a ratio to ``python -c "import numpy"`` measured in the same
run, so the numbers can be compared across machines and loads. The targets of the
issue, on an idle 2-core machine where ``import numpy`` takes about 0.1 s: ``import eots``
≤ 0.3 s (ratio ≤ 3), ``eots --help`` and ``eots list`` ≤ 0.5 s (ratio ≤ 5).

Also listed: which heavy packages ``import eots`` and ``import eots.cli.main`` load
(none of pint, scipy, numba, optuna, pandas, matplotlib should appear).
"""

from __future__ import annotations

import argparse
import statistics
import subprocess
import sys
import time
from pathlib import Path

EOTS = str(Path(sys.executable).with_name("eots"))
COMMANDS = {
    'python -c "import numpy"': [sys.executable, "-c", "import numpy"],
    'python -c "import eots"': [sys.executable, "-c", "import eots"],
    "eots --version": [EOTS, "--version"],
    "eots --help": [EOTS, "--help"],
    "eots list": [EOTS, "list"],
}
TARGET_RATIO = {'python -c "import eots"': 3.0, "eots --help": 5.0, "eots list": 5.0}
HEAVY = ("pint", "scipy", "numba", "optuna", "pandas", "matplotlib", "pydantic_core")


def wall_time(command: list[str], runs: int) -> float:
    """Median wall time of ``runs`` fresh starts of ``command``, after one warm-up."""
    subprocess.run(command, capture_output=True, check=True)
    times = []
    for _ in range(runs):
        start = time.perf_counter()
        subprocess.run(command, capture_output=True, check=True)
        times.append(time.perf_counter() - start)
    return statistics.median(times)


def heavy_modules(module: str) -> list[str]:
    code = (f"import sys, {module}; print(' '.join(m for m in {HEAVY!r} if m in sys.modules))")
    done = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                          check=True)
    return done.stdout.split()


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--runs", type=int, default=7, help="starts per command")
    args = parser.parse_args()
    times = {name: wall_time(cmd, args.runs) for name, cmd in COMMANDS.items()}
    numpy = times['python -c "import numpy"']
    print(f"start-up, median of {args.runs} fresh processes "
          f"(ratio to python -c 'import numpy' = {numpy:.3f} s)")
    print(f"{'command':28s} {'wall [s]':>9s} {'ratio':>7s} {'target ratio':>13s}")
    for name, seconds in times.items():
        target = TARGET_RATIO.get(name)
        verdict = "" if target is None else (
            f"{'≤':>4s} {target:g}  " + ("ok" if seconds / numpy <= target else "MISSED"))
        print(f"{name:28s} {seconds:9.3f} {seconds / numpy:7.2f} {verdict}")
    for module in ("eots", "eots.cli.main"):
        loaded = heavy_modules(module)
        print(f"heavy packages loaded by 'import {module}': {', '.join(loaded) or 'none'}")


if __name__ == "__main__":
    main()
