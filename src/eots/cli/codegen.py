"""``eots codegen``: embedded C for one controller's sample step (docs/codegen.md).

The two files go into ``--out`` as every command's outputs do (:class:`eots.io.outputs.
OutputFolder`): staged, moved into place with a manifest, a foreign non-empty folder
refused without ``--force``, a symlink in the folder replaced, never written through.
"""

from __future__ import annotations

import shlex
import tempfile
from pathlib import Path
from typing import Annotated

import typer

from eots.cli.commands import check_controller, fail

RATE_CHOICES = ("scenario", "none", "backward-difference", "tracking-observer")


def _rate_estimator(choice: str):
    from eots.config.rig import BackwardDifference, TrackingObserver

    if choice not in RATE_CHOICES:
        raise fail(f"unknown --rate-estimator {choice!r}; valid: {', '.join(RATE_CHOICES)}")
    return {"backward-difference": BackwardDifference(),
            "tracking-observer": TrackingObserver()}.get(choice)


def codegen(
    controller: Annotated[str, typer.Option(help="controller id (see `eots list`)")],
    out: Annotated[Path, typer.Option(help="folder for eots_<id>.h and eots_<id>.c")],
    scenario: Annotated[str, typer.Option(
        help="sampled scenario (or TOML) giving the axis model, sample period, drive limit "
             "and rate estimator")] = "sine",
    gains: Annotated[str | None, typer.Option(
        help="gains family instead of the scenario's (see `eots list`)")] = None,
    config: Annotated[Path | None, typer.Option(
        help="TOML overriding scenario tables, as for `eots run`")] = None,
    precision: Annotated[str, typer.Option(help="double or float")] = "double",
    rate_estimator: Annotated[str, typer.Option(
        help="scenario (the rig's), none, backward-difference or tracking-observer "
             "(defaults; parameters via --config [rig.rate_estimator])")] = "scenario",
    study: Annotated[bool, typer.Option(
        help="float: run the precision study (replay + closed loop on the rig plant) and "
             "write its result, with a warning past 10 % RMS change, into the header")] = True,
    force: Annotated[bool, typer.Option(
        help="write into a non-empty --out folder that eots did not create")] = False,
) -> None:
    """Write C99 code of one controller's sample step, its constants from the configuration."""
    from eots.codegen import (
        PRECISIONS,
        CodegenError,
        compile_shared,
        find_compiler,
        render,
        spec_from_scenario,
        write,
    )
    from eots.codegen.build import STRICT_FLAGS
    from eots.codegen.provenance import load_with_provenance
    from eots.config.presets import ConfigError
    from eots.io.outputs import OutputError, OutputFolder

    check_controller(controller)
    if precision not in PRECISIONS:
        raise fail(f"unknown --precision {precision!r}; valid: {', '.join(PRECISIONS)}")
    estimator = _rate_estimator(rate_estimator)
    options = {"--controller": controller, "--scenario": scenario, "--gains": gains,
               "--config": config, "--precision": precision,
               "--rate-estimator": rate_estimator, "--out": out}
    command = "eots codegen " + " ".join(f"{k} {shlex.quote(str(v))}"
                                         for k, v in options.items() if v is not None)
    folder = OutputFolder(out, command, force=force)
    try:
        folder.check()
    except OutputError as exc:
        raise fail(str(exc)) from None
    try:
        sc, prov = load_with_provenance(scenario, controller, gains=gains, config=config,
                                        rate_estimator=estimator, command=command)
        spec = spec_from_scenario(sc, controller, provenance=prov,
                                  rate_estimator=None if rate_estimator == "none"
                                  else "scenario")
        render(spec, precision)  # a constant outside the precision's range: before the study
    except (ConfigError, CodegenError, ValueError) as exc:
        raise fail(str(exc)) from None
    compiler = find_compiler()
    notes: tuple[str, ...] = ()
    with tempfile.TemporaryDirectory() as tmp:
        if precision == "float" and study:
            if compiler is None:
                notes = ("Float precision study not run: no C compiler where this was generated.",)
                typer.echo("warning: no C compiler: float precision study skipped", err=True)
            else:
                from eots.codegen.study import precision_study

                result = precision_study(sc, spec, Path(tmp) / "study")
                notes = result.header_notes()
                for line in notes:
                    typer.echo(line)
        try:
            code = render(spec, precision, notes=notes)
            with folder.staging() as staging:
                write(code, staging)
        except (CodegenError, OutputError) as exc:
            raise fail(str(exc)) from None
        except OSError as exc:  # full disk while staging: nothing was moved into --out
            raise fail(f"--out {out}: cannot write ({exc.strerror or exc})") from None
        header, source = out / code.header_name, out / code.source_name
        if compiler is None:
            typer.echo("warning: no C compiler found: the files were not test-compiled", err=True)
        else:
            try:
                compile_shared(code, Path(tmp) / "check", compiler=compiler)
            except CodegenError as exc:
                raise fail(f"generated code does not compile (a bug in eots): {exc}") from None
            typer.echo(f"compiled cleanly: {Path(compiler).name} {' '.join(STRICT_FLAGS)}")
    typer.echo(f"wrote {header} and {source}")


def register(app: typer.Typer) -> None:
    app.command("codegen")(codegen)
