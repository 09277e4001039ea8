"""A line on stderr when a numba kernel is compiled rather than loaded from the cache.

numba's ``numba:compile`` event fires only on a cache miss, so the notice appears on the
first run after an install or a change to the kernel sources, never on a cached start.
Kernels compiled as part of another one are not announced separately. A controller's
law adapter (a ``cfunc``, for which numba fires no event) is announced once compiled.
"""

from __future__ import annotations

import sys
import time

from numba.core import event

_depth = 0
_installed = False


class _Announcer(event.Listener):
    """Prints the outermost compile of an eots kernel; numba's own helpers compiled
    outside one (overload ``impl`` functions that a law adapter's compile pulls in) are
    not announced."""

    def on_start(self, ev: event.Event) -> None:
        global _depth
        _depth += 1
        if _depth == 1:
            dispatcher = ev.data["dispatcher"]
            module = getattr(getattr(dispatcher, "py_func", None), "__module__", "") or ""
            self.shown = module.startswith("eots")
            self.start = time.perf_counter()
            if self.shown:
                name = getattr(dispatcher, "__name__", "kernel")
                print(f"compiling {name} (first use after an install or an engine change; "
                      "cached afterwards) ...", file=sys.stderr, flush=True)

    def on_end(self, ev: event.Event) -> None:
        global _depth
        _depth -= 1
        if _depth == 0 and self.shown:
            print(f"  compiled in {time.perf_counter() - self.start:.1f} s", file=sys.stderr,
                  flush=True)


def _law_compiled(kind: str, seconds: float) -> None:
    print(f"compiled the law of controller kind {kind!r} in {seconds:.1f} s (first use "
          "after an install or a change of the law; cached afterwards)", file=sys.stderr,
          flush=True)


def announce_compiles() -> None:
    """Register the notice (once per process)."""
    global _installed
    if not _installed:
        from eots.control.law_abi import ON_COMPILED

        event.register("numba:compile", _Announcer())
        ON_COMPILED.append(_law_compiled)
        _installed = True
