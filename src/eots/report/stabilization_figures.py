"""Figures of the stabilisation page (docs/gimbal.md §4, §7).

Per scenario: the LOS error |err_el| and |err_xel| (G14) of each controller on a log
scale in µrad, drawn as its peak over short windows (:func:`eots.report.plotting.envelope`,
600 per run: the raw |e| dips to zero at every sign change and hides the level), the
start-up second (left out of the metrics) shaded; the LOS error's one-sided Welch PSD
per axis on a log–log axis (:func:`eots.analysis.jitter.los_psd`, after the start-up),
the drift/jitter corner marked; and the LOS inertial rate about one LOS axis against the
rate the locked gimbal would see there (the base rate about that axis, ``locked_rate_*``),
in mrad/s.
"""

from __future__ import annotations

from collections.abc import Mapping

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np

from eots.analysis.jitter import los_psd
from eots.analysis.los import URAD
from eots.report.plotting import WINDOWS, envelope

DPI = 110
LEGEND_LOC = "upper right"  # "best" is slow on 60 000-sample signals
#: the log axis spans this fraction of the largest peak up to it
LOG_FLOOR = 1e-3
#: the PSD's axis spans this many decades below its largest value
PSD_DECADES = 10
AXIS_NAMES = {"el": "elevation", "xel": "cross-elevation"}
Traces = Mapping[str, Mapping[str, np.ndarray]]
"""controller -> signals (``t``, ``los_el``, ``los_xel``, ``los_rate_*``, ``locked_rate_*``)."""


def _shade_startup(ax, transient_s: float, label: bool) -> None:
    ax.axvspan(0.0, transient_s, color="0.88", zorder=0,
               label=f"first {transient_s:g} s: start-up, not in the metrics" if label else None)


