"""One frequency of a sine-stream sweep: run, check it settled, extract the response
(docs/frequency.md §1–2)."""

from __future__ import annotations

import math
import warnings
from collections.abc import Sequence
from dataclasses import dataclass, field

import numpy as np

from eots.analysis.freqresp.excitation import (
    DEFAULT_RULE,
    Background,
    Input,
    Output,
    SettleRule,
    excited,
)
from eots.analysis.freqresp.harmonic import Harmonic, first_harmonic
from eots.config.scenario import Scenario
from eots.sim.batch import simulate_batch
from eots.sim.result import Result


@dataclass(frozen=True)
class Point:
    """The measured response at one frequency and amplitude.

    ``response``: first harmonic of the output per unit input amplitude (SI/SI);
    ``settled``: whether the two windows agreed (:class:`SettleRule`); ``duration``: the
    last run's length, s; ``message``: why a run failed (empty if it did not);
    ``warnings``: (category, text) of the warnings the runs raised.
    """

    frequency: float
    amplitude: float
    response: complex
    distortion: float
    settled: bool
    duration: float
    message: str = ""
    warnings: tuple[tuple[str, str], ...] = field(default=())


def _windows(t: np.ndarray, y: np.ndarray, frequency: float, periods: int,
             end: float) -> tuple[Harmonic, Harmonic]:
    """First harmonics over [end − 2W, end − W) and [end − W, end), W = periods/f."""
    width = periods / frequency
    tol = 1e-9 * max(1.0, end)
    last = (t >= end - width - tol) & (t < end - tol)
    before = (t >= end - 2 * width - tol) & (t < end - width - tol)
    return first_harmonic(t[before], y[before], frequency), \
        first_harmonic(t[last], y[last], frequency)


def agree(a: Harmonic, b: Harmonic, tolerance: float) -> bool:
    """Two windows' phasors agree within ``tolerance`` (relative) or 3 standard errors."""
    gap = abs(a.phasor - b.phasor)
    return gap <= tolerance * abs(b.phasor) or gap <= 3 * math.hypot(a.standard_error,
                                                                     b.standard_error)


@dataclass
class _Pending:
    """A point still being measured: its task, current settle time, warnings seen."""

    base: Scenario
    input: Input
    output: Output
    frequency: float
    amplitude: float
    rule: SettleRule
    background: Background
    settle: float = 0.0
    seen: set[tuple[str, str]] = field(default_factory=set)

    def scenario(self) -> Scenario:
        duration = self.settle + 2 * self.rule.window_periods(self.frequency) / self.frequency
        return excited(self.base, self.input, self.frequency, self.amplitude, duration,
                       self.background)

    def judge(self, scenario: Scenario, result: Result) -> Point | None:
        """The point, or ``None`` to run again with twice the settle time."""
        if not result.success:
            return Point(self.frequency, self.amplitude, complex("nan"), math.nan, False,
                         scenario.duration, result.message, tuple(sorted(self.seen)))
        periods = self.rule.window_periods(self.frequency)
        first, second = _windows(result.t, result[self.output], self.frequency, periods,
                                 scenario.duration)
        settled = agree(first, second, self.rule.tolerance)
        if settled or 2 * self.settle + 2 * periods / self.frequency > self.rule.max_duration:
            return Point(self.frequency, self.amplitude, second.phasor / self.amplitude,
                         second.distortion, settled, scenario.duration, "",
                         tuple(sorted(self.seen)))
        self.settle *= 2
        return None


def measure_all(tasks: Sequence[tuple], threads: int = 1) -> list[Point]:
    """:func:`measure` of every (base, input, output, frequency, amplitude, rule,
    background) task, in rounds: each round runs every unsettled point's next run as one
    batch (:func:`eots.sim.batch.simulate_batch`) on ``threads`` threads. Each run is the
    one :func:`measure` would make, and gives the same bits."""
    pending = {i: _Pending(*task) for i, task in enumerate(tasks)}
    for p in pending.values():
        p.settle = p.rule.first_settle(p.frequency)
    points: dict[int, Point] = {}
    while pending:
        order = list(pending)
        scenarios = [pending[i].scenario() for i in order]
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")  # kept per run below
            runs = simulate_batch(scenarios, traces=True, threads=threads)
        for i, scenario, run in zip(order, scenarios, runs, strict=True):
            pending[i].seen.update((c.__name__, m) for c, m in run.warnings)
            point = pending[i].judge(scenario, run.result)
            if point is not None:
                points[i] = point
                del pending[i]
    return [points[i] for i in range(len(tasks))]


def measure(base: Scenario, input: Input, output: Output, frequency: float,
            amplitude: float, rule: SettleRule = DEFAULT_RULE,
            background: Background = "quiet") -> Point:
    """Run ``base`` with the test sine at ``frequency`` until settled; see :class:`SettleRule`."""
    return measure_all([(base, input, output, frequency, amplitude, rule, background)])[0]
