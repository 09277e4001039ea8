"""``eots campaign``: Monte Carlo robustness studies and grid sweeps, local or on Dask."""

from __future__ import annotations

import functools
import inspect
import math
import warnings
from collections.abc import Callable, Iterator
from contextlib import contextmanager
from dataclasses import dataclass, fields
from pathlib import Path
from typing import Annotated, get_type_hints

import typer

from eots.cli.commands import (
    ControllerOption,
    check_controller,
    fail,
    number_or_quantity,
    one_axis_only,
)
from eots.cli.messages import announce_compiles, capped_workers, show_recorded

campaign = typer.Typer(no_args_is_help=True, help="Many runs of one scenario: Monte Carlo, grid.")

Duration = Annotated[str | None, typer.Option(help="shorten every run, e.g. '10 s'")]
DaskAddress = Annotated[str | None, typer.Option(
    "--dask", help="address of a running Dask scheduler, e.g. tcp://host:8786")]
LocalCluster = Annotated[int | None, typer.Option(
    "--local-cluster", help="start a local Dask cluster of N worker processes")]
Host = Annotated[str, typer.Option(
    help="interface the local cluster's scheduler, workers and dashboard listen on")]
Dashboard = Annotated[bool, typer.Option(
    "--dashboard", help="serve the local cluster's dashboard on HOST:8787 (off by default)")]
Processes = Annotated[int, typer.Option(
    min=1, help="runs at a time on this machine (threads of the batch kernel, without "
                "Dask); capped at the CPU count")]
Out = Annotated[Path | None, typer.Option(
    help="write one row per run to this CSV; runs are kept in OUT.incomplete.jsonl as "
         "they finish")]
Resume = Annotated[bool, typer.Option(
    "--resume", help="skip the runs an interrupted campaign into the same --out finished")]
Force = Annotated[bool, typer.Option(
    "--force", help="discard an unfinished campaign's runs in OUT.incomplete.jsonl")]
AllowLarge = Annotated[bool, typer.Option(
    help="run even above 1e8 plant steps per run or 1e10 in all")]
CONTROL_SUMMARY = ("rms_control_V", "control_variation_V_per_s")
TRACKING_SUMMARY = ("rms_error_deg", "max_error_deg", *CONTROL_SUMMARY)
CONNECT_TIMEOUT_S = 5


@dataclass(frozen=True)
class Where:
    """Where and how the runs go: the options every campaign command shares, declared
    once here (their types are the typer options, their defaults the commands')."""

    dask: DaskAddress = None
    local_cluster: LocalCluster = None
    host: Host = "127.0.0.1"
    dashboard: Dashboard = False
    processes: Processes = 1
    out: Out = None
    resume: Resume = False
    force: Force = False
    allow_large: AllowLarge = False


def _where_options(command: Callable[..., None]) -> Callable[..., None]:
    """``command(..., where)`` as a typer command taking :class:`Where`'s fields as
    options after its own; they reach it packed in one ``where``."""
    hints = get_type_hints(Where, include_extras=True)
    shared = [inspect.Parameter(f.name, inspect.Parameter.KEYWORD_ONLY, default=f.default,
                                annotation=hints[f.name]) for f in fields(Where)]
    signature = inspect.signature(command, eval_str=True)
    own = [p for p in signature.parameters.values() if p.name != "where"]

    @functools.wraps(command)
    def with_where(**options) -> None:
        where = Where(**{f.name: options.pop(f.name) for f in fields(Where)})
        command(**options, where=where)

    with_where.__signature__ = signature.replace(parameters=[*own, *shared])
    return with_where


@campaign.command("montecarlo")
@_where_options
def montecarlo(
    scenario: Annotated[str, typer.Argument(help="scenario id or TOML file")],
    controller: ControllerOption = None,
    runs: Annotated[int, typer.Option(help="number of runs")] = 100,
    seed: Annotated[int, typer.Option(help="seed of the perturbations")] = 0,
    mu: Annotated[str | None, typer.Option(help="range of true μ, 'LO,HI' (default: bounds)")] =
    None,
    nu: Annotated[str | None, typer.Option(help="range of true ν, 'LO,HI' (default: bounds)")] =
    None,
    inertia: Annotated[float, typer.Option(help="relative half-width of J")] = 0.1,
    disturbance: Annotated[float, typer.Option(
        help="relative half-width of the disturbance amplitudes")] = 0.2,
    duration: Duration = None,
    *,
    where: Where,
) -> None:
    """Seeded perturbations of the true plant (μ, ν, J, disturbance, noise seeds).

    Prints the statistics over the runs:
    for a step reference the step measures (settling times, overshoot, steady-state error),
    otherwise the error measures.
    """
    from eots.campaigns.montecarlo import Spread, monte_carlo
    from eots.config._base import first_error_line

    base = _scenario(scenario, controller, duration)
    try:
        spread = Spread(mu=_pair(mu, "mu"), nu=_pair(nu, "nu"), inertia=inertia,
                        disturbance=disturbance)
        cases = monte_carlo(base, runs, seed, spread)
    except ValueError as exc:  # pydantic's ValidationError included
        raise fail(first_error_line(exc)) from None
    _run(cases, where, f"eots campaign montecarlo {scenario}", per_point=False)


