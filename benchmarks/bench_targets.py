"""The speed targets of issue 13 in one table: `python benchmarks/bench_targets.py`
(run by `make bench`; ~3 minutes on an idle 2-core machine).

| target | limit |
|---|---|
| rig ``sine`` 60 s, NFTSM, one run, one thread | ≤ 20 ms |
| ``eots campaign montecarlo sine --runs 1000 --processes 2``, wall incl. start-up | ≥ 100 runs/s |
| NFTSM ideal 60 s, docs/model.md §3 starting gains, ≤ 1e-6 rad RMS from h = 1e-5 s | ≤ 0.5 s |
| PID + friction feed-forward ideal 60 s at ≤ 1e-6 rad | ≤ 20 ms |

Times are medians of ``--runs`` warm runs through the public ``simulate``; the load average
is printed before and after (other work on the machine inflates every wall time).
"""

from __future__ import annotations

import argparse
import os
import sys
import warnings
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))

from bench_campaign import command_wall
from bench_engine import PID_FF, REFERENCE_STEP, SPEC_NFTSM, Timing, rms, scenario

from eots import load_scenario, simulate

TOLERANCE = 1e-6  # rad RMS from the converged run


def ideal_row(name: str, gains, step: float, reference, runs: int, limit: float,
              **solver) -> list:
    """(name, setting, time, limit, deviation, verdict) of one ideal-mode target."""
    sc = scenario(gains, step)
    if solver:
        sc = sc.with_(solver=sc.solver.model_dump() | solver)
    timing = Timing(lambda: simulate(sc), runs)
    deviation = rms(timing.result.angle, reference.angle)
    met = timing.median <= limit and deviation <= TOLERANCE
    setting = f"h = {step:g} s" + ("" if not solver else ", refined")
    return [name, setting, timing.median, limit, deviation, "met" if met else
            f"missed ({timing.median / limit:.1f}x the time)" if deviation <= TOLERANCE else
            "missed (deviation)"]


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--runs", type=int, default=5, help="warm runs per timing")
    parser.add_argument("--campaign-runs", type=int, default=1000)
    args = parser.parse_args()
    print(f"load average at start {os.getloadavg()[0]:.2f}; {os.cpu_count()} cores")
    warnings.simplefilter("ignore")
    rows = []
    with_nftsm = simulate(scenario(SPEC_NFTSM, REFERENCE_STEP))
    with_pid = simulate(scenario(PID_FF, REFERENCE_STEP))
    rows.append(ideal_row("NFTSM ideal 60 s", SPEC_NFTSM, 2.5e-5, with_nftsm, args.runs, 0.5))
    rows.append(ideal_row("NFTSM ideal 60 s, refined", SPEC_NFTSM, 2e-4, with_nftsm, args.runs,
                          0.5, refine={"rate_error_below": "1e-8 rad/s", "substeps": 8}))
    rows.append(ideal_row("PID + FF ideal 60 s", PID_FF, 1e-3, with_pid, args.runs, 20e-3))
    rig = load_scenario("sine", "nftsm")
    simulate(rig)
    timing = Timing(lambda: simulate(rig), args.runs)
    rows.append(["rig sine 60 s, NFTSM", "preset (h = 1e-4 s, 1 kHz)", timing.median, 20e-3,
                 float("nan"), "met" if timing.median <= 20e-3 else
                 f"missed ({timing.median / 20e-3:.1f}x)"])
    wall = command_wall(args.campaign_runs, "60 s", 2)
    rate = args.campaign_runs / wall
    rows.append([f"montecarlo sine, {args.campaign_runs} runs", "--processes 2",
                 wall / args.campaign_runs, 1 / 100, float("nan"),
                 f"{rate:.1f} runs/s: " + ("met" if rate >= 100 else
                                           f"missed ({100 / rate:.1f}x)")])
    print(f"\n{'target':34s} {'setting':28s} {'time [s]':>10s} {'limit [s]':>10s} "
          f"{'RMS dev [rad]':>13s}  verdict")
    for name, setting, seconds, limit, deviation, verdict in rows:
        dev = "" if deviation != deviation else f"{deviation:.2e}"
        print(f"{name:34s} {setting:28s} {seconds:10.4f} {limit:10.4f} {dev:>13s}  {verdict}")
    print(f"load average at end {os.getloadavg()[0]:.2f}")


if __name__ == "__main__":
    main()
