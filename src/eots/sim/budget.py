"""Refuse runs too large to be meant (issue 10 "Bounded work"): plant steps and log memory.

A run above ``MAX_STEPS`` plant steps (minutes of compiled engine time: a 60 s rig run of
6e5 steps takes about 0.1 s) or ``MAX_LOG_BYTES`` of logged signals stops before it
starts, naming the fields that set the size, unless the caller passes
``allow_large=True`` (``eots run --allow-large``).
"""

from __future__ import annotations

MAX_STEPS = 100_000_000
MAX_LOG_BYTES = 2 * 1024**3


class RunTooLarge(ValueError):
    """The estimated step count or log size of a run exceeds the limits."""


def check_budget(steps: int, log_rows: int, signals: int, *, step_field: str,
                 allow_large: bool) -> None:
    """Raise :class:`RunTooLarge` naming ``step_field`` and ``solver.log_period``."""
    if allow_large:
        return
    log_bytes = 8 * log_rows * signals
    if steps > MAX_STEPS:
        raise RunTooLarge(f"duration / {step_field} gives {steps:.3g} plant steps, above the "
                          f"limit {MAX_STEPS:.0e}: lengthen {step_field} or shorten duration "
                          "(or allow it: allow_large=True, eots run --allow-large)")
    if log_bytes > MAX_LOG_BYTES:
        raise RunTooLarge(f"the log would take {log_bytes / 1024**3:.3g} GiB ({log_rows:.3g} "
                          f"rows × {signals} signals), above {MAX_LOG_BYTES / 1024**3:g} GiB: "
                          "lengthen solver.log_period (or allow it: allow_large=True, "
                          "eots run --allow-large)")
