"""``eots tune``: rerun the fair tuning of docs/baselines.md §4 with a progress bar."""

from __future__ import annotations

import warnings
from pathlib import Path
from typing import Annotated

import typer

from eots.cli.messages import EXIT_PARTIAL, announce_compiles, fail, show_recorded


def tune(
    family: Annotated[str | None, typer.Option(
        help="gains family to tune (see `eots list`), or 'all' for every tunable family")]
    = None,
    controller: Annotated[str | None, typer.Option(
        help="a tunable controller: nftsm, aibsm, pid, rate-loop (default: all)")] = None,
    trials: Annotated[int | None, typer.Option(
        help="trials per controller (default: the budget in the family's tuning table)")] = None,
    seed: Annotated[int | None, typer.Option(help="sampler seed (default: the family's)")] = None,
    storage: Annotated[Path, typer.Option(
        help="Optuna SQLite file; a study of the same plan in it is resumed")] = Path(
        "out/tuning.db"),
    resume: Annotated[bool, typer.Option(
        "--resume/--fresh", help="resume a stored study of the same plan (default), or "
                                 "replace it")] = True,
    write: Annotated[bool, typer.Option(
        "--write", help="store the tuned gains in the family's preset")] = False,
) -> None:
    """Tune every controller of a family by the same plan (objective, budget, seed).

    Every controller is tuned even if one finds no feasible trial;
    the command then exits with code 3, after summarising the others.
    """
    import optuna
    from rich.console import Console
    from rich.markup import escape
    from rich.progress import BarColumn, MofNCompleteColumn, Progress, TextColumn, TimeElapsedColumn

    from eots.campaigns.gainsfile import write_outcomes
    from eots.campaigns.storage import StorageError, open_storage, storage_reason
    from eots.campaigns.tuning import TUNABLE, NoFeasibleTrial, Plan, check_resumable, validate
    from eots.campaigns.tuning import tune as run_tuning
    from eots.config.presets import ConfigError, gains_families, tuning_info

    # tunable families name the scenario(s) their objective runs on ('paper' does not)
    families = [f for f in gains_families()
                if {"scenario", "scenarios"} & set(tuning_info(f))]
    if family is None:
        raise fail(f"give --family: one of {', '.join(families)}, or 'all' to tune every "
                   f"family ({len(families) * len(TUNABLE)} studies)")
    if family != "all" and family not in families:
        raise fail(f"unknown or untunable gains family {family!r}; valid: "
                   f"{', '.join(families)}, all")
    if controller is not None and controller not in TUNABLE:
        raise fail(f"controller {controller!r} is not tuned (the ablations nftsm-nocomp and "
                   f"nftsm-fixed reuse the nftsm gains); valid: {', '.join(TUNABLE)}")
    chosen = families if family == "all" else [family]
    controllers = [controller] if controller else list(TUNABLE)
    try:
        plans = [Plan.from_preset(f, trials=trials, seed=seed) for f in chosen]
        defaults = [Plan.from_preset(f) for f in chosen]
    except (ConfigError, ValueError) as exc:
        raise fail(str(exc)) from None
    if write and any((p.trials, p.seed) != (d.trials, d.seed)
                     for p, d in zip(plans, defaults, strict=True)):
        raise fail("--write needs the family's own budget and seed, so every controller is "
                   "tuned alike; change 'trials'/'seed' in the preset's [tuning] table instead")
    optuna.logging.set_verbosity(optuna.logging.WARNING)
    announce_compiles()
    try:
        db = open_storage(storage)
        if resume:  # refuse a mismatched plan before any work
            for plan in plans:
                for name in controllers:
                    check_resumable(plan, name, db)
    except (StorageError, ValueError) as exc:
        raise fail(str(exc)) from None
    console = Console()
    columns = (TextColumn("{task.description}"), BarColumn(), MofNCompleteColumn(),
               TextColumn("best {task.fields[best]}"), TimeElapsedColumn())
    failed: list[str] = []
    for plan in plans:
        if plan.two_axis:
            console.print(f"[bold]{plan.family}[/]: {escape(plan.objective.describe())} "
                          f"({plan.duration or 'preset lengths'}); constraints: no divergence, "
                          f"RMS U ≤ {plan.max_rms_voltage:g} V and TV(U)/T ≤ "
                          f"{plan.max_control_variation:g} V/s per axis"
                          + _margin_text(plan) + f"; {plan.trials} trials, seed {plan.seed}")
        else:
            console.print(f"[bold]{plan.family}[/]: {escape(plan.objective.describe())} on "
                          f"{plan.scenario} "
                          f"({plan.duration}), rig check {plan.check_scenario or '—'}, "
                          f"{plan.trials} trials, seed {plan.seed}")
        outcomes, lost = [], []
        with Progress(*columns, console=console) as progress, \
                warnings.catch_warnings(record=True) as caught:
            warnings.simplefilter("always", UserWarning)
            for name in controllers:
                task = progress.add_task(f"{plan.family}/{name}", total=plan.trials, best="—")

                def advance(study, trial, task=task):
                    best = _best_feasible(study)
                    progress.update(task, completed=_finished(study),
                                    best="—" if best is None else f"{best:.4g}")

                try:
                    outcome = run_tuning(plan, name, db, on_trial=advance, fresh=not resume)
                except NoFeasibleTrial as exc:
                    lost.append(str(exc))
                    continue
                except KeyboardInterrupt:
                    raise fail(f"interrupted; the finished trials are kept in {storage}: "
                               "rerun the same command to resume", code=130) from None
                except _storage_errors() as exc:
                    raise fail(f"--storage {storage}: {storage_reason(exc)}") from None
                validate(plan, outcome)
                outcomes.append(outcome)
        show_recorded(caught)
        for outcome in outcomes:
            _print_outcome(console, outcome)
        for text in lost:
            console.print(f"  {escape(text)}")
        failed += lost
        if write and lost:
            console.print(f"  not written: {plan.family} (every controller must be tuned "
                          "for --write)")
        elif write:
            path = write_outcomes(plan, outcomes)
            console.print(f"wrote {path}")
    console.print(f"studies in {storage}")
    if failed:
        raise fail(f"no feasible trial for {len(failed)} controller(s): "
                   + "; ".join(t.split(":")[0] for t in failed)
                   + "; the others are summarised above", code=EXIT_PARTIAL)


