"""A verdict for each claim of the paper, computed from the measured metrics.

Each claim is checked in several scenarios (the rig experiment and its ideal variant,
where both exist). The verdict is

- ``confirmed`` when the check holds in every scenario,
- ``not confirmed`` when it holds in none,
- ``depends on <assumption>`` otherwise: on the loop (rig vs ideal) when the split
  follows the mode, else on the scenario.

"A beats B" means A's metric is at least ``MARGIN`` (5 %) below B's; a run that
diverged, or a step that never settles, counts as an infinite metric. "About x" means
within ``TOLERANCE`` (±50 %) of x. Nothing here is hard-coded: change the metrics and
the verdicts change.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Mapping
from dataclasses import dataclass
from typing import Any

from eots.reproduction.paper import ENCODER_RESOLUTION_DEG, PROPOSED, REF3, STEP, TABLES
from eots.reproduction.plan import SCENARIO_BY_ID

MARGIN = 0.05
TOLERANCE = 0.5

METRIC_UNITS = {
    "rms_error_deg": "°", "max_error_deg": "°", "max_error_pct": " % of amplitude",
    "peak_to_peak_error_deg": "°", "settling_time_s": " s", "settling_time_001deg_s": " s",
    "overshoot_pct": " % of travel", "steady_state_error_deg": "°",
    "steady_state_oscillation_deg": "°", "friction_estimate_rms_error_Nm": " N m",
}
"""The unit every metric a verdict quotes is printed with."""
METRIC_NAMES = {
    "rms_error_deg": "RMS e", "max_error_deg": "max |e|", "max_error_pct": "max |e| %",
    "peak_to_peak_error_deg": "peak-to-peak e", "settling_time_s": "2 % settling",
    "settling_time_001deg_s": "0.01° settling", "overshoot_pct": "overshoot",
    "steady_state_error_deg": "steady-state |e|",
    "steady_state_oscillation_deg": "steady-state peak-to-peak",
    "friction_estimate_rms_error_Nm": "RMS F̂ − F_f",
}

Metrics = Mapping[str, Mapping[str, Mapping[str, Any] | None]]
"""scenario id → controller id → metrics (``None`` when the run diverged)."""


@dataclass(frozen=True)
class Check:
    """A claim's check in one scenario: the full ``evidence``, a ``short`` form for the
    summary table and, for a check against a paper figure that fails, ``side`` =
    "better" or "worse" (eots's value below or above the paper's tolerance band)."""

    scenario: str
    holds: bool
    evidence: str
    short: str = ""
    side: str = ""


@dataclass(frozen=True)
class Verdict:
    claim_id: str
    source: str
    claim: str
    rule: str
    verdict: str
    checks: tuple[Check, ...]

    @property
    def reading(self) -> str:
        """What a failed check against a paper figure means: eots does better (not a
        failure of the controller) or worse than the paper; "" otherwise."""
        sides = {c.side for c in self.checks if not c.holds}
        if sides == {"better"}:
            return "eots better than the paper's number: not a failure"
        if sides == {"worse"}:
            return "eots does worse than the paper's number"
        return ""

    def as_dict(self) -> dict[str, Any]:
        return {"claim_id": self.claim_id, "source": self.source, "claim": self.claim,
                "rule": self.rule, "verdict": self.verdict, "reading": self.reading,
                "checks": [c.__dict__ for c in self.checks]}


Test = Callable[[Mapping[str, Mapping[str, Any] | None], str], tuple]
"""(runs, scenario) → (holds, evidence, short[, side]): the fields of a :class:`Check`."""


@dataclass(frozen=True)
class Claim:
    claim_id: str
    source: str
    claim: str
    rule: str
    scenarios: tuple[str, ...]
    test: Test


def value(runs: Mapping[str, Mapping[str, Any] | None], controller: str, key: str) -> float:
    """A lower-is-better metric; ``inf`` for a diverged run or a missing value."""
    metrics = runs.get(controller)
    v = None if metrics is None else metrics.get(key)
    return math.inf if v is None else float(v)


def beats(a: float, b: float, margin: float = MARGIN) -> bool:
    """``a`` is at least ``margin`` below ``b`` (a finite value beats an infinite one)."""
    if math.isinf(a):
        return False
    return math.isinf(b) or a <= (1 - margin) * b


def near(a: float, target: float, tolerance: float = TOLERANCE) -> bool:
    """``a`` lies within ``tolerance`` (relative) of ``target``."""
    return abs(a - target) <= tolerance * abs(target)


def show(v: float, unit: str = "") -> str:
    """A metric for the evidence text: 4 significant digits, ``diverged/none`` for inf."""
    if math.isinf(v):
        return "none (diverged or not reached)"
    return f"{v:.4g}{unit}"


def show_metric(key: str, v: float, digits: int = 4) -> str:
    """``v`` with the unit of metric ``key`` ("not settled" for a settling time never
    reached)."""
    if math.isinf(v):
        return "not settled" if key.startswith("settling") else show(v)
    return f"{v:.{digits}g}{METRIC_UNITS.get(key, '')}"


def _ratio(a: float, b: float) -> str:
    if math.isinf(a) or math.isinf(b) or b == 0:
        return "n/a"
    return f"{a / b:.2g}"


def beats_on(rival: str, keys: tuple[str, ...], *, paper: str | None = None,
             controller: str = "nftsm") -> Test:
    """``controller`` beats ``rival`` on every metric of ``keys``; optional paper ratios."""

    def test(runs, scenario):
        parts, short, holds = [], [], True
        for key in keys:
            a, b = value(runs, controller, key), value(runs, rival, key)
            holds &= beats(a, b)
            text = (f"{METRIC_NAMES[key]}: {controller} {show_metric(key, a)} vs {rival} "
                    f"{show_metric(key, b)} (ratio {_ratio(a, b)}")
            brief = f"{METRIC_NAMES[key]} ×{_ratio(a, b)}"
            if paper:
                p = TABLES[paper]
                text += f"; paper {p[PROPOSED][key] / p[REF3][key]:.2f}"
                brief += f" (paper ×{p[PROPOSED][key] / p[REF3][key]:.2f})"
            parts.append(text + ")")
            short.append(brief)
        return holds, "; ".join(parts), ", ".join(short)

    return test


def beats_primary(rival: str, *, step_key: str, tracking_key: str = "rms_error_deg",
                  controller: str = "nftsm") -> Test:
    """``controller`` beats ``rival`` on ``step_key`` for steps, ``tracking_key`` otherwise."""

    def test(runs, scenario):
        key = step_key if SCENARIO_BY_ID[scenario].is_step else tracking_key
        return beats_on(rival, (key,), controller=controller)(runs, scenario)

    return test


def near_paper(keys: tuple[str, ...], reference: Mapping[str, float],
               controller: str = "nftsm") -> Test:
    """Every metric of ``controller`` within ``TOLERANCE`` of the paper's value."""

    def test(runs, scenario):
        parts, short, holds, sides = [], [], True, set()
        for key in keys:
            a, target = value(runs, controller, key), reference[key]
            ok = near(a, target)
            holds &= ok
            if not ok:
                sides.add("better" if a < target else "worse")
            unit = METRIC_UNITS.get(key, "")
            parts.append(f"{METRIC_NAMES[key]}: eots {show_metric(key, a)} vs paper "
                         f"{target:g}{unit} (ratio {_ratio(a, target)})")
            lower, higher = ("faster", "slower") if key.startswith("settling") else \
                ("lower", "higher")
            factor = (f"{target / a:.2g}× {lower}" if 0 < a < target else
                      f"{a / target:.2g}× {higher}" if math.isfinite(a) and a > target else "")
            short.append(f"{show_metric(key, a, 3)} vs paper {target:g}{unit}"
                         + (f" ({factor})" if factor and not ok else ""))
        side = "" if holds else (sides.pop() if len(sides) == 1 else "mixed")
        return holds, "; ".join(parts), ", ".join(short), side

    return test


