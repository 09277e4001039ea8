"""``eots reproduce [--out DIR] [--quick]``: the paper end to end (issue 4 item 4).

The outputs are staged and moved into ``DIR`` when complete, with a manifest
(:class:`eots.io.outputs.OutputFolder`).
"""

from __future__ import annotations

from pathlib import Path
from typing import Annotated

import typer


def reproduce(
    out: Annotated[Path, typer.Option(help="output directory (new, empty, or written by eots)")]
    = Path("out"),
    quick: Annotated[bool, typer.Option(help="short runs (3 s each), same outputs")] = False,
    jobs: Annotated[int | None, typer.Option(
        min=1, help="worker processes [default: CPUs; capped at the CPU count]")] = None,
    force: Annotated[bool, typer.Option(
        "--force", help="write into a non-empty folder that eots did not create")] = False,
) -> None:
    """Run every paper scenario for every controller; write metrics, figures and report."""
    from rich.console import Console
    from rich.progress import BarColumn, MofNCompleteColumn, Progress, TextColumn, TimeElapsedColumn

    from eots.cli.messages import capped_workers, fail
    from eots.config.presets import ConfigError
    from eots.io.outputs import OutputError, OutputFolder
    from eots.report.build import reproduce as run
    from eots.report.build import total_steps

    folder = OutputFolder(out, "eots reproduce" + (" --quick" if quick else ""), force=force)
    try:
        folder.check()
    except OutputError as exc:
        raise fail(str(exc)) from None
    jobs = capped_workers(jobs, "--jobs")
    console = Console(stderr=True)
    try:
        with folder.staging() as staging, Progress(
                TextColumn("{task.description:<48}"), BarColumn(), MofNCompleteColumn(),
                TimeElapsedColumn(), console=console) as bar:
            task = bar.add_task("starting (first use compiles the engine)", total=total_steps())

            def progress(what: str, done: int, total: int) -> None:
                bar.update(task, completed=done, total=total, description=what[:48])

            result = run(staging, quick=quick, jobs=jobs, progress=progress)
    except ConfigError as exc:
        raise fail(f"a preset cannot be used: {exc}") from None
    except OutputError as exc:
        raise fail(str(exc)) from None
    for v in result.verdicts:
        typer.echo(f"{v.claim_id:22s} {v.verdict}")
    diverged = [o for o in result.outcomes if not o.ok]
    typer.echo(f"{len(result.outcomes)} runs ({len(diverged)} diverged) in "
               f"{result.elapsed_s:.1f} s; wrote {out / 'report.html'} and "
               f"{len(folder.files)} files (listed in {out / 'eots-manifest.json'})")


def register(app: typer.Typer) -> None:
    app.command("reproduce")(reproduce)
