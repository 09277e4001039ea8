"""``eots identify static|presliding|experiment``: friction identification (docs/model.md §5).

Exit codes: 0 every identified parameter reliable (or ``--accept-unreliable``), 2 bad
input, 3 a parameter is unreliable (its reason is printed; no identified.toml is written).
"""

from __future__ import annotations

import math
import warnings
from pathlib import Path
from typing import Annotated, Any

import typer
from pydantic import ValidationError

from eots.cli.commands import fail
from eots.config._base import first_error_line
from eots.config.presets import ConfigError, load_axis

EXIT_UNRELIABLE = 3
EXIT_CODES = ("Exit codes: 0 every identified parameter is reliable (or --accept-unreliable "
              "was given); 2 bad input; 3 a parameter is unreliable: its reason is printed, "
              "the other outputs are written, identified.toml is not.")
identify_app = typer.Typer(no_args_is_help=True, add_completion=False,
                           help="Identify LuGre friction from test data or the simulated rig. "
                                + EXIT_CODES)

AsJson = Annotated[bool, typer.Option("--json", help="print the fitted parameters as JSON (SI)")]
Out = Annotated[Path | None, typer.Option(help="directory for the JSON summary, figure and "
                                                "axis TOML")]
Name = Annotated[str, typer.Option(help="name of the identified axis in its TOML")]
Accept = Annotated[bool, typer.Option(
    "--accept-unreliable", help="write identified.toml and exit 0 even when a parameter is "
    "unreliable (its description names them)")]
Force = Annotated[bool, typer.Option(
    "--force", help="write into a non-empty --out that eots did not write (files of an "
    "output's name are replaced, the others kept)")]
DIRECTION_HELP = ("both: one odd curve for both directions; positive/negative: that side "
                  "only; each: both together and each side alone")


def _run(job, *args, **kwargs):
    """Run a workflow job; map bad input to a clean CLI error; return the outcome."""
    from eots.identify.diagnostics import IdentificationError
    from eots.io.tables import TableError
    from eots.sim.simulate import SimulationDiverged
    from eots.units import UnitError

    try:
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")  # the outcome lists them; printed below
            outcome = job(*args, **kwargs)
    except (IdentificationError, TableError, UnitError, ConfigError, SimulationDiverged,
            ValueError) as exc:
        raise fail(first_error_line(exc) if isinstance(exc, ValidationError) else str(exc)
                   ) from None
    for message in outcome.warnings:
        typer.echo(f"warning: {message}", err=True)
    return outcome


def _folder(out: Path | None, command: str, force: bool):
    """The checked ``--out`` folder (before the work), or None without ``--out``."""
    from eots.identify.io import output_folder
    from eots.io.outputs import OutputError

    if out is None:
        return None
    try:
        return output_folder(out, command, force=force)
    except OutputError as exc:
        raise fail(str(exc)) from None


def _finish(outcome, folder, printed: dict[str, Any], as_json: bool, lines: list[str],
            accept: bool) -> None:
    """Print ``printed`` as JSON, or ``lines`` for a human; write the files into
    ``folder`` (if any); exit 3 when a parameter is unreliable and not accepted."""
    from eots.identify.io import write_outputs
    from eots.io.jsonout import NonFiniteError, dumps_finite
    from eots.io.outputs import OutputError

    try:
        typer.echo(dumps_finite(printed, indent=2) if as_json else "\n".join(lines))
    except NonFiniteError as exc:
        raise fail(str(exc)) from None
    if folder is not None:
        try:
            written, removed = write_outputs(folder, outcome.files)
        except OutputError as exc:
            raise fail(str(exc)) from None
        if not as_json:
            typer.echo("wrote " + ", ".join(str(p) for p in written))
        if removed:
            typer.echo("removed the earlier run's " + ", ".join(str(p) for p in removed),
                       err=True)
    if not outcome.unreliable:
        return
    names = ", ".join(outcome.unreliable)
    if accept:
        typer.echo(f"warning: unreliable {names} accepted (--accept-unreliable)", err=True)
        return
    withheld = (" identified.toml was not written (--accept-unreliable writes it);"
                if outcome.preset_withheld else "")
    typer.echo(f"error: unreliable {names} (reasons above);{withheld} exit code "
               f"{EXIT_UNRELIABLE}", err=True)
    raise typer.Exit(code=EXIT_UNRELIABLE)


def _axis(preset: str):
    """The preset's axis; its load warnings (e.g. no Stribeck dip) are printed."""
    try:
        with warnings.catch_warnings(record=True) as caught:
            warnings.simplefilter("always")
            axis = load_axis(preset)
    except ConfigError as exc:
        raise fail(str(exc)) from None
    for w in caught:
        typer.echo(f"warning: {w.message}", err=True)
    return axis


