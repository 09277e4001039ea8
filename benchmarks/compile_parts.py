"""Where a first use's compile goes, function by function:
`python benchmarks/compile_parts.py sine nftsm [--batch] [--top 20] [--inlines]`.

Run it with an empty cache (``NUMBA_CACHE_DIR=$(mktemp -d)``): it records numba's compile
events (``numba.core.event``) during a first ``simulate`` of the preset (0.5 s of it),
or with ``--batch`` during a first lockstep ``simulate_batch`` of eight Monte Carlo runs
after that simulate, and prints each compiled function's compile time, callees included
(a nested function's time is inside its caller's), and the ``llvm_lock`` /
``compiler_lock`` timers numba keeps for the top kernel (docs/numerics.md "Where a rig
loop's compile goes", "Lockstep batch").

``--inlines`` also times numba's IR inliner (``InlineWorker.inline_function``, wrapped
over the same span as the events): for each ``inline="always"`` call site, numba builds
the callee's IR again through its untyped pipeline (nested inlines included) and
deep-copies it. It prints the time per callee and caller (a nested inline's time is
inside its caller's) and the total of the outermost ones, the part of the compile that is
numba's inlining machinery.
"""

from __future__ import annotations

import argparse
import os
import time
import warnings

from numba.core import event
from numba.core import inline_closurecall as closurecall


class InlineTimes:
    """numba's IR inliner, timed while :meth:`start` is in force: per (callee, caller)
    the sites and seconds (a nested inline's time is inside its caller's), and the total
    of the outermost inlines."""

    def __init__(self) -> None:
        self.sites: dict[tuple[str, str], list] = {}
        self.total = 0.0
        self._depth = 0

    def start(self) -> None:
        """Wrap ``InlineWorker.inline_function`` for the rest of the process."""
        inline = closurecall.InlineWorker.inline_function

        def timed(worker, caller_ir, block, i, function, arg_typs=None):
            self._depth += 1
            began = time.perf_counter()
            try:
                return inline(worker, caller_ir, block, i, function, arg_typs)
            finally:
                seconds = time.perf_counter() - began
                self._depth -= 1
                if self._depth == 0:
                    self.total += seconds
                key = (f"{function.__module__.rsplit('.', 1)[-1]}.{function.__name__}",
                       caller_ir.func_id.func_name)
                entry = self.sites.setdefault(key, [0, 0.0])
                entry[0] += 1
                entry[1] += seconds

        closurecall.InlineWorker.inline_function = timed


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("preset")
    parser.add_argument("controller")
    parser.add_argument("--batch", action="store_true")
    parser.add_argument("--top", type=int, default=20)
    parser.add_argument("--inlines", action="store_true", help="time numba's IR inliner")
    args = parser.parse_args()
    warnings.simplefilter("ignore")
    from eots import load_scenario, simulate
    from eots.campaigns import monte_carlo
    from eots.sim.batch import simulate_batch

    print(f"load average {os.getloadavg()[0]:.2f}")
    base = load_scenario(args.preset, args.controller).with_(duration=0.5)
    recorder = event.RecordingListener()
    inlines = InlineTimes() if args.inlines else None

    def record() -> None:  # from here on: the first simulate, or with --batch the batch
        event.register("numba:compile", recorder)
        if inlines is not None:
            inlines.start()

    if not args.batch:
        record()
    start = time.perf_counter()
    simulate(base)
    print(f"first simulate: {time.perf_counter() - start:.1f} s")
    if args.batch:
        record()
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
    if inlines is not None:
        print(f"numba's inliner: {inlines.total:.2f} s in all (outermost inlines)")
        for (callee, caller), (count, seconds) in sorted(inlines.sites.items(),
                                                         key=lambda kv: -kv[1][1])[:args.top]:
            print(f"{seconds:7.2f} s  {count:2d}x  {callee} into {caller}")


if __name__ == "__main__":
    main()
