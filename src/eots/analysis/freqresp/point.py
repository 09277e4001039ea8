"""One frequency of a sine-stream sweep: run, check it settled, extract the response
(docs/frequency.md §1–2)."""

from __future__ import annotations

import math
import warnings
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
from eots.sim.simulate import simulate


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


def measure(base: Scenario, input: Input, output: Output, frequency: float,
            amplitude: float, rule: SettleRule = DEFAULT_RULE,
            background: Background = "quiet") -> Point:
    """Run ``base`` with the test sine at ``frequency`` until settled; see :class:`SettleRule`."""
    settle = rule.first_settle(frequency)
    periods = rule.window_periods(frequency)
    seen: set[tuple[str, str]] = set()
    while True:
        duration = settle + 2 * periods / frequency
        scenario = excited(base, input, frequency, amplitude, duration, background)
        with warnings.catch_warnings(record=True) as caught:
            warnings.simplefilter("always")
            result = simulate(scenario, throw=False)
        seen.update((w.category.__name__, str(w.message)) for w in caught)
        if not result.success:
            return Point(frequency, amplitude, complex("nan"), math.nan, False,
                         scenario.duration, result.message, tuple(sorted(seen)))
        first, second = _windows(result.t, result[output], frequency, periods,
                                 scenario.duration)
        settled = agree(first, second, rule.tolerance)
        if settled or 2 * settle + 2 * periods / frequency > rule.max_duration:
            return Point(frequency, amplitude, second.phasor / amplitude, second.distortion,
                         settled, scenario.duration, "", tuple(sorted(seen)))
        settle *= 2
