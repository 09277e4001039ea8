"""Shared pieces of the validated configuration: strict models and unit-carrying floats."""

from __future__ import annotations

from typing import Annotated, Any, Self

from pydantic import AfterValidator, BaseModel, BeforeValidator, ConfigDict, ValidationInfo

from eots.units import UnitError, no_unit_message, to_si, unit_scale


class Model(BaseModel):
    """Strict, immutable configuration model: unknown keys are errors."""

    model_config = ConfigDict(extra="forbid", frozen=True, allow_inf_nan=False)

    def with_(self, **changes: Any) -> Self:
        """A validated copy with top-level fields replaced (``scenario.with_(duration=…)``,
        for a one-axis or a two-axis scenario alike)."""
        return type(self).model_validate(self.model_dump() | changes)


def _converter(si_unit: str, *, bare_is_si: bool = False):
    def convert(value: Any, info: ValidationInfo) -> Any:
        wanted = (info.context or {}).get("require_units", False)
        require = not bare_is_si and (wanted is True or (isinstance(wanted, set | frozenset)
                                                         and info.field_name in wanted))
        if isinstance(value, bool):
            raise ValueError(f"expected a quantity such as \"1 {si_unit}\", got the boolean "
                             f"{str(value).lower()}")
        if isinstance(value, str):
            if bare_is_si and _plain_number(value) is not None:
                return _plain_number(value)
            try:
                return to_si(value, si_unit, what=info.field_name or "value")
            except UnitError as exc:
                raise ValueError(str(exc).split(": ", 1)[-1]) from None
        if require and isinstance(value, int | float) and not isinstance(value, bool):
            raise ValueError(no_unit_message(value, si_unit))
        return value

    return BeforeValidator(convert)


def _plain_number(text: str) -> float | None:
    """``float(text)`` for text that is a number alone (``"2500"``), else ``None``."""
    try:
        return float(text)
    except ValueError:
        return None


def Dimensional(si_unit: str) -> Any:
    """A float stored in ``si_unit``; accepts ``"<number> <unit>"`` strings (pint)."""
    return Annotated[float, _converter(si_unit)]


def Gain(si_unit: str) -> Any:
    """A controller gain stored in ``si_unit``: ``"2500 1/s**2"`` is converted, and a bare
    number is SI in files too (docs/configuration.md)."""
    return Annotated[float, _converter(si_unit, bare_is_si=True)]


def _unit_checker(si_unit: str):
    def check(value: Any) -> Any:
        try:
            unit_scale(value, si_unit, what="unit")
        except UnitError as exc:
            raise ValueError(str(exc).split(": ", 1)[-1]) from None
        return value

    return AfterValidator(check)


def Unit(si_unit: str) -> Any:
    """The name of a unit convertible to ``si_unit`` (a CSV column's unit), checked by pint."""
    return Annotated[str, _unit_checker(si_unit)]


def first_error_line(exc: Exception) -> str:
    """All pydantic errors on one line: ``field.path: message (got value); ...``."""
    from pydantic import ValidationError

    if not isinstance(exc, ValidationError):
        return str(exc)
    errors = exc.errors()
    parts = []
    for err in errors:
        if err["type"] == "too_short" and any(  # a container whose item already failed
                other["loc"][:len(err["loc"])] == err["loc"] and other is not err
                for other in errors):
            continue
        loc = ".".join(str(p) for p in err["loc"])
        msg = err["msg"].removeprefix("Value error, ")
        if err["type"] == "extra_forbidden":
            msg = "unknown key"
        elif err["type"] == "missing":
            msg = "missing field"
        elif err["type"] != "value_error":
            shown = repr(err.get("input"))
            msg += f" (got {shown if len(shown) <= 60 else shown[:57] + '...'})"
        parts.append(f"{loc}: {msg}" if loc else msg)
    return " ".join("; ".join(parts).split())
