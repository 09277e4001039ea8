"""``eots reproduce [--out DIR] [--quick]``: the paper end to end (issue 4 item 4)."""

from __future__ import annotations

from pathlib import Path
from typing import Annotated

import typer
from rich.console import Console
from rich.progress import BarColumn, MofNCompleteColumn, Progress, TextColumn, TimeElapsedColumn


def reproduce(
    out: Annotated[Path, typer.Option(help="output directory")] = Path("out"),
    quick: Annotated[bool, typer.Option(help="short runs (3 s each), same outputs")] = False,
    jobs: Annotated[int | None, typer.Option(min=1, help="worker processes [default: CPUs]")]
    = None,
) -> None:
    """Run every paper scenario for every controller; write metrics, figures and report."""
    from eots.cli.commands import fail
    from eots.config.presets import ConfigError
    from eots.report.build import reproduce as run
    from eots.report.build import total_steps

    if out.exists() and not out.is_dir():
        raise fail(f"--out {out} exists and is not a directory; give a directory to write "
                   "metrics, figures and the report into")

    console = Console(stderr=True)
    with Progress(TextColumn("{task.description:<48}"), BarColumn(), MofNCompleteColumn(),
                  TimeElapsedColumn(), console=console) as bar:
        task = bar.add_task("starting (first use compiles the engine)", total=total_steps())

        def progress(what: str, done: int, total: int) -> None:
            bar.update(task, completed=done, total=total, description=what[:48])

        try:
            result = run(out, quick=quick, jobs=jobs, progress=progress)
        except ConfigError as exc:
            raise fail(f"a preset cannot be used: {exc}") from None
    for v in result.verdicts:
        typer.echo(f"{v.claim_id:22s} {v.verdict}")
    diverged = [o for o in result.outcomes if not o.ok]
    typer.echo(f"{len(result.outcomes)} runs ({len(diverged)} diverged) in "
               f"{result.elapsed_s:.1f} s; wrote {out / 'report.html'} and {len(result.files)} "
               "files")


def register(app: typer.Typer) -> None:
    app.command("reproduce")(reproduce)
