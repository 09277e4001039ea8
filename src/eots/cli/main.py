"""``eots`` command line: one typer app; each command group lives in its own module."""

from __future__ import annotations

import typer

app = typer.Typer(no_args_is_help=True, add_completion=False,
                  help="eots: precision pointing control of electro-optical targeting systems.")


def _register() -> None:
    from eots.cli import bounds, campaign, commands, identify, reproduce, tune

    del commands  # registers `run` and `list` on import
    for module in (bounds, identify, reproduce, tune, campaign):
        module.register(app)


_register()

if __name__ == "__main__":
    app()
