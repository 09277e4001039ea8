"""The speed targets in one table: `python benchmarks/bench_targets.py` (run by
`make bench`; ~3 minutes on an idle 2-core machine).

Issue 22's targets are ratios to the hand-written numba RK4 peer of
`benchmarks/bench_peers.py` (the same PID + friction feed-forward loop, 60 s at
h = 1e-4 s), timed in the same run:

| target | limit |
|---|---|
| rig ``sine`` 60 s, NFTSM, one run, one thread | ≤ 0.1 × peer |
| rig ``stab-ship`` 60 s, AIBSM, one run | ≤ 0.2 × peer |
| ``eots campaign montecarlo sine --runs 1000 --processes 2`` | ≥ 100 runs/s, ≤ 500 MB |

and issue 13's ideal-mode targets in seconds:

| target | limit |
|---|---|
| NFTSM ideal 60 s, docs/model.md §3 starting gains, ≤ 1e-6 rad RMS from h = 1e-5 s | ≤ 0.5 s |
| PID + friction feed-forward ideal 60 s at ≤ 1e-6 rad | ≤ 20 ms |

The campaign's wall time includes its start-up; its memory is the peak RSS. Times are
medians of ``--runs`` warm runs through the public ``simulate``; the load average
is printed before and after (other work on the machine inflates every wall time). The
warm `eots reproduce` has its own benchmark (`benchmarks/bench_reproduce.py`).
"""

from __future__ import annotations

import argparse
import os
import sys
import warnings
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))

from bench_campaign import EOTS
from bench_engine import PID_FF, REFERENCE_STEP, SPEC_NFTSM, Timing, rms, scenario
from bench_peers import run_numba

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


def campaign(runs: int) -> tuple[float, float]:
    """(wall s, peak RSS MB) of the campaign command in a fresh process, start-up included."""
    import resource
    import subprocess
    import time

    start = time.perf_counter()
    subprocess.run([EOTS, "-q", "campaign", "montecarlo", "sine", "--runs", str(runs),
                    "--processes", "2"], check=True, stdout=subprocess.DEVNULL)
    wall = time.perf_counter() - start
    return wall, resource.getrusage(resource.RUSAGE_CHILDREN).ru_maxrss / 1024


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
    run_numba(1e-4, 60.0)  # compile the peer
    peer = Timing(lambda: run_numba(1e-4, 60.0), args.runs).median
    rows.append(["peer: numba RK4, PID + FF, 60 s", "h = 1e-4 s", peer, float("nan"),
                 float("nan"), "(the ratios' unit)"])
    for name, sid, controller, limit in (("rig sine 60 s, NFTSM", "sine", "nftsm", 0.1),
                                         ("rig stab-ship 60 s, AIBSM", "stab-ship", "aibsm",
                                          0.2)):
        rig = load_scenario(sid, controller)
        simulate(rig)
        timing = Timing(lambda rig=rig: simulate(rig), args.runs)
        ratio = timing.median / peer
        rows.append([name, f"preset (h = {rig.solver.step:g} s)", timing.median,
                     limit * peer, float("nan"),
                     f"{ratio:.3f}x peer: " + ("met" if ratio <= limit else
                                               f"missed ({ratio / limit:.1f}x)")])
    wall, rss = campaign(args.campaign_runs)
    rate = args.campaign_runs / wall
    verdict = "met" if rate >= 100 and rss <= 500 else "missed"
    rows.append([f"montecarlo sine, {args.campaign_runs} runs", "--processes 2",
                 wall / args.campaign_runs, 1 / 100, float("nan"),
                 f"{rate:.1f} runs/s, peak RSS {rss:.0f} MB: {verdict}"])
    print(f"\n{'target':34s} {'setting':28s} {'time [s]':>10s} {'limit [s]':>10s} "
          f"{'RMS dev [rad]':>13s}  verdict")
    for name, setting, seconds, limit, deviation, verdict in rows:
        dev = "" if deviation != deviation else f"{deviation:.2e}"
        print(f"{name:34s} {setting:28s} {seconds:10.4f} {limit:10.4f} {dev:>13s}  {verdict}")
    print(f"load average at end {os.getloadavg()[0]:.2f}")


if __name__ == "__main__":
    main()
