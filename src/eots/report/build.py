"""``reproduce(out)``: run the paper's scenarios × controllers, write metrics, figures and
the report (issue 4 item 4). One call regenerates every figure and table of the report.

Outputs in ``out``: ``metrics.json``, ``metrics.csv``, ``report.md`` (figures linked
from ``figures/``), ``report.html`` (figures embedded) and ``figures/*.png``.
"""

from __future__ import annotations

import base64
import datetime as dt
import functools
import os
import re
import subprocess
import time
import warnings
from collections.abc import Callable, Sequence
from dataclasses import dataclass
from importlib.metadata import version
from pathlib import Path
from typing import Any

from eots.config.presets import load_scenario, tuning_info
from eots.config.scenario import Scenario
from eots.report import assumptions, explain, figures, tables, templates
from eots.reproduction.collect import (
    metrics_by_scenario,
    metrics_document,
    metrics_frame,
    write_metrics,
)
from eots.reproduction.plan import (
    CONTROLLERS,
    PROPOSED,
    QUICK_DURATION_S,
    SCENARIO_BY_ID,
    SCENARIOS,
    PaperScenario,
)
from eots.reproduction.runner import FollowUp, Outcome, run_matrix
from eots.reproduction.scorecard import Score, scorecard
from eots.reproduction.scorecard import headline as scorecard_headline
from eots.reproduction.verdicts import MARGIN, METRIC_NAMES, TOLERANCE, Verdict, evaluate_all

PAPER = ("Yue et al., \"A Finite-Time Robust Adaptive Sliding Mode Control for "
         "Electro-Optical Targeting System With Friction Compensation\", IEEE Access 2019")
Progress = Callable[[str, int, int], None]
"""Called as (what just finished, steps done, total steps)."""


@dataclass
class Reproduction:
    """What ``reproduce`` wrote and found."""

    out: Path
    files: list[Path]
    outcomes: list[Outcome]
    verdicts: list[Verdict]
    elapsed_s: float


def total_steps() -> int:
    """Runs + figures + report, the length of the progress bar."""
    return len(SCENARIOS) * (len(CONTROLLERS) + 2) + 1


def reproduce(out: Path, *, quick: bool = False, jobs: int | None = None,
              progress: Progress | None = None) -> Reproduction:
    """Run everything and write the outputs into ``out`` (created if needed)."""
    start = time.perf_counter()
    jobs = jobs or min(os.cpu_count() or 1, len(SCENARIOS) * len(CONTROLLERS))
    out.mkdir(parents=True, exist_ok=True)
    (out / "figures").mkdir(exist_ok=True)
    total, done = total_steps(), 0

    def step(what: str) -> None:
        nonlocal done
        done += 1
        if progress is not None:
            progress(what, done, total)

    presets = _load_presets()
    modes = {sid: sc.rig.mode for sid, sc in presets.items()}
    pairs = [(s.id, c) for s in SCENARIOS for c in CONTROLLERS]
    ran: dict[str, list[Outcome]] = {}
    drawn: dict[tuple[str, str], dict[str, str]] = {}
    last_run = [start]

    def finished(outcome: Outcome) -> list[FollowUp]:
        # a scenario's two figures are drawn in the pool as soon as its last run is in,
        # beside the other scenarios' runs
        step(f"{outcome.scenario} / {outcome.controller}: {outcome.status}")
        runs = ran.setdefault(outcome.scenario, [])
        runs.append(outcome)
        if len(runs) < len(CONTROLLERS):
            return []
        scenario = SCENARIO_BY_ID[outcome.scenario]
        last_run[0] = time.perf_counter()
        return [(figures.scenario_png,
                 (scenario.id, modes[scenario.id], kind,
                  [o for o in runs if o.controller in figures.KINDS[kind][3]]),
                 functools.partial(_write_figure, out, scenario, modes[scenario.id], kind,
                                   drawn, step))
                for kind in figures.KINDS]

    outcomes = run_matrix(pairs, quick=quick, jobs=jobs, modes=modes, on_done=finished)
    # every figure is in: its follow-up ran before the pool closed
    metrics = metrics_by_scenario(outcomes)
    verdicts = evaluate_all(metrics, modes)
    figure_entries = [drawn[(s.id, kind)] for s in SCENARIOS for kind in figures.KINDS]
    elapsed = time.perf_counter() - start
    # runs_s: until the last scenario's runs were in (figures of the others drawn
    # meanwhile); figures_s: the rest, the figures of the last scenarios
    phases = {"runs_s": round(last_run[0] - start, 2),
              "figures_s": round(elapsed - (last_run[0] - start), 2)}
    meta = {"eots_version": version("eots"), "commit": _commit(), "quick": quick,
            "quick_duration_s": QUICK_DURATION_S if quick else None, "jobs": jobs,
            "elapsed_s": round(elapsed, 2), "phases": phases,
            "date": dt.datetime.now(dt.UTC).isoformat(timespec="seconds"),
            "margin": MARGIN, "tolerance": TOLERANCE, "modes": modes,
            "runs": {f"{o.scenario}/{o.controller}": round(o.elapsed_s, 3) for o in outcomes}}
    files = write_metrics(out, metrics_document(outcomes, modes, verdicts, meta),
                          metrics_frame(outcomes, modes))
    context = _context(presets, outcomes, metrics, verdicts, figure_entries, meta)
    (out / "report.md").write_text(templates.render_markdown(context))
    (out / "report.html").write_text(templates.render_html(context))
    step("report")
    files += [out / "report.md", out / "report.html", *(out / f["path"] for f in figure_entries)]
    return Reproduction(out, files, outcomes, verdicts, time.perf_counter() - start)


