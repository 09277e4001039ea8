"""``simulate(scenario)``: the one entry point over the engine (DESIGN "diffrax" anchor)."""

from __future__ import annotations

import math
import warnings
from dataclasses import dataclass

import numpy as np

from eots.config.budget import check_run_size
from eots.config.gimbal_scenario import GimbalScenario
from eots.config.scenario import Scenario
from eots.config.stability import check_scenario
from eots.control.registry import controller_kind
from eots.sim import engine
from eots.sim.engine import LOG_COLUMNS, N_LOG, N_PLANT, PLANT_STATES
from eots.sim.inputs import RigInputs, Steps
from eots.sim.interrupt import SimulationInterrupted, run_interruptibly
from eots.sim.packing import Packed, pack, pack_rig, pack_steps
from eots.sim.result import Result
from eots.sim.running_metrics import NO_MEASURES
from eots.sim.status import INTERRUPTED, OK, STATUS_NAMES, TOO_FAST


class SimulationDiverged(RuntimeError):
    """The state became non-finite or |ω| exceeded ``solver.max_rate``."""

    def __init__(self, message: str, time: float, state: dict[str, float]):
        super().__init__(message)
        self.time = time
        self.state = state


class CoarseEncoderWarning(UserWarning):
    """One encoder count per sample reads as a rate larger than the reference's
    (docs/model.md §3a.6)."""


def _steps(span: float, step: float, what: str) -> int:
    n = span / step
    if abs(n - round(n)) > 1e-6 * max(1.0, n):
        raise ValueError(f"{what}: {span:g} s is not a whole multiple of {step:g} s")
    return round(n)


def simulate(scenario: Scenario | GimbalScenario, *, throw: bool = True,
             allow_large: bool = False) -> Result:
    """Run ``scenario`` on the compiled engine and return its :class:`Result`.

    A diverging run raises :class:`SimulationDiverged` with the time and state of
    failure; with ``throw=False`` it returns the partial :class:`Result` instead, with
    ``success = False`` and the same text in ``message`` (diffrax's ``throw=False``).
    A :class:`~eots.config.gimbal_scenario.GimbalScenario` runs on the two-axis engine.
    Runs above 1e8 plant steps or 2 GiB of logs are refused before they start
    (:mod:`eots.config.budget`) unless ``allow_large``; a step beyond the observer's
    stability limit is warned about first (:mod:`eots.config.stability`).
    """
    if isinstance(scenario, GimbalScenario):
        from eots.sim.simulate_azel import simulate_azel

        return simulate_azel(scenario, _steps, throw, allow_large)
    run = prepare(scenario, allow_large=allow_large)
    X, k = run.state, run.packed
    logs = np.empty((N_LOG + len(k.kind.states), run.rows))
    if run.rig is None:
        (rows, status, t_end), _ = run_interruptibly(
            engine.run_ideal, (X, k.plant, k.controller, k.signals, run.steps, logs,
                                NO_MEASURES), run.steps.stop)
    else:
        (rows, status, t_end), _ = run_interruptibly(
            engine.run_rig, (X, k.plant, k.controller, k.signals, run.steps, run.rig, logs,
                              NO_MEASURES), run.steps.stop)
    return to_result(scenario, run, logs, rows, status, t_end, throw)


@dataclass(frozen=True)
class Prepared:
    """One-axis kernel inputs of a scenario: packed inputs, initial state X0, time grid,
    the rig's sampled loop (``None`` in ideal mode), logged rows and the last logged time."""

    packed: Packed
    state: np.ndarray
    steps: Steps
    rig: RigInputs | None
    rows: int
    t_last: float


