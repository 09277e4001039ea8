"""Axis and friction dynamics (docs/model.md §1)."""

from eots.model.friction import (
    bristle_rate,
    friction_torque,
    relaxation_rate,
    steady_state_friction,
    stribeck_g,
)

__all__ = [
    "bristle_rate",
    "friction_torque",
    "relaxation_rate",
    "steady_state_friction",
    "stribeck_g",
]
