"""``eots report``: report pages beyond ``eots reproduce``.

``eots report frequency`` (docs/frequency.md §7; the command is in
:mod:`eots.cli.report_frequency`) and ``eots report stabilization`` (the two-axis LOS
page, docs/gimbal.md §7). Outputs of ``stabilization`` are staged and moved into
``--out`` when complete, with a manifest (:class:`eots.io.outputs.OutputFolder`).
"""

from __future__ import annotations

from pathlib import Path
from typing import Annotated

import typer

from eots.cli.report_frequency import frequency

#: starts with the line ``eots --help`` shows (COMMANDS in eots.cli.main)
report_app = typer.Typer(no_args_is_help=True,
                         help="report pages beyond `eots reproduce`: frequency response, "
                              "two-axis LOS stabilization.")
report_app.command("frequency")(frequency)


@report_app.command("stabilization")
def stabilization(
    out: Annotated[Path, typer.Option(help="output directory (new, empty, or written by eots)")]
    = Path("out"),
    jobs: Annotated[int | None, typer.Option(
        min=1, help="worker processes [default: CPUs; capped at the CPU count]")] = None,
    quick: Annotated[bool, typer.Option(help="short runs (10 s each), same outputs")] = False,
    budget: Annotated[bool, typer.Option(
        help="the jitter budget: each run again without each error source (7 more runs "
             "each)")] = True,
    rejection: Annotated[bool, typer.Option(
        help="the base-motion rejection curve per LOS axis (a sine-stream sweep each)")]
    = True,
    force: Annotated[bool, typer.Option(
        "--force", help="write into a non-empty folder that eots did not create")] = False,
) -> None:
    """LOS stabilisation of the two-axis scenarios (stab-ship, stab-vehicle, track-ship)
    for every controller of their gains family, with a jitter budget and the base-motion
    rejection curves per run:
    stabilization.md, .html, .json and figures."""
    from eots.cli.messages import capped_workers, fail
    from eots.config.presets import ConfigError
    from eots.io.outputs import OutputError, OutputFolder
    from eots.report.stabilization import Plan, build

    flags = ((" --quick" if quick else "") + ("" if budget else " --no-budget")
             + ("" if rejection else " --no-rejection"))
    folder = OutputFolder(out, "eots report stabilization" + flags, force=force)
    try:
        folder.check()
    except OutputError as exc:
        raise fail(str(exc)) from None
    plan = Plan(quick=quick, jobs=capped_workers(jobs, "--jobs"), budget=budget,
                rejection=rejection)
    try:
        with folder.staging() as staging:
            page = build(staging, plan, command=folder.command,
                         progress=lambda what: typer.echo(what, err=True))
    except (ConfigError, OutputError) as exc:
        raise fail(str(exc)) from None
    diverged = sum(not c.ok for c in page.cases)
    typer.echo(f"{len(page.cases)} runs ({diverged} diverged) in {page.elapsed_s:.1f} s; wrote "
               f"{out / 'stabilization.html'} and {len(folder.files)} files (listed in "
               f"{out / 'eots-manifest.json'})")


def register(app: typer.Typer) -> None:
    """Add the ``eots report`` group to ``app``."""
    app.add_typer(report_app, name="report")
