"""What the command line says besides results: errors, warnings, compile notices, exit codes.

Exit codes (README "Command line", docs/decisions.md "Command line"):
0 success; 2 bad input or an output that cannot be written (one line on stderr, nothing
written); 3 the work ran but part of it gave no usable result (e.g. a controller with no
feasible tuning trial; the others are summarised first); 4 a simulation diverged (the
time and state of failure are printed, the partial trace saved if asked).
"""

from __future__ import annotations

import os
import warnings
from collections.abc import Iterable

import typer

EXIT_BAD_INPUT = 2
EXIT_PARTIAL = 3
EXIT_DIVERGED = 4
QUIET_ENV = "EOTS_QUIET"  # "1": silence eots's own warnings, also in worker processes

_shown: set[tuple[str, str]] = set()


def fail(message: str, code: int = EXIT_BAD_INPUT) -> typer.Exit:
    """Print ``error: message`` (one line) to stderr and return the exit to raise."""
    typer.echo(f"error: {' '.join(str(message).split())}", err=True)
    return typer.Exit(code=code)


def quiet() -> bool:
    return os.environ.get(QUIET_ENV, "") not in ("", "0")


def set_quiet(on: bool) -> None:
    """``--quiet``: silence the warnings eots defines (Stribeck, coarse encoder, ...)."""
    if on:
        os.environ[QUIET_ENV] = "1"  # inherited by worker processes


def is_known(category: type[Warning]) -> bool:
    """A warning eots defines itself (its class lives in an ``eots.`` module)."""
    return category.__module__.startswith("eots.")


def show_warning(message, category, filename=None, lineno=None, file=None, line=None) -> None:
    """``warning: <text>`` on stderr, without source lines, each distinct text once per
    command; eots's own warnings are silenced by ``--quiet`` / ``EOTS_QUIET=1``."""
    key = (category.__name__, str(message))
    if key in _shown or (quiet() and is_known(category)):
        return
    _shown.add(key)
    typer.echo(f"warning: {message}", err=True)


def show_recorded(caught: Iterable[warnings.WarningMessage]) -> None:
    """Show warnings recorded with ``catch_warnings(record=True)``, each text once."""
    for w in caught:
        show_warning(w.message, w.category)


def install() -> None:
    """Route Python warnings through :func:`show_warning`."""
    warnings.showwarning = show_warning


def announce_compiles() -> None:
    """Say on stderr when a compiled kernel is built (:mod:`eots.sim.compile_notice`)."""
    from eots.sim.compile_notice import announce_compiles as install_notice

    install_notice()


def capped_workers(requested: int | None, option: str) -> int | None:
    """``requested`` worker processes, capped at the CPU count with a warning."""
    cores = os.cpu_count() or 1
    if requested is not None and requested > cores:
        typer.echo(f"warning: {option} {requested} is more than the {cores} CPU cores; "
                   f"using {cores} (more processes than cores only add overhead)", err=True)
        return cores
    return requested
