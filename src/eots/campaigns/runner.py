"""Run many cases: in this process, on a local process pool, or on a Dask cluster.

The same :func:`eots.campaigns.objective.evaluate` runs each case wherever it runs, and
the rows come back in case order, so a campaign gives identical numbers on one core,
on a pool and on ``dask.distributed`` (every random input is seeded in the scenario).
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from concurrent.futures import Executor, ProcessPoolExecutor, as_completed
from typing import TYPE_CHECKING, Any

import pandas as pd

from eots.campaigns.cases import Case
from eots.campaigns.objective import evaluate

if TYPE_CHECKING:
    from distributed import Client


def run_cases(cases: Sequence[Case], *, client: Client | None = None, processes: int = 1,
              on_done: Callable[[], None] | None = None) -> pd.DataFrame:
    """Evaluate every case; one row per case: ``case``, its params, then its measures.

    ``client``: a ``dask.distributed.Client`` (its cluster is the caller's to start and
    close). Otherwise ``processes`` > 1 uses a local process pool, 1 runs here.
    ``on_done`` is called once per finished case (progress bars).
    """
    if processes < 1:
        raise ValueError(f"processes must be ≥ 1; got {processes}")
    scenarios = [case.scenario for case in cases]
    if client is not None:
        runs = _run_on(client.get_executor(pure=False), scenarios, on_done)
    elif processes > 1:
        with ProcessPoolExecutor(max_workers=processes) as pool:
            runs = _run_on(pool, scenarios, on_done)
    else:
        runs = []
        for scenario in scenarios:
            runs.append(evaluate(scenario))
            if on_done:
                on_done()
    rows = [{"case": i, **case.params, **run}
            for i, (case, run) in enumerate(zip(cases, runs, strict=True))]
    return pd.DataFrame(rows)


def _run_on(executor: Executor, scenarios: list[Any],
            on_done: Callable[[], None] | None) -> list[dict[str, Any]]:
    futures = [executor.submit(evaluate, scenario) for scenario in scenarios]
    for _ in as_completed(futures):
        if on_done:
            on_done()
    return [future.result() for future in futures]


def summarize(frame: pd.DataFrame, columns: Sequence[str]) -> pd.DataFrame:
    """Per measure over the runs that did not diverge: mean, median, 95th percentile, max;
    with the number of runs and of diverged runs."""
    finished = frame[~frame["diverged"].astype(bool)]
    stats = finished[list(columns)].describe(percentiles=[0.5, 0.95]).T
    stats = stats[["mean", "50%", "95%", "max"]].rename(columns={"50%": "median", "95%": "p95"})
    stats.insert(0, "diverged", int(frame["diverged"].astype(bool).sum()))
    stats.insert(0, "runs", len(frame))
    return stats
