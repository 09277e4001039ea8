"""Errors and warnings of friction identification (docs/model.md §5).

Errors stop a fit and name the data source and the row or column at fault; warnings
flag data that can be fitted but whose result a servo engineer should not trust.
"""

from __future__ import annotations

#: A relative standard error above this marks a parameter as not determined by the data.
UNDETERMINED = 0.5


class IdentificationError(ValueError):
    """Data that cannot be identified from; the message names the source and the row/column."""


class QuantisationLimitWarning(UserWarning):
    """Constant-speed runs so slow that encoder counts dither the speed loop's torque."""


class PreslidingResolutionWarning(UserWarning):
    """The presliding angle spans only a few encoder counts: σ0, σ1 are poorly determined."""


class BreakawayWarning(UserWarning):
    """A presliding record whose torque reaches the breakaway level (gross sliding possible)."""


class SaturationWarning(UserWarning):
    """The drive saturated while a steady torque was being averaged."""


class UndeterminedWarning(UserWarning):
    """A fitted parameter ended on its bound or has a standard error above half its value."""
