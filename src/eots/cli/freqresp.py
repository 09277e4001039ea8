"""``eots freqresp``: the measured frequency response of a scenario's loop
(docs/frequency.md)."""

from __future__ import annotations

import math
from pathlib import Path
from typing import Annotated

import typer

from eots.cli.commands import ControllerOption, check_controller, fail, one_axis_only

DEFAULT_AMPLITUDE = {"reference": "0.1 deg", "disturbance": "0.1 N*m", "base": "1 deg/s"}
DEFAULT_OUTPUT = {"one-axis": "error", "base": "los-el"}


def parse_list(text: str, option: str) -> list[str]:
    """Comma-separated items, none empty."""
    items = [item.strip() for item in text.split(",")]
    if not all(items):
        raise fail(f"{option} {text!r}: empty item; give comma-separated values")
    return items


def parse_amplitudes(text: str, input: str) -> list[float]:
    """``0.01deg,0.1deg`` → SI floats (rad or N m); a bare number is an error (text
    carries its unit, docs/configuration.md)."""
    from eots.analysis.freqresp.excitation import INPUT_UNITS
    from eots.units import UnitError, to_si

    out = []
    for item in parse_list(text, "--amplitude"):
        try:
            value = to_si(item, INPUT_UNITS[input], what="--amplitude")
        except UnitError as exc:
            raise fail(str(exc)) from None
        if not (math.isfinite(value) and value > 0):
            raise fail(f"--amplitude {item!r}: amplitudes must be > 0; got {value:g} "
                       f"{INPUT_UNITS[input]}")
        out.append(value)
    return out


def parse_frequencies(text: str) -> list[float]:
    out = []
    for item in parse_list(text, "--frequencies"):
        try:
            out.append(float(item))
        except ValueError:
            raise fail(f"--frequencies: {item!r} is not a number (Hz)") from None
    return out