def at_most(key: str, bound: Callable[[Mapping[str, Any]], float], what: str,
            controller: str = "nftsm") -> Test:
    """``controller``'s ``key`` ≤ ``bound(metrics)``."""

    def test(runs, scenario):
        metrics = runs.get(controller)
        if metrics is None:
            return False, f"{controller} diverged", "diverged"
        a, b = value(runs, controller, key), bound(metrics)
        unit = METRIC_UNITS.get(key, "")
        return (a <= b, f"{METRIC_NAMES[key]}: {controller} {show_metric(key, a)} "
                f"(bound {b:.4g}{unit}: {what})", f"{show_metric(key, a, 3)} (bound {b:.2g}{unit})")

    return test


def _one_count_pct(metrics: Mapping[str, Any]) -> float:
    return 100.0 * ENCODER_RESOLUTION_DEG / metrics["reference_amplitude_deg"]


STEP_PAIR = ("step", "step-ideal")
TRACKING = ("sim-sine", "sine", "multisine", "sine-ideal", "multisine-ideal")

CLAIMS: tuple[Claim, ...] = (
    Claim("sim-sine-error", "§IV, Fig. 3(b)",
          "in simulation the proposed controller's tracking error is smaller than [3]'s",
          "NFTSM beats AIBSM on RMS and on max |e|", ("sim-sine",),
          beats_on("aibsm", ("rms_error_deg", "max_error_deg"))),
    Claim("sim-sine-friction", "§IV, Fig. 3(d–f)",
          "the proposed friction observer estimates the friction better than [3]'s",
          "NFTSM beats AIBSM on the RMS of F̂ − F_f", ("sim-sine",),
          beats_on("aibsm", ("friction_estimate_rms_error_Nm",))),
    Claim("step-settling", "§V-A, Fig. 6(a)", "the axis reaches the 20° set angle in about 0.9 s",
          f"NFTSM's 2 % settling time within ±{TOLERANCE:.0%} of {STEP['settling_time_s']} s",
          STEP_PAIR, near_paper(("settling_time_s",), STEP)),
    Claim("step-overshoot", "§V-A, Fig. 6(a)", "the step response has no overshoot",
          f"NFTSM's overshoot ≤ one encoder count ({ENCODER_RESOLUTION_DEG}°) of the travel",
          STEP_PAIR, at_most("overshoot_pct", _one_count_pct, "one count")),
    Claim("step-steady-state", "§V-A, Fig. 6(c)", "the steady-state error is about 0.01°",
          f"NFTSM's max |e| over the last 20 % of the run ≤ "
          f"{STEP['steady_state_error_deg'] * (1 + TOLERANCE):g}°",
          STEP_PAIR, at_most("steady_state_error_deg",
                             lambda m: STEP["steady_state_error_deg"] * (1 + TOLERANCE),
                             "0.01° + 50 %")),
    Claim("step-faster", "§V-A", "the proposed controller converges faster than [3]",
          "NFTSM beats AIBSM on the 2 % settling time", STEP_PAIR,
          beats_on("aibsm", ("settling_time_s",))),
    Claim("step-vibration", "§V-A, Fig. 6(a)",
          "[3] oscillates in steady state; the proposed controller does not",
          "NFTSM beats AIBSM on the peak-to-peak error over the last 20 % of the run",
          STEP_PAIR, beats_on("aibsm", ("steady_state_oscillation_deg",))),
    Claim("sine-better", "§V-B, Table 2", "max |e| and RMS error are smaller than [3]'s",
          "NFTSM beats AIBSM on max |e| and on RMS", ("sine", "sine-ideal"),
          beats_on("aibsm", ("max_error_deg", "rms_error_deg"), paper="sine")),
    Claim("sine-magnitude", "§V-B, Table 2", "max |e| 0.78° (3.9 %), RMS 0.2789°",
          f"NFTSM's max |e|, % and RMS within ±{TOLERANCE:.0%} of the paper's", ("sine",),
          near_paper(("max_error_deg", "max_error_pct", "rms_error_deg"),
                     TABLES["sine"][PROPOSED])),
    Claim("multisine-better", "§V-C, Table 3", "max |e| and RMS error are smaller than [3]'s",
          "NFTSM beats AIBSM on max |e| and on RMS", ("multisine", "multisine-ideal"),
          beats_on("aibsm", ("max_error_deg", "rms_error_deg"), paper="multisine")),
    Claim("multisine-magnitude", "§V-C, Table 3", "max |e| 1.13° (3.9 %), RMS 0.3081°",
          f"NFTSM's max |e|, % and RMS within ±{TOLERANCE:.0%} of the paper's", ("multisine",),
          near_paper(("max_error_deg", "max_error_pct", "rms_error_deg"),
                     TABLES["multisine"][PROPOSED])),
    Claim("superior-overall", "§V, closing paragraph",
          "the proposed controller is superior to [3] in all three experiments",
          "NFTSM beats AIBSM on the 2 % settling time (step) and the RMS error (sines)",
          ("step", "sine", "multisine", "step-ideal", "sine-ideal", "multisine-ideal"),
          beats_primary("aibsm", step_key="settling_time_s")),
    Claim("compensation-helps", "§III, Conclusion; docs/baselines.md §3",
          "friction observation and compensation improve the tracking",
          "NFTSM beats nftsm-nocomp on the RMS error (sines) or steady-state error (step)",
          (*TRACKING, *STEP_PAIR),
          beats_primary("nftsm-nocomp", step_key="steady_state_error_deg")),
    Claim("adaptation-helps", "§III eq. 39–41; docs/baselines.md §3",
          "adapting μ̂, ν̂, Δ̂ improves the tracking",
          "NFTSM beats nftsm-fixed on the RMS error (sines) or steady-state error (step)",
          (*TRACKING, *STEP_PAIR),
          beats_primary("nftsm-fixed", step_key="steady_state_error_deg")),
)


