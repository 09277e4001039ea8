"""What one campaign run measures, and the tuning score built from it (docs/baselines.md §4).

Every measure is computed from the logged signals of a :class:`~eots.sim.result.Result`
(1 ms log), in the units an engineer reads: degrees, volts, seconds; RMS and total
variation are those of :mod:`eots.analysis.metrics`, so campaign numbers match the
report's. A run that diverges is a failure, not an exception: :func:`evaluate` records it.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Literal

import numpy as np

from eots.analysis.metrics import rms, total_variation
from eots.config.scenario import Scenario
from eots.sim.result import Result
from eots.sim.simulate import SimulationDiverged, simulate

ErrorMeasure = Literal["rms", "itae"]
SATURATION_MARGIN = 0.98  # |U| ≥ 98 % of the drive limit counts as saturated


def rms_error_deg(t: np.ndarray, error: np.ndarray) -> float:
    """Time-weighted RMS of e = y − yd in degrees (paper Tables 2–3)."""
    return math.degrees(rms(t, error))


def itae_deg(t: np.ndarray, error: np.ndarray) -> float:
    """Time-weighted mean |e| in degrees: ∫ t|e| dt / ∫ t dt over the run.

    The ITAE criterion normalised so that a constant error e0 scores |e0|; it rewards
    fast settling, no overshoot and a small steady error, where plain RMS over a step
    is dominated by the drive-limited slew.
    """
    tau = t - t[0]
    return math.degrees(float(np.trapezoid(tau * np.abs(error), t) / np.trapezoid(tau, t)))


ERROR_MEASURES = {"rms": "rms_error_deg", "itae": "itae_deg"}  # name -> key of measures()
MEASURE_NAMES = ("rms_error_deg", "itae_deg", "max_error_deg", "late_rms_error_deg",
                 "rms_control_V", "control_variation_V_per_s",
                 "late_control_variation_V_per_s", "late_saturation_fraction")


def control_variation_rate(t: np.ndarray, voltage: np.ndarray) -> float:
    """Total variation of U per second, V/s: Σ|U_k+1 − U_k| / duration (chattering)."""
    return total_variation(voltage) / float(t[-1] - t[0])


def saturation_fraction(voltage: np.ndarray, drive_limit: float | None) -> float:
    """Share of samples with |U| ≥ 98 % of the drive limit (0 without a limit)."""
    if drive_limit is None:
        return 0.0
    return float(np.mean(np.abs(voltage) >= SATURATION_MARGIN * drive_limit))


def second_half(t: np.ndarray) -> np.ndarray:
    """Mask of the samples after the run's midpoint (past any start-up transient)."""
    return t >= 0.5 * (t[0] + t[-1])


def measures(result: Result, drive_limit: float | None) -> dict[str, float]:
    """The measures of one finished run (degrees, volts, seconds)."""
    t, e, u = result.t, result.error, result.voltage
    late = second_half(t)
    return {
        "rms_error_deg": rms_error_deg(t, e),
        "itae_deg": itae_deg(t, e),
        "max_error_deg": math.degrees(float(np.max(np.abs(e)))),
        "late_rms_error_deg": rms_error_deg(t[late], e[late]),
        "rms_control_V": rms(t, u),
        "control_variation_V_per_s": control_variation_rate(t, u),
        "late_control_variation_V_per_s": control_variation_rate(t[late], u[late]),
        "late_saturation_fraction": saturation_fraction(u[late], drive_limit),
    }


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
        failed = dict.fromkeys(MEASURE_NAMES + (STEP_METRICS if is_step else ()), math.nan)
        return failed | {"diverged": True, "diverged_at_s": exc.time}
    out = measures(result, scenario.rig.drive_limit)
    if is_step:
        from eots.analysis.metrics import summary

        step = summary(result)
        out |= {k: math.nan if step[k] is None else float(step[k]) for k in STEP_METRICS}
    return out | {"diverged": False, "diverged_at_s": None}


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
