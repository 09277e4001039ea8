"""``eots bounds``: the NFTSM finite-time bounds of docs/model.md §4 from the command line."""

from __future__ import annotations

import json
from typing import Annotated

import typer

from eots.analysis.bounds import reaching_time_bound, sliding_time
from eots.cli.commands import fail

RHO_NOTE = ("holds only while rho(e2) = k2 phi2 |e2|^(phi2-1) >= rho_min along the "
            "trajectory; rho vanishes at e2 = 0, so check it on the run")


def bounds(
    k1: Annotated[float, typer.Option(help="surface gain k1 > 0")],
    k2: Annotated[float, typer.Option(help="surface gain k2 > 0")],
    phi1: Annotated[float, typer.Option(help="surface exponent phi1 > phi2")],
    phi2: Annotated[float, typer.Option(help="surface exponent, 1 < phi2 < 2")],
    e1: Annotated[float, typer.Option(help="initial error e1(0) on s = 0, rad")],
    k3: Annotated[float | None, typer.Option(help="reaching gain k3 > 0 (sgn term)")] = None,
    k4: Annotated[float | None, typer.Option(help="reaching gain k4 > 0 (linear term)")] = None,
    s0: Annotated[float | None, typer.Option(help="initial sliding variable s(0)")] = None,
    rho_min: Annotated[float | None, typer.Option(help="assumed lower bound of rho > 0")] = None,
    as_json: Annotated[bool, typer.Option("--json", help="print a JSON object")] = False,
) -> None:
    """Sliding time on s = 0 (closed form); with --k3 --k4 --s0 --rho-min, the reaching-time
    bound too. Gains in SI, errors in rad."""
    reaching = {"--k3": k3, "--k4": k4, "--s0": s0, "--rho-min": rho_min}
    given = [name for name, value in reaching.items() if value is not None]
    if given and len(given) < len(reaching):
        missing = [name for name in reaching if name not in given]
        raise fail(f"the reaching-time bound needs all of --k3 --k4 --s0 --rho-min; "
                   f"missing {' '.join(missing)}")
    try:
        out = {"sliding_time_s": sliding_time(k1, k2, phi1, phi2, e1)}
        if given:
            out["reaching_time_bound_s"] = reaching_time_bound(k3, k4, s0, rho_min)
    except ValueError as exc:
        raise fail(str(exc)) from None
    if as_json:
        typer.echo(json.dumps(out))
        return
    typer.echo(f"sliding time (docs/model.md §4, |e1(0)| = {abs(e1):g} rad): "
               f"{out['sliding_time_s']:.6g} s")
    if given:
        typer.echo(f"reaching time bound (s(0) = {s0:g}): {out['reaching_time_bound_s']:.6g} s")
        typer.echo(f"  {RHO_NOTE}")


def register(app: typer.Typer) -> None:
    """Add ``eots bounds`` to ``app``."""
    app.command("bounds")(bounds)
