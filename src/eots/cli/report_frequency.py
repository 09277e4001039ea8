"""``eots report frequency --out DIR``: the frequency-response page (docs/frequency.md §7).

The ``report`` group that holds it is :mod:`eots.cli.report`.
"""

from __future__ import annotations

from pathlib import Path
from typing import Annotated

import typer


def frequency(
    out: Annotated[Path, typer.Option(help="output directory")] = Path("out"),
    scenario: Annotated[str, typer.Option(help="rig scenario")] = "sine",
    controllers: Annotated[str, typer.Option(help="comma-separated controller ids")]
    = "nftsm,aibsm,pid",
    reference_amplitudes: Annotated[str, typer.Option(help="two amplitudes with unit")]
    = "0.1deg,1deg",
    disturbance_amplitudes: Annotated[str, typer.Option(help="two amplitudes with unit")]
    = "0.1 N*m,2 N*m",
    fmin: Annotated[float, typer.Option(help="lowest frequency, Hz")] = 0.1,
    fmax: Annotated[float, typer.Option(help="highest frequency, Hz")] = 200.0,
    points: Annotated[int, typer.Option(help="log-spaced frequencies (1 Hz is added)")] = 20,
    jobs: Annotated[int, typer.Option(help="worker processes (≤ CPU count)")] = 1,
) -> None:
    """Tracking and disturbance-rejection responses of each controller at two amplitudes:
    frequency.md, frequency.html, frequency.json and figures in --out."""
    from eots.analysis.freqresp import FrequencyResponseError
    from eots.cli.commands import check_controller, fail
    from eots.cli.freqresp import parse_amplitudes, parse_list
    from eots.config.presets import ConfigError
    from eots.report.frequency import Plan, build

    if out.exists() and not out.is_dir():
        raise fail(f"--out {out} exists and is not a directory")
    ids = tuple(parse_list(controllers, "--controllers"))
    for c in ids:
        check_controller(c)
    amps = {}
    for option, text, input in (("--reference-amplitudes", reference_amplitudes, "reference"),
                                ("--disturbance-amplitudes", disturbance_amplitudes,
                                 "disturbance")):
        amps[input] = parse_amplitudes(text, input)
        if len(amps[input]) != 2:
            raise fail(f"{option} {text!r}: give exactly two amplitudes")
    plan = Plan(scenario=scenario, controllers=ids,
                reference_amplitudes=tuple(amps["reference"]),
                disturbance_amplitudes=tuple(amps["disturbance"]), fmin=fmin, fmax=fmax,
                points=points, jobs=jobs)
    try:
        files = build(out, plan, progress=lambda what: typer.echo(what, err=True))
    except (ConfigError, FrequencyResponseError, ValueError) as exc:
        raise fail(str(exc)) from None
    typer.echo(f"wrote {out / 'frequency.html'} and {len(files)} files")

