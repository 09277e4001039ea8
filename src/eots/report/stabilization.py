"""The two-axis stabilisation page (``eots report stabilization``; issue 8 item 5).

Runs each two-axis scenario (``stab-ship``, ``stab-vehicle``, ``track-ship``) with every
controller its gains family holds, the same law on both axes, in a process pool of at most
the CPU count, and measures each run with :func:`eots.analysis.metrics.summary` (exposure
jitter first, then jitter and drift, LOS error, isolation, voltage; docs/gimbal.md §7) and
its jitter budget (:mod:`eots.report.stabilization_budget`, §7a). Writes into the output folder
``stabilization.md`` (figures linked), ``stabilization.html`` (figures embedded),
``stabilization.json`` (every run's metrics and each scenario's assumptions) and, per
scenario, ``figures/<scenario>-los.png`` (the LOS error), ``figures/<scenario>-psd.png``
(its Welch PSD, log–log) and ``figures/<scenario>-rate.png`` (LOS rate against the
locked-gimbal rate about the elevation LOS axis).
"""

from __future__ import annotations

import base64
import datetime as dt
import math
import multiprocessing
import os
import time
import warnings
from collections.abc import Callable, Sequence
from concurrent.futures import as_completed
from dataclasses import dataclass, field
from importlib.metadata import version
from pathlib import Path
from typing import Any

import numpy as np

from eots.analysis.gimbal_metrics import TRANSIENT_S
from eots.analysis.jitter import CORNER_HZ
from eots.analysis.los import EXCITED_FRACTION
from eots.analysis.metrics import summary
from eots.config.gimbal_scenario import GimbalScenario
from eots.config.presets import ConfigError, family_kinds, load_scenario, scenario_family
from eots.io.jsonout import dumps_finite
from eots.parallel import process_pool
from eots.report import stabilization_budget as budget
from eots.report import stabilization_figures as figures
from eots.report.plotting import window_label
from eots.report.stabilization_assumptions import assumption_rows
from eots.report.stabilization_templates import (
    BUDGET_INTRO,
    HTML,
    INTRO,
    LEAD_EXPOSURE,
    MARGINS_INTRO,
    MARKDOWN,
    findings,
    label,
    overall,
    render,
    sig,
)
from eots.sim.simulate import simulate

SCENARIOS = ("stab-ship", "stab-vehicle", "track-ship")
QUICK_DURATION_S = 10.0
"""``--quick`` shortens every run to this (or less): same outputs, short signals."""
REJECTION_HZ = (0.1, 50.0, 12)
"""The rejection curve's sweep: (lowest, highest, points), log-spaced."""
QUICK_REJECTION_HZ = (1.0, 50.0, 5)
REJECTION_AMPLITUDE = math.radians(1.0)
"""The rejection curve's base-rate amplitude: 1 °/s (the curve of a loop with friction
depends on it)."""
RATE_AXIS = "el"
"""The LOS axis of the rate figure: elevation, which carries the ships' pitch and the
vehicle's largest base rate (docs/assumptions.md, base motion)."""
FIGURE_SIGNALS = ("t", "los_el", "los_xel", f"los_rate_{RATE_AXIS}",
                  f"locked_rate_{RATE_AXIS}")
#: table columns: (header, path of the value in summary()); jitter first
COLUMNS = (
    *((f"{x} jitter {a} [µrad]", ("jitter_urad", "exposure", x, a))
      for x in ("10 ms", "33 ms") for a in ("el", "xel")),
    (f"jitter >{CORNER_HZ:g} Hz total [µrad]", ("jitter_urad", "total")),
    (f"drift <{CORNER_HZ:g} Hz total [µrad]", ("drift_urad", "total")),
    ("RMS total [µrad]", ("los_rms_urad", "total")),
    ("peak total [µrad]", ("los_peak_urad", "total")),
    ("isolation el [dB]", ("isolation_db", "el")), ("isolation xel [dB]", ("isolation_db", "xel")),
    ("axis error az RMS [µrad]", ("rms_error_urad_az",)),
    ("axis error el RMS [µrad]", ("rms_error_urad_el",)),
    ("RMS U az [V]", ("rms_control_V_az",)), ("RMS U el [V]", ("rms_control_V_el",)),
)
HEADER = ["controller", *(h for h, _ in COLUMNS)]
TITLE = "Two-axis LOS stabilisation: jitter, drift and their budget per controller"