def static(
    file: Annotated[Path, typer.Argument(help="CSV with columns velocity,torque")],
    as_json: AsJson = False,
    out: Out = None,
    preset: Annotated[str | None, typer.Option(
        help="axis preset or TOML giving the motor and σ0, σ1 of the identified axis TOML "
             "(without it no TOML is written)")] = None,
    direction: Annotated[str, typer.Option(help=DIRECTION_HELP)] = "both",
    velocity_unit: Annotated[str, typer.Option(help="unit of the velocity column")] = "rad/s",
    torque_unit: Annotated[str, typer.Option(help="unit of the torque column")] = "N*m",
    torque_noise: Annotated[str | None, typer.Option(
        help="standard deviation of one measured steady torque, e.g. '0.02 N*m', for the "
             "misfit check (default: 1 % of the median |torque|)")] = None,
    name: Name = "identified",
    accept_unreliable: Accept = False,
    force: Force = False,
) -> None:
    """Fit Fc, Fs, ωs, σ2 of the Stribeck curve (eq. 7–10) to a constant-speed test.

    Exit codes: 0 reliable (or --accept-unreliable), 2 bad input, 3 a parameter is
    unreliable (no identified.toml is written).
    """
    from eots.identify.outputs import static_entries
    from eots.identify.table import parameter_table
    from eots.identify.workflow import static_job

    folder = _folder(out, "static", force)
    axis = _axis(preset) if preset else None
    noise = _quantity(torque_noise, "N*m", "--torque-noise") if torque_noise else None
    outcome = _run(static_job, file, velocity_unit=velocity_unit, torque_unit=torque_unit,
                   direction=direction, preset=axis, name=name, torque_noise=noise,
                   accept_unreliable=accept_unreliable)
    fit = outcome.static
    entries = static_entries(fit)
    lines = [*parameter_table(entries, outcome.unreliable),
             f"rms residual {fit.rms_:.3g} N m over {fit.n_} points; noise floor "
             f"{fit.noise_floor_:.3g} N m"]
    for side, entry in entries.get("directions", {}).items():
        lines += ["", f"{side} side only:",
                  *parameter_table(entry, fit.directions_[side].reliability_)]
    _finish(outcome, folder, entries, as_json, lines, accept_unreliable)


def presliding(
    file: Annotated[Path, typer.Argument(help="CSV with columns time,torque,angle")],
    preset: Annotated[str, typer.Option(
        help="axis preset or TOML giving J and the static Fc, Fs, ωs, σ2 (e.g. the TOML "
             "written by `eots identify static --preset`)")],
    as_json: AsJson = False,
    out: Out = None,
    time_unit: Annotated[str, typer.Option(help="unit of the time column")] = "s",
    torque_unit: Annotated[str, typer.Option(help="unit of the torque column")] = "N*m",
    angle_unit: Annotated[str, typer.Option(help="unit of the angle column")] = "rad",
    c1: Annotated[float, typer.Option(help="weight of the mean square error (eq. 15)")] = 1.0,
    c2: Annotated[float, typer.Option(help="weight of the max error (eq. 15)")] = 0.0,
    resolution: Annotated[str | None, typer.Option(
        help="encoder resolution, e.g. '0.001 deg' (default: read from the data)")] = None,
    angle_noise: Annotated[str, typer.Option(
        help="angle noise std before quantisation, for the misfit check")] = "0 deg",
    max_rows: Annotated[int, typer.Option(
        min=3, help="refuse longer records (the fit takes about 20 s per 100000 rows)")
        ] = 100_000,
    name: Name = "identified",
    accept_unreliable: Accept = False,
    force: Force = False,
) -> None:
    """Fit σ0, σ1 (eq. 11–15) to a presliding test: torque held between samples, angle.

    Exit codes: 0 reliable (or --accept-unreliable), 2 bad input, 3 a parameter is
    unreliable (no identified.toml is written).
    """
    from eots.identify.outputs import presliding_entries
    from eots.identify.table import parameter_table
    from eots.identify.workflow import presliding_job

    folder = _folder(out, "presliding", force)
    axis = _axis(preset)
    step = _quantity(resolution, "rad", "--resolution") if resolution else None
    noise = _quantity(angle_noise, "rad", "--angle-noise")
    outcome = _run(presliding_job, file, axis, time_unit=time_unit, torque_unit=torque_unit,
                   angle_unit=angle_unit, c1=c1, c2=c2, resolution=step, name=name,
                   angle_noise=noise, max_samples=max_rows,
                   accept_unreliable=accept_unreliable)
    fit = outcome.presliding
    entries = presliding_entries(fit)
    floor = "unknown" if fit.noise_floor_ is None else f"{math.degrees(fit.noise_floor_):.3g} deg"
    lines = [*parameter_table(entries, outcome.unreliable),
             f"first guess eq. 11–12: sigma0 {fit.initial_guess_['sigma0']:.6g} N m/rad, sigma1 "
             f"{fit.initial_guess_['sigma1']:.6g} N m s/rad; rms residual "
             f"{math.degrees(fit.rms_):.3g} deg, noise floor {floor}"]
    _finish(outcome, folder, entries, as_json, lines, accept_unreliable)


