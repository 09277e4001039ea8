"""The jitter budget of the stabilisation page (issue 21 item 5; docs/gimbal.md §7a).

Each (scenario, controller) runs again with each error source of
:mod:`eots.config.error_sources` switched off in turn, and once with all of them off.
A source's contribution to a metric m is c = √(m_all² − m_without²): what switching it
off removes, in quadrature. It is negative, −√(m_without² − m_all²), where switching the
source off makes the metric larger (the source was cancelling another). The floor is m
with every source off. The sources add in quadrature when √(Σ c² + floor²) equals m_all;
the ratio of the two says how far they do in these runs (sources that interact, such as
friction excited by the base motion, give a ratio above 1).
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from typing import Any

from eots.analysis.metrics import summary
from eots.config.error_sources import SOURCES, without
from eots.config.gimbal_scenario import GimbalScenario
from eots.report.stabilization_templates import LEAD_EXPOSURE, label, sig
from eots.sim.simulate import simulate

ALL, NONE = "all sources", "all off"
METRICS: dict[str, tuple[str, ...]] = {
    f"{LEAD_EXPOSURE} exposure jitter total [µrad]":
        ("jitter_urad", "exposure", LEAD_EXPOSURE, "total"),
    "drift total [µrad]": ("drift_urad", "total"),
}
"""Budget tables: title -> path of the value in :func:`summary`."""
QUADRATURE_BAND = (0.8, 1.25)
"""√(Σ c² + floor²) / m_all within this band: the sources add (about) in quadrature."""


def _values(metrics: Mapping[str, Any]) -> dict[str, float]:
    out = {}
    for title, path in METRICS.items():
        value: Any = metrics
        for key in path:
            value = value[key]
        out[title] = float(value)
    return out


def budget_runs(scenario: GimbalScenario, metrics: Mapping[str, Any]
                ) -> dict[str, dict[str, float] | None]:
    """The budget's metric values: :data:`ALL` (from ``metrics``, the run with every
    source on), each source's name (the run without it) and :data:`NONE`; ``None`` for a
    run that diverged."""
    runs: dict[str, dict[str, float] | None] = {ALL: _values(metrics)}
    for name, off in [*((s, (s,)) for s in SOURCES), (NONE, tuple(SOURCES))]:
        result = simulate(without(scenario, *off), throw=False)
        runs[name] = _values(summary(result)) if result.success else None
    return runs


def contribution(total: float, without_it: float) -> float:
    """√(total² − without²), negative (−√(without² − total²)) if switching off raised it."""
    d = total**2 - without_it**2
    return math.copysign(math.sqrt(abs(d)), d)


def quadrature_ratio(runs: Mapping[str, Mapping[str, float] | None], title: str
                     ) -> float | None:
    """√(Σ c² + floor²) / m_all for one metric, or None if a run diverged or m_all is 0."""
    if any(v is None for v in runs.values()) or runs[ALL][title] == 0:
        return None
    total = runs[ALL][title]
    parts = sum(contribution(total, runs[s][title]) ** 2 for s in SOURCES)
    return math.sqrt(parts + runs[NONE][title] ** 2) / total


def table(budgets: Mapping[str, Mapping[str, Mapping[str, float] | None]], title: str
          ) -> tuple[list[str], list[list[str]]]:
    """(header, rows) of one metric's budget: a row per source (its contribution), then
    the measured total, the floor and the quadrature sum; a column per controller."""
    header = ["source", *(label(c) for c in budgets)]

    def cells(value) -> list[str]:
        return [value(r) if all(v is not None for v in r.values()) else "—"
                for r in budgets.values()]

    rows = [[f"{s} (c)", *cells(lambda r, s=s: sig(contribution(r[ALL][title], r[s][title])))]
            for s in SOURCES]
    rows.append([NONE + " (floor)", *cells(lambda r: sig(r[NONE][title]))])
    rows.append(["√(Σ c² + floor²)", *cells(lambda r: sig(
        quadrature_ratio(r, title) * r[ALL][title]) if r[ALL][title] else "0")])
    rows.append([f"{ALL} (measured)", *cells(lambda r: sig(r[ALL][title]))])
    return header, rows


def findings(budgets: Mapping[str, Mapping[str, Mapping[str, float] | None]]) -> list[str]:
    """Per metric: each controller's largest contribution, and whether the sources add in
    quadrature (:data:`QUADRATURE_BAND`) or interact."""
    out = []
    for title in METRICS:
        name = title.split(" [")[0]
        tops, ratios = [], {}
        for c, runs in budgets.items():
            if any(v is None for v in runs.values()):
                tops.append(f"{label(c)} — (a run diverged)")
                continue
            parts = {s: contribution(runs[ALL][title], runs[s][title]) for s in SOURCES}
            top = max(parts, key=parts.get)
            tops.append(f"{label(c)} {top} ({sig(parts[top])} of {sig(runs[ALL][title])} µrad)")
            if (ratio := quadrature_ratio(runs, title)) is not None:
                ratios[c] = ratio
        out.append(f"Largest contribution to the {name}: " + ", ".join(tops) + ".")
        if ratios:
            lo, hi = QUADRATURE_BAND
            add = [label(c) for c, r in ratios.items() if lo <= r <= hi]
            interact = [label(c) for c, r in ratios.items() if not lo <= r <= hi]
            text = f"√(Σ c² + floor²) over the measured {name}: " + ", ".join(
                f"{label(c)} {r:.2f}" for c, r in ratios.items())
            verdicts = [f"the sources add about in quadrature ({lo:g} to {hi:g}) for "
                        f"{', '.join(add)}"] if add else []
            if interact:
                verdicts.append(f"they do not for {', '.join(interact)}: the sources interact "
                                "(a source's effect depends on the others being on)")
            out.append(f"{text}; {'; '.join(verdicts)}.")
    return out


def budget_json(budgets: Mapping[str, Mapping[str, Mapping[str, float] | None]]
                ) -> dict[str, Any]:
    """The JSON of one scenario's budget: per controller, each run's values, each source's
    contribution and the quadrature ratio, per metric."""
    out: dict[str, Any] = {}
    for c, runs in budgets.items():
        entry: dict[str, Any] = {"runs": dict(runs)}
        if all(v is not None for v in runs.values()):
            entry["contributions"] = {t: {s: contribution(runs[ALL][t], runs[s][t])
                                          for s in SOURCES} for t in METRICS}
            entry["quadrature_ratio"] = {t: quadrature_ratio(runs, t) for t in METRICS}
        out[c] = entry
    return out