def default_controllers(scenarios: Sequence[str] = SCENARIOS) -> tuple[str, ...]:
    """Every kind the scenarios' gains families hold gains for, in the families' order."""
    kinds: dict[str, None] = {}
    for sid in scenarios:
        if (family := scenario_family(sid)) is not None:
            kinds |= dict.fromkeys(family_kinds(family))
    return tuple(kinds)


@dataclass(frozen=True)
class Plan:
    """What the page runs; ``jobs`` ``None``: one worker per core, at most one per run;
    ``budget``: also run each case without each error source (7 more runs per case);
    ``rejection``: also sweep each case's base-motion rejection curve per LOS axis."""

    scenarios: tuple[str, ...] = SCENARIOS
    controllers: tuple[str, ...] = field(default_factory=default_controllers)
    quick: bool = False
    jobs: int | None = None
    budget: bool = True
    rejection: bool = True

    def pairs(self) -> list[tuple[str, str]]:
        return [(s, c) for s in self.scenarios for c in self.controllers]

    def workers(self) -> int:
        return self.jobs or min(os.cpu_count() or 1, len(self.pairs()))


@dataclass
class Case:
    """One run: its summary() (or why it diverged), the signals the figures draw and its
    jitter budget (:func:`~eots.report.stabilization_budget.budget_runs`; empty if not
    asked for or if the run diverged)."""

    scenario: str
    controller: str
    status: str  # "ok" | "diverged"
    metrics: dict[str, Any] = field(default_factory=dict)
    message: str = ""
    signals: dict[str, np.ndarray] = field(default_factory=dict)
    warnings: list[str] = field(default_factory=list)
    elapsed_s: float = 0.0
    budget: dict[str, dict[str, float] | None] = field(default_factory=dict)
    rejection: dict[str, dict[str, Any]] = field(default_factory=dict)
    margins: dict[str, dict[str, dict]] = field(default_factory=dict)

    @property
    def ok(self) -> bool:
        return self.status == "ok"


@dataclass
class Page:
    """What :func:`build` wrote and ran."""

    files: list[Path]
    cases: list[Case]
    elapsed_s: float


def load(scenario_id: str, controller: str, quick: bool = False) -> GimbalScenario:
    """The preset two-axis scenario for ``controller``, shortened to
    :data:`QUICK_DURATION_S` if ``quick``."""
    scenario = load_scenario(scenario_id, controller)
    if not isinstance(scenario, GimbalScenario):
        raise ConfigError(f"scenario {scenario_id!r} is a single-axis scenario; the "
                          "stabilization page runs two-axis ([[axes]]) scenarios")
    if quick and scenario.duration > QUICK_DURATION_S:
        scenario = GimbalScenario.model_validate(scenario.model_dump()
                                                 | {"duration": QUICK_DURATION_S})
    return scenario


def rejection_curves(scenario: GimbalScenario, quick: bool = False) -> dict[str, dict]:
    """Per LOS axis, the isolation against the base rate that moves that axis most at the
    initial angles (:func:`eots.analysis.freqresp.isolation.isolation_response`, quiet
    background, :data:`REJECTION_AMPLITUDE`)."""
    from eots.analysis.freqresp import log_frequencies
    from eots.analysis.freqresp.excitation import BASE_INPUTS, LOS_OUTPUTS
    from eots.analysis.freqresp.isolation import isolation_response, locked_share

    low, high, points = QUICK_REJECTION_HZ if quick else REJECTION_HZ
    frequencies = log_frequencies(low, high, points)
    curves = {}
    for output, axis in LOS_OUTPUTS.items():
        source = max(BASE_INPUTS, key=lambda i: locked_share(scenario, i, output))
        r = isolation_response(scenario, input=source, output=output,
                               frequencies=frequencies, amplitudes=[REJECTION_AMPLITUDE])[0]
        d = r.to_dict()
        curves[axis] = {"input": source, "frequency_hz": d["frequency_hz"],
                        "isolation_db": d["isolation_db"],
                        "harmonic_distortion": d["harmonic_distortion"],
                        "settled": d["settled"], "failures": d["failures"]}
    return curves


