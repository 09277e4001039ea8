"""The assumptions behind each run, read from the presets, as rows for the report.

The paper gives neither the rig (sample rate, drive limit, rate estimator, disturbance)
nor the gains (docs/model.md §6, docs/baselines.md §4): the report prints what eots assumed,
from the validated scenarios themselves, so the printed values are the simulated ones. Why
those values were chosen is in ``docs/assumptions.md``.
"""

from __future__ import annotations

import math
from typing import Any

from eots.config.presets import gains_data, preset_root, read_toml, tuning_info
from eots.config.scenario import Scenario
from eots.reproduction.plan import KINDS

UNITS = {"bandwidth": "Hz", "cutoff": "Hz", "window": "samples"}
GAINS_CONTROLLERS = KINDS


def _deg(rad: float) -> str:
    return f"{math.degrees(rad):.4g}°"


def _num(x: Any) -> str:
    return f"{x:.4g}" if isinstance(x, float) else str(x).lower() if isinstance(x, bool) else str(x)


def describe_reference(scenario: Scenario) -> str:
    ref = scenario.reference
    if ref.kind == "sine":
        parts = [f"{_deg(c.amplitude)} @ {c.frequency:g} Hz" for c in ref.components]
        return " + ".join(parts) + (f", offset {_deg(ref.offset)}" if ref.offset else "")
    if ref.kind == "step":
        text = f"{_deg(ref.amplitude)} step at {ref.time:g} s from {_deg(ref.initial)}"
        return text + (f", minimum-jerk over {ref.rise_time:g} s"
                       if ref.prefilter != "none" else ", not pre-filtered")
    if ref.kind == "ramp":
        return f"ramp {_deg(ref.rate)}/s from {ref.time:g} s"
    return f"table {ref.file}"


def describe_disturbance(scenario: Scenario) -> str:
    d = scenario.disturbance
    parts = [f"{d.constant:g} N m constant"] if d.constant else []
    parts += [f"{s.amplitude:g} N m sine @ {s.frequency:g} Hz" for s in d.sines]
    if d.noise is not None:
        parts.append(f"noise {d.noise.std:g} N m RMS, {d.noise.bandwidth:g} Hz band, "
                     f"seed {d.noise.seed}")
    if d.table is not None:
        parts.append(f"table {d.table.file}")
    return " + ".join(parts) or "none"


def describe_rate_estimator(scenario: Scenario) -> str:
    est = scenario.rig.rate_estimator.model_dump()
    kind = est.pop("kind")
    return kind + ": " + ", ".join(
        f"{k} {_num(v)}{' ' + UNITS[k] if k in UNITS and v is not None else ''}"
        for k, v in est.items())


def rig_row(scenario: Scenario) -> dict[str, str]:
    """The loop and plant assumptions of one scenario, formatted with units."""
    rig, friction = scenario.rig, scenario.axis.friction
    sampled = rig.mode == "rig"
    na = "— (continuous)"
    return {
        "scenario": scenario.name,
        "mode": rig.mode,
        "reference": describe_reference(scenario),
        "duration": f"{scenario.duration:g} s",
        "sample period": f"{rig.sample_period * 1e3:g} ms, ZOH" if sampled else na,
        "encoder": _deg(rig.encoder_resolution) if sampled else na,
        "angle noise": (f"{_deg(rig.angle_noise_std)} RMS, seed {rig.seed}"
                        if sampled else na),
        "rate estimator": describe_rate_estimator(scenario) if sampled else "true rate",
        "computation delay": ("one sample" if rig.computation_delay else "none")
        if sampled else na,
        "drive limit": f"±{rig.drive_limit:g} V" if rig.drive_limit else "none",
        "true μ, ν": f"{friction.mu:g}, {friction.nu:g}",
        "disturbance Δ(t)": describe_disturbance(scenario),
        "axis": scenario.axis.name,
        "solver step": f"{scenario.solver.step * 1e3:g} ms",
    }


def gains_family(scenario_id: str) -> str | None:
    """The gains family (``controllers/<family>.toml``) a preset scenario uses."""
    return read_toml(preset_root() / "scenarios" / f"{scenario_id}.toml").get("gains")


def flatten(table: dict[str, Any], prefix: str = "") -> list[tuple[str, str]]:
    """Nested tables as (``a.b``, formatted value) pairs."""
    out = []
    for key, v in table.items():
        if isinstance(v, dict):
            out += flatten(v, f"{prefix}{key}.")
        else:
            out.append((f"{prefix}{key}", _num(v)))
    return out


def gains_rows(family: str) -> list[list[str]]:
    """One row per controller of ``family``: [controller, ``name = value, …``]."""
    return [[c, ", ".join(f"{k} = {v}" for k, v in flatten(gains_data(family, c))
                          if k != "kind")]
            for c in GAINS_CONTROLLERS]


def tuning_rows(family: str) -> list[list[str]]:
    """The family's ``[tuning]`` table (objective, budget, seed, how chosen) as rows."""
    return [[k, v] for k, v in flatten(tuning_info(family))]
