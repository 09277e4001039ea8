"""``eots`` command line: one typer app; each command group lives in its own module."""

from __future__ import annotations

import warnings

import typer

app = typer.Typer(no_args_is_help=True, add_completion=False,
                  help="eots: precision pointing control of electro-optical targeting systems.")


def _one_line_warning(message, category, filename, lineno, file=None, line=None) -> None:
    """Warnings as ``warning: <text>`` on stderr, without source lines."""
    typer.echo(f"warning: {message}", err=True)


warnings.showwarning = _one_line_warning


def _register() -> None:
    from eots.cli import bounds, campaign, commands, identify, reproduce, tune

    del commands  # registers `run` and `list` on import
    for module in (bounds, identify, reproduce, tune, campaign):
        module.register(app)
    from eots.cli import freqresp, report_frequency
    freqresp.register(app)
    report_frequency.register(app)


_register()

if __name__ == "__main__":
    app()
