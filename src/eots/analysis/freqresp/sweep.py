"""A sine-stream sweep over frequencies and amplitudes (docs/frequency.md).

>>> fr = frequency_response(scenario, input="disturbance", output="error",
...                         frequencies=log_frequencies(0.1, 200, 30), amplitudes=[0.1])
>>> fr[0].magnitude_db, fr[0].phase_deg, fr[0].to_dict()

Each (frequency, amplitude) is an independent run (:func:`eots.analysis.freqresp.point.
measure`); all of them go through the batch kernel together (:func:`~eots.analysis.freqresp.
point.measure_all`), ``jobs`` runs at a time on threads.
"""

from __future__ import annotations

import math
import os
from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np

from eots.analysis.freqresp.excitation import (
    BASE_INPUTS,
    DEFAULT_RULE,
    INPUT_UNITS,
    INPUTS,
    OUTPUT_UNITS,
    OUTPUTS,
    Background,
    FrequencyResponseError,
    Input,
    Output,
    SettleRule,
)
from eots.analysis.freqresp.point import Point, measure_all
from eots.config.budget import RunTooLarge, check_total_work
from eots.config.sampling import check_below_nyquist, plant_step
from eots.config.scenario import Scenario

#: frequencies × amplitudes of one sweep (each is a run of its own)
MAX_RUNS = 1000


@dataclass(frozen=True)
class FrequencyResponse:
    """The measured response of one scenario at one input amplitude.

    ``response`` is complex, in output SI units per input SI unit (rad/rad, rad/(N m),
    V/rad, V/(N m)); magnitudes in dB are 20 log10 of it.
    """

    scenario: str
    controller: str
    mode: str
    input: str
    output: str
    amplitude: float
    points: tuple[Point, ...]

    @property
    def frequency_hz(self) -> np.ndarray:
        return np.array([p.frequency for p in self.points])

    @property
    def response(self) -> np.ndarray:
        return np.array([p.response for p in self.points])

    @property
    def magnitude_db(self) -> np.ndarray:
        return 20 * np.log10(np.abs(self.response))

    @property
    def phase_deg(self) -> np.ndarray:
        """Phase unwrapped along frequency, the first point in (−180°, 180°]."""
        return np.degrees(np.unwrap(np.angle(self.response)))

    @property
    def isolation_db(self) -> np.ndarray:
        """−|response| in dB: for a base-motion input, the isolation (higher is better)."""
        return -self.magnitude_db

    @property
    def harmonic_distortion(self) -> np.ndarray:
        return np.array([p.distortion for p in self.points])

    @property
    def settled(self) -> np.ndarray:
        return np.array([p.settled for p in self.points])

    @property
    def failures(self) -> list[str]:
        return [p.message for p in self.points if p.message]

    def at(self, frequency: float) -> complex:
        """The response at a measured frequency (within 1e-9 relative)."""
        for p in self.points:
            if math.isclose(p.frequency, frequency, rel_tol=1e-9):
                return p.response
        raise KeyError(f"{frequency:g} Hz was not measured")

    def bandwidth_hz(self, level_db: float = -3.0) -> float | None:
        """The lowest frequency where the magnitude crosses ``level_db`` downwards,
        interpolated in log frequency; ``None`` if it stays above over the sweep."""
        f, m = self.frequency_hz, self.magnitude_db
        below = np.nonzero(m < level_db)[0]
        if below.size == 0:
            return None
        i = below[0]
        if i == 0:
            return float(f[0])
        x = (level_db - m[i - 1]) / (m[i] - m[i - 1])
        return float(10 ** (np.log10(f[i - 1]) + x * (np.log10(f[i]) - np.log10(f[i - 1]))))

    def to_dict(self) -> dict[str, Any]:
        """The ``eots freqresp --json`` object (docs/frequency.md §3); NaN → null."""
        def clean(values) -> list[float | None]:
            return [float(v) if math.isfinite(v) else None for v in values]

        return {
            "frequency_hz": clean(self.frequency_hz),
            "magnitude_db": clean(self.magnitude_db),
            "phase_deg": clean(self.phase_deg),
            "harmonic_distortion": clean(self.harmonic_distortion),
            "settled": [bool(s) for s in self.settled],
            "input": self.input,
            "output": self.output,
            "amplitude": self.amplitude,
            "scenario": self.scenario,
            "controller": self.controller,
            "mode": self.mode,
            "units": {"frequency": "Hz", "amplitude": INPUT_UNITS[self.input],
                      "magnitude": f"dB re 1 {OUTPUT_UNITS[self.output]}/"
                                   f"({INPUT_UNITS[self.input]})",
                      "phase": "deg", "harmonic_distortion": "fraction of AC output energy"},
            "failures": self.failures,
        } | ({"isolation_db": clean(self.isolation_db)} if self.input in BASE_INPUTS else {})


def log_frequencies(fmin: float, fmax: float, points: int) -> np.ndarray:
    """``points`` frequencies spaced evenly in log between fmin and fmax (Hz)."""
    if not 0 < fmin < fmax:
        raise FrequencyResponseError(f"need 0 < fmin < fmax; got fmin = {fmin:g} Hz, "
                                     f"fmax = {fmax:g} Hz")
    if points < 2:
        raise FrequencyResponseError(f"points must be ≥ 2; got {points}")
    return np.geomspace(fmin, fmax, points)


