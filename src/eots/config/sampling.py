"""Sampling limits: one rule for every signal the engine samples (docs/numerics.md
"Sampling limits").

A signal with content at or above the Nyquist rate 1/(2 h) of the step h that samples
it is refused: sampled, it would alias to a lower frequency, and the run would answer a
question nobody asked. The step is the plant step for what acts on the plant
(disturbance, base motion, the test sine of a disturbance sweep) and, on the rig, the
controller's sample period for what the controller reads (reference, gyro, the test
sine of a rig sweep) and for a law's own filters (a gains model's ``check_sample_period``).
"""

from __future__ import annotations

import math


class SamplingError(ValueError):
    """Content at or above the Nyquist rate of its sampling step, in one line."""


def plant_step(solver, rig) -> float:
    """The step the plant is integrated with: ``solver.step`` (ideal), or the sample
    period split into whole substeps no longer than ``solver.step`` (rig)."""
    if rig.mode == "ideal":
        return solver.step
    return rig.sample_period / max(1, math.ceil(rig.sample_period / solver.step - 1e-9))


def check_below_nyquist(field: str, frequency: float, step: float, sampler: str,
                        error: type[ValueError] = SamplingError) -> None:
    """Refuse ``frequency`` (Hz) at or above 1/(2 ``step``); ``sampler`` names the step
    (``"plant step (solver.step)"``)."""
    limit = 0.5 / step
    if frequency >= limit:
        raise error(f"{field}: {frequency:g} Hz is at or above the Nyquist rate {limit:g} Hz "
                    f"of the {step * 1e3:g} ms {sampler}; use content below {limit:g} Hz or "
                    f"a shorter step")


def reference_sampler(scenario) -> tuple[float, str]:
    """(step, name) of what samples the reference: the controller's period on the rig."""
    if scenario.rig.mode == "rig":
        return scenario.rig.sample_period, "controller sample period (rig.sample_period)"
    return scenario.solver.step, "plant step (solver.step)"


def _torque_content(prefix: str, disturbance) -> list[tuple[str, float]]:
    out = [(f"{prefix}disturbance.sines[{i}].frequency", s.frequency)
           for i, s in enumerate(disturbance.sines)]
    if disturbance.noise is not None and disturbance.noise.std > 0:
        out.append((f"{prefix}disturbance.noise.bandwidth", disturbance.noise.bandwidth))
    return out


def _reference_content(prefix: str, reference) -> list[tuple[str, float]]:
    return [(f"{prefix}reference.components[{i}].frequency", c.frequency)
            for i, c in enumerate(getattr(reference, "components", ()))]


def _base_motion_content(motion) -> list[tuple[str, float]]:
    if motion.kind == "random":
        return [("base_motion.high", motion.high)]
    if motion.kind == "sines":
        return [(f"base_motion.{axis}[{i}].frequency", s.frequency)
                for axis in ("roll", "pitch", "yaw") for i, s in enumerate(getattr(motion, axis))]
    return []


def check_scenario_sampling(scenario) -> None:
    """Every sampled signal of a one- or two-axis scenario below its Nyquist rate."""
    h = plant_step(scenario.solver, scenario.rig)
    plant = "plant step (solver.step)" if scenario.rig.mode == "ideal" else \
        "plant step (rig.sample_period in whole substeps of at most solver.step)"
    ref_step, ref_name = reference_sampler(scenario)
    axes = getattr(scenario, "axes", None)
    parts = [(f"axes.{a.name}.", a) for a in axes] if axes is not None else [("", scenario)]
    for prefix, part in parts:
        for field, f in _reference_content(prefix, part.reference):
            check_below_nyquist(field, f, ref_step, ref_name)
        for field, f in _torque_content(prefix, part.disturbance):
            check_below_nyquist(field, f, h, plant)
    if axes is not None:
        for field, f in _base_motion_content(scenario.base_motion):
            check_below_nyquist(field, f, h, plant)
    if scenario.rig.mode == "rig":
        for prefix, part in parts:
            check = getattr(part.controller, "check_sample_period", None)
            if check is not None:  # a law with filters (eots.config.controllers.RateLoopGains)
                check(scenario.rig.sample_period, f"{prefix}controller.")
