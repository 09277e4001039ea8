"""Run many cases: in this process, on a local process pool, or on a Dask cluster.

The same :func:`eots.campaigns.objective.evaluate` runs each case wherever it runs, and
the rows come back in case order, so a campaign gives identical numbers on one core,
on a pool and on ``dask.distributed`` (every random input is seeded in the scenario).
Warnings raised in a worker are re-raised here, so a command shows each once.
Pool workers die with this process (:func:`eots.parallel.process_pool`).
"""

from __future__ import annotations

import warnings
from collections.abc import Callable, Mapping, Sequence
from concurrent.futures import Executor, as_completed
from typing import TYPE_CHECKING, Any

import pandas as pd

from eots.campaigns.cases import Case
from eots.campaigns.objective import evaluate
from eots.config.scenario import Scenario
from eots.parallel import process_pool

if TYPE_CHECKING:
    from distributed import Client

Run = dict[str, Any]


def evaluate_recording(scenario: Scenario) -> tuple[Run, list[tuple[type[Warning], str]]]:
    """:func:`evaluate` with the step metrics, and the warnings it raised (in a worker)."""
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        run = evaluate(scenario, step_metrics=True)
    return run, [(w.category, str(w.message)) for w in caught]


def run_cases(cases: Sequence[Case], *, client: Client | None = None, processes: int = 1,
              on_done: Callable[[], None] | None = None,
              finished: Mapping[int, Run] | None = None,
              on_run: Callable[[int, Run], None] | None = None) -> pd.DataFrame:
    """Evaluate every case; one row per case: ``case``, its params, then its measures.

    ``client``: a ``dask.distributed.Client`` (its cluster is the caller's to start and
    close). Otherwise ``processes`` > 1 uses a local process pool, 1 runs here.
    ``finished``: runs already done (case index -> run, from a journal), not rerun.
    ``on_run(index, run)`` is called as each case finishes (journal), then ``on_done()``
    (progress bars).
    """
    if processes < 1:
        raise ValueError(f"processes must be ≥ 1; got {processes}")
    runs: dict[int, Run] = dict(finished or {})
    todo = [i for i in range(len(cases)) if i not in runs]

    def done(index: int, run: Run, caught: list[tuple[type[Warning], str]]) -> None:
        for category, message in caught:
            warnings.warn(message, category, stacklevel=1)
        runs[index] = run
        if on_run:
            on_run(index, run)
        if on_done:
            on_done()

    if client is not None:
        _run_on(client.get_executor(pure=False), cases, todo, done)
    elif processes > 1 and len(todo) > 1:
        with process_pool(min(processes, len(todo))) as pool:
            _run_on(pool, cases, todo, done)
    else:
        for i in todo:
            done(i, *evaluate_recording(cases[i].scenario))
    rows = [{"case": i, **case.params, **runs[i]} for i, case in enumerate(cases)]
    return pd.DataFrame(rows)


def _run_on(executor: Executor, cases: Sequence[Case], todo: list[int],
            done: Callable[[int, Run, list], None]) -> None:
    futures = {executor.submit(evaluate_recording, cases[i].scenario): i for i in todo}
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
