"""Compile, or load from the cache, every kernel the built-in scenarios need
(``eots warm``; docs/numerics.md "One engine").

The engine is compiled once for every controller, so warming it is a short run of each
of its entry points (one-axis ideal and rig loops, their batch drivers, the two-axis
loops, the step-by-step controller, the plant over one sample) with any one kind,
plus each registered kind's law adapter. A warm cache makes each of these a load.
"""

from __future__ import annotations

import fcntl
import re
import time
import warnings
from collections.abc import Callable, Iterator
from pathlib import Path

import numpy as np

SHORT = {"duration": "0.01 s"}
IDEAL = {"rig": {"mode": "ideal", "encoder_resolution": "0 deg", "angle_noise_std": "0 deg"}}


def _scenario(name: str, extra: dict | None = None):
    """A short run of preset ``name`` with the registry's default controller (the engine
    is the same for every controller)."""
    from eots.config.presets import load_scenario

    return load_scenario(name, overrides={**SHORT, **(extra or {})})


def _run(name: str, extra: dict | None = None) -> None:
    from eots.sim.simulate import simulate

    simulate(_scenario(name, extra=extra), throw=False)


def _batch(*names: str) -> None:
    from eots.sim.batch import simulate_batch

    simulate_batch([_scenario(n) for n in names], traces=True, threads=1)


def _laws() -> None:
    from eots.control.registry import kinds

    for kind in kinds():
        kind.compiled_law  # noqa: B018  (compiles or loads the adapter)


def _stepper() -> None:
    from eots.control.stepper import DigitalController, Reference

    sc = _scenario("sine")
    ctl = DigitalController(sc.controller, sc.controller_model, sample_period=1e-3)
    ctl.update(0.0, 0.0, 0.0, Reference(0.0))
    ctl.derivatives(0.0, 0.0, Reference(0.0))


def _plant_step() -> None:
    """The one-axis plant over a sample, which the SIL harness (eots.codegen) calls."""
    from eots.sim import engine
    from eots.sim.packing import pack

    k = pack(_scenario("sine"))
    engine.advance_sample(np.zeros(engine.N_PLANT), 0.0, 1e-4, 10, 0.0, k.plant, k.signals,
                          1.0)


#: (what, how): each compiles one part of the engine
PARTS: tuple[tuple[str, Callable[[], None]], ...] = (
    ("controller laws (one adapter per kind)", _laws),
    ("one-axis ideal loop", lambda: _run("sim-sine")),
    ("one-axis rig loop", lambda: _run("sine")),
    ("one-axis batch (ideal, and rig in lockstep)",
     lambda: (_batch("sim-sine"), _batch("sine"))),
    ("two-axis ideal loop", lambda: _run("stab-ship", IDEAL)),
    ("two-axis rig loop", lambda: _run("stab-ship")),
    ("step-by-step controller", _stepper),
    ("plant over a sample (the SIL harness)", _plant_step),
)


def warm(lane: int = 0) -> Iterator[tuple[str, float | None]]:
    """Compile or load each of :data:`PARTS`, yielding (what, seconds) as each is done;
    seconds is None for a part skipped as already done.

    Each part runs under its own lock file in the cache folder and leaves a marker there
    when done, and an odd ``lane`` takes the parts from the end: two processes warming at
    once (``eots warm --jobs 2``, the test suite's two workers) compile different parts
    side by side, and a part already done (by the other, or earlier into this cache
    folder) is skipped, never compiled twice. A marker holds
    :func:`eots._numba_cache.source_stamp`, the source stamps numba's own index checks,
    so it counts only while numba would load the part's kernels (not after a fresh clone
    or checkout of the same sources). The laws are always run (a load when cached): a
    plugin's kinds and sources are outside the stamp.
    """
    from eots import _numba_cache

    folder = _numba_cache.cache_folder()
    stamp = _numba_cache.source_stamp(Path(_numba_cache.__file__).parent)
    folder.mkdir(parents=True, exist_ok=True)
    order = list(PARTS)
    if lane % 2:
        order.reverse()
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        for what, how in order:
            name = re.sub(r"[^a-z0-9]+", "-", what.lower()).strip("-")
            with open(folder / f".warm-{name}.lock", "w") as lock:
                fcntl.flock(lock, fcntl.LOCK_EX)
                try:
                    start = time.perf_counter()
                    done = folder / f".warm-{name}.done"
                    seconds = None
                    if how is _laws or not (done.exists() and done.read_text() == stamp):
                        how()
                        done.write_text(stamp)
                        seconds = time.perf_counter() - start
                finally:
                    fcntl.flock(lock, fcntl.LOCK_UN)
            yield what, seconds


def warm_lane(lane: int) -> None:
    """All of :func:`warm` in one lane (a worker process of ``eots warm --jobs``)."""
    for _ in warm(lane):
        pass
