"""The tuning score of the two-axis (stabilization) families (docs/gains.md, "stabilization").

One two-axis run is measured as the report measures it (:func:`eots.analysis.gimbal_metrics.
gimbal_summary`: the first :data:`~eots.analysis.gimbal_metrics.TRANSIENT_S` left out; the
LOS error in µrad): the exposure jitter at the plan's exposure and the drift below the
1 Hz corner, per LOS axis (el, xel) and ``total`` = √(el² + xel²), and per gimbal axis
(az, el) the RMS drive voltage and its total variation per second. Only what the score
and its constraints need is computed (no PSD, no isolation), so a trial costs little more
than its runs. A run that diverges is recorded, not raised (``diverged = True``).

The score :class:`StabilizationObjective` sums, over the plan's scenarios,
``exposure jitter total + drift_weight × drift total`` (µrad).
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass
from typing import Any

import numpy as np

from eots.analysis import jitter
from eots.analysis.gimbal_metrics import TRANSIENT_S, exposure_label, measured_window
from eots.analysis.metrics import total_variation
from eots.config.gimbal_scenario import GimbalScenario
from eots.sim.simulate import SimulationDiverged, simulate

AXES = ("az", "el")
LOS_AXES = ("el", "xel")
#: the measures of one two-axis run (µrad, V, V/s), as recorded in a family's results
MEASURE_NAMES = (
    *(f"exposure_jitter_{a}_urad" for a in (*LOS_AXES, "total")),
    *(f"drift_{a}_urad" for a in (*LOS_AXES, "total")),
    *(f"rms_control_V_{a}" for a in AXES),
    *(f"control_variation_V_per_s_{a}" for a in AXES),
)


def gimbal_measures(result, exposure: float, transient: float = TRANSIENT_S
                    ) -> dict[str, float]:
    """The :data:`MEASURE_NAMES` of a finished two-axis run (``exposure`` in s)."""
    s = result.signals
    keep = measured_window(s["t"], transient)
    t = s["t"][keep]
    out: dict[str, float] = {}
    drift, expo = {}, {}
    for axis in LOS_AXES:
        e = s[f"los_{axis}"][keep]
        drift[axis] = jitter.drift_jitter_urad(t, e)[0]
        expo[axis] = jitter.exposure_jitter_urad(t, e, exposure)
    for name, values in (("exposure_jitter", expo), ("drift", drift)):
        for axis in LOS_AXES:
            out[f"{name}_{axis}_urad"] = float(values[axis])
        out[f"{name}_total_urad"] = math.hypot(values["el"], values["xel"])
    span = float(t[-1] - t[0])
    for axis in AXES:
        u = s[f"voltage_{axis}"][keep]
        out[f"rms_control_V_{axis}"] = float(np.sqrt(np.mean(u * u)))
        out[f"control_variation_V_per_s_{axis}"] = total_variation(u) / span
    return out


def evaluate_gimbal(scenario: GimbalScenario, exposure: float) -> dict[str, Any]:
    """Simulate a two-axis ``scenario`` and return its measures; a divergence gives
    ``diverged = True``, ``diverged_at_s`` and every measure NaN."""
    try:
        result = simulate(scenario)
    except SimulationDiverged as exc:
        return dict.fromkeys(MEASURE_NAMES, math.nan) | {"diverged": True,
                                                         "diverged_at_s": exc.time}
    return gimbal_measures(result, exposure) | {"diverged": False, "diverged_at_s": None}


def evaluate_all(scenarios: Mapping[str, GimbalScenario], exposure: float) -> dict[str, Any]:
    """Every scenario's measures under its name, and ``diverged`` if one diverged (the
    scenarios after a diverged one are not run)."""
    out: dict[str, Any] = {"diverged": False}
    for name, scenario in scenarios.items():
        out[name] = run = evaluate_gimbal(scenario, exposure)
        if run["diverged"]:
            out["diverged"] = True
            break
    return out


@dataclass(frozen=True)
class StabilizationObjective:
    """J = Σ over the scenarios of (exposure jitter total + w · drift total), in µrad.

    ``drift_weight`` w is dimensionless: with w = 0.02, 50 µrad of drift (below 1 Hz)
    costs as much as 1 µrad of exposure jitter.
    """

    exposure: float
    drift_weight: float
    scenarios: tuple[str, ...]

    def __post_init__(self) -> None:
        if not (math.isfinite(self.exposure) and self.exposure > 0):
            raise ValueError(f"exposure must be > 0 s; got {self.exposure}")
        if not (math.isfinite(self.drift_weight) and self.drift_weight >= 0):
            raise ValueError(f"drift_weight must be ≥ 0; got {self.drift_weight}")
        if not self.scenarios:
            raise ValueError("scenarios: give at least one two-axis scenario")

    def term(self, run: Mapping[str, Any]) -> float:
        """One scenario's share of J."""
        return float(run["exposure_jitter_total_urad"]) + self.drift_weight * float(
            run["drift_total_urad"])

    def __call__(self, runs: Mapping[str, Any]) -> float:
        """The score of :func:`evaluate_all`'s record (``inf`` if a run diverged)."""
        if runs["diverged"]:
            return math.inf
        return sum(self.term(runs[name]) for name in self.scenarios)

    def describe(self) -> str:
        return (f"sum over {', '.join(self.scenarios)} of {exposure_label(self.exposure)} "
                f"exposure jitter total [urad] + {self.drift_weight:g} x drift (< 1 Hz) total "
                "[urad]")
