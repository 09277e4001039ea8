"""Ctrl-C stops a long compiled run within a second and keeps what was computed (issue 10)."""

from __future__ import annotations

import signal
import threading
import time
import warnings

import pytest

from eots import load_scenario, simulate
from eots.sim.interrupt import SimulationInterrupted


def _scenario(duration: str):
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        return load_scenario("sine", "pid", overrides={"duration": duration})


def _interrupt_after(seconds: float) -> dict[str, float]:
    sent: dict[str, float] = {}

    def fire() -> None:
        if sent.get("done"):  # the run ended first: a late Ctrl-C would stop pytest itself
            return
        sent["at"] = time.perf_counter()
        signal.pthread_kill(threading.main_thread().ident, signal.SIGINT)

    threading.Timer(seconds, fire).start()
    return sent


@pytest.mark.parametrize("throw", [False, True])
def test_ctrl_c_returns_the_partial_run_quickly(throw: bool) -> None:
    simulate(_scenario("1 s"))  # compiled (or loaded) before the clock starts
    long = _scenario("3000 s")  # at 0.1 ms steps, seconds of engine time: longer than the wait
    long = long.with_(solver={"step": 1e-4, "log_period": 0.1})
    # Python's own Ctrl-C handler: a library an earlier test in this process started (Dask)
    # may have replaced it, and the run then never hears the Ctrl-C
    previous = signal.signal(signal.SIGINT, signal.default_int_handler)
    try:
        _interrupted_run(long, throw)
    finally:
        signal.signal(signal.SIGINT, previous)


def _interrupted_run(long, throw: bool) -> None:
    sent = _interrupt_after(2.0)  # the 3000 s run is packed and its kernel running by then
    try:
        if throw:
            with pytest.raises(SimulationInterrupted) as e:
                simulate(long, throw=True)
            result = e.value.result
        else:
            result = simulate(long, throw=False)
    finally:
        sent["done"] = 1.0
    assert "at" in sent, "the run ended before the Ctrl-C was sent: make it longer"
    latency = time.perf_counter() - sent["at"]
    assert latency < 1.0, f"returned {latency:.3f} s after Ctrl-C"
    assert not result.success and result.meta["status"] == "interrupted"
    assert "interrupted (Ctrl-C) at t = " in result.message
    assert 0.0 < result.t[-1] < 3000.0  # the rows computed so far, and only those
