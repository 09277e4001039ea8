"""Campaigns: many scenarios at once (DESIGN "Campaign") — Monte Carlo, grids, tuning.

Runs go through :func:`run_cases`, on the batch kernel's threads in this process or on a
Dask cluster; tuning (:mod:`eots.campaigns.tuning`) is the fair procedure of docs/baselines.md §4.
"""

from eots.campaigns.cases import Case, with_values
from eots.campaigns.grid import grid
from eots.campaigns.montecarlo import Spread, monte_carlo
from eots.campaigns.objective import Objective, evaluate
from eots.campaigns.runner import run_cases, summarize

__all__ = ["Case", "Objective", "Spread", "evaluate", "grid", "monte_carlo", "run_cases",
           "summarize", "with_values"]