def _load_presets() -> dict[str, Scenario]:
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")  # each run records its own warnings
        return {s.id: load_scenario(s.id, PROPOSED) for s in SCENARIOS}


def _commit() -> str | None:
    try:
        done = subprocess.run(["git", "rev-parse", "--short", "HEAD"], capture_output=True,
                              text=True, cwd=Path(__file__).parent, timeout=5, check=True)
    except (OSError, subprocess.SubprocessError):
        return None
    return done.stdout.strip() or None


def _write_figure(out: Path, scenario: PaperScenario, mode: str, kind: str,
                  drawn: dict[tuple[str, str], dict[str, str]], step: Callable[[str], None],
                  data: bytes) -> None:
    """Write the PNG ``data`` of one figure and keep its report entry in ``drawn``."""
    name_of, _, title, _ = figures.KINDS[kind]
    name = name_of(scenario)
    (out / "figures" / name).write_bytes(data)
    drawn[(scenario.id, kind)] = {"path": f"figures/{name}", "caption": title(scenario, mode),
                                  "base64": base64.b64encode(data).decode("ascii")}
    step(f"figure {name}")


def headline(metrics, modes: dict[str, str]) -> str:
    """NFTSM against AIBSM on every error metric of each scenario (issue 9 item 4)."""
    return scorecard_headline(scorecard(metrics, modes))


def summary_rows(verdicts: Sequence[Verdict]) -> list[list[str]]:
    """The summary table: claim, verdict (with its reading) and the short numbers."""
    return [[v.claim, v.verdict + (f" ({v.reading})" if v.reading else ""),
             "; ".join(f"{c.scenario} {'✓' if c.holds else '✗'} {c.short}" for c in v.checks)]
            for v in verdicts]


def scorecard_table(scores: Sequence[Score]) -> dict:
    return {"header": ["scenario", "loop", "NFTSM vs AIBSM", "NFTSM better on",
                       "NFTSM worse on", "within 5 %", "NFTSM vs AIBSM, each metric"],
            "rows": [[s.scenario, s.mode, s.outcome,
                      *(", ".join(METRIC_NAMES[m] for m in k) or "—"
                        for k in (s.better, s.worse, s.even)),
                      "; ".join(s.numbers)] for s in scores]}


