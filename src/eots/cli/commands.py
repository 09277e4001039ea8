"""``eots run`` and ``eots list``."""

from __future__ import annotations

import json
import math
from pathlib import Path
from typing import Annotated

import typer

from eots.cli.main import app
from eots.config.presets import (
    ConfigError,
    axis_names,
    gains_families,
    load_scenario,
    scenario_names,
)


def fail(message: str) -> typer.Exit:
    """Print ``message`` to stderr and return the exit to raise."""
    typer.echo(f"error: {message}", err=True)
    return typer.Exit(code=2)


def number_or_quantity(text: str) -> float | str:
    """A CLI value: a bare number (SI) as float, anything else (``"24 V"``) as text."""
    try:
        return float(text)
    except ValueError:
        return text


def check_controller(controller: str) -> None:
    """Refuse an unknown controller id, listing the valid ones."""
    from eots.control.registry import controller_ids

    if controller not in controller_ids():
        raise fail(f"unknown controller {controller!r}; valid: {', '.join(controller_ids())}")


def _check_output(path: Path | None, suffixes: tuple[str, ...], option: str) -> None:
    """Refuse an output path before the run: wrong extension or missing folder."""
    if path is None:
        return
    if path.suffix not in suffixes:
        raise fail(f"{option} {path}: unknown extension {path.suffix!r}; use {', '.join(suffixes)}")
    if not path.parent.is_dir():
        raise fail(f"{option} {path}: folder {path.parent} does not exist")


@app.command("list")
def list_presets() -> None:
    """Axis presets, scenarios, controllers and gain families."""
    typer.echo("axes:        " + ", ".join(axis_names()))
    typer.echo("scenarios:   " + ", ".join(scenario_names()))
    from eots.control.registry import controller_ids

    typer.echo("controllers: " + ", ".join(controller_ids()))
    typer.echo("gain families: " + ", ".join(gains_families()))


@app.command()
def run(
    scenario: Annotated[str, typer.Argument(help="scenario id (see `eots list`) or TOML file")],
    controller: Annotated[str, typer.Option(help="controller id")] = "nftsm",
    gains: Annotated[str | None, typer.Option(
        help="gains family instead of the scenario's (see `eots list`)")] = None,
    config: Annotated[Path | None, typer.Option(help="TOML overriding scenario tables")] = None,
    save: Annotated[Path | None, typer.Option(help="trace file, .csv or .parquet")] = None,
    plot: Annotated[Path | None, typer.Option(help="figure file, .png")] = None,
    as_json: Annotated[bool, typer.Option("--json", help="print metrics as JSON")] = False,
) -> None:
    """Simulate one scenario with one controller and print its metrics."""
    from eots.analysis.metrics import summary
    from eots.config.presets import read_toml
    from eots.sim.simulate import SimulationDiverged, simulate

    check_controller(controller)
    _check_output(save, (".csv", ".parquet", ".pq"), "--save")
    _check_output(plot, (".png", ".pdf", ".svg"), "--plot")
    try:
        overrides = read_toml(config) if config else None
        sc = load_scenario(scenario, controller, gains=gains, overrides=overrides)
        result = simulate(sc)
    except (ConfigError, SimulationDiverged, ValueError) as exc:
        raise fail(str(exc)) from None
    metrics = summary(result)
    if save:
        result.save(save)
    if plot:
        fig = result.plot(("angle", "error", "voltage"))
        fig.savefig(plot, dpi=120)
    if as_json:
        typer.echo(json.dumps(metrics, indent=2, allow_nan=False,
                              default=lambda v: None))
    else:
        for key, value in metrics.items():
            shown = "—" if value is None or (isinstance(value, float) and math.isnan(value)) \
                else f"{value:.6g}" if isinstance(value, float) else value
            typer.echo(f"{key:28s} {shown}")
