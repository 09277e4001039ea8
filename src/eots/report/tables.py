"""Tables of the report: eots beside the paper's Tables 2–3 and step figures, and the
full metrics of every scenario. A table is ``{"header": [...], "rows": [[...], ...]}``."""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from typing import Any

from eots.reproduction.paper import PROPOSED, REF3, STEP, TABLES
from eots.reproduction.plan import CONTROLLER_LABELS, KINDS, RIVAL
from eots.reproduction.verdicts import Metrics

Table = dict[str, list]

COMPARISON_CONTROLLERS = KINDS
METRIC_COLUMNS = (
    ("rms_error_deg", "RMS e [°]"), ("max_error_deg", "max |e| [°]"),
    ("max_error_pct", "max |e| [%]"), ("peak_to_peak_error_deg", "p-p e [°]"),
    ("settling_time_s", "settling 2 % [s]"), ("settling_time_001deg_s", "settling 0.01° [s]"),
    ("overshoot_pct", "overshoot [%]"), ("steady_state_error_deg", "steady |e| [°]"),
    ("rms_control_V", "RMS U [V]"), ("control_total_variation_V", "TV(U) [V]"),
    ("reaching_time_s", "reaching [s]"), ("friction_estimate_rms_error_Nm", "RMS F̂−F [N m]"),
)
STEP_ROWS = (
    ("settling_time_s", "settling time, 2 % [s]"),
    ("settling_time_001deg_s", "settling time, 0.01° [s]"),
    ("overshoot_pct", "overshoot [%]"),
    ("steady_state_error_deg", "steady-state |e| [°]"),
    ("steady_state_oscillation_deg", "steady-state p-p e [°]"),
)
TABLE_ROWS = (("max_error_deg", "MAX = max |e| [°]"), ("max_error_pct", "Percentage [%]"),
              ("rms_error_deg", "RMS [°]"))


def fmt(v: Any) -> str:
    """4 significant digits; ``—`` for a missing value."""
    if v is None:
        return "—"
    if isinstance(v, float):
        return f"{v:.4g}"
    return str(v)


def _get(metrics: Metrics, scenario: str, controller: str, key: str) -> Any:
    runs = metrics.get(scenario, {})
    if controller not in runs:
        return "not run"
    if runs[controller] is None:
        return "diverged"
    metrics = runs[controller]
    v = metrics.get(key)
    if v is None and key.startswith("settling") and metrics.get("settled") is not None:
        return "not settled"
    if v is None and key == "reaching_time_s" and "reaching_threshold" in metrics:
        return f"not reached (|s| < {metrics['reaching_threshold']:g})"
    return v


def _ratio(metrics: Metrics, scenario: str, controller: str, key: str) -> Any:
    a, b = (_get(metrics, scenario, c, key) for c in (controller, RIVAL))
    return a / b if isinstance(a, float) and isinstance(b, float) and b else None


def _eots_header(rig: str, ideal: str) -> list[str]:
    return [f"eots {rig}: {c}" for c in COMPARISON_CONTROLLERS] + \
           [f"eots {ideal}: {c}" for c in COMPARISON_CONTROLLERS]


def paper_table(metrics: Metrics, paper_id: str) -> Table:
    """Table 2 (``sine``) or 3 (``multisine``) beside eots's rig and ideal numbers."""
    paper = TABLES[paper_id]
    ideal = f"{paper_id}-ideal"
    scenarios = (paper_id, ideal)
    rows = []
    for key, label in TABLE_ROWS:
        rows.append([label, fmt(paper[PROPOSED][key]), fmt(paper[REF3][key])]
                    + [fmt(_get(metrics, s, c, key))
                       for s in scenarios for c in COMPARISON_CONTROLLERS])
    for key, label in (("max_error_deg", "MAX ratio to [3] / AIBSM"),
                       ("rms_error_deg", "RMS ratio to [3] / AIBSM")):
        rows.append([label, fmt(paper[PROPOSED][key] / paper[REF3][key]), "1"]
                    + [fmt(_ratio(metrics, s, c, key))
                       for s in scenarios for c in COMPARISON_CONTROLLERS])
    return {"title": f"{paper['source']} beside eots ('{paper_id}' and '{ideal}')",
            "header": ["", "paper: proposed", "paper: [3]", *_eots_header(paper_id, ideal)],
            "rows": rows}


def step_table(metrics: Metrics) -> Table:
    """The step figures of §V-A beside eots's rig and ideal numbers."""
    rows = []
    for key, label in STEP_ROWS:
        rows.append([label, fmt(STEP.get(key)), "slower, oscillates" if key in
                     ("settling_time_s", "steady_state_oscillation_deg") else "—"]
                    + [fmt(_get(metrics, s, c, key)) for s in ("step", "step-ideal")
                       for c in COMPARISON_CONTROLLERS])
    return {"title": f"{STEP['source']} beside eots ('step' and 'step-ideal')",
            "header": ["", "paper: proposed", "paper: [3]", *_eots_header("step", "step-ideal")],
            "rows": rows}


def scenario_table(metrics: Metrics, scenario: str, controllers: Sequence[str]) -> Table:
    """Every metric of every controller in ``scenario``."""
    rows = []
    for c in controllers:
        status = _get(metrics, scenario, c, "rms_error_deg")
        state = status if isinstance(status, str) else "ok"
        rows.append([CONTROLLER_LABELS.get(c, c) + f" ({c})", state]
                    + [fmt(_get(metrics, scenario, c, key)) if state == "ok" else "—"
                       for key, _ in METRIC_COLUMNS])
    return {"title": scenario, "header": ["controller", "status", *(h for _, h in METRIC_COLUMNS)],
            "rows": rows}


def assumptions_table(rows: Sequence[Mapping[str, str]]) -> Table:
    """Rig assumption rows (one per scenario) as a transposed table: one column each."""
    keys = list(rows[0])
    return {"title": "rig and plant assumptions",
            "header": [keys[0], *(r[keys[0]] for r in rows)],
            "rows": [[k, *(r[k] for r in rows)] for k in keys[1:]]}
