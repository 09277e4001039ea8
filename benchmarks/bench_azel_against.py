"""Two-axis rig kernel against another commit's, in one process:
`python benchmarks/bench_azel_against.py DIR`.

DIR is another commit's ``src`` folder (``mkdir DIR && git archive COMMIT src | tar -x
--strip-components=1 -C DIR``) whose two-axis engine takes the same packed inputs as
this one (true since the two-axis engine's first commit, c68be5e included). Both
engines are compiled into this process by the same numba from their own sources (a
separate process per engine puts the compiled code elsewhere in memory, which moved
timings here by up to ±10 %), and the single-axis ``sine`` kernel is timed with them
as the yardstick. Each round runs the three kernels (60 s, NFTSM, inputs packed once,
as ``bench_azel.py``'s "kernel alone", ``stab-ship`` at ``sine``'s plant step of 1e-4 s,
so that the ratio to one axis is per plant step), in alternating order; printed: the minimum and
10th-percentile CPU time of each, their ratios, and the load average.
"""

from __future__ import annotations

import argparse
import os
import statistics
import time
import warnings
from pathlib import Path

import bench_azel
from bench_azel import double_kernel, scenarios, single_kernel

from eots.sim import kernels
from eots.sim.packing_azel import pack_azel
from eots.sim.simulate import CoarseEncoderWarning


def baseline_kernel(src: Path, double):
    """:func:`bench_azel.double_kernel` on the engine compiled from ``src``."""
    kind = pack_azel(double).kind
    module = kernels._cached_module(kind, kernels._importable(kind.law), src)
    own = bench_azel.kernels_for
    bench_azel.kernels_for = lambda _kind: module
    try:
        return double_kernel(double)
    finally:
        bench_azel.kernels_for = own


def alternating_rounds(runs: dict, rounds: int) -> tuple[dict, dict]:
    """CPU seconds of each of ``runs`` (name: callable) over ``rounds`` rounds, the order
    reversed every other round: (minimum, 10th percentile) by name."""
    cpu: dict[str, list[float]] = {name: [] for name in runs}
    for i in range(rounds):
        for name, run in (runs.items() if i % 2 == 0 else reversed(runs.items())):
            c0 = time.process_time()
            run()
            cpu[name].append(time.process_time() - c0)
    return ({name: min(v) for name, v in cpu.items()},
            {name: statistics.quantiles(v, n=10, method="inclusive")[0] for name, v in cpu.items()})


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("src", type=Path, help="another commit's src folder")
    parser.add_argument("--rounds", type=int, default=10, help="rounds (≥ 4)")
    args = parser.parse_args()
    if args.rounds < 4:
        parser.error("--rounds must be at least 4")
    if not (args.src / "eots/sim/engine_azel.py").is_file():
        parser.error(f"{args.src} holds no eots/sim/engine_azel.py")
    warnings.simplefilter("ignore", CoarseEncoderWarning)
    single, _, double = scenarios(60.0)  # stab-ship at sine's step
    runs = {"sine (1 axis)": single_kernel(single), "stab-ship here": double_kernel(double),
            f"stab-ship {args.src}": baseline_kernel(args.src, double)}
    print(f"load average at start {os.getloadavg()[0]:.2f}; compiling or loading 3 kernels")
    for run in runs.values():
        run()
    low, p10 = alternating_rounds(runs, args.rounds)
    one, here, there = runs
    print(f"\n60 s rig runs, NFTSM, kernels alone, CPU ms over {args.rounds} rounds:")
    print(f"{'':28s} {'min':>8s} {'p10':>8s} {'min / 1 axis':>13s}")
    for name in runs:
        print(f"{name:28s} {low[name] * 1e3:8.1f} {p10[name] * 1e3:8.1f} "
              f"{low[name] / low[one]:13.2f}")
    print(f"\nhere / {args.src}: {low[here] / low[there]:.3f} (min), "
          f"{p10[here] / p10[there]:.3f} (p10); load average at end {os.getloadavg()[0]:.2f}")


if __name__ == "__main__":
    main()
