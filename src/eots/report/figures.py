"""Figures like the paper's: Fig. 3 (simulation) and Figs. 6–8 (experiments).

Fig. 3: angle, error, rate, control, friction vs observed friction. Figs. 6–8: angle,
error, control. Each compares the proposed NFTSM with the AIBSM baseline (the paper's
blue and green curves); a second figure per scenario shows the error of every
controller. Angles in degrees. A step's error axis is symmetric-log (linear within one
encoder count, 0.01°, shaded) so the 20° transient and the steady state both show.
"""

from __future__ import annotations

from collections.abc import Mapping
from pathlib import Path

import matplotlib.pyplot as plt

from eots.report.plotting import plot_signals
from eots.reproduction.paper import ENCODER_RESOLUTION_DEG
from eots.reproduction.plan import COMPARED, CONTROLLER_LABELS, PaperScenario
from eots.sim.result import Result

FIG3_SIGNALS = ("angle", "error", "rate", "voltage")
EXPERIMENT_SIGNALS = ("angle", "error", "voltage")
DPI = 110
LEGEND_LOC = "upper right"  # "best" costs ~1 s per figure on 60 000-sample signals


def figure_name(scenario: PaperScenario) -> str:
    """``fig3-sim-sine.png``, ``fig6-step.png``, … ."""
    return f"fig{scenario.figure.removeprefix('Fig. ')}-{scenario.id}.png"


def errors_name(scenario: PaperScenario) -> str:
    return f"errors-{scenario.id}.png"


def _title(scenario: PaperScenario, mode: str, missing: list[str], what: str = "") -> str:
    text = (what or f"{scenario.figure} like: {scenario.experiment}") + \
        f" — eots scenario '{scenario.id}' ({mode})"
    if missing:
        text += f"\nno curve for {', '.join(missing)}: run diverged"
    return text


def _labels(results: Mapping[str, Result]) -> list[str]:
    return [CONTROLLER_LABELS.get(c, c) for c in results]


def _empty(title: str):
    fig, ax = plt.subplots(figsize=(8, 2))
    ax.text(0.5, 0.5, "every run of this scenario diverged", ha="center", va="center")
    ax.set_axis_off()
    fig.suptitle(title, fontsize=9)
    return fig


def _log_error_axis(ax) -> None:
    ax.set_yscale("symlog", linthresh=ENCODER_RESOLUTION_DEG)
    ax.axhspan(-ENCODER_RESOLUTION_DEG, ENCODER_RESOLUTION_DEG, color="0.9", zorder=0)


def paper_figure(scenario: PaperScenario, mode: str, results: Mapping[str, Result]):
    """The paper-like figure of ``scenario`` for the ``COMPARED`` controllers present."""
    shown = {c: results[c] for c in COMPARED if c in results}
    missing = [c for c in COMPARED if c not in results]
    title = _title(scenario, mode, missing)
    if not shown:
        return _empty(title)
    fig3 = scenario.figure == "Fig. 3"
    signals = FIG3_SIGNALS if fig3 else EXPERIMENT_SIGNALS
    rows = len(signals) + fig3
    fig, axes = plt.subplots(rows, 1, sharex=True, figsize=(8, 1.9 * rows + 0.8),
                             squeeze=False)
    axes = axes[:, 0]
    plot_signals(list(shown.values()), signals, labels=_labels(shown), axes=axes[:len(signals)],
                 legend_loc="lower right" if scenario.is_step else LEGEND_LOC)
    if fig3:
        axes[len(signals) - 1].set_xlabel("")
        _friction_panel(axes[-1], shown)
    if scenario.is_step:
        _log_error_axis(axes[signals.index("error")])
    axes[-1].set_xlabel("time [s]")
    fig.suptitle(title, fontsize=9)
    fig.tight_layout()
    return fig


def _friction_panel(ax, results: Mapping[str, Result]) -> None:
    for i, (controller, r) in enumerate(results.items()):
        color = f"C{i}"
        name = CONTROLLER_LABELS.get(controller, controller)
        ax.plot(r.t, r.friction, color=color, lw=1.0, label=f"{name}: friction F_f")
        ax.plot(r.t, r.friction_est, color=color, lw=1.0, ls="--",
                label=f"{name}: observed F̂")
    ax.set_ylabel("friction [N m]", fontsize=8)
    ax.grid(alpha=0.3)
    ax.legend(fontsize=7, ncols=2, loc=LEGEND_LOC)


def errors_figure(scenario: PaperScenario, mode: str, results: Mapping[str, Result]):
    """The tracking error of every controller that ran (ablations and PID included)."""
    missing = [c for c in CONTROLLER_LABELS if c not in results]
    title = _title(scenario, mode, missing, "Tracking error of every controller")
    if not results:
        return _empty(title)
    fig = plot_signals(list(results.values()), ("error",), labels=_labels(results),
                       legend_loc=LEGEND_LOC)
    if scenario.is_step:
        _log_error_axis(fig.axes[0])
    fig.suptitle(title, fontsize=9)
    fig.set_size_inches(8, 3.6)
    fig.tight_layout()
    return fig


def save(fig, path: Path) -> Path:
    fig.savefig(path, dpi=DPI)
    plt.close(fig)
    return path
