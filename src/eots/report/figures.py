"""Figures like the paper's: Fig. 3 (simulation) and Figs. 6–8 (experiments).

Each paper-like figure compares the proposed NFTSM with the AIBSM baseline (the paper's
blue and green curves): angle, |e| on a log axis (so the t = 0 transient and the
steady-state difference the claims are about both show), the drive voltage as a
per-window range (chattering signals would otherwise hide each other) and the friction
estimate's error F̂ − F; Fig. 3 adds F and F̂ as the paper's Fig. 3(d–f). A second
figure per scenario shows |e| of every controller, the ablations in their own panel.
Long signals are drawn as per-window envelopes (``WINDOWS`` windows per run, the window
stated on the axis). Angles in degrees; every line and band is labelled.
"""

from __future__ import annotations

import io
from collections.abc import Mapping, Sequence
from typing import Any

import matplotlib.pyplot as plt
import numpy as np
from matplotlib.mathtext import MathTextParser

from eots.control.registry import color as color_of
from eots.report.plotting import envelope, window_label
from eots.reproduction.paper import ENCODER_RESOLUTION_DEG
from eots.reproduction.plan import (
    ABLATIONS,
    COMPARED,
    CONTROLLER_LABELS,
    CONTROLLERS,
    PROPOSED,
    SCENARIO_BY_ID,
    PaperScenario,
)
from eots.sim.result import Result

DPI = 110
"""Figures are created at the DPI they are saved at, so the layout pass and the saved
drawing share one renderer and its text-size caches (issue 22 item 4)."""
PNG_COMPRESS_LEVEL = 3
"""zlib level of the PNGs: as small as the default 6 on these line plots, and faster."""
_MATHTEXT = MathTextParser("path")
"""One mathtext parser for every figure: the log axes' tick labels ($10^{-3}$, …) are
parsed once per process instead of once per figure (a renderer has its own parser)."""
LEGEND_LOC = "upper right"  # "best" costs ~1 s per figure on 60 000-sample signals
START_UP = 0.05
"""Sines: voltage and F̂ − F axes are scaled to t ≥ START_UP × duration (the start-up
transient is clipped, and the axis label says so)."""
STEP_BAND = 0.02
"""The 2 % settling band of a step, as a fraction of the travel."""


def figure_name(scenario: PaperScenario) -> str:
    """``fig3-sim-sine.png``, ``fig6-step.png``, … ."""
    return f"fig{scenario.figure.removeprefix('Fig. ')}-{scenario.id}.png"


def errors_name(scenario: PaperScenario) -> str:
    return f"errors-{scenario.id}.png"


def paper_title(scenario: PaperScenario, mode: str) -> str:
    """Figure and caption title: paper figure, scenario, loop and the controllers compared."""
    return (f"{scenario.figure} like: {scenario.experiment} — scenario '{scenario.id}' "
            f"({mode}): " + " vs ".join(CONTROLLER_LABELS[c] for c in COMPARED))


def errors_title(scenario: PaperScenario, mode: str) -> str:
    return (f"Tracking error |e| of every controller — scenario '{scenario.id}' ({mode}): "
            "baselines (top), ablations of NFTSM (bottom)")


def _with_missing(title: str, missing: list[str]) -> str:
    return title + (f"\nno curve for {', '.join(missing)}: run diverged" if missing else "")


def _label(controller: str) -> str:
    return CONTROLLER_LABELS.get(controller, controller)


def _subplots(*args, **kwargs):
    """``plt.subplots`` at ``DPI``, its renderer sharing ``_MATHTEXT``."""
    fig, axes = plt.subplots(*args, dpi=DPI, **kwargs)
    fig.canvas.get_renderer().mathtext_parser = _MATHTEXT
    return fig, axes


def _empty(title: str):
    fig, ax = _subplots(figsize=(8, 2))
    ax.text(0.5, 0.5, "every run of this scenario diverged", ha="center", va="center")
    ax.set_axis_off()
    fig.suptitle(title, fontsize=9)
    return fig


def _metric_note(scenario: PaperScenario, m: Mapping[str, Any] | None) -> str:
    """The run's headline numbers for its legend entry, with units."""
    if not m:
        return ""
    if scenario.is_step:
        settle = m.get("settling_time_s")
        return (f": 2 % settling {settle:.3g} s" if settle is not None else ": not settled") \
            + f", steady |e| {m['steady_state_error_deg']:.2g}°"
    return f": RMS {m['rms_error_deg']:.2g}°, max {m['max_error_deg']:.2g}°"