def prepare(scenario: Scenario, *, allow_large: bool = False, traces: bool = True) -> Prepared:
    """Check and pack ``scenario`` for the engine (run size only if ``traces``)."""
    if traces:  # before the input tables are sampled
        states = controller_kind(scenario.controller.kind).states
        check_run_size(scenario, log_columns=N_LOG + len(states), allow_large=allow_large)
    k = pack(scenario)
    states = k.kind.states
    check_scenario(scenario)
    X = np.zeros(N_PLANT + len(states))
    X[0], X[1] = scenario.initial_angle, scenario.initial_rate
    X[N_PLANT:] = k.state0
    solver, rig = scenario.solver, scenario.rig
    if rig.mode == "ideal":
        h = solver.step
        n = _steps(scenario.duration, h, "duration / solver.step")
        every = max(1, _steps(solver.log_period, h, "solver.log_period / solver.step"))
        return Prepared(k, X, pack_steps(h, n, every, solver.max_rate, solver.refine), None,
                        n // every + 1, (n // every) * every * h)
    ts = rig.sample_period
    substeps = max(1, math.ceil(ts / solver.step - 1e-9))
    n = _steps(scenario.duration, ts, "duration / rig.sample_period")
    h = ts / substeps
    every = max(1, _steps(solver.log_period, h, "solver.log_period / plant step"))
    _warn_coarse_encoder(scenario)
    last = (n * substeps - 1) // every * every  # the last plant step logged
    return Prepared(k, X, pack_steps(h, n, every, solver.max_rate),
                    pack_rig(rig, scenario.controller_model, substeps, n, silent_empty=True),
                    n * substeps // every + 1, last // substeps * ts + last % substeps * h)


def to_result(scenario: Scenario, run: Prepared, logs: np.ndarray, rows: int, status: int,
              t_end: float, throw: bool) -> Result:
    """The :class:`Result` of a finished kernel call (a divergence raised if ``throw``)."""
    rig, solver, states = scenario.rig, scenario.solver, run.packed.kind.states
    X = run.state
    message = ""
    if status != OK:
        message = divergence(f"scenario {scenario.name!r} ({scenario.controller.kind})", status,
                             t_end, (*PLANT_STATES, *states), X, solver.max_rate, throw)
    # contiguous rows, no copy
    signals = dict(zip((*LOG_COLUMNS, *states), logs[:, :rows], strict=True))
    if rig.mode == "ideal":
        signals.pop("angle_meas")
        signals.pop("rate_meas")
    meta = {"step_s": run.steps.h, "mode": rig.mode,
            "controller": scenario.controller_id or scenario.controller.kind,
            "status": STATUS_NAMES[status]}
    if rig.mode == "ideal" and solver.refine is not None:
        meta["refined_steps"] = int(run.steps.refined[0])
    result = Result(signals, scenario.model_dump(mode="json"), meta,
                    success=status == OK, message=message)
    return finish(result, status, throw)


def finish(result: Result, status: int, throw: bool) -> Result:
    """``result``, or :class:`SimulationInterrupted` carrying it after a Ctrl-C if ``throw``."""
    if status == INTERRUPTED and throw:
        raise SimulationInterrupted(result.message, result)
    return result


def divergence(what: str, status: int, t_end: float, names, X, max_rate: float,
               throw: bool) -> str:
    """The message of a run that stopped early (time, cause, state); a divergence is
    raised if ``throw`` (an interruption is raised by :func:`finish`, with the result)."""
    state = dict(zip(names, map(float, X), strict=True))
    if status == INTERRUPTED:
        return f"{what} interrupted (Ctrl-C) at t = {t_end:.6g} s"
    why = (f"|rate| exceeded solver.max_rate = {max_rate:g} rad/s" if status == TOO_FAST
           else "the state became non-finite")
    message = (f"{what} diverged at t = {t_end:.6g} s: {why}; state: "
               + ", ".join(f"{n}={v:.4g}" for n, v in state.items()))
    if throw:
        raise SimulationDiverged(message, t_end, state)
    return message


def _warn_coarse_encoder(scenario: Scenario) -> None:
    rig, ref = scenario.rig, scenario.reference
    if rig.encoder_resolution <= 0:
        return
    count_rate = rig.encoder_resolution / rig.sample_period
    peak = _peak_reference_rate(ref)
    if peak is not None and count_rate > peak:
        warnings.warn(
            f"one encoder count per sample reads as {count_rate:.3g} rad/s, more than the "
            f"reference's peak rate {peak:.3g} rad/s: the rate estimate is mostly quantisation "
            "noise (docs/model.md §3a.6); the rate estimator choice matters",
            CoarseEncoderWarning, stacklevel=3)


def _peak_reference_rate(ref) -> float | None:
    comps = getattr(ref, "components", None)
    if comps:
        return sum(abs(c.amplitude) * 2 * math.pi * c.frequency for c in comps)
    return None
