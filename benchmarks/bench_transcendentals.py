"""Cost of the engine's elementary operations: `python benchmarks/bench_transcendentals.py`.

Times, in numba loops of 2 000 000 calls (docs/numerics.md "Cost of a plant step"):
- exp, expm1, sin, cos, tanh, pow (x ** 0.5, x ** 1.2), a division and the engine's
  φ3 series (``etdrk4.phi`` below |z| = 1/2: 13 Horner terms): throughput
  (independent arguments, the calls can overlap) and latency (each argument depends on
  the previous result, as along the engine's stage chain);
- ``np.searchsorted`` on a 6 002-row column (the ``sine`` preset's disturbance table,
  100 Hz over 60 s) at increasing times, and a forward cursor over the same column.
Prints ns per call (the fastest of 7 runs after compiling: the machine is shared) and
the load average.
"""

from __future__ import annotations

import math
import os
import time

import numpy as np
from numba import njit

from eots.sim.etdrk4 import phi

N = 2_000_000


def _loops(op):
    """(throughput, latency) kernels applying ``op`` N times."""

    @njit(error_model="numpy")
    def throughput(x0, dx):
        acc = 0.0
        x = x0
        for _ in range(N):
            acc += op(x)
            x += dx
        return acc

    @njit(error_model="numpy")
    def latency(x0, dx):
        x = x0
        for _ in range(N):
            x = x0 + dx * op(x)
        return x

    return throughput, latency


OPS = {
    "exp": (njit(inline="always")(lambda x: math.exp(-x)), 1e-3, 1e-9),
    "expm1": (njit(inline="always")(lambda x: math.expm1(-x)), 1e-3, 1e-9),
    "sin": (njit(inline="always")(lambda x: math.sin(x)), 0.3, 1e-6),
    "cos": (njit(inline="always")(lambda x: math.cos(x)), 0.3, 1e-6),
    "tanh": (njit(inline="always")(lambda x: math.tanh(x)), 0.3, 1e-9),
    "x ** 0.5": (njit(inline="always")(lambda x: x ** 0.5), 0.3, 1e-9),
    "x ** 1.2": (njit(inline="always")(lambda x: x ** 1.2), 0.3, 1e-9),
    "division": (njit(inline="always")(lambda x: 1.0 / x), 0.3, 1e-9),
    "phi series (13 terms)": (njit(inline="always")(lambda x: phi(-x)[2]), 1e-2, 1e-9),
    "add (loop overhead)": (njit(inline="always")(lambda x: x + 1.0), 0.3, 1e-9),
}


@njit(error_model="numpy")
def _search(col, t0, dt):
    acc = 0
    for k in range(N):
        acc += np.searchsorted(col, t0 + k * dt, side="right")
    return acc


@njit(error_model="numpy")
def _cursor(col, t0, dt):
    acc = 0
    j = 0
    for k in range(N):
        t = t0 + k * dt
        while j < col.size and col[j] <= t:
            j += 1
        acc += j
    return acc


def _ns(fn, *args) -> float:
    fn(*args)
    times = []
    for _ in range(7):
        t = time.perf_counter()
        fn(*args)
        times.append(time.perf_counter() - t)
    return min(times) / N * 1e9


def main() -> None:
    print(f"load average {os.getloadavg()[0]:.2f}; ns per call, fastest of 7 x {N} calls")
    print(f"{'operation':22s} {'throughput':>11s} {'latency':>9s}")
    for name, (op, x0, dx) in OPS.items():
        thr, lat = _loops(op)
        print(f"{name:22s} {_ns(thr, x0, dx):11.2f} {_ns(lat, x0, dx):9.2f}")
    col = np.arange(6002) / 100.0
    dt = 60.0 / N
    print(f"{'searchsorted (6002)':22s} {_ns(_search, col, 0.0, dt):11.2f}")
    print(f"{'forward cursor':22s} {_ns(_cursor, col, 0.0, dt):11.2f}")
    print(f"load average {os.getloadavg()[0]:.2f} at the end")


if __name__ == "__main__":
    main()