def experiment(
    preset: Annotated[str, typer.Option(help="axis preset or TOML: the simulated truth")],
    out: Annotated[Path, typer.Option(help="directory for CSVs, fits, figures, axis TOML")],
    friction: Annotated[list[str] | None, typer.Option(
        help="change a friction value of the truth, e.g. 'stribeck_velocity=1 deg/s' "
             "(repeatable)")] = None,
    encoder_resolution: Annotated[str, typer.Option(help="encoder step")] = "0.01 deg",
    angle_noise: Annotated[str, typer.Option(help="angle noise std before quantisation")
                           ] = "0 deg",
    sample_period: Annotated[str, typer.Option(help="DSP sample period")] = "1 ms",
    drive_limit: Annotated[str, typer.Option(help="drive voltage limit")] = "24 V",
    seed: Annotated[int, typer.Option(help="noise seed")] = 0,
    speeds: Annotated[int, typer.Option(help="speeds per direction")] = 16,
    min_speed: Annotated[str | None, typer.Option(help="slowest speed (default ωs/10)")] = None,
    max_speed: Annotated[str | None, typer.Option(
        help="fastest speed (default half the no-load speed)")] = None,
    loop_bandwidth: Annotated[str, typer.Option(help="speed-loop triple pole")] = "60 rad/s",
    velocity_unit: Annotated[str, typer.Option(help="velocity unit in static.csv")] = "rad/s",
    torque_unit: Annotated[str, typer.Option(help="torque unit in the CSVs")] = "N*m",
    time_unit: Annotated[str, typer.Option(help="time unit in presliding.csv")] = "s",
    angle_unit: Annotated[str, typer.Option(help="angle unit in presliding.csv")] = "rad",
    as_json: Annotated[bool, typer.Option("--json", help="print the comparison as JSON")
                       ] = False,
    accept_unreliable: Accept = False,
    force: Force = False,
) -> None:
    """Simulate static and presliding tests on a preset, fit, compare with the truth, plot.

    The default 0.01° encoder cannot measure the published ωs = 0.01 deg/s (see
    docs/identification.md); a form that identifies paper-2019-swapped reliably:
    --encoder-resolution '1e-6 deg' --loop-bandwidth '150 rad/s' --min-speed '0.002 deg/s'.
    Exit codes: 0 reliable (or --accept-unreliable), 2 bad input, 3 a parameter is
    unreliable (no identified.toml is written).
    """
    from eots.identify.experiments import IDENTIFICATION_RIG, StaticExperiment
    from eots.identify.workflow import experiment_job

    folder = _folder(out, "experiment", force)
    truth = _axis(preset)
    try:
        truth = truth.with_friction(require_units=True, **_assignments(friction or []))
        rig = IDENTIFICATION_RIG.model_copy(update={
            "encoder_resolution": _quantity(encoder_resolution, "rad", "--encoder-resolution"),
            "angle_noise_std": _quantity(angle_noise, "rad", "--angle-noise"),
            "sample_period": _quantity(sample_period, "s", "--sample-period"),
            "drive_limit": _quantity(drive_limit, "V", "--drive-limit"), "seed": seed})
        rig = type(rig).model_validate(rig.model_dump())
        design = StaticExperiment.model_validate({
            "count": speeds, "loop_bandwidth": loop_bandwidth,
            "min_speed": min_speed, "max_speed": max_speed})
    except ValidationError as exc:
        raise fail(first_error_line(exc)) from None
    from eots.identify.table import parameter_table

    outcome = _run(experiment_job, truth, rig=rig, static_design=design,
                   units={"velocity": velocity_unit, "torque": torque_unit, "time": time_unit,
                          "angle": angle_unit}, accept_unreliable=accept_unreliable)
    table = outcome.summary["comparison"]
    _finish(outcome, folder, table, as_json, parameter_table(table, outcome.unreliable),
            accept_unreliable)


def _quantity(text: str, si_unit: str, option: str) -> float:
    from eots.units import UnitError, to_si

    try:
        return to_si(text, si_unit, what=option)
    except UnitError as exc:
        raise fail(str(exc)) from None


def _assignments(items: list[str]) -> dict[str, Any]:
    changes: dict[str, Any] = {}
    for item in items:
        key, sep, value = item.partition("=")
        if not sep:
            raise fail(f"--friction {item!r}: expected NAME=VALUE, e.g. 'coulomb=1.5 N*m'")
        changes[key.strip()] = value.strip()
    return changes


def register(app: typer.Typer) -> None:
    """Add ``eots identify static|presliding|experiment`` to ``app``."""
    identify_app.command("static")(static)
    identify_app.command("presliding")(presliding)
    identify_app.command("experiment")(experiment)
    app.add_typer(identify_app, name="identify")
