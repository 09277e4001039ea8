"""A controller's tuning search space, as plain data (used by :mod:`eots.campaigns.tuning`)."""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from typing import Any


@dataclass(frozen=True)
class Param:
    """One searched parameter: Optuna name, range, log scale."""

    name: str
    low: float
    high: float
    log: bool = True


@dataclass(frozen=True)
class SearchSpace:
    """The searched parameters of one controller, its start point and how a point
    becomes a gains table (``build(point, fixed, nominal)``)."""

    params: tuple[Param, ...]
    start: dict[str, float]
    build: Callable[[dict[str, float], dict[str, Any], Any], dict[str, Any]]

    def suggest(self, trial) -> dict[str, float]:
        """Draw a point from an Optuna trial."""
        return {p.name: trial.suggest_float(p.name, p.low, p.high, log=p.log)
                for p in self.params}
