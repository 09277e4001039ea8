"""Start-up benchmark (issue 9 part 5, issue 22 item 5), run by ``make bench``.

Each command is started ``--runs`` times as a fresh process, after one warm-up start
(which also fills numba's cache for the ``eots run`` commands); the median wall time is
reported in seconds and as a ratio to ``python -c "import numpy"`` measured in the same
run, so the numbers can be compared across machines and loads. The CPU time (user +
system of the child) is shown beside it: on a shared machine it moves less with the load
than the wall time. The targets, on an idle 2-core machine where ``import numpy`` takes
about 0.1-0.2 s: ``import eots`` ≤ 3 × numpy, ``eots --help`` and ``eots list`` ≤ 5 ×
(issue 9), a warm ``eots run sine --controller nftsm --json`` ≤ 6 × and a warm
``eots run stab-ship --controller aibsm --json`` ≤ 8 × (issue 22 item 5). The load
average is printed before and after: compare numbers only at similar loads.

Also listed: which heavy packages ``import eots`` and ``import eots.cli.main`` load
(none of pint, scipy, numba, optuna, pandas, matplotlib should appear), and which the
warm one-axis run loads (no scipy.signal, scipy.integrate, pandas, matplotlib, optuna).
"""

from __future__ import annotations

import argparse
import os
import resource
import statistics
import subprocess
import sys
import time
from pathlib import Path

EOTS = str(Path(sys.executable).with_name("eots"))
NUMPY = 'python -c "import numpy"'
SINE = "eots run sine --controller nftsm --json"
SHIP = "eots run stab-ship --controller aibsm --json"
COMMANDS = {
    NUMPY: [sys.executable, "-c", "import numpy"],
    'python -c "import eots"': [sys.executable, "-c", "import eots"],
    "eots --version": [EOTS, "--version"],
    "eots --help": [EOTS, "--help"],
    "eots list": [EOTS, "list"],
    SINE: [EOTS, "run", "sine", "--controller", "nftsm", "--json"],
    SHIP: [EOTS, "run", "stab-ship", "--controller", "aibsm", "--json"],
}
TARGET_RATIO = {'python -c "import eots"': 3.0, "eots --help": 5.0, "eots list": 5.0,
                SINE: 6.0, SHIP: 8.0}
HEAVY = ("pint", "scipy", "numba", "optuna", "pandas", "matplotlib", "pydantic_core")
RUN_HEAVY = ("scipy.signal", "scipy.integrate", "scipy.stats", "pandas", "matplotlib",
             "optuna", "rich")


def _child_cpu() -> float:
    usage = resource.getrusage(resource.RUSAGE_CHILDREN)
    return usage.ru_utime + usage.ru_stime


def wall_time(command: list[str], runs: int) -> tuple[float, float]:
    """Median (wall, CPU) seconds of ``runs`` fresh starts of ``command``, after one
    warm-up start."""
    subprocess.run(command, capture_output=True, check=True)
    walls, cpus = [], []
    for _ in range(runs):
        cpu = _child_cpu()
        start = time.perf_counter()
        subprocess.run(command, capture_output=True, check=True)
        walls.append(time.perf_counter() - start)
        cpus.append(_child_cpu() - cpu)
    return statistics.median(walls), statistics.median(cpus)


def heavy_modules(code: str, heavy: tuple[str, ...]) -> list[str]:
    """Which of ``heavy`` are in ``sys.modules`` after ``code`` ran in a fresh process."""
    probe = f"{code}\nimport sys; print(' '.join(m for m in {heavy!r} if m in sys.modules))"
    done = subprocess.run([sys.executable, "-c", probe], capture_output=True, text=True,
                          check=True)
    return done.stdout.splitlines()[-1].split() if done.stdout.strip() else []


def _load() -> str:
    return " ".join(f"{x:.2f}" for x in os.getloadavg())


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--runs", type=int, default=7, help="starts per command")
    parser.add_argument("--only-runs", action="store_true",
                        help="only the numpy import and the two warm `eots run` commands")
    args = parser.parse_args()
    names = [NUMPY, SINE, SHIP] if args.only_runs else list(COMMANDS)
    before = _load()
    times = {name: wall_time(COMMANDS[name], args.runs) for name in names}
    numpy, numpy_cpu = times[NUMPY]
    print(f"start-up, median of {args.runs} fresh processes after one warm-up "
          f"(ratio to {NUMPY} = {numpy:.3f} s wall, {numpy_cpu:.3f} s CPU); "
          f"load average {before} before, {_load()} after")
    print(f"{'command':44s} {'wall [s]':>9s} {'ratio':>7s} {'CPU [s]':>8s} {'ratio':>7s} "
          f"{'target ratio':>13s}")
    for name, (seconds, cpu) in times.items():
        target = TARGET_RATIO.get(name)
        verdict = "" if target is None else (
            f"{'≤':>4s} {target:g}  " + ("ok" if seconds / numpy <= target else "MISSED"))
        print(f"{name:44s} {seconds:9.3f} {seconds / numpy:7.2f} {cpu:8.3f} "
              f"{cpu / numpy_cpu:7.2f} {verdict}")
    if args.only_runs:
        return
    for module in ("eots", "eots.cli.main"):
        loaded = heavy_modules(f"import {module}", HEAVY)
        print(f"heavy packages loaded by 'import {module}': {', '.join(loaded) or 'none'}")
    run = ("import sys\nfrom eots.cli.main import app\nsys.argv = ['eots', 'run', 'sine', "
           "'--json']\ntry:\n    app()\nexcept SystemExit:\n    pass")
    loaded = heavy_modules(run, RUN_HEAVY)
    print(f"packages loaded by a warm 'eots run sine --json': {', '.join(loaded) or 'none'} "
          f"(of {', '.join(RUN_HEAVY)})")


if __name__ == "__main__":
    main()
