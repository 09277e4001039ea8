"""``eots run`` and ``eots list``, and the small helpers every command module shares.

Only typer and the standard library are imported here at module level: the other
command modules import these helpers, and ``eots list`` must start fast.
"""

from __future__ import annotations

import math
import sys
from pathlib import Path
from typing import Annotated, Any

import typer

from eots.catalog import BUILTIN_CONTROLLER_IDS, names, plugins_installed
from eots.cli.messages import EXIT_DIVERGED, announce_compiles, fail

__all__ = ["ControllerOption", "check_controller", "fail", "number_or_quantity", "one_axis_only",
           "register"]

TRACE_SUFFIXES = (".csv", ".parquet", ".pq")
ControllerOption = Annotated[str | None, typer.Option(
    help="controller id (see `eots list`) [default: the first registered kind, the paper's]")]
FIGURE_SUFFIXES = (".png", ".pdf", ".svg")


def number_or_quantity(text: str) -> float | str:
    """A CLI value: a bare number (SI) as float, anything else (``"24 V"``) as text."""
    try:
        return float(text)
    except ValueError:
        return text


def check_controller(controller: str | None) -> str:
    """The id to run: ``controller``, or the registry's default when None; an unknown id
    is refused, listing the valid ones."""
    from eots.control.registry import controller_ids, default_id

    if controller is None:
        return default_id()
    if controller not in controller_ids():
        raise fail(f"unknown controller {controller!r}; valid: {', '.join(controller_ids())}")
    return controller


def one_axis_only(scenario, command: str, hint: str = "") -> None:
    """Refuse a two-axis scenario for a command that measures one axis (``hint``: what
    else the command offers for it)."""
    if hasattr(scenario, "axes"):
        raise fail(f"{command} supports one-axis scenarios only; {scenario.name!r} is a "
                   "two-axis scenario ([[axes]]): run it with `eots run` or `eots report "
                   f"stabilization`{', ' + hint if hint else ''}")


def check_output(path: Path | None, suffixes: tuple[str, ...], option: str) -> None:
    """Refuse an output file before the run: wrong extension, a directory, a missing or
    read-only folder."""
    from eots.io.outputs import OutputError, check_file_target

    if path is None:
        return
    if path.suffix not in suffixes:
        raise fail(f"{option} {path}: unknown extension {path.suffix!r}; use {', '.join(suffixes)}")
    try:
        check_file_target(path, option)
    except OutputError as exc:
        raise fail(str(exc)) from None


def list_presets() -> None:
    """Axis presets, scenarios, controllers and gain families."""
    typer.echo("axes:        " + ", ".join(names("axes")))
    typer.echo("scenarios:   " + ", ".join(names("scenarios")))
    typer.echo("controllers: " + ", ".join(_controller_ids()))
    typer.echo("gain families: " + ", ".join(names("controllers")))


def _controller_ids() -> tuple[str, ...]:
    """The registry's ids if it is loaded (kinds registered in this process) or a plugin
    is installed, else the built-in ones, which a fresh process without plugins registers
    (a test checks they agree)."""
    if "eots.control.registry" not in sys.modules and not plugins_installed():
        return BUILTIN_CONTROLLER_IDS
    from eots.control.registry import controller_ids

    return controller_ids()


def run(
    scenario: Annotated[str, typer.Argument(help="scenario id (see `eots list`) or TOML file")],
    controller: ControllerOption = None,
    gains: Annotated[str | None, typer.Option(
        help="gains family instead of the scenario's (see `eots list`)")] = None,
    config: Annotated[Path | None, typer.Option(help="TOML overriding scenario tables")] = None,
    save: Annotated[Path | None, typer.Option(
        help="trace file, .csv (scenario in FILE.csv.json) or .parquet")] = None,
    plot: Annotated[Path | None, typer.Option(help="figure file, .png, .pdf or .svg")] = None,
    as_json: Annotated[bool, typer.Option("--json", help="print metrics as JSON")] = False,
    allow_large: Annotated[bool, typer.Option(
        help="run even above 1e8 plant steps, 2 GiB of logs or 1 GiB of input tables")] = False,
    exposure: Annotated[str | None, typer.Option(
        help="two-axis runs: exposure times of the exposure jitter, comma separated "
             "[default: 10ms,33ms]")] = None,
    margins: Annotated[bool, typer.Option(
        "--margins", help="two-axis runs: add each axis's loop margins at the drive input "
                          "(linear part at the zero state; docs/frequency.md §10)")] = False,
) -> None:
    """Simulate one scenario with one controller and print its metrics.

    A run that diverges prints the time and state of failure,
    saves the trace up to that time if --save is given, and exits with code 4.
    """
    controller = check_controller(controller)
    check_output(save, TRACE_SUFFIXES, "--save")
    check_output(plot, FIGURE_SUFFIXES, "--plot")
    announce_compiles()
    from eots.analysis.metrics import summary
    from eots.config.budget import check_run_size
    from eots.config.presets import ConfigError, load_scenario, read_toml
    from eots.io.outputs import OutputError
    from eots.sim.simulate import simulate

    try:
        overrides = read_toml(config) if config else None
        sc = load_scenario(scenario, controller, gains=gains, overrides=overrides)
        exposures = None if exposure is None else check_exposure_option(exposure, sc)
        if margins and not hasattr(sc, "axes"):
            raise ValueError("--margins: the loop margins are a metric of two-axis runs; "
                             f"{sc.name!r} is a single-axis scenario (see `eots freqresp` "
                             "and docs/frequency.md §6 for one axis)")
        check_run_size(sc, allow_large=allow_large)  # before the input tables are sampled
        result = simulate(sc, throw=False, allow_large=allow_large)
    except (ConfigError, ValueError) as exc:
        raise fail(str(exc)) from None
    try:
        _write(result, save, plot)
    except OutputError as exc:
        raise fail(str(exc)) from None
    if not result.success:  # Ctrl-C (130, as a shell reports SIGINT) or a divergence
        interrupted = result.meta.get("status") == "interrupted"
        raise fail(result.message, code=130 if interrupted else EXIT_DIVERGED)
    metrics = summary(result, exposures=exposures)
    if margins:
        from eots.interop.axis_margins import scenario_margins

        metrics["loop_margins"] = scenario_margins(sc)
    if as_json:
        from eots.io.jsonout import dumps_finite

        typer.echo(dumps_finite(metrics, non_finite="null", indent=2))
    else:
        for key, value in metrics.items():
            typer.echo(f"{key:28s} {_shown(value)}")