def run_case(scenario_id: str, controller: str, quick: bool = False,
             with_budget: bool = False, with_rejection: bool = False) -> Case:
    """Simulate one scenario with one controller and measure it, with its jitter budget
    if ``with_budget`` and its rejection curves if ``with_rejection`` (a diverged run is
    kept, with the engine's message, and has no metrics)."""
    start = time.perf_counter()
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        scenario = load(scenario_id, controller, quick)
        result = simulate(scenario, throw=False)
        if result.success:
            from eots.interop.axis_margins import scenario_margins

            metrics = summary(result)
            case = Case(scenario_id, controller, "ok", metrics=metrics,
                        signals={k: result.signals[k] for k in FIGURE_SIGNALS},
                        budget=budget.budget_runs(scenario, metrics) if with_budget else {},
                        rejection=rejection_curves(scenario, quick) if with_rejection
                        else {}, margins=scenario_margins(scenario))
        else:
            case = Case(scenario_id, controller, "diverged", message=result.message)
    case.warnings = sorted({f"{w.category.__name__}: {w.message}" for w in caught})
    case.elapsed_s = time.perf_counter() - start
    return case


def run_all(plan: Plan, on_done: Callable[[Case], None] | None = None) -> list[Case]:
    """Every (scenario, controller) run of ``plan``, in its order. With more than one
    worker, the first run goes alone, so that the two-axis engine (the same for every
    controller) is compiled once into numba's cache rather than by every worker; each
    controller then adds only its law's adapter."""
    pairs, jobs = plan.pairs(), plan.workers()
    flags = (plan.quick, plan.budget, plan.rejection)
    done: dict[tuple[str, str], Case] = {}

    def finish(case: Case) -> None:
        done[(case.scenario, case.controller)] = case
        if on_done is not None:
            on_done(case)

    if jobs == 1:
        for s, c in pairs:
            finish(run_case(s, c, *flags))
    else:
        with process_pool(jobs, mp_context=multiprocessing.get_context("spawn")) as pool:
            finish(pool.submit(run_case, *pairs[0], *flags).result())
            futures = [pool.submit(run_case, s, c, *flags) for s, c in pairs
                       if (s, c) not in done]
            for future in as_completed(futures):
                finish(future.result())
    return [done[p] for p in pairs]


def cell(metrics: dict[str, Any], path: Sequence[str]) -> str:
    """A table cell: the metric at ``path``, 4 significant digits, ``—`` if undefined."""
    value: Any = metrics
    for key in path:
        value = value[key]
    return "—" if value is None else sig(value, 4)


def table_rows(cases: Sequence[Case]) -> list[list[str]]:
    return [[label(c.controller), *(cell(c.metrics, p) for _, p in COLUMNS)] if c.ok
            else [label(c.controller), "diverged", *("—" for _ in COLUMNS[1:])]
            for c in cases]


def purpose(scenario: GimbalScenario) -> str:
    """"hold the LOS still" or "follow a moving target", from the references."""
    still = all(a.reference.kind == "step" and a.reference.amplitude == 0
                and a.reference.initial == 0 for a in scenario.axes)
    return ("hold the line of sight still in inertial space" if still
            else "follow a target moving in inertial space")


