"""``eots report frequency --out DIR``: the frequency-response page (docs/frequency.md §7).

The ``report`` group that holds it is :mod:`eots.cli.report`. The page is staged and
moved into ``--out`` with a manifest (:class:`eots.io.outputs.OutputFolder`), as every
command's folder outputs are: a non-empty folder eots did not create needs ``--force``.
"""

from __future__ import annotations

from pathlib import Path
from typing import Annotated

import typer


def frequency(
    out: Annotated[Path, typer.Option(help="output directory (new, empty, or written by eots)")]
    = Path("out"),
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
    force: Annotated[bool, typer.Option(
        "--force", help="write into a non-empty folder that eots did not create")] = False,
) -> None:
    """Tracking and disturbance-rejection responses of each controller at two amplitudes:
    frequency.md, frequency.html, frequency.json and figures in --out."""
    from eots.analysis.freqresp import FrequencyResponseError
    from eots.cli.commands import check_controller, fail
    from eots.cli.freqresp import parse_amplitudes, parse_list
    from eots.config.presets import ConfigError
    from eots.io.outputs import OutputError, OutputFolder
    from eots.report.frequency import Plan, build

    folder = OutputFolder(out, "eots report frequency", force=force)
    try:
        folder.check()
    except OutputError as exc:
        raise fail(str(exc)) from None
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
        with folder.staging() as staging:
            build(staging, plan, command=folder.command,
                  progress=lambda what: typer.echo(what, err=True))
    except (ConfigError, FrequencyResponseError, ValueError) as exc:  # OutputError included
        raise fail(str(exc)) from None
    except OSError as exc:  # full disk while staging: nothing was moved into --out
        raise fail(f"--out {out}: cannot write ({exc.strerror or exc})") from None
    typer.echo(f"wrote {out / 'frequency.html'} and {len(folder.files)} files (listed in "
               f"{out / 'eots-manifest.json'})")

