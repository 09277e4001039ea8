"""Run many cases: in this process on the batch kernel, or on a Dask cluster.

Cases go in chunks through :func:`eots.campaigns.objective.evaluate_batch`: one compiled
call per chunk, parallel over its runs on ``processes`` threads here, or one chunk per
Dask task, each worker running its chunk. Every run gives the bits it gives alone and the
rows come back in case order, so a campaign gives identical numbers on one core, on
several and on ``dask.distributed`` (every random input is seeded in the scenario).
Warnings raised in a worker are re-raised here, so a command shows each once.
"""

from __future__ import annotations

import warnings
from collections.abc import Callable, Mapping, Sequence
from concurrent.futures import Executor, as_completed
from typing import TYPE_CHECKING, Any

import pandas as pd

from eots.campaigns.cases import Case
from eots.campaigns.objective import evaluate_batch
from eots.config.scenario import Scenario

if TYPE_CHECKING:
    from distributed import Client

RUNS_PER_THREAD = 32  # a chunk's runs per thread: journal, progress and Ctrl-C granularity
DASK_CHUNK = 16  # runs per Dask task

Run = dict[str, Any]


def evaluate_recording(scenarios: Sequence[Scenario], threads: int = 1
                       ) -> tuple[list[Run], list[tuple[type[Warning], str]]]:
    """:func:`evaluate_batch` with the step metrics, and the warnings it raised."""
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        runs = evaluate_batch(scenarios, step_metrics=True, threads=threads)
    return runs, list(dict.fromkeys((w.category, str(w.message)) for w in caught))


def trace_columns(scenario: Scenario) -> int | None:
    """Logged columns of a run whose trace a campaign keeps (a step: its settling
    measures need it, :func:`eots.campaigns.objective.evaluate_batch`), None otherwise."""
    if scenario.reference.kind != "step":
        return None
    from eots.control.registry import controller_kind
    from eots.sim.engine import N_LOG

    return N_LOG + len(controller_kind(scenario.controller.kind).states)


def chunk_size(scenarios: Sequence[Scenario], runs: int) -> int:
    """Runs per batch call: ``runs``, fewer where the runs keep traces that would exceed
    :data:`~eots.config.budget.MAX_LOG_BYTES` together (at least one run)."""
    from eots.config.budget import MAX_LOG_BYTES, run_size

    kept = [run_size(s).log_bytes(n) for s in scenarios if (n := trace_columns(s))]
    return max(1, min(runs, int(MAX_LOG_BYTES // max(kept)))) if kept else runs


def chunks(todo: Sequence[int], size: int) -> list[list[int]]:
    """``todo`` cut into consecutive pieces of ``size`` (the last may be shorter)."""
    return [list(todo[i:i + size]) for i in range(0, len(todo), size)]


def run_cases(cases: Sequence[Case], *, client: Client | None = None, processes: int = 1,
              on_done: Callable[[], None] | None = None,
              finished: Mapping[int, Run] | None = None,
              on_run: Callable[[int, Run], None] | None = None) -> pd.DataFrame:
    """Evaluate every case; one row per case: ``case``, its params, then its measures.

    ``client``: a ``dask.distributed.Client`` (its cluster is the caller's to start and
    close). Otherwise the batch kernel runs here on ``processes`` threads.
    ``finished``: runs already done (case index -> run, from a journal), not rerun.
    ``on_run(index, run)`` is called as each case finishes (journal), then ``on_done()``
    (progress bars); both after the chunk holding the case.
    """
    if processes < 1:
        raise ValueError(f"processes must be ≥ 1; got {processes}")
    runs: dict[int, Run] = dict(finished or {})
    todo = [i for i in range(len(cases)) if i not in runs]

    def done(chunk: list[int], chunk_runs: list[Run],
             caught: list[tuple[type[Warning], str]]) -> None:
        for category, message in caught:
            warnings.warn(message, category, stacklevel=1)
        for index, run in zip(chunk, chunk_runs, strict=True):
            runs[index] = run
            if on_run:
                on_run(index, run)
            if on_done:
                on_done()

    scenarios = [cases[i].scenario for i in todo]
    if client is not None:  # a chunk per Dask task, each held by one worker
        _run_on(client.get_executor(pure=False), cases,
                chunks(todo, chunk_size(scenarios, DASK_CHUNK)), done)
    else:
        for chunk in chunks(todo, chunk_size(scenarios, RUNS_PER_THREAD * processes)):
            done(chunk, *evaluate_recording([cases[i].scenario for i in chunk], processes))
    rows = [{"case": i, **case.params, **runs[i]} for i, case in enumerate(cases)]
    return pd.DataFrame(rows)


def _run_on(executor: Executor, cases: Sequence[Case], pieces: list[list[int]],
            done: Callable[[list[int], list[Run], list], None]) -> None:
    futures = {executor.submit(evaluate_recording, [cases[i].scenario for i in chunk]): chunk
               for chunk in pieces}
    for future in as_completed(futures):
        done(futures[future], *future.result())


def summarize(frame: pd.DataFrame, columns: Sequence[str]) -> pd.DataFrame:
    """Per measure over the runs that did not diverge: how many have a value (``n``; a
    step that never settles has no settling time), mean, median, 95th percentile, max;
    with the number of runs and of diverged runs."""
    finished = frame[~frame["diverged"].astype(bool)]
    present = [c for c in columns if c in frame.columns]
    stats = finished[present].astype(float).describe(percentiles=[0.5, 0.95]).T
    stats = stats[["count", "mean", "50%", "95%", "max"]].rename(
        columns={"count": "n", "50%": "median", "95%": "p95"})
    stats["n"] = stats["n"].astype(int)
    stats.insert(0, "diverged", int(frame["diverged"].astype(bool).sum()))
    stats.insert(0, "runs", len(frame))
    return stats