def _margin_text(plan) -> str:
    parts = [f"{what} ≥ {value:g} {unit}" for what, value, unit in (
        ("phase margin", plan.min_phase_margin, "°"), ("gain margin", plan.min_gain_margin, "dB"))
        if value is not None]
    return f", and for the linear laws {' and '.join(parts)}" if parts else ""


def _storage_errors() -> tuple[type[BaseException], ...]:
    import sqlalchemy.exc

    return (sqlalchemy.exc.SQLAlchemyError,)


def _finished(study) -> int:
    from optuna.trial import TrialState

    return len(study.get_trials(deepcopy=False, states=(TrialState.COMPLETE,)))


def _best_feasible(study) -> float | None:
    values = [t.value for t in study.get_trials(deepcopy=False)
              if t.value is not None and all(v <= 0 for v in t.constraints.values())]
    return min(values) if values else None


def _print_outcome(console, outcome) -> None:
    console.print(f"  {outcome.controller:6s} objective {outcome.value:.5g} (trial "
                  f"{outcome.trial}; {outcome.feasible}/{outcome.trials} feasible, "
                  f"{outcome.diverged} diverged)")
    for name, run in outcome.validation.items():
        if "exposure_jitter_el_urad" in run:  # a two-axis run
            shown = "diverged" if run["diverged"] else (
                f"exposure jitter el/xel {run['exposure_jitter_el_urad']:.3g}/"
                f"{run['exposure_jitter_xel_urad']:.3g} µrad, drift el/xel "
                f"{run['drift_el_urad']:.3g}/{run['drift_xel_urad']:.3g} µrad, RMS U az/el "
                f"{run['rms_control_V_az']:.3g}/{run['rms_control_V_el']:.3g} V")
            console.print(f"         {name:16s} {shown}")
            continue
        shown = "diverged" if run["diverged"] else (
            f"RMS e {run['rms_error_deg']:.4g}°, max |e| {run['max_error_deg']:.4g}°, "
            f"ITAE {run['itae_deg']:.4g}°, "
            f"TV(U)/T {run['control_variation_V_per_s']:.4g} V/s")
        console.print(f"         {name:16s} {shown}")


def register(app: typer.Typer) -> None:
    app.command("tune")(tune)