SCENARIO_PREFIX = re.compile(r"scenario '[^']*': ")


def distinct_warnings(outcomes: Sequence[Outcome]) -> list[dict[str, Any]]:
    """Each distinct warning once (the scenario name taken out of its text), with the
    scenarios and the number of runs that raised it."""
    seen: dict[str, dict[str, Any]] = {}
    for o in outcomes:
        for w in o.warnings:
            entry = seen.setdefault(SCENARIO_PREFIX.sub("", w),
                                    {"scenarios": [], "runs": 0})
            entry["runs"] += 1
            if o.scenario not in entry["scenarios"]:
                entry["scenarios"].append(o.scenario)
    return [{"message": m, "count": e["runs"], "scenarios": ", ".join(e["scenarios"])}
            for m, e in sorted(seen.items())]


def _gains_caveat(families: Sequence[str]) -> str:
    untuned = [f"'{f}' ({tuning_info(f).get('status', 'no [tuning] table')})"
               for f in families
               if "untuned" in str(tuning_info(f).get("status", "untuned")).lower()]
    if not untuned:
        return ""
    return ("the gains of " + ", ".join(untuned) + " are not the result of the fair tuning "
            "procedure; the comparisons in these families may change once they are tuned.")


def _context(presets: dict[str, Scenario], outcomes: Sequence[Outcome], metrics,
             verdicts: Sequence[Verdict], figure_entries, meta: dict[str, Any]) -> dict:
    families: dict[str, list[str]] = {}
    for sid in presets:
        families.setdefault(assumptions.gains_family(sid) or "(inline)", []).append(sid)
    amplitudes = {o.scenario: o.metrics["reference_amplitude_deg"] for o in outcomes if o.ok}
    return {
        "title": "eots reproduction of Yue et al. (IEEE Access 2019)",
        "paper": PAPER, "command": "eots reproduce" + (" --quick" if meta["quick"] else ""),
        "version": meta["eots_version"], "commit": meta["commit"], "date": meta["date"],
        "runs": len(outcomes), "elapsed_s": meta["elapsed_s"], "jobs": meta["jobs"],
        "quick": meta["quick"],
        "prose": templates.prose(margin=round(100 * MARGIN), tolerance=round(100 * TOLERANCE),
                                 quick_duration=QUICK_DURATION_S),
        "verdicts": verdicts, "headline": headline(metrics, meta["modes"]),
        "summary": {"header": ["claim", "verdict", "numbers per scenario (✓ holds, ✗ not)"],
                    "rows": summary_rows(verdicts)},
        "scorecard": scorecard_table(scorecard(metrics, meta["modes"])),
        "friction": explain.friction_paragraphs(outcomes),
        "friction_table": explain.peaks_table(outcomes),
        "gains_caveat": _gains_caveat([f for f in families if f != "(inline)"]),
        "paper_tables": [tables.step_table(metrics), tables.paper_table(metrics, "sine"),
                         tables.paper_table(metrics, "multisine")],
        "figures": figure_entries,
        "scenario_tables": [
            tables.scenario_table(metrics, s.id, CONTROLLERS)
            | {"figure": s.figure, "mode": presets[s.id].rig.mode,
               "amplitude": tables.fmt(amplitudes.get(s.id))} for s in SCENARIOS],
        "assumptions": tables.assumptions_table(
            [assumptions.rig_row(sc) for sc in presets.values()]),
        "gains": [{"family": f, "scenarios": sids,
                   "tuning": {"header": ["key", "value"], "rows": assumptions.tuning_rows(f)},
                   "table": {"header": ["controller", "gains (SI)"],
                             "rows": assumptions.gains_rows(f)}}
                  for f, sids in families.items() if f != "(inline)"],
        "diverged": [o for o in outcomes if not o.ok],
        "warnings": distinct_warnings(outcomes),
    }
