"""How much work a scenario asks for, before it runs (docs/decisions.md "Numbers").

Pure arithmetic on the validated configuration (one- or two-axis): plant steps, logged
rows, and the input tables the engine samples (band-limited noise, base motion). A run
beyond :data:`MAX_STEPS` steps, :data:`MAX_LOG_BYTES` of logs or :data:`MAX_TABLE_BYTES`
of input tables is refused with the fields and the estimate unless the caller allows
large runs; so is a campaign or a sweep whose runs add up to more than
:data:`MAX_TOTAL_STEPS` (:func:`check_total_work`).
"""

from __future__ import annotations

from dataclasses import dataclass

from eots.config.sampling import plant_step

MAX_STEPS = 1e8
MAX_LOG_BYTES = 2 * 1024**3
MAX_TABLE_BYTES = 1024**3
MAX_TOTAL_STEPS = 1e10
#: rows per second of the engine's input tables (eots.sim.packing, eots.config.gimbal)
NOISE_RATE_PER_HZ, BASE_RATE_PER_HZ, MIN_TABLE_RATE = 20.0, 200.0, 100.0
NOISE_COLUMNS, BASE_COLUMNS = 2, 7


class RunTooLarge(ValueError):
    """A scenario (or a set of runs) whose size exceeds the limits."""


@dataclass(frozen=True)
class RunSize:
    """Plant steps, logged rows and input-table bytes of one run."""

    steps: float
    log_rows: float
    table_bytes: float = 0.0

    def log_bytes(self, columns: int) -> float:
        return self.log_rows * columns * 8.0


def _table_bytes(scenario) -> float:
    """Bytes of the sampled input tables: noise at 20 × bandwidth, base motion at
    200 × its fastest frequency (at least 100 rows/s each)."""
    duration = scenario.duration
    parts = getattr(scenario, "axes", None) or (scenario,)
    total = 0.0
    for part in parts:
        noise = part.disturbance.noise
        if noise is not None and noise.std > 0:
            rate = max(NOISE_RATE_PER_HZ * noise.bandwidth, MIN_TABLE_RATE)
            total += duration * rate * NOISE_COLUMNS * 8.0
    motion = getattr(scenario, "base_motion", None)
    if motion is not None and motion.kind in ("sines", "random"):
        top = motion.high if motion.kind == "random" else max(motion.frequencies, default=0.0)
        total += duration * max(BASE_RATE_PER_HZ * top, MIN_TABLE_RATE) * BASE_COLUMNS * 8.0
    return total


def run_size(scenario) -> RunSize:
    """Steps = duration / plant step; log rows = duration / log_period + 1."""
    solver = scenario.solver
    step = plant_step(solver, scenario.rig)
    log_every = max(step, solver.log_period)
    return RunSize(scenario.duration / step, scenario.duration / log_every + 1,
                   _table_bytes(scenario))


def _gib(n: float) -> str:
    return f"{n / 1024**3:.3g} GiB"


def check_run_size(scenario, *, log_columns: int | None = None,
                   allow_large: bool = False) -> RunSize:
    """The run's size, or :class:`RunTooLarge` naming duration, solver.step and
    solver.log_period with the estimate. Without ``log_columns`` (before the engine is
    known) the logs are not counted."""
    size = run_size(scenario)
    if allow_large:
        return size
    logs = size.log_bytes(log_columns) if log_columns is not None else 0.0
    if size.steps > MAX_STEPS or logs > MAX_LOG_BYTES or size.table_bytes > MAX_TABLE_BYTES:
        logged = f" and {_gib(logs)} of logs" if log_columns is not None else ""
        tables = f", {_gib(size.table_bytes)} of input tables" if size.table_bytes else ""
        raise RunTooLarge(
            f"duration = {scenario.duration:g} s with solver.step = {scenario.solver.step:g} s "
            f"and solver.log_period = {scenario.solver.log_period:g} s needs "
            f"{size.steps:.3g} steps{logged}{tables} (limits: {MAX_STEPS:.0e} steps, "
            f"{MAX_LOG_BYTES / 1024**3:g} GiB of logs, {MAX_TABLE_BYTES / 1024**3:g} GiB of "
            "input tables); shorten the run, lengthen the steps, or allow large runs")
    return size


def check_total_work(what: str, runs: int, steps: float, *, allow_large: bool = False,
                     hint: str = "") -> float:
    """``steps`` plant steps over ``runs`` runs of a campaign or sweep, or
    :class:`RunTooLarge` with the estimate above :data:`MAX_TOTAL_STEPS`."""
    if not allow_large and steps > MAX_TOTAL_STEPS:
        raise RunTooLarge(f"{what}: {runs} runs need at least {steps:.3g} plant steps in all "
                          f"(limit {MAX_TOTAL_STEPS:.0e}); {hint or 'fewer or shorter runs'}")
    return steps
