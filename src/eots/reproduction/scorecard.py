"""NFTSM against the AIBSM baseline on every error metric of each scenario: the headline.

A claim's rule picks one metric (the 2 % settling time of a step, say); the headline
must not. For each scenario the scorecard compares NFTSM with AIBSM on every error
metric of that kind of run (``STEP_METRICS`` or ``TRACKING_METRICS``) with the verdicts'
5 % margin, and calls the scenario a win, a loss or mixed.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass

from eots.reproduction.plan import SCENARIO_BY_ID
from eots.reproduction.verdicts import METRIC_NAMES, Metrics, beats, show_metric, value

# Every error metric of a step run, steady-state oscillation included; not the shorter
# list of eots.campaigns.objective.STEP_METRICS, which is what a campaign row records.
STEP_METRICS = ("settling_time_s", "settling_time_001deg_s", "overshoot_pct",
                "steady_state_error_deg", "steady_state_oscillation_deg")
TRACKING_METRICS = ("rms_error_deg", "max_error_deg", "peak_to_peak_error_deg")


@dataclass(frozen=True)
class Score:
    """One scenario: the metrics on which NFTSM is better, worse, or within the margin."""

    scenario: str
    mode: str
    better: tuple[str, ...]
    worse: tuple[str, ...]
    even: tuple[str, ...]
    numbers: tuple[str, ...]

    @property
    def outcome(self) -> str:
        if self.better and not self.worse:
            return "better"
        if self.worse and not self.better:
            return "worse"
        return "mixed" if self.better else "even"


def score(metrics: Metrics, scenario: str, mode: str, controller: str = "nftsm",
          rival: str = "aibsm") -> Score:
    """Compare ``controller`` with ``rival`` on every error metric of ``scenario``."""
    runs = metrics[scenario]
    keys = STEP_METRICS if SCENARIO_BY_ID[scenario].is_step else TRACKING_METRICS
    better, worse, even, numbers = [], [], [], []
    for key in keys:
        a, b = value(runs, controller, key), value(runs, rival, key)
        (better if beats(a, b) else worse if beats(b, a) else even).append(key)
        numbers.append(f"{METRIC_NAMES[key]} {show_metric(key, a)} vs {show_metric(key, b)}")
    return Score(scenario, mode, tuple(better), tuple(worse), tuple(even), tuple(numbers))


def scorecard(metrics: Metrics, modes: Mapping[str, str]) -> list[Score]:
    """A :class:`Score` for every scenario present in ``metrics``, in plan order."""
    return [score(metrics, s, modes[s]) for s in SCENARIO_BY_ID if s in metrics]


def _names(keys: Sequence[str]) -> str:
    return ", ".join(METRIC_NAMES[k] for k in keys)


def headline(scores: Sequence[Score]) -> str:
    """One paragraph: where NFTSM is better than AIBSM on every error metric, worse on
    every one, or mixed (and on which)."""
    if not scores:
        return ""

    def names(outcome: str) -> str:
        return ", ".join(f"{s.scenario} ({s.mode})" for s in scores if s.outcome == outcome)

    parts = [f"{label} in {names(o)}" for o, label in
             (("better", "better on all"), ("worse", "worse on all"),
              ("even", "within 5 % on all")) if names(o)]
    mixed = [f"{s.scenario} ({s.mode}: better on {_names(s.better)}; worse on "
             f"{_names(s.worse)})" for s in scores if s.outcome == "mixed"]
    if mixed:
        parts.append("mixed in " + ", ".join(mixed))
    wins = sum(s.outcome == "better" for s in scores)
    return (f"NFTSM against the AIBSM baseline, every error metric of each scenario weighed "
            f"(5 % margin): NFTSM wins outright in {wins} of {len(scores)} scenarios — "
            + "; ".join(parts) + ".")