@campaign.command("grid")
@_where_options
def grid(
    scenario: Annotated[str, typer.Argument(help="scenario id or TOML file")],
    param: Annotated[list[str], typer.Option(
        "--set", help="PATH=V1,V2,... e.g. axis.friction.mu=0.8,1,1.2 (repeatable)")],
    controller: ControllerOption = None,
    duration: Duration = None,
    *,
    where: Where,
) -> None:
    """Every combination of the values given ('24 V': a dimensional value carries its unit;
    gains and dimensionless values are plain numbers, SI).

    Prints one row per grid point, then the statistics over the points.
    """
    from eots.campaigns.grid import grid as make_grid

    base = _scenario(scenario, controller, duration)
    try:
        assignments = dict(_assignment(p) for p in param)
        _as_typed(base, assignments)
        cases = make_grid(base, assignments)
    except ValueError as exc:
        raise fail(str(exc)) from None
    _run(cases, where, f"eots campaign grid {scenario}", per_point=True)


def _scenario(scenario: str, controller: str | None, duration: str | None):
    from eots.config.presets import ConfigError, load_scenario

    controller = check_controller(controller)
    try:
        base = load_scenario(scenario, controller,
                             overrides={"duration": duration} if duration else None)
    except ConfigError as exc:
        raise fail(str(exc)) from None
    one_axis_only(base, "eots campaign")
    return base


def _as_typed(base, assignments: dict[str, list[float | str]]) -> None:
    """Each bare number validated as the text it was typed as: a dimensional value
    given without its unit is refused as in a file (``needs a unit``); gains and
    dimensionless values are plain numbers (docs/configuration.md)."""
    from eots.campaigns.cases import with_values

    for path, values in assignments.items():
        for value in values:
            if isinstance(value, float):
                with_values(base, {path: repr(value)})


def _pair(text: str | None, name: str) -> tuple[float, float] | None:
    if text is None:
        return None
    try:
        low, high = (float(v) for v in text.split(","))
    except ValueError:
        raise fail(f"--{name} takes 'LO,HI', two numbers; got {text!r}") from None
    return low, high


def _assignment(text: str) -> tuple[str, list[float | str]]:
    path, sep, values = text.partition("=")
    if not sep or not path or not values:
        raise fail(f"--set takes PATH=V1,V2,...; got {text!r}")
    return path.strip(), [number_or_quantity(v.strip()) for v in values.split(",")]


@contextmanager
def _client(where: Where) -> Iterator[object | None]:
    """No client, a client of a running scheduler, or a local cluster on ``where.host``
    (loopback unless told otherwise; dashboard only with ``--dashboard``)."""
    if where.dask and where.local_cluster:
        raise fail("give either --dask ADDRESS or --local-cluster N, not both")
    if not (where.dask or where.local_cluster):
        yield None
        return
    from distributed import Client, LocalCluster

    if where.dask:
        try:
            client = Client(where.dask, timeout=CONNECT_TIMEOUT_S)
        except (OSError, TimeoutError, ValueError, TypeError) as exc:
            reason = " ".join(str(exc).split()) or type(exc).__name__
            raise fail(f"--dask {where.dask}: cannot connect to a Dask scheduler within "
                       f"{CONNECT_TIMEOUT_S} s ({reason[:160]}); give tcp://HOST:PORT of a "
                       "running scheduler") from None
        with client:
            yield client
        return
    workers = capped_workers(where.local_cluster, "--local-cluster")
    dashboard = f"{where.host}:8787" if where.dashboard else None
    with LocalCluster(n_workers=workers, threads_per_worker=1, host=where.host,
                      dashboard_address=dashboard, worker_dashboard_address=None) as cluster, \
            Client(cluster) as client:
        if where.dashboard:
            typer.echo(f"dashboard: {client.dashboard_link}", err=True)
        yield client