def _abs_error_panel(ax, scenario: PaperScenario, results: Mapping[str, Result],
                     metrics: Mapping[str, Mapping[str, Any] | None]) -> None:
    """max |e| per window on a log axis, one line per run, the reference bands labelled."""
    floor, peak, window = np.inf, 0.0, ""
    for controller, r in results.items():
        t, _, hi = envelope(r.t, np.degrees(np.abs(r.error)))
        window = window_label(r.t)
        ax.plot(t, hi, color=color_of(controller), lw=1.0,
                label=_label(controller) + _metric_note(scenario, metrics.get(controller)))
        positive = hi[hi > 0]
        if positive.size:
            floor, peak = min(floor, np.percentile(positive, 1)), max(peak, positive.max())
    ax.axhline(ENCODER_RESOLUTION_DEG, color="0.4", lw=0.8, ls=":",
               label=f"one encoder count ({ENCODER_RESOLUTION_DEG}°)")
    amplitude = next((m["reference_amplitude_deg"] for m in metrics.values() if m), None)
    if scenario.is_step and amplitude:
        band = STEP_BAND * amplitude
        ax.axhline(band, color="0.4", lw=0.8, ls="--",
                   label=f"2 % settling band ({band:.2g}°)")
    ax.set_yscale("log")
    if np.isfinite(floor):
        ax.set_ylim(min(floor, ENCODER_RESOLUTION_DEG) / 3, max(peak, 1e-2) * 3)
    ax.set_ylabel(f"|e| [deg]\nmax per {window}", fontsize=8)
    ax.grid(alpha=0.3)
    ax.legend(fontsize=7, loc=LEGEND_LOC, ncols=1)


def _range_panel(ax, results: Mapping[str, Result], values, ylabel: str,
                 *, symlog: float | None = None, clip_start: bool = False) -> None:
    """Per-window min–max band and mean of ``values(result)``, drawn back to front so the
    first controller (NFTSM) is on top; ``clip_start`` scales the axis to the run after
    its start-up (``START_UP``)."""
    window, low, high, start = "", np.inf, -np.inf, 0.0
    for z, (controller, r) in enumerate(reversed(list(results.items()))):
        t, lo, hi = envelope(r.t, values(r))
        _, mean, _ = envelope(r.t, values(r), reduce="mean")
        window = window_label(r.t)
        start = START_UP * float(r.t[-1]) if clip_start else 0.0
        late = t >= start
        low, high = min(low, lo[late].min()), max(high, hi[late].max())
        color = color_of(controller)
        ax.fill_between(t, lo, hi, color=color, alpha=0.3, lw=0, zorder=z,
                        label=f"{_label(controller)}: range per window")
        ax.plot(t, mean, color=color, lw=0.9, zorder=z + 0.5,
                label=f"{_label(controller)}: mean per window")
    if symlog is not None:
        ax.set_yscale("symlog", linthresh=symlog)
    if clip_start and np.isfinite(low) and high > low:
        pad = 0.08 * (high - low)
        ax.set_ylim(low - pad, high + pad)
        window += f"; axis for t ≥ {start:.2g} s"
    ax.set_ylabel(f"{ylabel}\nper {window}", fontsize=8)
    ax.grid(alpha=0.3)
    handles, labels = ax.get_legend_handles_labels()
    ax.legend(handles[::-1], labels[::-1], fontsize=7, loc=LEGEND_LOC, ncols=2)


def _angle_panel(ax, results: Mapping[str, Result]) -> None:
    first = next(iter(results.values()))
    ax.plot(first.t, np.degrees(first.yd), "k--", lw=1.0, label="reference yd")
    for controller, r in results.items():
        ax.plot(r.t, np.degrees(r.angle), color=color_of(controller), lw=1.0,
                label=_label(controller))
    ax.set_ylabel("angle [deg]", fontsize=8)
    ax.grid(alpha=0.3)
    ax.legend(fontsize=7, loc="lower right", ncols=3)