def window_count(t: np.ndarray) -> int:
    """About :data:`~eots.report.plotting.WINDOWS` windows of whole samples that leave
    out less than one window's samples at the end (``envelope`` drops the remainder)."""
    per = max(2, len(t) // WINDOWS)
    return max(1, len(t) // per)


def los_error_figure(title: str, traces: Traces, labels: Mapping[str, str],
                     transient_s: float):
    """|LOS error| per LOS axis (two panels), one line per controller: the peak over
    each window of :func:`envelope`, log µrad."""
    fig, axes = plt.subplots(2, 1, sharex=True, figsize=(9, 5.6))
    peak = max((float(np.max(np.abs(s[f"los_{a}"]))) for s in traces.values()
                for a in ("el", "xel")), default=0.0) * URAD
    for ax, axis in zip(axes, ("el", "xel"), strict=True):
        _shade_startup(ax, transient_s, axis == "el")
        for i, (controller, s) in enumerate(traces.items()):
            times, _, peaks = envelope(s["t"], np.abs(s[f"los_{axis}"]),
                                       window_count(s["t"]))
            ax.plot(times, peaks * URAD, lw=1.0, color=f"C{i}", label=labels[controller])
        ax.set_yscale("log")
        if peak > 0:
            ax.set_ylim(peak * LOG_FLOOR, peak * 2)
        ax.set_ylabel(f"peak |LOS error {axis}| [µrad]", fontsize=8)
        ax.set_title(f"{AXIS_NAMES[axis]} (err_{axis} > 0: LOS "
                     f"{'above' if axis == 'el' else 'right of'} the target)", fontsize=8)
        ax.grid(alpha=0.3, which="both")
    return _finish(fig, axes, traces, title, "time [s]")


def psd_figure(title: str, traces: Traces, labels: Mapping[str, str], transient_s: float,
               corner_hz: float):
    """The LOS error's Welch PSD per LOS axis (two panels, log–log, µrad²/Hz), one line
    per controller, from ``transient_s`` on; a dashed line at ``corner_hz``."""
    fig, axes = plt.subplots(2, 1, sharex=True, figsize=(9, 5.6))
    for ax, axis in zip(axes, ("el", "xel"), strict=True):
        top = 0.0
        for i, (controller, s) in enumerate(traces.items()):
            keep = s["t"] >= transient_s
            f, p = los_psd(s["t"][keep], s[f"los_{axis}"][keep])
            ax.loglog(f[1:], p[1:], lw=0.8, color=f"C{i}", label=labels[controller])
            top = max(top, float(p[1:].max()))
        if top > 0:
            ax.set_ylim(top * 10.0**-PSD_DECADES, top * 10)
        ax.axvline(corner_hz, color="k", ls="--", lw=0.8,
                   label=f"{corner_hz:g} Hz: drift below, jitter above" if axis == "el" else None)
        ax.set_ylabel(f"PSD of LOS error {axis} [µrad²/Hz]", fontsize=8)
        ax.set_title(AXIS_NAMES[axis], fontsize=8)
        ax.grid(alpha=0.3, which="both")
    return _finish(fig, axes, traces, title, "frequency [Hz]")


def _finish(fig, axes, traces: Traces, title: str, xlabel: str, loc: str = LEGEND_LOC):
    """The two-panel figures' common end: a note when every run diverged, the legend,
    the x label and the title."""
    if not traces:
        axes[0].text(0.5, 0.5, "every run of this scenario diverged", ha="center",
                     va="center", transform=axes[0].transAxes)
    axes[0].legend(fontsize=7, ncols=4, loc=loc)
    axes[-1].set_xlabel(xlabel)
    fig.suptitle(title, fontsize=9)
    fig.tight_layout()
    return fig


def locked_rate_spread(traces: Traces, axis: str) -> float:
    """Largest difference, rad/s, between the runs' locked-gimbal rates about ``axis``
    (they differ only through the gimbal angles each run reached)."""
    rates = [s[f"locked_rate_{axis}"] for s in traces.values()]
    n = min((len(r) for r in rates), default=0)
    if len(rates) < 2 or n == 0:
        return 0.0
    stack = np.vstack([r[:n] for r in rates])
    return float(np.max(stack.max(axis=0) - stack.min(axis=0)))


def rate_figure(title: str, traces: Traces, labels: Mapping[str, str], axis: str,
                transient_s: float, legends: Mapping[str, str] | None = None):
    """Top: the locked-gimbal (base) rate about LOS ``axis``; bottom: the LOS inertial
    rate about it, per controller (mrad/s, each panel on its own scale; ``legends``:
    the bottom panel's labels, default ``labels``)."""
    legends = legends or labels
    fig, (top, bottom) = plt.subplots(2, 1, sharex=True, figsize=(9, 5.6))
    for ax in (top, bottom):
        _shade_startup(ax, transient_s, ax is top)
    if traces:
        first = next(iter(traces))
        s = traces[first]
        top.plot(s["t"], s[f"locked_rate_{axis}"] * 1e3, lw=0.8, color="k",
                 label=f"locked gimbal (base rate about the LOS {axis} axis), "
                       f"{labels[first]} run")
    # the largest LOS rate first, so the smallest is drawn on top
    order = sorted(traces, key=lambda c: -float(np.std(traces[c][f"los_rate_{axis}"])))
    for controller in order:
        s = traces[controller]
        i = list(traces).index(controller)
        bottom.plot(s["t"], s[f"los_rate_{axis}"] * 1e3, lw=0.6, color=f"C{i}",
                    label=legends[controller])
    top.set_ylabel(f"locked rate {axis} [mrad/s]", fontsize=8)
    bottom.set_ylabel(f"LOS rate {axis} [mrad/s]", fontsize=8)
    if not traces:
        bottom.text(0.5, 0.5, "every run of this scenario diverged", ha="center",
                    va="center", transform=bottom.transAxes)
    for ax in (top, bottom):
        ax.grid(alpha=0.3)
        if ax.get_legend_handles_labels()[0]:
            ax.legend(fontsize=7, ncols=2, loc=LEGEND_LOC)
    bottom.set_xlabel("time [s]")
    fig.suptitle(title, fontsize=9)
    fig.tight_layout()
    return fig


def save(fig, path) -> None:
    fig.savefig(path, dpi=DPI)
    plt.close(fig)


Curves = Mapping[str, Mapping[str, Mapping[str, object]]]
"""controller -> LOS axis -> {"input", "frequency_hz", "isolation_db", "settled"}."""


def rejection_figure(title: str, curves: Curves, labels: Mapping[str, str]):
    """The base-motion rejection curve per LOS axis (two panels): isolation in dB against
    frequency, one line per controller; points that did not settle hollow."""
    fig, axes = plt.subplots(2, 1, sharex=True, figsize=(9, 5.6))
    for ax, axis in zip(axes, ("el", "xel"), strict=True):
        inputs = set()
        for i, (controller, by_axis) in enumerate(curves.items()):
            if axis not in by_axis:
                continue
            c = by_axis[axis]
            inputs.add(c["input"])
            f = np.asarray(c["frequency_hz"], float)
            iso = np.array([np.nan if v is None else v for v in c["isolation_db"]], float)
            ok = np.asarray(c["settled"], bool)
            ax.semilogx(f, iso, "-", lw=1.1, color=f"C{i}", label=labels[controller])
            ax.plot(f[ok], iso[ok], "o", ms=3.5, color=f"C{i}")
            ax.plot(f[~ok], iso[~ok], "o", ms=5, mfc="none", color=f"C{i}")
        ax.axhline(0.0, color="k", lw=0.8)
        ax.set_ylabel(f"isolation {axis} [dB]", fontsize=8)
        ax.set_title(f"{AXIS_NAMES[axis]}, against the base rate {', '.join(sorted(inputs))}",
                     fontsize=8)
        ax.grid(alpha=0.3, which="both")
    return _finish(fig, axes, curves, title, "frequency of the base rate [Hz]", "lower left")
