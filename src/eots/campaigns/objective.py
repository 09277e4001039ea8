"""What one campaign run measures, and the tuning score built from it (docs/baselines.md §4).

Every measure is a sum over the logged rows of a run (1 ms log), in the units an engineer
reads: degrees, volts, seconds (:mod:`eots.sim.running_metrics`: RMS and ITAE of e by the
trapezoid rule, max |e|, RMS and total variation of U, and the same over the second half;
they agree with :mod:`eots.analysis.metrics`, the report's, to rounding). The batch kernel
accumulates them as it runs, :func:`measures` sums the same way over a logged result.
A run that diverges is a failure, not an exception: :func:`evaluate` records it.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass
from typing import Literal

from eots.config.scenario import Scenario
from eots.sim.batch import simulate_batch
from eots.sim.result import Result
from eots.sim.running_metrics import series_measures
from eots.sim.simulate import SimulationDiverged, simulate

ErrorMeasure = Literal["rms", "itae"]


ERROR_MEASURES = {"rms": "rms_error_deg", "itae": "itae_deg"}  # name -> key of measures()
MEASURE_NAMES = ("rms_error_deg", "itae_deg", "max_error_deg", "late_rms_error_deg",
                 "rms_control_V", "control_variation_V_per_s",
                 "late_control_variation_V_per_s", "late_saturation_fraction")


def measures(result: Result, drive_limit: float | None) -> dict[str, float]:
    """The measures of one finished run (degrees, volts, seconds), summed over its logged
    rows by :mod:`eots.sim.running_metrics`, the sums a batch run accumulates (so a
    campaign's numbers do not depend on whether its runs kept their traces)."""
    return series_measures(result.t, result.error, result.voltage, drive_limit)


STEP_METRICS = ("settling_time_s", "settling_time_001deg_s", "overshoot_pct",
                "steady_state_error_deg")  # of eots.analysis.metrics.summary, for steps


def evaluate(scenario: Scenario, *, step_metrics: bool = False
             ) -> dict[str, float | bool | None]:
    """Simulate ``scenario`` and return its measures; a divergence is recorded as
    ``diverged = True`` with ``diverged_at_s`` and every measure NaN.

    ``step_metrics``: for a step reference, add the settling times (2 % of the travel
    and 0.01°), overshoot and steady-state error of :func:`eots.analysis.metrics.summary`
    (NaN when the run does not settle), the measures a step is judged by.
    """
    is_step = step_metrics and scenario.reference.kind == "step"
    try:
        result = simulate(scenario)
    except SimulationDiverged as exc:
        return _failed(is_step, exc.time)
    return _row(measures(result, scenario.rig.drive_limit), result if is_step else None)


def _failed(is_step: bool, time: float) -> dict[str, float | bool | None]:
    failed = dict.fromkeys(MEASURE_NAMES + (STEP_METRICS if is_step else ()), math.nan)
    return failed | {"diverged": True, "diverged_at_s": time}


def _row(values: dict[str, float], step: Result | None) -> dict[str, float | bool | None]:
    """A finished run's row: its measures, and the step measures of ``step`` if given."""
    row: dict[str, float | bool | None] = dict(values)
    if step is not None:
        from eots.analysis.metrics import summary

        found = summary(step)
        row |= {k: math.nan if found[k] is None else float(found[k]) for k in STEP_METRICS}
    return row | {"diverged": False, "diverged_at_s": None}


def evaluate_batch(scenarios: Sequence[Scenario], *, step_metrics: bool = False,
                   threads: int | None = None) -> list[dict[str, float | bool | None]]:
    """:func:`evaluate` of many scenarios, one batch kernel call per controller kind and
    mode (:func:`eots.sim.batch.simulate_batch`), ``threads`` runs at a time;
    each row has the bits :func:`evaluate` gives for its scenario alone.

    Traces are kept only where the step measures need them (step references with
    ``step_metrics``): those runs go through their own batch call, so a run that needs no
    trace never has one allocated (what :func:`eots.campaigns.runner.chunk_size` counts);
    the other measures are accumulated in the kernel.
    """
    traced = [step_metrics and s.reference.kind == "step" for s in scenarios]
    runs: list = [None] * len(scenarios)
    for keep in (True, False):
        members = [i for i, t in enumerate(traced) if t == keep]
        if members:
            batch = simulate_batch([scenarios[i] for i in members], traces=keep,
                                   threads=threads)
            for i, run in zip(members, batch, strict=True):
                runs[i] = run
    out = []
    for is_step, run in zip(traced, runs, strict=True):
        if run.measures is None:
            out.append(_failed(is_step, run.time))
        else:
            out.append(_row(run.measures, run.result if is_step else None))
    return out


@dataclass(frozen=True)
class Objective:
    """J = E + w · TV(U)/T: the error measure E (deg) plus a small chattering weight.

    ``chatter_weight`` w is in degrees per V/s: with w = 1e-6, chattering of
    1 000 V/s costs as much as 0.001° of error.
    """

    error_measure: ErrorMeasure
    chatter_weight: float

    def __post_init__(self) -> None:
        if self.error_measure not in ERROR_MEASURES:
            raise ValueError(f"error_measure must be one of {sorted(ERROR_MEASURES)}; "
                             f"got {self.error_measure!r}")
        if not self.chatter_weight >= 0:
            raise ValueError(f"chatter_weight must be ≥ 0; got {self.chatter_weight}")

    def __call__(self, run: dict[str, float | bool | None]) -> float:
        """The score of one evaluated run (``inf`` if it diverged)."""
        if run["diverged"]:
            return math.inf
        error = float(run[ERROR_MEASURES[self.error_measure]])
        return error + self.chatter_weight * float(run["control_variation_V_per_s"])

    def describe(self) -> str:
        name = {"rms": "RMS e", "itae": "ITAE-weighted mean |e|"}[self.error_measure]
        return f"{name} [deg] + {self.chatter_weight:g} deg/(V/s) x TV(U)/T [V/s]"
