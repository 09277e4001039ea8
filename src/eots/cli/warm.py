"""``eots warm``: compile, or load from the cache, every kernel the built-in scenarios need."""

from __future__ import annotations

import time

import typer


def warm() -> None:
    """Compile every kernel once, so that no later command waits for a compile. About a
    minute and a half on 2 cores from an empty cache, a few seconds when cached."""
    from rich.progress import BarColumn, Progress, TextColumn, TimeElapsedColumn

    from eots._numba_cache import cache_folder
    from eots.sim.warm import PARTS, warm

    start = time.perf_counter()
    with Progress(TextColumn("{task.description}"), BarColumn(), TimeElapsedColumn(),
                  transient=False) as progress:
        task = progress.add_task("compiling the engine", total=len(PARTS))
        for what, seconds in warm():
            progress.console.print(f"  {what}: {seconds:.1f} s")
            progress.advance(task)
    typer.echo(f"kernels ready in {time.perf_counter() - start:.1f} s (cache: {cache_folder()})")


def register(app: typer.Typer) -> None:
    """Add ``eots warm`` to ``app``."""
    app.command("warm")(warm)