def _friction_panel(ax, results: Mapping[str, Result]) -> None:
    """Fig. 3(d–f): true friction F_f and the compensated estimate F̂ (axis clipped to the
    true friction's range so the start-up transient of F̂ does not hide it)."""
    limit = 0.0
    for controller, r in results.items():
        color = color_of(controller)
        ax.plot(r.t, r.friction, color=color, lw=1.0, label=f"{_label(controller)}: F (true)")
        ax.plot(r.t, r.friction_est, color=color, lw=1.0, ls="--",
                label=f"{_label(controller)}: $\\hat F$ (estimate)")
        limit = max(limit, float(np.abs(r.friction).max()))
    ax.set_ylim(-1.5 * limit, 1.5 * limit)
    ax.set_ylabel("friction [N m]\n(axis ±1.5 max|F|)", fontsize=8)
    ax.grid(alpha=0.3)
    ax.legend(fontsize=7, ncols=2, loc=LEGEND_LOC)


def paper_figure(scenario: PaperScenario, mode: str, results: Mapping[str, Result],
                 metrics: Mapping[str, Mapping[str, Any] | None] | None = None):
    """The paper-like figure of ``scenario`` for the ``COMPARED`` controllers present."""
    shown = {c: results[c] for c in COMPARED if c in results}
    title = _with_missing(paper_title(scenario, mode), [c for c in COMPARED if c not in results])
    if not shown:
        return _empty(title)
    fig3 = scenario.figure == "Fig. 3"
    rows = 5 if fig3 else 4
    fig, axes = _subplots(rows, 1, sharex=True, figsize=(9, 2.0 * rows + 0.9))
    _angle_panel(axes[0], shown)
    _abs_error_panel(axes[1], scenario, shown, metrics or {})
    clip = not scenario.is_step
    _range_panel(axes[2], shown, lambda r: r.voltage, "drive voltage U [V]", clip_start=clip)
    if fig3:
        _friction_panel(axes[3], shown)
    _range_panel(axes[-1], shown, lambda r: r.friction_est - r.friction,
                 r"$\hat F - F$ (estimate − true) [N m]", symlog=1.0 if scenario.is_step else None,
                 clip_start=clip)
    axes[-1].set_xlabel("time [s]")
    fig.suptitle(title, fontsize=9)
    fig.tight_layout()
    return fig


def errors_figure(scenario: PaperScenario, mode: str, results: Mapping[str, Result],
                  metrics: Mapping[str, Mapping[str, Any] | None] | None = None):
    """|e| of every controller that ran: NFTSM, AIBSM and PID on top; NFTSM and its
    ablations below (their errors are up to 1000× larger and would flatten the others)."""
    missing = [c for c in CONTROLLER_LABELS if c not in results]
    title = _with_missing(errors_title(scenario, mode), missing)
    if not results:
        return _empty(title)
    groups = ([c for c in results if c not in ABLATIONS],
              [c for c in results if c in ABLATIONS or c == PROPOSED])
    groups = [g for g in groups if g]
    fig, axes = _subplots(len(groups), 1, sharex=True, figsize=(9, 2.6 * len(groups) + 0.9),
                          squeeze=False)
    for ax, group in zip(axes[:, 0], groups, strict=True):
        _abs_error_panel(ax, scenario, {c: results[c] for c in group}, metrics or {})
    axes[-1, 0].set_xlabel("time [s]")
    fig.suptitle(title, fontsize=9)
    fig.tight_layout()
    return fig


def png(fig) -> bytes:
    """``fig`` as PNG bytes at ``DPI``; closes the figure."""
    buffer = io.BytesIO()
    fig.savefig(buffer, format="png", dpi=DPI,
                pil_kwargs={"compress_level": PNG_COMPRESS_LEVEL})
    plt.close(fig)
    return buffer.getvalue()


KINDS = {"paper": (figure_name, paper_figure, paper_title, COMPARED),
         "errors": (errors_name, errors_figure, errors_title, tuple(CONTROLLER_LABELS))}
"""The two figures of a scenario: file name, builder, caption title and the controllers
whose runs it draws."""


def scenario_png(scenario_id: str, mode: str, kind: str, runs: Sequence[Any]) -> bytes:
    """The ``kind`` figure of a scenario from its runs (``Outcome``s, in any order: the
    curves, legends and panels follow ``CONTROLLERS``) as PNG bytes. Module level, so a
    worker process of ``eots reproduce`` can draw it."""
    runs = sorted(runs, key=lambda o: CONTROLLERS.index(o.controller))
    results = {o.controller: o.result for o in runs if o.ok}
    metrics = {o.controller: o.metrics if o.ok else None for o in runs}
    _, build, _, _ = KINDS[kind]
    return png(build(SCENARIO_BY_ID[scenario_id], mode, results, metrics))
