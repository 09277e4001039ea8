"""The friction observer's explicit step-stability limit (docs/model.md §3a.1).

Linearised about estimates equal to the truth, the observer correction
ẑ' ⊃ −γ q κ/J (q = e2 for AIBSM, q = ρ s for NFTSM) and the compensation term μ̂ ẑ κ/J
of the error dynamics form a fast pair. For AIBSM (s = e2):

    e2' = −c2 e2 + (μ̂ κ/J) ẑ + …,    ẑ' = −γ κ e2/J − (|ω|/g) ẑ + …

so λ² + (c2 + |ω|/g) λ + c2|ω|/g + γ μ̂ κ²/J² = 0, an oscillation of frequency
ω_n = |κ| √(γ μ̂)/J once that term dominates (NFTSM: s' = ρ e2' + …, so
ω_n = ρ |κ| √(γ μ̂)/J with ρ = k2 φ2 |e2|^(φ2−1)). The engine integrates this coupling
explicitly (RK4 stages; only the relaxation −|ω|/g is exact), and RK4 is stable on the
imaginary axis up to |λ h| = 2√2 (a kind states its coupling factor, 1 or ρ, as
:attr:`~eots.control.registry.ControllerKind.step_stability`); eots requires ω_n h ≤ 2.5
(a 12 % margin). Measured on sim-sine, AIBSM, paper gains (μ̂ = 1, at rest, ω_n = 2.05e4
√γ rad/s): the limit allows γ ≤ 1.48 at h = 1e-4 s and γ ≤ 5.93 at 5e-5 s; runs diverge
from γ = 1.8 and γ = 7 (``benchmarks/observer_step_limit.py``, docs/decisions.md
"Observer step limit").

At t = 0 (κ at the initial rate, ρ at e2(0) = ω(0) − yd'(0), μ̂ = mu0) the limit is a
fact about the first steps: exceeding it in the ideal loop is a configuration error
(:func:`start_limit_error`, raised by Scenario validation). Along the run κ and ρ grow
with speed; :func:`check_scenario` warns before a run when the step exceeds the limit
at the reference's peak rate, or at the start of a sampled (rig) loop, whose observer
is advanced once per sample.
"""

from __future__ import annotations

import math
import warnings
from dataclasses import dataclass

import numpy as np

RK4_MARGIN = 2.5  # ω_n h allowed; RK4's imaginary-axis stability bound is 2√2 ≈ 2.83


class StepStabilityWarning(UserWarning):
    """The step may exceed the observer's explicit stability limit along the run."""


@dataclass(frozen=True)
class StepLimit:
    """Largest stable step (s) at a stated operating point, and that point."""

    step: float
    where: str


def reference_rates(reference) -> tuple[float, float]:
    """(yd'(0), a bound of |yd'|) in rad/s; 0 where the config does not give one (raw
    step, table)."""
    from eots.config.signals import RampReference, SineReference, StepReference

    if isinstance(reference, SineReference):
        start = sum(c.amplitude * 2 * math.pi * c.frequency * math.cos(c.phase)
                    for c in reference.components)
        peak = sum(abs(c.amplitude) * 2 * math.pi * c.frequency for c in reference.components)
        return start, peak
    if isinstance(reference, StepReference):
        if reference.prefilter == "minimum-jerk":
            return 0.0, 1.875 * abs(reference.amplitude) / reference.rise_time
        return 0.0, 0.0
    if isinstance(reference, RampReference):
        return (reference.rate if reference.time == 0 else 0.0), abs(reference.rate)
    return 0.0, 0.0


def kappa(friction, rate: np.ndarray | float) -> np.ndarray:
    """κ(ω) = σ0 − σ1|ω|/g(ω) with the nominal σ's (docs/model.md §1, §3)."""
    w = np.abs(np.asarray(rate, dtype=float))
    g = (friction.coulomb + (friction.stiction - friction.coulomb)
         * np.exp(-(w / friction.stribeck_velocity) ** 2)) / friction.sigma0
    return friction.sigma0 - friction.sigma1 * w / g


def _observer_gains(scenario):
    """The gains when their kind runs a friction observer with a step limit, else None."""
    from eots.control.registry import controller_kind

    gains = scenario.controller
    coupling = controller_kind(gains.kind).step_stability
    if coupling is None or coupling(gains, 0.0) is None:
        return None
    return gains


def _limit(gains, inertia: float, kappa_abs: float, e2: float) -> float:
    from eots.control.registry import controller_kind

    est = gains.estimation
    rate = kappa_abs * math.sqrt(est.gamma * max(est.mu0, 1e-12)) / inertia
    rate *= controller_kind(gains.kind).step_stability(gains, e2)
    return math.inf if rate == 0 else RK4_MARGIN / rate


def start_limit(scenario) -> StepLimit | None:
    """The step limit at t = 0, or None for laws without the friction observer."""
    gains = _observer_gains(scenario)
    if gains is None:
        return None
    model = scenario.controller_model
    yd_rate, _ = reference_rates(scenario.reference)
    w0 = scenario.initial_rate
    k0 = float(abs(kappa(model.friction, w0)))
    step = _limit(gains, model.motor.inertia, k0, w0 - yd_rate)
    return StepLimit(step, f"at t = 0 (ω = {w0:g} rad/s, |κ| = {k0:.4g} N m/rad)")


def peak_limit(scenario) -> StepLimit | None:
    """The step limit over |ω| up to the reference's peak rate (None: no observer or no
    stated peak)."""
    gains = _observer_gains(scenario)
    _, peak = reference_rates(scenario.reference)
    if gains is None or peak == 0:
        return None
    model = scenario.controller_model
    k_max = float(np.max(np.abs(kappa(model.friction, np.linspace(0.0, peak, 201)))))
    step = _limit(gains, model.motor.inertia, k_max, peak)
    return StepLimit(step, f"up to the reference's peak rate {peak:.3g} rad/s "
                           f"(|κ| ≤ {k_max:.4g} N m/rad)")


def _message(scenario, step: float, what: str, limit: StepLimit) -> str:
    g = scenario.controller
    return (f"{what} = {step:g} s exceeds the {g.kind} friction observer's stability limit "
            f"{limit.step:.3g} s {limit.where} with gamma = {g.estimation.gamma:g} "
            f"(docs/model.md §3a.1); use {what} <= {limit.step:.3g} s or a smaller gamma")


def start_limit_error(scenario) -> str | None:
    """The message when the ideal loop's solver.step exceeds :func:`start_limit`."""
    if scenario.rig.mode != "ideal":
        return None
    limit = start_limit(scenario)
    if limit is None or scenario.solver.step <= limit.step:
        return None
    return _message(scenario, scenario.solver.step, "solver.step", limit)


def check_scenario(scenario) -> list[str]:
    """Warn (:class:`StepStabilityWarning`) before a run whose step may exceed the observer's
    limit along it; returns the messages. Call once per run, before the engine."""
    ideal = scenario.rig.mode == "ideal"
    step, what = ((scenario.solver.step, "solver.step") if ideal
                  else (scenario.rig.sample_period, "rig.sample_period"))
    limits = [peak_limit(scenario)] + ([] if ideal else [start_limit(scenario)])
    messages = [_message(scenario, step, what, lim) for lim in limits
                if lim is not None and step > lim.step]
    for message in messages[:1]:
        warnings.warn(message, StepStabilityWarning, stacklevel=2)
    return messages[:1]
