"""Unit conversion at the edges (DESIGN "Conventions"): pint parses, SI radians inside.

Dimensional configuration values are strings such as ``"473 N*m/deg"``; they are
converted once, here, to the SI unit a field declares. Radians are dimensionless in
pint, so ``"deg"`` converts to radians by the factor pi/180.
"""

from __future__ import annotations

from functools import lru_cache

import pint


@lru_cache(maxsize=1)
def registry() -> pint.UnitRegistry:
    """The package's single pint registry."""
    return pint.UnitRegistry()


class UnitError(ValueError):
    """A value with a missing, unknown or wrongly dimensioned unit."""


def to_si(value: str | float | int, si_unit: str, *, what: str = "value") -> float:
    """Convert ``value`` to the float magnitude in ``si_unit``.

    Strings are parsed by pint; bare numbers are taken as already in ``si_unit``.
    Raises :class:`UnitError` naming ``what``, the unit given and the unit expected.
    """
    if isinstance(value, bool):
        raise UnitError(f"{what}: expected a quantity in {si_unit}, got the boolean {value}")
    if isinstance(value, int | float):
        return float(value)
    ureg = registry()
    try:
        quantity = ureg.Quantity(value)
    except (pint.errors.UndefinedUnitError, pint.errors.DefinitionSyntaxError) as exc:
        raise UnitError(f"{what}: unknown unit in {value!r} ({exc})") from None
    except Exception as exc:  # pint raises assorted parser errors on garbage
        raise UnitError(f"{what}: cannot read {value!r} as a quantity ({exc})") from None
    try:
        return float(quantity.to(si_unit).magnitude)
    except pint.errors.DimensionalityError:
        raise UnitError(
            f"{what}: {value!r} (read as {quantity.units:~}, i.e. {quantity.units}) has the "
            f"wrong dimension; expected a quantity convertible to {si_unit}"
        ) from None


def from_si(value: float, si_unit: str, unit: str) -> float:
    """Convert a float in ``si_unit`` to ``unit`` (for display and CSV columns)."""
    return float(registry().Quantity(value, si_unit).to(unit).magnitude)


def has_dimension(unit: str, si_unit: str) -> bool:
    """True when ``unit`` converts to ``si_unit``."""
    try:
        registry().Quantity(1.0, unit).to(si_unit)
    except Exception:
        return False
    return True
