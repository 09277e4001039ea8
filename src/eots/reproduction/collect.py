"""The reproduction's numbers as ``metrics.json`` and ``metrics.csv`` (issue 4 item 4).

``metrics.json``: ``{"scenarios": {id: {"mode", "reference_amplitude_deg",
"controllers": {controller: {status, message, <metrics>}}}}, "claims": [...],
"meta": {...}}``. A diverged run stays in the tables with ``status = "diverged"``, its
message and ``null`` metrics.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from pathlib import Path
from typing import Any

import pandas as pd

from eots.analysis.metrics import SUMMARY_KEYS
from eots.io.jsonout import dumps_finite
from eots.reproduction.runner import Outcome
from eots.reproduction.verdicts import Metrics, Verdict


def run_entry(outcome: Outcome) -> dict[str, Any]:
    """One controller's entry: status, message and every metric (``None`` if diverged)."""
    metrics = outcome.metrics if outcome.ok else dict.fromkeys(SUMMARY_KEYS)
    return {"status": outcome.status, "message": outcome.message, **metrics}


def metrics_by_scenario(outcomes: Sequence[Outcome]) -> Metrics:
    """scenario → controller → metrics, ``None`` for a diverged run (for the verdicts)."""
    table: dict[str, dict[str, Any]] = {}
    for o in outcomes:
        table.setdefault(o.scenario, {})[o.controller] = o.metrics if o.ok else None
    return table


def metrics_document(outcomes: Sequence[Outcome], modes: Mapping[str, str],
                     verdicts: Sequence[Verdict], meta: Mapping[str, Any]) -> dict[str, Any]:
    """The ``metrics.json`` payload."""
    scenarios: dict[str, Any] = {}
    for o in outcomes:
        entry = scenarios.setdefault(o.scenario, {"mode": modes[o.scenario],
                                                  "reference_amplitude_deg": None,
                                                  "controllers": {}})
        entry["controllers"][o.controller] = run_entry(o)
        if o.ok and entry["reference_amplitude_deg"] is None:
            entry["reference_amplitude_deg"] = o.metrics["reference_amplitude_deg"]
    return {"scenarios": scenarios, "claims": [v.as_dict() for v in verdicts],
            "meta": dict(meta)}


def metrics_frame(outcomes: Sequence[Outcome], modes: Mapping[str, str]) -> pd.DataFrame:
    """One row per scenario × controller (the ``metrics.csv`` table)."""
    rows = [{"scenario": o.scenario, "mode": modes[o.scenario], "controller": o.controller,
             **run_entry(o)} for o in outcomes]
    return pd.DataFrame(rows)


def write_metrics(out: Path, document: Mapping[str, Any], frame: pd.DataFrame) -> list[Path]:
    """Write ``metrics.json`` (strict JSON: no NaN) and ``metrics.csv`` into ``out``."""
    json_path, csv_path = out / "metrics.json", out / "metrics.csv"
    json_path.write_text(dumps_finite(document, indent=2) + "\n")
    frame.to_csv(csv_path, index=False, float_format="%.6g")
    return [json_path, csv_path]
