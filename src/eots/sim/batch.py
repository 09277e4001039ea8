"""Many one-axis runs in one compiled call, parallel over the runs (docs/numerics.md
"Batch runs", "Lockstep batch").

:func:`simulate_batch` packs each scenario as :func:`eots.sim.simulate.simulate` does,
concatenates the per-run arrays (:class:`~eots.sim.inputs.Ragged`), and calls a kernel
once per thread, each call without the GIL on its share (numba's ``prange`` cannot take
the batch's named tuples of arrays into its parallel region): ideal runs one by one
through ``engine.run_batch_ideal``; rig runs in lockstep groups of one family (the same
sample period, plant steps per sample and length; :func:`lockstep_groups`) through
``lockstep.run_batch_lockstep``. Either way every run gives the bits it gives alone.
Without traces a run keeps only its accumulated measures (:mod:`eots.sim.running_metrics`):
memory grows with the number of runs, not with runs × samples.
"""

from __future__ import annotations

import os
import warnings
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from eots.config.scenario import Scenario
from eots.sim import engine
from eots.sim import lockstep as lockstep_kernel
from eots.sim.engine import N_LOG, PLANT_STATES
from eots.sim.inputs import (
    Batch,
    ControllerBatch,
    Ragged,
    RigBatch,
    SignalsBatch,
    StepsBatch,
)
from eots.sim.interrupt import run_all_interruptibly
from eots.sim.lanes import LANES
from eots.sim.result import Result
from eots.sim.running_metrics import finish, new_accumulators
from eots.sim.simulate import Prepared, divergence, prepare, to_result
from eots.sim.status import OK, STATUS_NAMES


@dataclass(frozen=True)
class BatchRun:
    """One run of a batch: its status, the time it reached, its measures (``None`` if it
    stopped early), the message of a run that stopped, its traces if asked for, and the
    warnings its scenario raised (each also raised once by :func:`simulate_batch`)."""

    status: str
    time: float
    measures: dict[str, float] | None
    message: str
    result: Result | None
    warnings: tuple[tuple[type[Warning], str], ...] = ()


def ragged(parts: Sequence[np.ndarray]) -> Ragged:
    """The concatenation of ``parts`` along axis 0 with their offsets."""
    at = np.zeros(len(parts) + 1, dtype=np.int64)
    at[1:] = np.cumsum([len(p) for p in parts])
    return Ragged(np.ascontiguousarray(np.concatenate(parts)), at)


def _stack(runs: Sequence[Prepared]) -> Batch:
    packed = [r.packed for r in runs]
    steps = [r.steps for r in runs]
    signals = [p.signals for p in packed]
    controllers = [p.controller for p in packed]
    return Batch(
        plants=np.array([p.plant for p in packed]),
        controller=ControllerBatch(np.array([c.law for c in controllers], dtype=np.int64),
                                   np.array([c.params for c in controllers]),
                                   np.array([c.lower for c in controllers]),
                                   np.array([c.upper for c in controllers])),
        signals=SignalsBatch(np.array([s.ref_kind for s in signals], dtype=np.int64),
                             ragged([s.ref_params for s in signals]),
                             ragged([s.ref_table for s in signals]),
                             ragged([s.dist_params for s in signals]),
                             ragged([s.dist_table for s in signals])),
        steps=StepsBatch(np.array([s.h for s in steps]),
                         np.array([s.count for s in steps], dtype=np.int64),
                         np.array([s.log_every for s in steps], dtype=np.int64),
                         np.array([s.max_rate for s in steps]),
                         steps[0].stop,  # one flag: every run polls the first run's
                         np.array([s.refine_below for s in steps]),
                         np.array([s.refine_substeps for s in steps], dtype=np.int64),
                         np.zeros(len(steps), dtype=np.int64)))


def _stack_rig(runs: Sequence[Prepared]) -> RigBatch:
    rigs = [r.rig for r in runs]
    return RigBatch(np.array([r.ts for r in rigs]),
                    np.array([r.substeps for r in rigs], dtype=np.int64),
                    np.array([r.resolution for r in rigs]),
                    ragged([r.noise for r in rigs]),
                    np.array([r.est_kind for r in rigs], dtype=np.int64),
                    ragged([r.est_params for r in rigs]),
                    np.array([r.delay for r in rigs], dtype=np.bool_))


