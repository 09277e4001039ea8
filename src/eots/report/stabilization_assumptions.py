"""The assumptions of a two-axis scenario, read from the validated scenario, as table rows.

Printed by ``eots report stabilization`` so that the page shows the simulated values
(gimbal, base motion, gyros, rig); why they were chosen is in docs/assumptions.md, the
physics in docs/gimbal.md. Preset names (gimbal, base motion, axis, gains family) come from
the scenario file, the values from the validated :class:`GimbalScenario`.
"""

from __future__ import annotations

import math

from eots.config.gimbal import Gyro, PrincipalInertias
from eots.config.gimbal_scenario import GimbalScenario
from eots.config.presets import ConfigError, preset_root, read_toml, tuning_info
from eots.report.assumptions import (
    describe_disturbance,
    describe_rate_estimator,
    describe_reference,
)

DEG = 180.0 / math.pi


def scenario_file(scenario_id: str) -> dict:
    """The raw TOML of a preset scenario (for the preset names it refers to)."""
    return read_toml(preset_root() / "scenarios" / f"{scenario_id}.toml")


def _inertias(j: PrincipalInertias) -> str:
    return f"({j.x:g}, {j.y:g}, {j.z:g}) kg m²"


def describe_gimbal(scenario: GimbalScenario) -> str:
    g = scenario.gimbal
    imbalance = "balanced" if g.imbalance is None or g.imbalance.mass == 0 else (
        f"imbalance {g.imbalance.mass:g} kg at ({g.imbalance.offset_x * 1e3:g}, 0, "
        f"{g.imbalance.offset_z * 1e3:g}) mm")
    return (f"{g.name}: azimuth body J_A (x, y, z) = {_inertias(g.azimuth)}, elevation body "
            f"J_E = {_inertias(g.elevation)}, {imbalance}")


def describe_base_motion(scenario: GimbalScenario, preset: str | None) -> str:
    m = scenario.base_motion
    name = f"preset {preset!r}: " if preset else ""
    if m.kind == "sines":
        parts = [f"{axis} {s.amplitude * DEG:.4g}°/s at {s.frequency:g} Hz"
                 + (f", phase {s.phase * DEG:g}°" if s.phase else "")
                 for axis in ("roll", "pitch", "yaw") for s in getattr(m, axis)]
        return name + "sines, " + "; ".join(parts)
    if m.kind == "random":
        levels = ", ".join(f"{axis} {getattr(m, axis) * DEG**2:.3g}"
                           for axis in ("roll", "pitch", "yaw"))
        return (name + f"band-limited random, one-sided PSD {levels} (°/s)²/Hz, band "
                f"{m.low:g}–{m.high:g} Hz, seed {m.seed}")
    if m.kind == "constant":
        return name + (f"constant rates roll {m.roll * DEG:g}, pitch {m.pitch * DEG:g}, "
                       f"yaw {m.yaw * DEG:g} °/s")
    return name + f"table {m.file} ({m.time_unit}, {m.rate_unit})"


def describe_gyro(gyro: Gyro | None) -> str:
    if gyro is None:
        return "none"
    text = (f"bandwidth {gyro.bandwidth:g} Hz, noise density "
            f"{gyro.noise_density * DEG:.3g} °/s/√Hz, bias {gyro.bias * DEG:.3g} °/s")
    if gyro.quantisation:
        text += f", quantisation {gyro.quantisation * DEG:.3g} °/s"
    return text + f", seed {gyro.seed}"


def describe_sensors(scenario: GimbalScenario) -> str:
    s = scenario.sensors
    source = f"blend {s.blend:g} × gyro + {1 - s.blend:g} × encoder" if s.rate_source == "blend" \
        else s.rate_source
    return f"rate from {source}; azimuth gyro {s.azimuth_gyro}"


def describe_rig(scenario: GimbalScenario) -> str:
    rig = scenario.rig
    if rig.mode == "ideal":
        return "ideal (continuous loop, true state)"
    parts = [f"{rig.sample_period * 1e3:g} ms ZOH", f"encoder {rig.encoder_resolution * DEG:g}°",
             f"drive ±{rig.drive_limit:g} V" if rig.drive_limit else "no drive limit",
             "one-sample delay" if rig.computation_delay else "no delay",
             f"seed {rig.seed}"]
    if scenario.sensors.rate_source != "gyro":  # the encoder-derived rate is read
        parts.insert(-1, f"encoder rate estimator {describe_rate_estimator(scenario)}")
    if rig.angle_noise_std:
        parts.insert(2, f"angle noise {rig.angle_noise_std * DEG:.3g}° RMS")
    return ", ".join(parts)


def describe_gains_family(family: str | None) -> str:
    """The gains family's name and how its gains were chosen (its ``[tuning]`` table)."""
    if family is None:
        return "per-axis [axes.controller] tables"
    try:
        info = tuning_info(family)
    except ConfigError:
        return family
    where = info.get("scenarios", info.get("scenario"))
    parts = [str(info.get("status", "no [tuning] record"))]
    if where:
        parts.append("objective on " + (" + ".join(where) if isinstance(where, list)
                                        else str(where)))
    if "trials" in info:
        parts.append(f"{info['trials']} trials, seed {info.get('seed')}")
    return f"{family}: " + ", ".join(parts) + " (docs/gains.md)"


def assumption_rows(scenario_id: str, scenario: GimbalScenario,
                    quick_from: float | None = None) -> list[list[str]]:
    """[what, value] rows of one scenario; ``quick_from``: the preset duration before
    ``--quick`` shortened it."""
    raw = scenario_file(scenario_id)
    duration = f"{scenario.duration:g} s"
    if quick_from is not None:
        duration += f" (--quick; the preset runs {quick_from:g} s)"
    rows = [["duration", duration], ["gimbal", describe_gimbal(scenario)],
            ["base motion", describe_base_motion(scenario, raw.get("base_motion")
                                                 if isinstance(raw.get("base_motion"), str)
                                                 else None)]]
    raw_axes = raw.get("axes", [])
    for i, axis in enumerate(scenario.axes):
        preset = raw_axes[i].get("axis") if i < len(raw_axes) else None
        friction = axis.axis.friction
        rows += [
            [f"{axis.name} axis", f"{preset if isinstance(preset, str) else axis.axis.name}, "
                                  f"true μ = {friction.mu:g}, ν = {friction.nu:g}"],
            [f"{axis.name} reference (inertial)", describe_reference(axis)],
            [f"{axis.name} disturbance", describe_disturbance(axis)],
            [f"{axis.name} gyro", describe_gyro(axis.gyro)],
        ]
    rows += [["sensors", describe_sensors(scenario)], ["rig", describe_rig(scenario)],
             ["gains family", describe_gains_family(raw.get("gains"))],
             ["solver", f"step {scenario.solver.step * 1e3:g} ms, log every "
                        f"{scenario.solver.log_period * 1e3:g} ms"]]
    return rows
