"""Two-axis scenario files: ``[[axes]]`` tables, a gimbal and a base-motion preset (docs/gimbal.md).

A scenario file with an ``axes`` array is a :class:`GimbalScenario`. Each axis names an
axis preset (``axis = "paper-2019"``) or gives the table, and may carry ``truth`` (μ, ν)
like a one-axis scenario; ``gains = <family>`` fills every axis's controller from that
family (an axis's own ``[axes.controller]`` table wins), so ``--controller`` and
``--gains`` work as for one axis.
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

from eots.config.gimbal import _preset, base_motion_data


def is_gimbal_data(data: dict[str, Any]) -> bool:
    """True for the raw data of a two-axis scenario file."""
    return "axes" in data


def gimbal_scenario_data(data: dict[str, Any], path: Path, controller: str,
                         gains: str | None) -> dict[str, Any]:
    """Raw two-axis data with the gimbal, base-motion, axis and gains presets filled in."""
    from eots.config.presets import ConfigError, axis_table, gains_data

    data = dict(data)
    if not isinstance(data["axes"], list):
        raise ConfigError(f"{path}: axes must be an array of tables ([[axes]])")
    family = gains if gains is not None else data.pop("gains", None)
    data.pop("gains", None)
    if isinstance(data.get("gimbal"), str):
        data["gimbal"] = dict(_preset("gimbal", data["gimbal"])[1])
    if isinstance(data.get("base_motion"), str):
        data["base_motion"] = base_motion_data(data["base_motion"])
    axes = []
    for raw in data["axes"]:
        axis = dict(raw)
        axis["axis"] = axis_table(axis.get("axis", "paper-2019"), axis.pop("truth", {}))
        if "controller" not in axis or gains is not None:
            if family is None:
                raise ConfigError(f"{path}: needs 'gains = <family>' or [axes.controller] tables")
            axis["controller"] = gains_data(family, controller)
        axes.append(axis)
    data["axes"] = axes
    data.setdefault("controller_id", controller)
    data.setdefault("name", path.stem)
    return data