def _run(cases, where: Where, command: str, *, per_point: bool) -> None:
    from rich.console import Console
    from rich.progress import Progress

    from eots.campaigns.journal import Journal
    from eots.campaigns.runner import run_cases, summarize
    from eots.io.outputs import OutputError, atomic_write, check_file_target

    if where.resume and where.out is None:
        raise fail("--resume needs --out: the finished runs are kept beside that CSV")
    if where.out is not None:
        if where.out.suffix != ".csv":
            raise fail(f"--out {where.out}: unknown extension {where.out.suffix!r}; use .csv")
        try:
            check_file_target(where.out, "--out")
        except OutputError as exc:
            raise fail(str(exc)) from None
    _check_work(cases, where.allow_large)
    processes = capped_workers(where.processes, "--processes")
    announce_compiles()  # the batch kernel compiles in this process, once
    columns = _columns(cases[0].scenario)
    err = Console(stderr=True)
    with _client(where) as client:
        journal = Journal(where.out, cases, command) if where.out else None
        try:
            finished = journal.open(resume=where.resume, force=where.force) if journal else {}
        except OutputError as exc:
            raise fail(str(exc)) from None
        if finished:
            err.print(f"resuming: {len(finished)} of {len(cases)} runs already done "
                      f"({journal.path})", markup=False)
        complete = False
        try:
            with Progress(console=err) as progress, \
                    warnings.catch_warnings(record=True) as caught:
                warnings.simplefilter("always", UserWarning)
                task = progress.add_task("runs", total=len(cases), completed=len(finished))
                frame = run_cases(cases, client=client, processes=processes,
                                  finished=finished, on_run=journal.add if journal else None,
                                  on_done=lambda: progress.advance(task))
            complete = True
        except ValueError as exc:
            raise fail(str(exc)) from None
        except KeyboardInterrupt:
            kept = f"; the finished runs are kept in {journal.path}, add --resume" \
                if journal else ""
            raise fail(f"interrupted{kept}", code=130) from None
        finally:
            if journal:
                journal.close(complete=False)
    show_recorded(caught)
    if where.out:
        try:
            with atomic_write(where.out) as tmp:
                frame.to_csv(tmp, index=False)
        except OutputError as exc:
            raise fail(f"{exc}; the runs are kept in {journal.path}") from None
        journal.close(complete=complete)
        err.print(f"wrote {where.out} ({len(frame)} runs)", markup=False)
    tables = [_points_table(frame, cases, columns)] if per_point else []
    for table in [*tables, _stats_table(summarize(frame, columns))]:
        _print_whole(table)


def _check_work(cases, allow_large: bool) -> None:
    """Refuse, before any run, a run or a campaign above the limits of
    :mod:`eots.config.budget`, with the estimate."""
    from eots.campaigns.runner import trace_columns
    from eots.config.budget import check_run_size, check_total_work

    try:  # a step run's trace is kept for its settling measures: its logs count
        sizes = [check_run_size(c.scenario, log_columns=trace_columns(c.scenario),
                                allow_large=allow_large) for c in cases]
        check_total_work("campaign", len(cases), sum(s.steps for s in sizes),
                         allow_large=allow_large,
                         hint="use fewer runs or grid values, a shorter --duration, or "
                              "--allow-large")
    except ValueError as exc:
        raise fail(f"{exc}") from None


def _columns(scenario) -> tuple[str, ...]:
    """The measures printed for a campaign of ``scenario``: for a step the step measures
    a run records (:data:`eots.campaigns.objective.STEP_METRICS`), else the error
    measures; then the control effort."""
    from eots.campaigns.objective import STEP_METRICS

    if scenario.reference.kind == "step":
        return (*STEP_METRICS, *CONTROL_SUMMARY)
    return TRACKING_SUMMARY


def _print_whole(table) -> None:
    """Print ``table`` on stdout wide enough that no column name or number is cut."""
    from rich.console import Console
    from rich.measure import Measurement

    console = Console()
    needed = Measurement.get(console, console.options.update(width=10_000), table).maximum
    Console(width=max(console.width, needed)).print(table)


def _points_table(frame, cases, columns):
    """One row per grid point: its values, whether it diverged, its measures."""
    from rich.table import Table

    params = list(cases[0].params)
    table = Table("case", *params, "diverged", *columns, title="grid points")
    for _, row in frame.iterrows():
        table.add_row(str(row["case"]), *(_cell(row[p]) for p in params),
                      "yes" if row["diverged"] else "no", *(_cell(row[c]) for c in columns))
    return table


def _stats_table(stats):
    from rich.table import Table

    table = Table("measure", *map(str, stats.columns), title="over the runs that finished")
    for name, row in stats.iterrows():
        table.add_row(str(name), *(_cell(v) for v in row))
    return table


def _cell(value) -> str:
    if isinstance(value, float):
        return "—" if math.isnan(value) else f"{value:.4g}"
    return str(value)


def register(app: typer.Typer) -> None:
    app.add_typer(campaign, name="campaign")
