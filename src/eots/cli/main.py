"""``eots`` command line: one typer app; each command group lives in its own module."""

from __future__ import annotations

import typer

app = typer.Typer(no_args_is_help=True, add_completion=False,
                  help="eots: precision pointing control of electro-optical targeting systems.")


def _register() -> None:
    from eots.cli import commands  # noqa: F401  (registers run, list)

    for module in ("bounds", "identify", "reproduce", "tune", "campaign"):
        try:
            mod = __import__(f"eots.cli.{module}", fromlist=["register"])
        except ModuleNotFoundError as exc:
            if exc.name != f"eots.cli.{module}":
                raise
            continue
        mod.register(app)


_register()

if __name__ == "__main__":
    app()
