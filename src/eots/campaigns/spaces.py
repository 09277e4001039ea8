"""Tuning search spaces: each controller's own, from its registration.

The spaces themselves (ranges inside what the theory allows, start points) are declared
with the controller (:mod:`eots.control.builtin` for the built-ins), so that a new
controller becomes tunable by registering a :class:`SearchSpace`.
"""

from __future__ import annotations

from collections.abc import Iterator, Mapping

from eots.control.registry import kinds
from eots.control.search_space import Param, SearchSpace

Space = SearchSpace

__all__ = ["SPACES", "Param", "Space", "tunable"]


def tunable() -> tuple[str, ...]:
    """The controller kinds that have a search space."""
    return tuple(k.name for k in kinds() if k.search_space is not None)


class _Spaces(Mapping[str, SearchSpace]):
    """Read-only view: controller kind -> its search space (registry, looked up live)."""

    def __getitem__(self, name: str) -> SearchSpace:
        for kind in kinds():
            if kind.name == name and kind.search_space is not None:
                return kind.search_space
        raise KeyError(name)

    def __iter__(self) -> Iterator[str]:
        return iter(tunable())

    def __len__(self) -> int:
        return len(tunable())


SPACES: Mapping[str, SearchSpace] = _Spaces()
