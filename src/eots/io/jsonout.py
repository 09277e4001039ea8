"""The one way eots writes JSON: never a non-finite number (docs/decisions.md "Numbers").

``json.dumps`` writes ``Infinity``/``NaN``, which are not JSON and hide a failed result;
with ``allow_nan=False`` it raises without saying which value. :func:`dumps_finite`
names the key path of the first non-finite value instead; ``None`` stays ``null``.
Where a non-finite number means "undefined" (a metric of a step that never settles, a
diverged campaign run) the writer says so with ``non_finite="null"``. numpy scalars and
arrays are written as Python numbers and lists. Every command writes JSON through here:
``eots run --json``, ``eots bounds``, ``eots identify``, the campaign journal.
"""

from __future__ import annotations

import json
import math
from typing import Any, Literal


class NonFiniteError(ValueError):
    """A result to be printed as JSON holds an infinite or NaN number."""


def _plain(value: Any) -> Any:
    """numpy scalars and arrays as Python numbers and lists (others unchanged)."""
    if hasattr(value, "tolist") and type(value).__module__ == "numpy":
        return value.tolist()
    return value


def find_non_finite(value: Any, path: str = "$") -> tuple[str, float] | None:
    """(key path, value) of the first infinite or NaN float inside ``value``, or None."""
    value = _plain(value)
    if isinstance(value, float) and not math.isfinite(value):
        return path, value
    if isinstance(value, dict):
        for key, item in value.items():
            found = find_non_finite(item, f"{path}.{key}")
            if found:
                return found
    elif isinstance(value, list | tuple):
        for i, item in enumerate(value):
            found = find_non_finite(item, f"{path}[{i}]")
            if found:
                return found
    return None


def nulled(value: Any) -> Any:
    """``value`` with every infinite or NaN float (numpy's too) replaced by None."""
    value = _plain(value)
    if isinstance(value, float) and not math.isfinite(value):
        return None
    if isinstance(value, dict):
        return {key: nulled(item) for key, item in value.items()}
    if isinstance(value, list | tuple):
        return [nulled(item) for item in value]
    return value


def dumps_finite(value: Any, *, non_finite: Literal["refuse", "null"] = "refuse",
                 **kwargs: Any) -> str:
    """``json.dumps(value)``, refusing (:class:`NonFiniteError`, one line naming the key)
    any infinite or NaN number, or writing it as ``null`` (``non_finite="null"``);
    numpy scalars and arrays are converted."""
    if non_finite == "null":
        value = nulled(value)
    found = find_non_finite(value)
    if found is not None:
        path, bad = found
        raise NonFiniteError(f"{path.removeprefix('$.')} is {bad}, not a finite number; "
                             "refusing to print it as JSON")
    return json.dumps(value, allow_nan=False, default=_default, **kwargs)


def _default(value: Any) -> Any:
    plain = _plain(value)
    if plain is value:
        raise TypeError(f"{type(value).__name__} is not JSON serialisable")
    return plain
