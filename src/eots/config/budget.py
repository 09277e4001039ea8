"""How much work a scenario asks for, before it runs (docs/decisions.md "Numbers").

Pure arithmetic on the validated configuration: plant steps and logged rows. A run
beyond :data:`MAX_STEPS` steps or :data:`MAX_LOG_BYTES` of logs is refused with the
fields and the estimate unless the caller allows large runs.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

MAX_STEPS = 1e8
MAX_LOG_BYTES = 2 * 1024**3


class RunTooLarge(ValueError):
    """A scenario whose step count or log size exceeds the limits."""


@dataclass(frozen=True)
class RunSize:
    """Plant steps and logged rows of one run."""

    steps: float
    log_rows: float

    def log_bytes(self, columns: int) -> float:
        return self.log_rows * columns * 8.0


def run_size(scenario) -> RunSize:
    """Steps = duration / plant step; log rows = duration / log_period + 1."""
    solver, rig = scenario.solver, scenario.rig
    if rig.mode == "ideal":
        step = solver.step
    else:
        step = rig.sample_period / max(1, math.ceil(rig.sample_period / solver.step - 1e-9))
    log_every = max(step, solver.log_period)
    return RunSize(scenario.duration / step, scenario.duration / log_every + 1)


def check_run_size(scenario, *, log_columns: int, allow_large: bool = False) -> RunSize:
    """The run's size, or :class:`RunTooLarge` naming duration, solver.step and
    solver.log_period with the estimate."""
    size = run_size(scenario)
    if allow_large:
        return size
    logs = size.log_bytes(log_columns)
    if size.steps > MAX_STEPS or logs > MAX_LOG_BYTES:
        raise RunTooLarge(
            f"duration = {scenario.duration:g} s with solver.step = {scenario.solver.step:g} s "
            f"and solver.log_period = {scenario.solver.log_period:g} s needs "
            f"{size.steps:.3g} steps and {logs / 1024**3:.3g} GiB of logs (limits: "
            f"{MAX_STEPS:.0e} steps, {MAX_LOG_BYTES / 1024**3:g} GiB); shorten the run, "
            "lengthen the steps, or allow large runs")
    return size
