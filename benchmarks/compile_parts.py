"""Where a first use's compile goes, function by function:
`python benchmarks/compile_parts.py sine nftsm [--batch] [--top 20]`.

Run it with an empty cache (``NUMBA_CACHE_DIR=$(mktemp -d)``): it records numba's compile
events (``numba.core.event``) during a first ``simulate`` of the preset (0.5 s of it),
or with ``--batch`` during a first lockstep ``simulate_batch`` of eight Monte Carlo runs
after that simulate, and prints each compiled function's compile time, callees included
(a nested function's time is inside its caller's), and the ``llvm_lock`` /
``compiler_lock`` timers numba keeps for the top kernel (docs/numerics.md "Where a rig
loop's compile goes", "Lockstep batch").
"""

from __future__ import annotations

import argparse
import os
import time
import warnings

from numba.core import event


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("preset")
    parser.add_argument("controller")
    parser.add_argument("--batch", action="store_true")
    parser.add_argument("--top", type=int, default=20)
    args = parser.parse_args()
    warnings.simplefilter("ignore")
    from eots import load_scenario, simulate
    from eots.campaigns import monte_carlo
    from eots.sim.batch import simulate_batch

    print(f"load average {os.getloadavg()[0]:.2f}")
    base = load_scenario(args.preset, args.controller).with_(duration=0.5)
    recorder = event.RecordingListener()
    if not args.batch:
        event.register("numba:compile", recorder)
    start = time.perf_counter()
    simulate(base)
    print(f"first simulate: {time.perf_counter() - start:.1f} s")
    if args.batch:
        event.register("numba:compile", recorder)
        cases = [c.scenario for c in monte_carlo(base, 8, seed=3)]
        start = time.perf_counter()
        simulate_batch(cases, threads=2)
        print(f"first lockstep batch: {time.perf_counter() - start:.1f} s")
    began, spent, top = {}, {}, None
    for stamp, e in recorder.buffer:
        dispatcher = e.data["dispatcher"]
        key = (getattr(dispatcher, "py_func", dispatcher).__qualname__, str(e.data["args"]))
        if e.is_start:
            began[key] = stamp
        elif key in began:
            spent[key] = stamp - began.pop(key)
            if top is None or spent[key] > spent[top[0]]:
                top = (key, dispatcher, e.data["args"])
    for (name, _), seconds in sorted(spent.items(), key=lambda kv: -kv[1])[:args.top]:
        print(f"{seconds:7.2f} s  {name}")
    if top is not None:
        timers = top[1].get_metadata(top[2]).get("timers", {})
        print(f"{top[0][0]}: " + ", ".join(f"{k} {v:.2f} s" for k, v in timers.items()))


if __name__ == "__main__":
    main()