def freqresp(
    scenario: Annotated[str, typer.Argument(help="scenario id (see `eots list`) or TOML file")],
    controller: ControllerOption = None,
    gains: Annotated[str | None, typer.Option(help="gains family instead of the scenario's")]
    = None,
    config: Annotated[Path | None, typer.Option(help="TOML overriding scenario tables")] = None,
    axis: Annotated[str | None, typer.Option(help="axis preset or TOML instead of the "
                                             "scenario's, e.g. frictionless")] = None,
    input: Annotated[str, typer.Option("--input", help=(
        "reference | disturbance (one axis); base-roll | base-pitch | base-yaw (two axes: "
        "the base-motion rejection curve)"))] = "disturbance",
    output: Annotated[str | None, typer.Option(help=(
        "error | angle | voltage (one axis, default error); los-el | los-xel (base-motion "
        "input, default los-el)"))] = None,
    fmin: Annotated[float, typer.Option(help="lowest frequency, Hz")] = 0.1,
    fmax: Annotated[float, typer.Option(help="highest frequency, Hz")] = 200.0,
    points: Annotated[int, typer.Option(help="frequencies, log-spaced")] = 30,
    frequencies: Annotated[str | None, typer.Option(
        help="comma-separated frequencies in Hz, instead of --fmin/--fmax/--points")] = None,
    amplitude: Annotated[str | None, typer.Option(
        help="test-sine amplitude(s) with unit, comma-separated: '0.01deg,0.1deg' "
             "(reference), '0.1 N*m' (disturbance) or '1 deg/s' (base rate); default "
             "0.1 deg, 0.1 N*m or 1 deg/s")] = None,
    background: Annotated[str, typer.Option(
        help="quiet: test sine alone on the operating point; scenario: added to the "
             "scenario's own reference and disturbance")] = "quiet",
    max_duration: Annotated[float, typer.Option(help="longest run per frequency, s")] = 600.0,
    as_json: Annotated[bool, typer.Option("--json", help="print the response as JSON")]
    = False,
    plot: Annotated[Path | None, typer.Option(help="Bode plot file, .png/.pdf/.svg")] = None,
    jobs: Annotated[int, typer.Option(help="worker processes (≤ CPU count)")] = 1,
) -> None:
    """Sine-stream frequency response of the closed loop, measured on the simulation.

    With a base-motion input (base-roll, base-pitch, base-yaw) on a two-axis scenario:
    the isolation of its LOS against one base rate (docs/frequency.md §9).
    """
    from eots.analysis.freqresp import (
        FrequencyResponseError,
        SettleRule,
        frequency_response,
        log_frequencies,
    )
    from eots.analysis.freqresp.excitation import BASE_INPUTS, INPUTS
    from eots.analysis.freqresp.isolation import check_isolation_sweep, isolation_response
    from eots.analysis.freqresp.sweep import check_sweep, sweep_work
    from eots.cli.commands import FIGURE_SUFFIXES, check_output
    from eots.config.presets import ConfigError, load_axis, load_scenario, read_toml

    controller = check_controller(controller)
    base = input in BASE_INPUTS
    if not base and input not in INPUTS:
        raise fail(f"--input {input!r}: valid: {', '.join((*INPUTS, *BASE_INPUTS))}")
    output = output or DEFAULT_OUTPUT["base" if base else "one-axis"]
    if background not in ("quiet", "scenario"):
        raise fail(f"--background {background!r}: valid: quiet, scenario")
    check_output(plot, FIGURE_SUFFIXES, "--plot")
    amplitudes = parse_amplitudes(amplitude if amplitude is not None
                                  else DEFAULT_AMPLITUDE["base" if base else input], input)
    try:
        freqs = parse_frequencies(frequencies) if frequencies is not None else \
            list(log_frequencies(fmin, fmax, points))
        rule = SettleRule(max_duration=max_duration)
        overrides = read_toml(config) if config else None
        sc = load_scenario(scenario, controller, gains=gains, overrides=overrides)
        if base:
            if axis:
                raise fail("--axis replaces the axis of a one-axis scenario; give a two-axis "
                           "scenario's axes in --config")
            check_isolation_sweep(sc, input, output, freqs, amplitudes, rule)
            typer.echo(f"sweep: {len(freqs) * len(amplitudes)} two-axis runs", err=True)
            responses = isolation_response(sc, input=input, output=output, frequencies=freqs,
                                           amplitudes=amplitudes, rule=rule,
                                           background=background, jobs=jobs)
        else:
            one_axis_only(sc, "eots freqresp", hint=f"or a base-motion --input "
                                                     f"({', '.join(BASE_INPUTS)})")
            if axis:
                sc = sc.with_(axis=load_axis(axis), nominal=None)
            check_sweep(sc, input, output, freqs, amplitudes, rule)
            work = sweep_work(sc, freqs, amplitudes, rule)
            typer.echo(f"sweep: {len(freqs) * len(amplitudes)} runs, at least {work:.3g} "
                       "plant steps (more where a run must settle longer)", err=True)
            responses = frequency_response(sc, input=input, output=output,
                                           frequencies=freqs, amplitudes=amplitudes,
                                           rule=rule, background=background, jobs=jobs)
    except (ConfigError, FrequencyResponseError, ValueError) as exc:
        raise fail(str(exc)) from None
    by_kind: dict[str, list[str]] = {}
    for kind, message in sorted({w for r in responses for p in r.points for w in p.warnings}):
        by_kind.setdefault(kind, []).append(message)
    for messages in by_kind.values():  # one line per kind of warning
        more = f" (and {len(messages) - 1} similar)" if len(messages) > 1 else ""
        typer.echo(f"warning: {messages[0]}{more}", err=True)
    for r in responses:
        for message in r.failures:
            typer.echo(f"warning: {message}", err=True)
        unsettled = [f"{p.frequency:g}" for p in r.points if not p.settled and not p.message]
        if unsettled:
            typer.echo(f"warning: not settled within {max_duration:g} s at "
                       f"{', '.join(unsettled)} Hz (amplitude {r.amplitude:g})", err=True)
    if plot:
        from eots.analysis.freqresp.plot import bode
        from eots.io.outputs import OutputError, atomic_write

        try:
            with atomic_write(plot) as tmp:
                bode(responses).savefig(tmp, dpi=120)
        except OutputError as exc:
            raise fail(str(exc)) from None
    if as_json:
        from eots.io.jsonout import NonFiniteError, dumps_finite

        docs = [r.to_dict() for r in responses]
        try:
            typer.echo(dumps_finite(docs[0] if len(docs) == 1 else docs, indent=1))
        except NonFiniteError as exc:
            raise fail(str(exc)) from None
        return
    for r in responses:
        what = ("isolation in dB (locked-gimbal rate over LOS rate; phase of the LOS rate "
                "against the locked-gimbal rate)" if base
                else f"magnitude in {r.to_dict()['units']['magnitude']}")
        typer.echo(f"{r.input} → {r.output}, amplitude {r.amplitude:g} "
                   f"{r.to_dict()['units']['amplitude']} ({r.mode}); {what}")
        gain = "isolation" if base else "|G| [dB]"
        typer.echo(f"{'f [Hz]':>10} {gain:>10} {'phase [°]':>10} {'distortion':>10} "
                   "settled")
        for p, m, ph in zip(r.points, r.isolation_db if base else r.magnitude_db,
                            r.phase_deg, strict=True):
            typer.echo(f"{p.frequency:10.4g} {m:10.3f} {ph:10.2f} {p.distortion:10.2e} "
                       f"{'yes' if p.settled else 'no'}")


def register(app: typer.Typer) -> None:
    """Add ``eots freqresp`` to ``app``."""
    app.command("freqresp")(freqresp)
