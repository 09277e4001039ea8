"""Parameter sweeps: every combination of the values given for some scenario fields."""

from __future__ import annotations

import itertools
from collections.abc import Sequence
from typing import Any

from eots.campaigns.cases import Case, with_values
from eots.config.scenario import Scenario


def grid(base: Scenario, values: dict[str, Sequence[Any]]) -> list[Case]:
    """One case per point of the Cartesian product of ``values`` (dotted path -> values).

    Paths and values as in :func:`eots.campaigns.cases.with_values`; the first path
    varies slowest.
    """
    if not values:
        raise ValueError("a grid needs at least one parameter with values")
    for path, options in values.items():
        if len(options) == 0:
            raise ValueError(f"grid parameter {path!r} has no values")
    paths = list(values)
    return [Case(with_values(base, dict(zip(paths, point, strict=True))),
                 dict(zip(paths, point, strict=True)))
            for point in itertools.product(*values.values())]
