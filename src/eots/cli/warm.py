"""``eots warm``: compile, or load from the cache, every kernel the built-in scenarios need."""

from __future__ import annotations

import time
from concurrent.futures import ProcessPoolExecutor
from multiprocessing import get_context
from typing import Annotated

import typer


def warm(jobs: Annotated[int, typer.Option(
        min=1, max=2, help="processes compiling side by side (1 or 2; 2 takes the parts "
                           "from both ends)")] = 2) -> None:
    """Compile every kernel once, so that no later command waits for a compile. About a
    minute on 2 cores from an empty cache, a few seconds when cached."""
    from rich.progress import BarColumn, Progress, TextColumn, TimeElapsedColumn

    from eots._numba_cache import cache_folder
    from eots.sim.warm import PARTS, warm, warm_lane

    start = time.perf_counter()
    with ProcessPoolExecutor(max_workers=1, mp_context=get_context("spawn")) as pool, \
            Progress(TextColumn("{task.description}"), BarColumn(), TimeElapsedColumn(),
                     transient=False) as progress:
        other = pool.submit(warm_lane, 1) if jobs == 2 else None
        task = progress.add_task("compiling the engine", total=len(PARTS))
        for what, seconds in warm(0):
            progress.console.print(f"  {what}: " + ("done already" if seconds is None
                                                     else f"{seconds:.1f} s"))
            progress.advance(task)
        if other is not None:
            other.result()
    typer.echo(f"kernels ready in {time.perf_counter() - start:.1f} s (cache: {cache_folder()})")


def register(app: typer.Typer) -> None:
    """Add ``eots warm`` to ``app``."""
    app.command("warm")(warm)
