"""A campaign case: one scenario variant and the parameter values that made it.

Variants change the *true* plant; the controller keeps the model it was designed on
(``Scenario.nominal`` is frozen to the base's controller model before any change), so
a Monte Carlo or grid over J, μ, ν measures robustness, not a re-designed controller.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any

from pydantic import ValidationError

from eots.config._base import first_error_line
from eots.config.scenario import Scenario


@dataclass(frozen=True)
class Case:
    """One run of a campaign: ``params`` (dotted path -> value) applied to a scenario."""

    scenario: Scenario
    params: dict[str, Any] = field(default_factory=dict)


def freeze_nominal(scenario: Scenario) -> Scenario:
    """``scenario`` with its controller model made explicit, so plant changes leave it."""
    if scenario.nominal is not None:
        return scenario
    return scenario.with_(nominal=scenario.controller_model.model_dump())


def with_values(scenario: Scenario, values: dict[str, Any]) -> Scenario:
    """A validated copy of ``scenario`` with ``values`` set at dotted paths.

    Paths name fields of the scenario's dump (``axis.friction.mu``,
    ``rig.drive_limit``, ``reference.components.0.amplitude``); numbers are SI, strings
    may carry units (``"24 V"``). An unknown path or an invalid value is a ValueError.
    """
    data = freeze_nominal(scenario).model_dump(mode="json")
    for path, value in values.items():
        _set_path(data, path, value)
    try:
        return Scenario.model_validate(data)
    except ValidationError as exc:
        raise ValueError(f"scenario {scenario.name!r} with {values}: "
                         f"{first_error_line(exc)}") from None


def _set_path(data: dict[str, Any], path: str, value: Any) -> None:
    *parents, last = path.split(".")
    node: Any = data
    for depth, key in enumerate([*parents, last]):
        where = ".".join(parents[:depth]) or "<scenario>"
        if isinstance(node, dict) and key not in node:
            raise ValueError(f"unknown parameter {path!r}: {where} has no {key!r}; "
                             f"valid: {', '.join(sorted(node))}")
        if isinstance(node, list) and not (key.isdigit() and int(key) < len(node)):
            raise ValueError(f"unknown parameter {path!r}: {where} is a list of {len(node)}; "
                             f"use an index 0..{len(node) - 1}")
        if not isinstance(node, dict | list):
            raise ValueError(f"unknown parameter {path!r}: {where} is a value, not a table")
        if depth < len(parents):
            node = node[int(key)] if isinstance(node, list) else node[key]
    node[int(last) if isinstance(node, list) else last] = value