def build(out: Path, plan: Plan = Plan(), *, command: str = "eots report stabilization",
          progress: Callable[[str], None] | None = None) -> Page:
    """Run, draw and write the page into ``out`` (created if needed)."""
    start = time.perf_counter()
    say = progress or (lambda _: None)
    (out / "figures").mkdir(parents=True, exist_ok=True)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")  # each run records its own warnings
        presets = {s: load(s, plan.controllers[0], plan.quick) for s in plan.scenarios}
        full = {s: load(s, plan.controllers[0]).duration for s in plan.scenarios}
    say(f"{len(plan.pairs())} runs on {plan.workers()} worker(s) (the first run compiles "
        "the two-axis engine)")
    cases = run_all(plan, on_done=lambda c: say(
        f"{c.scenario} / {c.controller}: {c.status} ({c.elapsed_s:.1f} s)"))
    sections, data = [], {}
    for sid in plan.scenarios:
        mine = [c for c in cases if c.scenario == sid]
        sc = presets[sid]
        quick_from = full[sid] if sc.duration < full[sid] else None
        rows = assumption_rows(sid, sc, quick_from)
        section = {
            "id": sid, "purpose": purpose(sc), "rows": table_rows(mine),
            "findings": findings({c.controller: c.metrics for c in mine if c.ok},
                                 {c.controller: c.message for c in mine if not c.ok},
                                 sc.rig.drive_limit if sc.rig.mode == "rig" else None),
            "figures": _figures(out, sid, mine), "assumptions": rows,
            "warnings": sorted({w for c in mine for w in c.warnings}),
            "budget": _budget_tables(mine),
            "margins": _margin_rows(mine),
            "budget_findings": budget.findings({c.controller: c.budget for c in mine
                                                if c.budget}),
        }
        sections.append(section)
        data[sid] = {
            "duration_s": sc.duration, "assumptions": dict(rows),
            "runs": {c.controller: {"status": c.status, "message": c.message,
                                    "metrics": c.metrics, "warnings": c.warnings,
                                    "elapsed_s": round(c.elapsed_s, 3)} for c in mine},
            "budget": budget.budget_json({c.controller: c.budget for c in mine if c.budget}),
            "rejection": {c.controller: c.rejection for c in mine if c.rejection},
            "loop_margins": {c.controller: c.margins for c in mine if c.margins},
        }
    best = {s["id"]: _best(cases, s["id"]) for s in sections}
    elapsed = time.perf_counter() - start
    context = {"title": TITLE, "command": command, "version": version("eots"),
               "date": dt.date.today().isoformat(), "elapsed": elapsed,
               "intro": INTRO.format(transient=TRANSIENT_S, corner=CORNER_HZ,
                                     excited=EXCITED_FRACTION * 100),
               "overall": overall(best),
               "budget_intro": BUDGET_INTRO.format(sources=", ".join(budget.SOURCES)),
               "margins_intro": MARGINS_INTRO,
               "header": HEADER, "margin_header": MARGIN_HEADER, "scenarios": sections}
    files = [out / "stabilization.md", out / "stabilization.html", out / "stabilization.json"]
    files[0].write_text(render(MARKDOWN, context, html=False))
    for s in sections:
        for f in s["figures"]:
            f["base64"] = base64.b64encode((out / f["path"]).read_bytes()).decode()
    files[1].write_text(render(HTML, context, html=True))
    meta = {"command": command, "eots_version": version("eots"), "quick": plan.quick,
            "quick_duration_s": QUICK_DURATION_S if plan.quick else None,
            "jobs": plan.workers(), "elapsed_s": round(elapsed, 2),
            "date": dt.datetime.now(dt.UTC).isoformat(timespec="seconds"),
            "table_columns": {h: list(p) for h, p in COLUMNS},
            "budget_sources": list(budget.SOURCES), "budget_metrics": {
                t: list(p) for t, p in budget.METRICS.items()} if plan.budget else {}}
    files[2].write_text(dumps_finite({"meta": meta, "scenarios": data}, non_finite="null",
                                     indent=1) + "\n")
    say("page written")
    figure_files = [out / f["path"] for s in sections for f in s["figures"]]
    return Page(files + figure_files, cases, time.perf_counter() - start)


MARGIN_HEADER = ["controller", "axis", "rig crossover [Hz]", "rig phase margin [°]",
                 "rig gain margin [dB]", "rig gain-reduction margin [dB]",
                 "ideal crossover [Hz]", "ideal phase margin [°]", "note"]


def _margin_rows(cases: Sequence[Case]) -> list[list[str]]:
    """The loop-margin table (:func:`eots.interop.axis_margins.axis_margins`): a row per
    controller and gimbal axis; — where a margin is undefined."""
    def num(x: float | None) -> str:
        return "—" if x is None else sig(x, 3)

    rows = []
    for c in cases:
        for axis, models in c.margins.items():
            rig, ideal = models.get("rig", {}), models["ideal"]
            rows.append([label(c.controller), axis,
                         *(num(rig.get(k)) for k in ("crossover_hz", "phase_margin_deg",
                                                     "gain_margin_db",
                                                     "gain_reduction_margin_db")),
                         num(ideal["crossover_hz"]), num(ideal["phase_margin_deg"]),
                         rig.get("note") or ideal["note"] or ""])
    return rows