def lockstep_groups(runs: Sequence[Prepared], threads: int) -> tuple[np.ndarray, np.ndarray]:
    """(groups, sizes): the rig runs cut into groups of one family (the same sample period,
    plant steps per sample and number of samples), each at most ``LANES`` runs and as
    even as can be. A family is cut into a multiple of ``threads`` groups where each keeps
    ``MIN_LANES`` runs, so that the threads' shares are even; one with fewer groups than
    threads into a group per thread (7 runs on 2 threads: 4 and 3). A group of fewer than
    ``MIN_LANES`` runs runs per run. Row g of ``groups`` holds ``sizes[g]`` run indices
    (then −1)."""
    families: dict[tuple[float, int, int], list[int]] = {}
    for i, r in enumerate(runs):
        families.setdefault((r.rig.ts, r.rig.substeps, r.steps.count), []).append(i)
    parts = []
    for members in families.values():
        count = -(-len(members) // LANES)
        even = -(-count // threads) * threads
        if len(members) >= even * lockstep_kernel.MIN_LANES:
            count = even
        elif count < threads:
            count = min(threads, len(members))
        parts += np.array_split(np.array(members, dtype=np.int64), count)
    groups = np.full((len(parts), LANES), -1, dtype=np.int64)
    for g, part in enumerate(parts):
        groups[g, :part.size] = part
    return groups, np.array([p.size for p in parts], dtype=np.int64)


def one_run_groups(count: int) -> tuple[np.ndarray, np.ndarray]:
    """(groups, sizes) of ``count`` runs, each its own group: every run per run."""
    groups = np.full((count, LANES), -1, dtype=np.int64)
    groups[:, 0] = np.arange(count)
    return groups, np.ones(count, dtype=np.int64)


def simulate_batch(scenarios: Sequence[Scenario], *, traces: bool = False,
                   threads: int | None = None, lockstep: bool = True) -> list[BatchRun]:
    """Run every scenario on the compiled engine, ``threads`` at a time (default: the CPU
    count), one kernel call per thread per controller kind and mode (ideal or rig).
    ``lockstep``: rig runs of one family advance in lockstep groups (the default; the
    same bits as per run, faster from ``MIN_LANES`` runs on); ``False`` runs each alone.

    Runs that diverge are reported, not raised (``status`` "diverged", ``measures``
    ``None``); a Ctrl-C raises :class:`KeyboardInterrupt` after the kernel has stopped.
    ``traces``: also return each run's :class:`Result` (memory runs × samples).
    """
    if not scenarios:
        return []
    groups: dict[tuple[str, str], list[int]] = {}
    for i, s in enumerate(scenarios):
        groups.setdefault((s.controller.kind, s.rig.mode), []).append(i)
    if len(groups) > 1:  # one kernel per controller kind and mode
        out: list[BatchRun | None] = [None] * len(scenarios)
        for members in groups.values():
            for i, run in zip(members, simulate_batch([scenarios[i] for i in members],
                                                      traces=traces, threads=threads,
                                                      lockstep=lockstep), strict=True):
                out[i] = run
        return out
    runs, raised = [], []
    for scenario in scenarios:
        with warnings.catch_warnings(record=True) as caught:
            warnings.simplefilter("always")
            runs.append(prepare(scenario, traces=traces))
        raised.append(tuple((w.category, str(w.message)) for w in caught))
    for category, message in dict.fromkeys(w for ws in raised for w in ws):
        warnings.warn(message, category, stacklevel=2)
    X = np.array([r.state for r in runs])
    width = max(r.rows for r in runs) if traces else 0
    logs = np.empty((len(runs), N_LOG + X.shape[1] - len(PLANT_STATES), width))
    acc = np.concatenate([new_accumulators(1, 0.5 * r.t_last, s.rig.drive_limit)
                          for r, s in zip(runs, scenarios, strict=True)])
    rows = np.zeros(len(runs), dtype=np.int64)
    status = np.zeros(len(runs), dtype=np.int64)
    t_end = np.zeros(len(runs))
    batch = _stack(runs)
    count = min(threads or os.cpu_count() or 1, len(runs))
    if runs[0].rig is None:
        kernel, args = engine.run_batch_ideal, (X, batch, logs, acc, rows, status, t_end)
    else:
        groups, sizes = lockstep_groups(runs, count) if lockstep else one_run_groups(len(runs))
        count = min(count, len(sizes))
        kernel, args = lockstep_kernel.run_batch_lockstep, (
            X, batch, _stack_rig(runs), logs, acc, rows, status, t_end, groups, sizes)
    _, interrupted = run_all_interruptibly(
        [(kernel, (*args, first, count)) for first in range(count)], batch.steps.stop)
    if interrupted:
        raise KeyboardInterrupt("batch interrupted (Ctrl-C); its runs are discarded")
    for i, r in enumerate(runs):  # each run's count of refined steps, for its Result
        r.steps.refined[0] = batch.steps.refined[i]
    return [_outcome(s, r, X[i], logs[i], int(rows[i]), int(status[i]), float(t_end[i]),
                     acc[i], traces, raised[i])
            for i, (s, r) in enumerate(zip(scenarios, runs, strict=True))]


def _outcome(scenario: Scenario, run: Prepared, X: np.ndarray, logs: np.ndarray, rows: int,
             status: int, t_end: float, acc: np.void, traces: bool,
             raised: tuple[tuple[type[Warning], str], ...]) -> BatchRun:
    if status == OK:
        measures, message = finish(acc), ""
    else:
        measures = None
        message = divergence(f"scenario {scenario.name!r} ({scenario.controller.kind})",
                             status, t_end, (*PLANT_STATES, *run.packed.kind.states), X,
                             scenario.solver.max_rate, throw=False)
    result = None
    if traces:
        final = Prepared(run.packed, X, run.steps, run.rig, run.rows, run.t_last)
        result = to_result(scenario, final, np.ascontiguousarray(logs), rows, status, t_end,
                           throw=False)
    return BatchRun(STATUS_NAMES[status], t_end, measures, message, result, raised)
