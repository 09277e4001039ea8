"""Unit conversion at the edges (docs/decisions.md "Units: angle is a dimension").

Dimensional values given as text (TOML, CLI options, CSV unit arguments) are strings
such as ``"473 N*m/deg"``; they are converted once, here, to the SI unit a field
declares. The registry is pint's default one with a single change: the radian is the
base unit of its own dimension ``[angle]`` (degree, arcminute, turn, rpm derived from
it), so ``"4.78 N*m/deg"`` is not a torque, ``"473 N*m"`` is not a stiffness in N m/rad
and ``"1 1/s"`` is not a rate in rad/s. Text without a unit is an error for a
dimensional field; bare floats are SI only from Python. The registry is built on
first use, so ``import eots.units`` does not import pint.
"""

from __future__ import annotations

import math
import re
from functools import lru_cache
from typing import TYPE_CHECKING

if TYPE_CHECKING:
    import pint

ANGLE_BASE = ("radian = [] = rad", "radian = [angle] = rad")
CONSTANTS_IMPORT = "@import constants_en.txt"
MAX_TEXT = 200
# an exponent must be a plain number (m**2, s^-1): 9**9**9 or 9**(9**9) would make pint's
# parser compute a gigantic integer
_EXPONENT = re.compile(r"(\*\*|\^)\s*([-+]?[0-9.]*)\s*(\*\*|\^|\()?")


class UnitError(ValueError):
    """A value with a missing, unknown or wrongly dimensioned unit."""


@lru_cache(maxsize=1)
def registry() -> pint.UnitRegistry:
    """The package's single pint registry: pint's defaults with ``[angle]`` a dimension."""
    from importlib.resources import files

    import pint

    root = files("pint")
    text = (root / "default_en.txt").read_text(encoding="utf-8")
    if ANGLE_BASE[0] not in text or CONSTANTS_IMPORT not in text:
        raise RuntimeError(f"pint {pint.__version__}: default_en.txt no longer defines "
                           f"{ANGLE_BASE[0]!r}; eots.units needs updating")
    text = text.replace(ANGLE_BASE[0], ANGLE_BASE[1]).replace(
        CONSTANTS_IMPORT, (root / "constants_en.txt").read_text(encoding="utf-8"))
    ureg = pint.UnitRegistry(None)
    ureg.load_definitions(text.splitlines())
    return ureg


def _dims(ureg: pint.UnitRegistry, unit: str) -> str:
    dims = ureg.get_dimensionality(unit)
    return str(dims) if dims else "dimensionless"


def no_unit_message(value: object, si_unit: str) -> str:
    """The one message for a bare number where a dimensional value is needed."""
    return (f"needs a unit, e.g. \"{value} {si_unit}\" (got {value!r}; bare numbers are SI "
            "only from Python)")


def _parse(text: str, what: str) -> pint.Quantity:
    if len(text) > MAX_TEXT:
        raise UnitError(f"{what}: {len(text)} characters is too long for a quantity "
                        f"(at most {MAX_TEXT})")
    for match in _EXPONENT.finditer(text):
        if not match.group(2) or match.group(3) or len(match.group(2)) > 6:
            raise UnitError(f"{what}: cannot read {text!r}: exponents must be plain numbers "
                            "such as m**2 or s**-1")
    ureg = registry()
    if not text:
        raise UnitError(f"{what}: empty text; expected a number with a unit")
    try:
        return ureg.Quantity(text)
    except Exception as exc:  # pint raises assorted errors on garbage
        import pint

        detail = " ".join(str(exc).split()) or type(exc).__name__
        kind = "unknown unit in" if isinstance(exc, pint.UndefinedUnitError) else "cannot read"
        raise UnitError(f"{what}: {kind} {text!r} ({detail})") from None


def to_si(value: str, si_unit: str, *, what: str = "value") -> float:
    """The magnitude of the quantity ``value`` (text with a unit) in ``si_unit``.

    Raises :class:`UnitError`, one line naming ``what``, the unit given and the unit
    expected, for a missing, unknown or wrongly dimensioned unit or a non-finite result.
    """
    ureg = registry()
    dimensionless = not ureg.get_dimensionality(si_unit)
    if isinstance(value, bool) or not isinstance(value, str | int | float):
        raise UnitError(f"{what}: expected a quantity in {si_unit}, got {value!r}")
    if isinstance(value, int | float):
        if not dimensionless:
            raise UnitError(f"{what}: {no_unit_message(value, si_unit)}")
        quantity = ureg.Quantity(float(value))
    else:
        quantity = _parse(value.strip(), what)
    if not isinstance(quantity, ureg.Quantity):  # a plain number such as "4.78"
        quantity = ureg.Quantity(quantity)
    if quantity.dimensionless and not dimensionless:
        raise UnitError(f"{what}: {no_unit_message(value, si_unit)}")
    try:
        magnitude = quantity.to(si_unit).magnitude
    except Exception:
        raise UnitError(
            f"{what}: {value!r} has the wrong dimension: {quantity.units:~} is "
            f"{_dims(ureg, str(quantity.units))}, which does not convert to {si_unit} "
            f"({_dims(ureg, si_unit)})") from None
    if isinstance(magnitude, complex) or not math.isfinite(magnitude):
        raise UnitError(f"{what}: {value!r} is not a finite quantity in {si_unit}")
    return float(magnitude)


def unit_scale(unit: str, si_unit: str, *, what: str = "unit") -> float:
    """The factor that converts numbers in ``unit`` to ``si_unit`` (CSV columns)."""
    if not isinstance(unit, str) or not unit.strip():
        raise UnitError(f"{what}: no unit given; expected one convertible to {si_unit}")
    ureg = registry()
    try:
        parsed = ureg.parse_units(unit.strip())
    except Exception:
        raise UnitError(f"{what}: unit {unit!r} is unknown or not a {si_unit} unit (not a unit "
                        "pint can read)") from None
    try:
        return float(ureg.Quantity(1.0, parsed).to(si_unit).magnitude)
    except Exception:
        raise UnitError(f"{what}: unit {unit!r} is unknown or not a {si_unit} unit (it is "
                        f"{_dims(ureg, unit)}, not {_dims(ureg, si_unit)})") from None


def from_si(value: float, si_unit: str, unit: str) -> float:
    """Convert a float in ``si_unit`` to ``unit`` (for display and CSV columns)."""
    return float(registry().Quantity(value, si_unit).to(unit).magnitude)


def has_dimension(unit: str, si_unit: str) -> bool:
    """True when ``unit`` is a unit that converts to ``si_unit``."""
    try:
        unit_scale(unit, si_unit)
    except UnitError:
        return False
    return True