def sweep_work(scenario: Scenario, frequencies: Sequence[float], amplitudes: Sequence[float],
               rule: SettleRule) -> float:
    """Plant steps of every first run (S + 2 W periods, :meth:`SettleRule.shortest_run`):
    the least the sweep costs; a run that does not settle doubles S, up to max_duration."""
    step = plant_step(scenario.solver, scenario.rig)
    return len(amplitudes) * sum(rule.shortest_run(f) for f in frequencies) / step


def check_test_sines(scenario: Any, frequencies: Sequence[float],
                     amplitudes: Sequence[float], unit: str) -> None:
    """One-line errors for test sines that cannot be run: none given, a frequency or an
    amplitude (in ``unit``) not finite and > 0, a frequency at or above the Nyquist rate
    of what samples it (the controller on the rig, the plant step ideal)."""
    if len(frequencies) == 0 or len(amplitudes) == 0:
        raise FrequencyResponseError("need at least one frequency and one amplitude")
    for f in frequencies:
        if not (math.isfinite(f) and f > 0):
            raise FrequencyResponseError(f"frequencies must be finite and > 0 Hz; got {f:g}")
    for a in amplitudes:
        if not (math.isfinite(a) and a > 0):
            raise FrequencyResponseError(f"amplitudes must be > 0 {unit}; got {a:g}")
    if scenario.rig.mode == "rig":
        step, sampler = scenario.rig.sample_period, "controller sample period (rig.sample_period)"
    else:
        step, sampler = scenario.solver.step, "plant step (solver.step)"
    check_below_nyquist("test sine", max(frequencies), step, sampler, FrequencyResponseError)


def check_sweep(scenario: Scenario, input: str, output: str, frequencies: Sequence[float],
                amplitudes: Sequence[float], rule: SettleRule) -> None:
    """One-line errors for a sweep that cannot be run (docs/frequency.md §4)."""
    if input not in INPUTS:
        raise FrequencyResponseError(f"unknown input {input!r}; valid: {', '.join(INPUTS)}")
    if output not in OUTPUTS:
        raise FrequencyResponseError(f"unknown output {output!r}; valid: {', '.join(OUTPUTS)}")
    if not isinstance(scenario, Scenario):
        raise FrequencyResponseError(
            f"the frequency response is measured on one-axis scenarios only; "
            f"{getattr(scenario, 'name', '?')!r} is a two-axis scenario")
    check_test_sines(scenario, frequencies, amplitudes, INPUT_UNITS[input])
    runs = len(frequencies) * len(amplitudes)
    work = sweep_work(scenario, frequencies, amplitudes, rule)
    if runs > MAX_RUNS:
        raise FrequencyResponseError(
            f"{len(frequencies)} frequencies × {len(amplitudes)} amplitudes are {runs} runs "
            f"(limit {MAX_RUNS}) of at least {work:.3g} plant steps in all; give fewer "
            "frequencies")
    try:
        check_total_work("sweep", runs, work, hint="give fewer or higher frequencies")
    except RunTooLarge as exc:
        raise FrequencyResponseError(str(exc)) from None
    low = min(frequencies)
    need = rule.shortest_run(low)
    if need > rule.max_duration:
        raise FrequencyResponseError(
            f"{low:g} Hz needs a run of at least {need:g} s (settle "
            f"{rule.first_settle(low):g} s + 2 × {rule.window_periods(low)} periods), longer "
            f"than the maximum run length {rule.max_duration:g} s; raise the maximum or the "
            "lowest frequency")


def frequency_response(scenario: Scenario, *, input: Input = "disturbance",
                       output: Output = "error", frequencies: Sequence[float],
                       amplitudes: Sequence[float], rule: SettleRule = DEFAULT_RULE,
                       background: Background = "quiet",
                       jobs: int = 1) -> list[FrequencyResponse]:
    """Measure the response at every frequency, for each amplitude (SI: rad or N m).

    One :class:`FrequencyResponse` per amplitude, in the order given. ``jobs`` threads
    (at most the CPU count) share the runs.
    """
    frequencies = [float(f) for f in frequencies]
    amplitudes = [float(a) for a in amplitudes]
    check_sweep(scenario, input, output, frequencies, amplitudes, rule)
    cores = os.cpu_count() or 1
    if not 1 <= jobs <= cores:
        raise FrequencyResponseError(f"jobs must lie between 1 and {cores} (the CPU count); "
                                     f"got {jobs}")
    tasks = [(scenario, input, output, f, a, rule, background)
             for a in amplitudes for f in frequencies]
    points = measure_all(tasks, threads=jobs)
    controller = scenario.controller_id or scenario.controller.kind
    n = len(frequencies)
    return [FrequencyResponse(scenario.name, controller, scenario.rig.mode, input, output, a,
                              tuple(points[i * n:(i + 1) * n]))
            for i, a in enumerate(amplitudes)]
