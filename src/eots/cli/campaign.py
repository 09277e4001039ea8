"""``eots campaign``: Monte Carlo robustness studies and grid sweeps, local or on Dask."""

from __future__ import annotations

import warnings
from collections.abc import Iterator
from contextlib import contextmanager
from pathlib import Path
from typing import Annotated

import typer

from eots.cli.commands import check_controller, fail, number_or_quantity

campaign = typer.Typer(no_args_is_help=True, help="Many runs of one scenario: Monte Carlo, grid.")

Controller = Annotated[str, typer.Option(help="controller id (see `eots list`)")]
Duration = Annotated[str | None, typer.Option(help="shorten every run, e.g. '10 s'")]
DaskAddress = Annotated[str | None, typer.Option(
    "--dask", help="address of a running Dask scheduler, e.g. tcp://host:8786")]
LocalCluster = Annotated[int | None, typer.Option(
    "--local-cluster", help="start a local Dask cluster of N worker processes")]
Processes = Annotated[int, typer.Option(help="local process pool size (without Dask)")]
Out = Annotated[Path | None, typer.Option(help="write one row per run to this CSV")]
SUMMARY = ("rms_error_deg", "max_error_deg", "rms_control_V", "control_variation_V_per_s")


@campaign.command("montecarlo")
def montecarlo(
    scenario: Annotated[str, typer.Argument(help="scenario id or TOML file")],
    controller: Controller = "nftsm",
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
    dask: DaskAddress = None,
    local_cluster: LocalCluster = None,
    processes: Processes = 1,
    out: Out = None,
) -> None:
    """Seeded perturbations of the true plant (μ, ν, J, disturbance, noise seeds)."""
    from eots.campaigns.montecarlo import Spread, monte_carlo
    from eots.config._base import first_error_line

    base = _scenario(scenario, controller, duration)
    try:
        spread = Spread(mu=_pair(mu, "mu"), nu=_pair(nu, "nu"), inertia=inertia,
                        disturbance=disturbance)
        cases = monte_carlo(base, runs, seed, spread)
    except ValueError as exc:  # pydantic's ValidationError included
        raise fail(first_error_line(exc)) from None
    _run(cases, dask, local_cluster, processes, out)


@campaign.command("grid")
def grid(
    scenario: Annotated[str, typer.Argument(help="scenario id or TOML file")],
    param: Annotated[list[str], typer.Option(
        "--set", help="PATH=V1,V2,... e.g. axis.friction.mu=0.8,1,1.2 (repeatable)")],
    controller: Controller = "nftsm",
    duration: Duration = None,
    dask: DaskAddress = None,
    local_cluster: LocalCluster = None,
    processes: Processes = 1,
    out: Out = None,
) -> None:
    """Every combination of the values given (numbers are SI; '24 V' carries a unit)."""
    from eots.campaigns.grid import grid as make_grid

    base = _scenario(scenario, controller, duration)
    try:
        cases = make_grid(base, dict(_assignment(p) for p in param))
    except ValueError as exc:
        raise fail(str(exc)) from None
    _run(cases, dask, local_cluster, processes, out)


def _scenario(scenario: str, controller: str, duration: str | None):
    from eots.config.presets import ConfigError, load_scenario

    check_controller(controller)
    try:
        return load_scenario(scenario, controller,
                             overrides={"duration": duration} if duration else None)
    except ConfigError as exc:
        raise fail(str(exc)) from None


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
def _client(address: str | None, workers: int | None) -> Iterator[object | None]:
    if address and workers:
        raise fail("give either --dask ADDRESS or --local-cluster N, not both")
    if not (address or workers):
        yield None
        return
    from distributed import Client, LocalCluster

    if address:
        with Client(address) as client:
            yield client
    else:
        with LocalCluster(n_workers=workers, threads_per_worker=1) as cluster, \
                Client(cluster) as client:
            yield client


def _run(cases, dask: str | None, local_cluster: int | None, processes: int,
         out: Path | None) -> None:
    from rich.console import Console
    from rich.progress import Progress

    from eots.campaigns.runner import run_cases, summarize

    console = Console()
    with _client(dask, local_cluster) as client, Progress(console=console) as progress, \
            warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always", UserWarning)
        task = progress.add_task("runs", total=len(cases))
        try:
            frame = run_cases(cases, client=client, processes=processes,
                              on_done=lambda: progress.advance(task))
        except ValueError as exc:
            raise fail(str(exc)) from None
    for message in sorted({str(w.message) for w in caught}):  # once each, not per run
        console.print(f"warning: {message}", markup=False)
    if out:
        out.parent.mkdir(parents=True, exist_ok=True)
        frame.to_csv(out, index=False)
        console.print(f"wrote {out} ({len(frame)} runs)")
    console.print(_table(summarize(frame, SUMMARY)))


def _table(stats):
    from rich.table import Table

    table = Table("measure", *map(str, stats.columns))
    for name, row in stats.iterrows():
        table.add_row(str(name), *(f"{v:.4g}" for v in row))
    return table


def register(app: typer.Typer) -> None:
    app.add_typer(campaign, name="campaign")