def evaluate(claim: Claim, metrics: Metrics, modes: Mapping[str, str]) -> Verdict:
    """Check ``claim`` in each of its scenarios present in ``metrics`` and conclude."""
    checks = tuple(Check(s, *claim.test(metrics[s], s)) for s in claim.scenarios
                   if s in metrics)
    return Verdict(claim.claim_id, claim.source, claim.claim, claim.rule,
                   conclude(checks, modes), checks)


def conclude(checks: tuple[Check, ...], modes: Mapping[str, str]) -> str:
    """``confirmed`` / ``not confirmed`` / ``depends on …`` from the per-scenario checks."""
    if not checks:
        return "not evaluated (no scenario ran)"
    holding = [c.scenario for c in checks if c.holds]
    failing = [c.scenario for c in checks if not c.holds]
    if not failing:
        return "confirmed"
    if not holding:
        return "not confirmed"
    hold_modes = {modes[s] for s in holding}
    fail_modes = {modes[s] for s in failing}
    if hold_modes == {"rig"} and fail_modes == {"ideal"}:
        return "depends on the loop: holds on the sampled rig, not in the ideal loop"
    if hold_modes == {"ideal"} and fail_modes == {"rig"}:
        return ("depends on the loop: holds in the ideal loop, not on the sampled rig "
                "(sampling, encoder quantisation, rate estimation)")
    return (f"depends on the scenario: holds in {', '.join(holding)}; "
            f"not in {', '.join(failing)}")


def evaluate_all(metrics: Metrics, modes: Mapping[str, str]) -> list[Verdict]:
    """Every claim in ``CLAIMS``."""
    return [evaluate(c, metrics, modes) for c in CLAIMS]
