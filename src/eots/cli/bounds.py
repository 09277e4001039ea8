"""``eots bounds``: the NFTSM finite-time bounds of docs/model.md §4 from the command line."""

from __future__ import annotations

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
    e1: Annotated[str, typer.Option(help="initial error e1(0) on s = 0, with its unit: "
                                         "'0.3 rad', '17 deg'")],
    k3: Annotated[float | None, typer.Option(help="reaching gain k3 > 0 (sgn term)")] = None,
    k4: Annotated[float | None, typer.Option(help="reaching gain k4 > 0 (linear term)")] = None,
    s0: Annotated[str | None, typer.Option(
        help="initial sliding variable s(0), an angle: '0.1 rad'")] = None,
    rho_min: Annotated[float | None, typer.Option(help="assumed lower bound of rho > 0")] = None,
    as_json: Annotated[bool, typer.Option("--json", help="print a JSON object")] = False,
) -> None:
    """Sliding time on s = 0 (closed form); with --k3 --k4 --s0 --rho-min, the reaching-time
    bound too. Gains are plain SI numbers; e1 and s0 carry an angle unit."""
    from eots.io.jsonout import NonFiniteError, dumps_finite
    from eots.units import UnitError, to_si

    reaching = {"--k3": k3, "--k4": k4, "--s0": s0, "--rho-min": rho_min}
    given = [name for name, value in reaching.items() if value is not None]
    if given and len(given) < len(reaching):
        missing = [name for name in reaching if name not in given]
        raise fail(f"the reaching-time bound needs all of --k3 --k4 --s0 --rho-min; "
                   f"missing {' '.join(missing)}")
    try:
        e1_rad = to_si(e1, "rad", what="--e1")
        out = {"sliding_time_s": sliding_time(k1, k2, phi1, phi2, e1_rad)}
        if given:
            s0_rad = to_si(s0, "rad", what="--s0")
            out["reaching_time_bound_s"] = reaching_time_bound(k3, k4, s0_rad, rho_min)
        text = dumps_finite(out) if as_json else None
    except (UnitError, NonFiniteError, ValueError) as exc:
        raise fail(str(exc)) from None
    if text is not None:
        typer.echo(text)
        return
    typer.echo(f"sliding time (docs/model.md §4, |e1(0)| = {abs(e1_rad):g} rad): "
               f"{out['sliding_time_s']:.6g} s")
    if given:
        typer.echo(f"reaching time bound (s(0) = {s0_rad:g} rad): "
                   f"{out['reaching_time_bound_s']:.6g} s")
        typer.echo(f"  {RHO_NOTE}")


def register(app: typer.Typer) -> None:
    """Add ``eots bounds`` to ``app``."""
    app.command("bounds")(bounds)
