"""Run the scenario × controller matrix, in parallel processes, keeping every outcome.

A run that diverges is kept as an :class:`Outcome` with ``status = "diverged"`` and the
engine's message, never dropped. Warnings raised during a run (e.g. the Fs < Fc
``StribeckWarning``, ``CoarseEncoderWarning``) are recorded with it for the report.
"""

from __future__ import annotations

import multiprocessing
import time
import warnings
from collections.abc import Callable, Iterable, Mapping, Sequence
from concurrent.futures import FIRST_COMPLETED, Future, wait
from dataclasses import dataclass, field
from typing import Any

from eots.analysis.metrics import summary
from eots.config.presets import load_scenario
from eots.parallel import process_pool
from eots.reproduction.friction_peak import friction_peak
from eots.reproduction.plan import QUICK_DURATION_S
from eots.sim.result import Result
from eots.sim.simulate import SimulationDiverged, simulate

FIGURE_SIGNALS = ("t", "yd", "angle", "error", "rate", "voltage", "friction", "friction_est")


@dataclass
class Outcome:
    """One run: its metrics (or why it failed) and the signals the figures need."""

    scenario: str
    controller: str
    status: str  # "ok" | "diverged"
    metrics: dict[str, Any] = field(default_factory=dict)
    message: str = ""
    result: Result | None = None
    warnings: list[str] = field(default_factory=list)
    elapsed_s: float = 0.0
    friction_peak: dict[str, Any] | None = None

    @property
    def ok(self) -> bool:
        return self.status == "ok"


def run_one(scenario_id: str, controller: str, quick: bool = False) -> Outcome:
    """Simulate one preset scenario with one controller and measure it."""
    start = time.perf_counter()
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        scenario = load_scenario(scenario_id, controller)
        if quick:
            scenario = scenario.with_(duration=min(scenario.duration, QUICK_DURATION_S))
        try:
            result = simulate(scenario)
        except SimulationDiverged as exc:
            outcome = Outcome(scenario_id, controller, "diverged", message=str(exc))
        else:
            kept = {k: result.signals[k] for k in FIGURE_SIGNALS}
            outcome = Outcome(scenario_id, controller, "ok", metrics=summary(result),
                              result=Result(kept, {}, dict(result.meta)),
                              friction_peak=friction_peak(result, scenario))
    outcome.warnings = sorted({f"{w.category.__name__}: {w.message}" for w in caught})
    outcome.elapsed_s = time.perf_counter() - start
    return outcome


def one_per_mode(pairs: Sequence[tuple[str, str]],
                 modes: Mapping[str, str]) -> list[tuple[str, str]]:
    """The first pair of each loop mode: running these first compiles each engine
    kernel (``run_ideal``, ``run_rig``) once, in parallel, into numba's cache, instead of
    every worker compiling both (~30 s each on an idle core)."""
    return list({modes[s]: (s, c) for s, c in reversed(pairs)}.values())


FollowUp = tuple[Callable[..., Any], tuple[Any, ...], Callable[[Any], None]]
"""Work that ``on_done`` can hand back: (function, arguments, called with its result)."""


def run_matrix(pairs: Iterable[tuple[str, str]], *, quick: bool = False, jobs: int = 1,
               modes: Mapping[str, str] | None = None,
               on_done: Callable[[Outcome], Iterable[FollowUp] | None] | None = None,
               ) -> list[Outcome]:
    """Run every (scenario, controller) pair; ``jobs > 1`` uses that many processes.

    ``modes`` (scenario → "ideal" | "rig") lets a parallel run compile each kernel once
    first (:func:`one_per_mode`). Returns the outcomes in the order of ``pairs``;
    ``on_done`` is called as each ends and may return follow-up work (:data:`FollowUp`,
    e.g. the figures of a scenario whose runs are all in), which runs in the same pool,
    queued behind the runs already submitted (in this process when ``jobs == 1``).
    """
    pairs = list(pairs)
    if jobs < 1:
        raise ValueError(f"jobs must be ≥ 1; got {jobs}")
    done: dict[tuple[str, str], Outcome] = {}

    def finish(outcome: Outcome) -> list[FollowUp]:
        done[(outcome.scenario, outcome.controller)] = outcome
        return list((on_done(outcome) or ()) if on_done is not None else ())

    if jobs == 1:
        for scenario, controller in pairs:
            for fn, args, then in finish(run_one(scenario, controller, quick)):
                then(fn(*args))
    else:
        first = one_per_mode(pairs, modes) if modes is not None else []
        context = multiprocessing.get_context("spawn")
        with process_pool(jobs, mp_context=context) as pool:  # workers die with us
            follow: dict[Future, Callable[[Any], None]] = {}

            def submit(work: list[FollowUp]) -> None:
                for fn, args, then in work:
                    follow[pool.submit(fn, *args)] = then

            later: list[FollowUp] = []
            for outcome in pool.map(run_one, *zip(*first, strict=True),
                                    [quick] * len(first)):
                later += finish(outcome)
            pending = {pool.submit(run_one, s, c, quick) for s, c in pairs
                       if (s, c) not in done}
            submit(later)
            pending |= set(follow)
            while pending:
                finished, pending = wait(pending, return_when=FIRST_COMPLETED)
                for future in finished:
                    if future in follow:
                        follow.pop(future)(future.result())
                        continue
                    before = set(follow)
                    submit(finish(future.result()))
                    pending |= set(follow) - before
    return [done[p] for p in pairs]
