"""The sine-stream experiment: which scenario runs at each frequency, and for how long
(docs/frequency.md §1).

A test sine ``amplitude · sin(2π f t)`` is added at the input, on a copy of the scenario:
to the reference (as a sine component) or to the disturbance torque (as a torque sine).
With ``background = "quiet"`` (the default) the scenario's own excitation is removed
first: the reference holds the initial angle and the disturbance keeps only its constant
part (the operating point), so the measured response is the response to the test sine
alone; the rig (sampling, encoder, noise, estimator, drive limit, delay) is kept.
``"scenario"`` keeps the scenario's reference and disturbance and adds the test sine.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Literal

from eots.config.rig import Solver
from eots.config.scenario import Scenario
from eots.config.signals import (
    Disturbance,
    RampReference,
    Sine,
    SineReference,
    TorqueSine,
)

Input = Literal["reference", "disturbance"]
Output = Literal["error", "angle", "voltage"]
Background = Literal["quiet", "scenario"]
INPUTS: tuple[str, ...] = ("reference", "disturbance")
OUTPUTS: tuple[str, ...] = ("error", "angle", "voltage")
#: two-axis scenarios: a base rate in, the LOS rate about one LOS axis out
#: (eots.analysis.freqresp.isolation)
BASE_INPUTS = {"base-roll": "roll", "base-pitch": "pitch", "base-yaw": "yaw"}
LOS_OUTPUTS = {"los-el": "el", "los-xel": "xel"}
INPUT_UNITS = {"reference": "rad", "disturbance": "N*m"} | dict.fromkeys(BASE_INPUTS, "rad/s")
OUTPUT_UNITS = {"error": "rad", "angle": "rad", "voltage": "V"} | dict.fromkeys(LOS_OUTPUTS,
                                                                             "rad/s")
#: logged samples per period of the test sine, at least (log period ≤ 1 ms as well)
SAMPLES_PER_PERIOD = 50


class FrequencyResponseError(ValueError):
    """A sweep that cannot be run as asked, in one line."""


@dataclass(frozen=True)
class SettleRule:
    """How long each frequency runs (docs/frequency.md §1).

    A run lasts a settling time S followed by two measurement windows of W whole periods;
    S starts at max(``periods``/f, ``time``), W = max(``measure_periods``,
    ⌈``measure_time``·f⌉) periods. The response is settled when the first harmonics of
    the two windows agree within ``tolerance`` (relative) or within 3 standard errors
    of the fits; otherwise S is doubled and the run repeated, up to ``max_duration``.
    """

    periods: float = 2.0
    time: float = 1.0
    measure_periods: int = 3
    measure_time: float = 0.1
    tolerance: float = 2e-3
    max_duration: float = 600.0

    def __post_init__(self) -> None:
        for name in ("periods", "time", "measure_time", "tolerance", "max_duration"):
            if not getattr(self, name) > 0:
                raise FrequencyResponseError(f"settle rule: {name} must be > 0; "
                                             f"got {getattr(self, name)}")
        if self.measure_periods < 1:
            raise FrequencyResponseError(
                f"settle rule: measure_periods must be ≥ 1; got {self.measure_periods}")

    def window_periods(self, frequency: float) -> int:
        """W: whole periods in each measurement window."""
        return max(self.measure_periods, math.ceil(self.measure_time * frequency - 1e-9))

    def first_settle(self, frequency: float) -> float:
        """S of the first run, s."""
        return max(self.periods / frequency, self.time)

    def shortest_run(self, frequency: float) -> float:
        """The first run's length: S + 2 W periods, s."""
        return self.first_settle(frequency) + 2 * self.window_periods(frequency) / frequency


DEFAULT_RULE = SettleRule()


def plant_step(scenario: Scenario) -> float:
    """The engine's plant step h: ``solver.step``, or the rig's sample period split into
    whole substeps."""
    if scenario.rig.mode == "rig":
        ts = scenario.rig.sample_period
        return ts / max(1, math.ceil(ts / scenario.solver.step - 1e-9))
    return scenario.solver.step


def excited(base: Scenario, input: Input, frequency: float, amplitude: float,
            duration: float, background: Background = "quiet") -> Scenario:
    """``base`` with the test sine at ``input``, lasting at least ``duration`` (rounded up
    to whole samples) and logged at ≥ ``SAMPLES_PER_PERIOD`` samples per period."""
    reference, disturbance = base.reference, base.disturbance
    if background == "quiet":
        reference = RampReference(rate=0.0, initial=base.initial_angle)
        disturbance = Disturbance(constant=disturbance.constant)
    if input == "reference":
        test = Sine(amplitude=amplitude, frequency=frequency)
        if isinstance(reference, SineReference):
            reference = reference.model_copy(update={"components": (*reference.components,
                                                                    test)})
        elif isinstance(reference, RampReference) and reference.rate == 0.0:
            reference = SineReference(offset=reference.initial, components=(test,))
        else:
            raise FrequencyResponseError(
                f"background 'scenario' adds the test sine to a sine reference; scenario "
                f"{base.name!r} has a {reference.kind} reference (use background 'quiet')")
    else:
        test = TorqueSine(amplitude=amplitude, frequency=frequency)
        disturbance = disturbance.model_copy(update={"sines": (*disturbance.sines, test)})
    quantum = base.rig.sample_period if base.rig.mode == "rig" else base.solver.step
    duration = math.ceil(duration / quantum - 1e-9) * quantum
    h = plant_step(base)
    per_log = max(1, min(math.floor(1.0 / (frequency * SAMPLES_PER_PERIOD * h) + 1e-9),
                         math.floor(1e-3 / h + 1e-9)))
    solver = Solver(step=base.solver.step, log_period=per_log * h,
                    max_rate=base.solver.max_rate)
    return base.with_(reference=reference, disturbance=disturbance, duration=duration,
                      solver=solver, name=f"{base.name}@{frequency:g}Hz")