def check_exposure_option(text: str, scenario) -> tuple[float, ...]:
    """``--exposure 10ms,33ms`` as seconds, checked against the scenario before the run:
    ValueError naming ``--exposure`` (a one-axis scenario, a bad unit, an exposure shorter
    than two logged samples or longer than the measured record)."""
    from eots.analysis.gimbal_metrics import measured_record_s
    from eots.analysis.jitter import check_exposures
    from eots.config.gimbal_scenario import GimbalScenario
    from eots.units import to_si

    if not isinstance(scenario, GimbalScenario):
        raise ValueError("--exposure: the exposure jitter is a metric of two-axis runs; "
                         f"{scenario.name!r} is a one-axis scenario")
    values = [to_si(part, "s", what="--exposure") for part in text.split(",")]
    sample = max(scenario.solver.step, scenario.solver.log_period)
    return check_exposures(values, measured_record_s(scenario.duration), sample,
                           field="--exposure")


def _write(result, save: Path | None, plot: Path | None) -> None:
    """Write the trace and the figure; say on stderr what was written."""
    from eots.io.outputs import atomic_write
    from eots.sim.result import sidecar

    span = f"t = 0 to {result.t[-1]:.6g} s" + (
        "" if result.success else f", partial: {result.meta.get('status', 'diverged')}")
    if save:
        result.save(save)
        extra = f", scenario in {sidecar(save)}" if save.suffix == ".csv" else ""
        typer.echo(f"wrote {save}: {len(result.t)} samples x {len(result.names)} signals, "
                   f"{span}{extra}", err=True)
    if plot:
        signals = (("los_el", "los_xel", "voltage_az", "voltage_el") if result.meta.get("axes") == 2
                   else ("angle", "error", "voltage"))
        fig = result.plot(signals)
        with atomic_write(plot) as tmp:
            fig.savefig(tmp, dpi=120)
        typer.echo(f"wrote {plot}: {span}", err=True)


def _margins_shown(margins: dict[str, dict[str, dict[str, Any]]]) -> str:
    """``loop_margins`` on one line per axis and model (docs/frequency.md §10)."""
    def one(m: dict[str, Any]) -> str:
        if m["crossover_hz"] is None:
            return m["note"] or "no gain crossover"
        gm = "∞" if m["gain_margin_db"] is None else f"{m['gain_margin_db']:.3g} dB"
        return (f"crossover {m['crossover_hz']:.3g} Hz, phase margin "
                f"{m['phase_margin_deg']:.3g}°, gain margin {gm}")
    lines = [f"{axis} {model}: {one(m)}" for axis, models in margins.items()
             for model, m in models.items()]
    return ("\n" + " " * 29).join(lines)


def _shown(value: Any) -> str:
    if isinstance(value, dict) and "frequency_hz" in value:  # a spectrum: too long for a line
        return f"{len(value['frequency_hz'])} frequencies (see --json)"
    if isinstance(value, dict) and value and all(
            isinstance(v, dict) and all(isinstance(m, dict) and "crossover_hz" in m
                                        for m in v.values()) for v in value.values()):
        return _margins_shown(value)
    if value is None or (isinstance(value, float) and math.isnan(value)):
        return "—"
    return f"{value:.6g}" if isinstance(value, float) else str(value)


def register(app: typer.Typer) -> None:
    app.command("list")(list_presets)
    app.command("run")(run)