def _budget_tables(cases: Sequence[Case]) -> list[dict[str, Any]]:
    """One budget table per metric of :data:`~eots.report.stabilization_budget.METRICS`
    (none if the budget was not run)."""
    budgets = {c.controller: c.budget for c in cases if c.budget}
    if not budgets:
        return []
    return [dict(zip(("title", "header", "rows"), (title, *budget.table(budgets, title)),
                     strict=True)) for title in budget.METRICS]


def _rejection_figure(out: Path, scenario: str, cases: Sequence[Case],
                      labels: dict[str, str], note: str) -> list[dict[str, str]]:
    curves = {c.controller: c.rejection for c in cases if c.rejection}
    if not curves:
        return []
    path = f"figures/{scenario}-rejection.png"
    figures.save(figures.rejection_figure(
        f"{scenario}: base-motion rejection, one base rate of "
        f"{math.degrees(REJECTION_AMPLITUDE):g} °/s at a time{note}", curves, labels),
        out / path)
    return [{"path": path, "caption": (
        f"{scenario}: isolation of the LOS in elevation and cross-elevation against a sine "
        f"base rate of {math.degrees(REJECTION_AMPLITUDE):g} °/s about the base axis that "
        "moves it most (named above each panel), the other base rates off, the references "
        "held and "
        "only the constant disturbance kept; measured per frequency by a sine stream "
        "(docs/frequency.md §9). Higher is better; 0 dB is a locked gimbal; hollow points "
        "did not settle.")}]


def _best(cases: Sequence[Case], scenario: str) -> str | None:
    """The controller of the lowest total exposure jitter at :data:`LEAD_EXPOSURE`."""
    ok = [c for c in cases if c.scenario == scenario and c.ok]
    return min(ok, key=lambda c: c.metrics["jitter_urad"]["exposure"][LEAD_EXPOSURE]["total"]
               ).controller if ok else None


def _figures(out: Path, scenario: str, cases: Sequence[Case]) -> list[dict[str, str]]:
    traces = {c.controller: c.signals for c in cases if c.ok}
    labels = {c.controller: label(c.controller) for c in cases}
    missing = [label(c.controller) for c in cases if not c.ok]
    note = f"; no curve for {', '.join(missing)} (diverged)" if missing else ""
    los = f"figures/{scenario}-los.png"
    figures.save(figures.los_error_figure(
        f"{scenario}: |LOS error| per axis (log scale){note}", traces, labels, TRANSIENT_S),
        out / los)
    psd = f"figures/{scenario}-psd.png"
    figures.save(figures.psd_figure(
        f"{scenario}: LOS error PSD per axis (Welch, log–log){note}", traces, labels,
        TRANSIENT_S, CORNER_HZ), out / psd)
    iso = {c.controller: c.metrics["isolation_db"][RATE_AXIS] for c in cases if c.ok}
    rate_labels = {c: f"{labels[c]}, isolation {v:.3g} dB" if v is not None
                   else f"{labels[c]}, isolation —" for c, v in iso.items()}
    spread = figures.locked_rate_spread(traces, RATE_AXIS)
    t = next(iter(traces.values()))["t"] if traces else None
    window = window_label(t, figures.window_count(t)) if t is not None else "window"
    rate = f"figures/{scenario}-rate.png"
    figures.save(figures.rate_figure(
        f"{scenario}: LOS {RATE_AXIS} rate against the locked-gimbal rate{note}", traces,
        labels, RATE_AXIS, TRANSIENT_S, rate_labels), out / rate)
    rejection = _rejection_figure(out, scenario, cases, labels, note)
    return [
        {"path": los, "caption": f"{scenario}: |LOS error| in elevation and cross-elevation "
                                 "of each controller, µrad on a log scale: its peak in "
                                 f"each {window}."},
        {"path": psd, "caption": f"{scenario}: one-sided Welch PSD of the LOS error in "
                                 "elevation and cross-elevation of each controller, "
                                 f"µrad²/Hz, after the first {TRANSIENT_S:g} s; below the "
                                 f"dashed line at {CORNER_HZ:g} Hz its power is drift, above "
                                 "it jitter."},
        {"path": rate, "caption": f"{scenario}: top, the rate about the LOS {RATE_AXIS} axis "
                                  "the locked gimbal would see (base rate; the runs' locked "
                                  f"rates differ by at most {spread * 1e3:.2g} mrad/s); "
                                  "bottom, the LOS inertial rate of each controller, with "
                                  "its isolation."},
        *rejection,
    ]
