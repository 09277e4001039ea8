"""Named parameter records for the kernels: one dtype per packed layout (DESIGN "Named inputs").

A record is a NumPy structured scalar: kernels read ``P.inertia`` instead of indexing a
float vector by a separate constant, so a layout is defined once, by its field names.
"""

from __future__ import annotations

from collections.abc import Iterable, Mapping

import numpy as np


def float_dtype(names: Iterable[str]) -> np.dtype:
    """A structured dtype of float64 fields, in the order given."""
    return np.dtype([(name, np.float64) for name in names])


def make_record(dtype: np.dtype, values: Mapping[str, float]) -> np.void:
    """A record of ``dtype`` filled from ``values``; every field must be given once."""
    missing = set(dtype.names) - set(values)
    extra = set(values) - set(dtype.names)
    if missing or extra:
        raise KeyError(f"record fields: missing {sorted(missing)}, unknown {sorted(extra)}")
    array = np.zeros(1, dtype=dtype)
    for name, value in values.items():
        array[0][name] = float(value)
    return array[0]


def with_fields(record: np.void, **changes: float) -> np.void:
    """A copy of ``record`` with some fields replaced."""
    array = np.array([record], dtype=record.dtype)
    for name, value in changes.items():
        array[0][name] = float(value)
    return array[0]


def as_dict(record: np.void) -> dict[str, float]:
    """The fields of ``record`` by name."""
    return {name: float(record[name]) for name in record.dtype.names}
