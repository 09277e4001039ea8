"""``eots`` command line: one typer app; each command group lives in its own module.

Command modules are imported only when their command runs (or its own ``--help`` is
asked for): ``eots --help`` lists the commands from :data:`COMMANDS` without importing
pint, SciPy, numba or Optuna (docs/decisions.md "Start-up").
"""

from __future__ import annotations

import os
from importlib import import_module
from typing import Annotated

import typer
from typer._click import exceptions as click  # typer vendors click: its exceptions
from typer.core import TyperCommand, TyperGroup

from eots.cli import messages

#: command -> (module with ``register(app)``, one-line help shown by ``eots --help``)
COMMANDS = {
    "list": ("eots.cli.commands", "Axis presets, scenarios, controllers and gain families."),
    "run": ("eots.cli.commands", "Simulate one scenario with one controller and print its "
                                 "metrics."),
    "bounds": ("eots.cli.bounds", "Sliding time on s = 0 (closed form); with --k3 --k4 --s0 "
                                  "--rho-min, the reaching-time bound too."),
    "identify": ("eots.cli.identify", "Identify LuGre friction from test data or the "
                                      "simulated rig."),
    "reproduce": ("eots.cli.reproduce", "Run every paper scenario for every controller; write "
                                        "metrics, figures and report."),
    "tune": ("eots.cli.tune", "Tune every controller of a family by the same plan "
                              "(objective, budget, seed)."),
    "campaign": ("eots.cli.campaign", "Many runs of one scenario: Monte Carlo, grid."),
    "freqresp": ("eots.cli.freqresp", "Sine-stream frequency response of the closed loop, "
                                      "measured on the simulation."),
    "report": ("eots.cli.report", "report pages beyond `eots reproduce`: frequency "
                                  "response, two-axis LOS stabilization."),
    "codegen": ("eots.cli.codegen", "Write C99 code of one controller's sample step, its "
                                    "constants from the configuration."),
    "warm": ("eots.cli.warm", "Compile every kernel once, so that no later command waits "
                              "for a compile."),
}


def real_command(name: str) -> TyperCommand | TyperGroup:
    """The click command ``name``, built by importing its module."""
    holder = typer.Typer()
    import_module(COMMANDS[name][0]).register(holder)
    return typer.main.get_group(holder).commands[name]


class LazyCommand(TyperCommand):
    """Stands in for a command in the listing; builds the real one when it is invoked."""

    def __init__(self, name: str, help_text: str) -> None:
        super().__init__(name, help=help_text, short_help=help_text)

    def make_context(self, info_name, args, parent=None, **extra):
        return real_command(self.name).make_context(info_name, args, parent=parent, **extra)


class LazyGroup(TyperGroup):
    """The ``eots`` group: lazy commands, and every error as one line on stderr."""

    def __init__(self, *args, **kwargs) -> None:
        super().__init__(*args, **kwargs)
        for name, (_, help_text) in COMMANDS.items():
            self.commands.setdefault(name, LazyCommand(name, help_text))

    def main(self, args=None, prog_name=None, complete_var=None, standalone_mode=True,
             **extra):
        if not standalone_mode:
            return super().main(args, prog_name, complete_var, standalone_mode=False, **extra)
        try:
            code = super().main(args, prog_name, complete_var, standalone_mode=False, **extra)
        except click.NoArgsIsHelpError as exc:  # the help is printed already
            raise SystemExit(exc.exit_code) from None
        except click.UsageError as exc:  # unknown option, bad value, missing argument
            where = f" (see '{exc.ctx.command_path} --help')" if exc.ctx else ""
            raise SystemExit(_error(exc.format_message() + where, exc.exit_code)) from None
        except click.ClickException as exc:
            raise SystemExit(_error(exc.format_message(), exc.exit_code)) from None
        except typer.Abort:
            raise SystemExit(_error("aborted", 130)) from None
        except Exception as exc:  # a bug: one line, the traceback with EOTS_DEBUG=1
            if os.environ.get("EOTS_DEBUG"):
                raise
            raise SystemExit(_error(f"internal error, please report it: "
                                    f"{type(exc).__name__}: {exc} (EOTS_DEBUG=1 shows the "
                                    "traceback)", 1)) from None
        raise SystemExit(code if isinstance(code, int) else 0)


def _error(message: str, code: int) -> int:
    typer.echo(f"error: {' '.join(message.split())}", err=True)
    return code


def _version(value: bool) -> None:
    if value:
        from importlib.metadata import version

        typer.echo(f"eots {version('eots')}")
        raise typer.Exit()


app = typer.Typer(cls=LazyGroup, no_args_is_help=True, add_completion=False,
                  help="eots: precision pointing control of electro-optical targeting systems.")


@app.callback()
def main(
    version: Annotated[bool, typer.Option("--version", callback=_version, is_eager=True,
                                          help="print the version and exit")] = False,
    quiet: Annotated[bool, typer.Option(
        "--quiet", "-q", help="silence eots's known warnings (Stribeck, coarse encoder, ...); "
                              "also EOTS_QUIET=1")] = False,
) -> None:
    """eots: precision pointing control of electro-optical targeting systems."""
    messages.set_quiet(quiet)


messages.install()

if __name__ == "__main__":
    app()
