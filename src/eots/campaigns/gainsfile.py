"""Store tuned gains in a gains-family preset (``presets/controllers/<family>.toml``).

The file keeps its layout: ``[tuning]`` (the plan and, under ``[tuning.results.<id>]``,
each controller's best objective, budget, seed and date, the measures of the scored
run (``run``, on the plan's shortened scenario) and of the rig check (``check``), and
of the full-length ``validation`` runs), then one table per registered kind, in
registration order. Variants are derived from their kind's table when loaded. A two-axis
plan records, per scenario, the jitter, drift and drive measures of the scored runs.

TOML writers drop comments: the comment lines just above a controller's table that is
not rewritten (a hand-chosen entry) are carried over; the file's header is regenerated.
"""

from __future__ import annotations

import datetime
from collections.abc import Sequence
from pathlib import Path
from typing import Any

import optuna
import tomli_w

from eots.campaigns.stabilization_objective import MEASURE_NAMES as AZEL_MEASURES
from eots.campaigns.tuning import Outcome, Plan
from eots.config.presets import preset_root, read_toml
from eots.control.registry import kinds
from eots.io.outputs import atomic_write

KEPT_MEASURES = ("rms_error_deg", "itae_deg", "max_error_deg", "late_rms_error_deg",
                 "control_variation_V_per_s", "late_control_variation_V_per_s",
                 "late_saturation_fraction")
HEADER = """\
# Gains for the '{family}' scenario family, SI units (rad, s, V, N m).
# Written by `eots tune --family {family} --write`: every controller tuned by the same
# plan ([tuning]: objective, budget, seed, rig check); see docs/gains.md.
"""
AZEL_HEADER = """\
# Gains for the '{family}' scenario family (two-axis scenarios), SI units (rad, s, V, N m);
# both gimbal axes use a controller's one table.
# Written by `eots tune --family {family} --write`: every controller tuned by the same
# plan ([tuning]: objective, constraints, budget, seed); see docs/gains.md.
"""


def family_path(family: str) -> Path:
    return preset_root() / "controllers" / f"{family}.toml"


def write_outcomes(plan: Plan, outcomes: Sequence[Outcome], path: Path | None = None) -> Path:
    """Replace the tuned controllers' tables in the family file and record the results."""
    path = path or family_path(plan.family)
    data = read_toml(path)
    kept = table_comments(path.read_text(encoding="utf-8"))
    tuning = dict(data.get("tuning", {}))
    results = dict(tuning.get("results", {}))
    for outcome in outcomes:
        if outcome.family != plan.family:
            raise ValueError(f"outcome of family {outcome.family!r} cannot go in {path}")
        data[outcome.controller] = outcome.gains
        results[outcome.controller] = _record(plan, outcome)
    tuning |= {"status": "tuned",
               "sampler": f"optuna {optuna.__version__} TPESampler (multivariate), seeded",
               "results": results}
    data["tuning"] = tuning
    order = ("tuning", *(kind.name for kind in kinds()))
    ordered = {key: data[key] for key in order if key in data}
    ordered |= {key: value for key, value in data.items() if key not in ordered}
    rewritten = {o.controller for o in outcomes} | {"tuning"}
    text = tomli_w.dumps(ordered)
    for table, comment in kept.items():
        if table not in rewritten:
            text = text.replace(f"\n[{table}]\n", f"\n{comment}[{table}]\n", 1)
    header = AZEL_HEADER if plan.two_axis else HEADER
    with atomic_write(path) as tmp:
        tmp.write_text(header.format(family=plan.family) + "\n" + text)
    return path


def table_comments(text: str) -> dict[str, str]:
    """Top-level table name -> the comment lines just above its ``[name]`` header (the
    file's leading comment block excluded: it is the header, regenerated)."""
    out: dict[str, str] = {}
    block: list[str] = []
    seen_content = False
    for line in text.splitlines():
        stripped = line.strip()
        if stripped.startswith("#"):
            block.append(stripped + "\n")
            continue
        if stripped.startswith("[") and not stripped.startswith("[["):
            name = stripped.strip("[]").strip()
            if block and seen_content and "." not in name:
                out[name.strip('"')] = "".join(block)
            seen_content = True
        elif stripped:
            seen_content = True
        block = []
    return out


def _record(plan: Plan, outcome: Outcome) -> dict[str, Any]:
    if plan.two_axis:
        run = {name: {k: outcome.run[name][k] for k in AZEL_MEASURES}
               for name in plan.scenarios}
    else:
        run = {k: outcome.run[k] for k in KEPT_MEASURES}
    record: dict[str, Any] = {
        "objective": outcome.value, "best_trial": outcome.trial, "trials": outcome.trials,
        "seed": plan.seed, "feasible_trials": outcome.feasible,
        "diverged_trials": outcome.diverged, "date": datetime.date.today().isoformat(),
        "study": outcome.study_name,
        "run": run,
    }
    if outcome.check is not None:
        record["check"] = {k: outcome.check[k] for k in KEPT_MEASURES}
    if outcome.validation:
        record["validation"] = outcome.validation
    return record
