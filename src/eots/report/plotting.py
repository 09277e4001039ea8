"""Time-series figures of results (angles shown in degrees, units in every label)."""

from __future__ import annotations

import math
from collections.abc import Sequence

import matplotlib
import numpy as np

matplotlib.use("Agg")
import matplotlib.pyplot as plt

from eots.sim.result import Result, state_units_of, unit_of

LABELS = {
    "angle": "angle", "yd": "reference", "error": "error e1 = y − yd", "rate": "rate",
    "voltage": "drive voltage U", "friction": "friction torque", "friction_est":
    "friction estimate", "sliding": "sliding variable", "disturbance": "disturbance Δ",
    "zhat": "observer ẑ", "muhat": "μ̂", "nuhat": "ν̂", "deltahat": "Δ̂",
}
ANGULAR = {"rad": "deg", "rad/s": "deg/s", "rad/s**2": "deg/s²"}


def _scaled(name: str, degrees: bool, state_units) -> tuple[float, str]:
    unit = unit_of(name, state_units)
    if degrees and unit in ANGULAR:
        return 180.0 / math.pi, ANGULAR[unit]
    return 1.0, unit.replace("**2", "²")


def plot_signals(results: Sequence[Result], signals: Sequence[str], *, labels=None,
                 degrees: bool = True, axes=None, title: str | None = None,
                 legend_loc: str = "best"):
    """One panel per signal, one line per result; returns the figure.

    ``legend_loc`` is matplotlib's legend ``loc``; a fixed place is much faster to draw
    than ``"best"`` for long signals.
    """
    if axes is None:
        fig, axes = plt.subplots(len(signals), 1, sharex=True,
                                 figsize=(8, 1.9 * len(signals) + 0.6), squeeze=False)
        axes = axes[:, 0]
    else:
        fig = axes[0].figure
    labels = labels or [r.meta.get("controller", f"run {i}") for i, r in enumerate(results)]
    for ax, name in zip(axes, signals, strict=True):
        factor, unit = _scaled(name, degrees, state_units_of(results[0].scenario))
        if name == "angle":
            ref = results[0]
            ax.plot(ref.t, ref.yd * factor, "k--", lw=1.0, label="reference")
        for r, lab in zip(results, labels, strict=True):
            ax.plot(r.t, r[name] * factor, lw=1.0, label=lab)
        ax.set_ylabel(f"{LABELS.get(name, name)} [{unit}]", fontsize=8)
        ax.grid(alpha=0.3)
    axes[0].legend(fontsize=7, ncols=min(4, len(results) + 1), loc=legend_loc)
    axes[-1].set_xlabel("time [s]")
    if title:
        fig.suptitle(title, fontsize=10)
    fig.tight_layout()
    return fig


WINDOWS = 600
"""Windows per run for the envelopes of long, chattering signals."""


def envelope(t: np.ndarray, x: np.ndarray, windows: int = WINDOWS, *,
             reduce: str = "range") -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """(window mid-times, min, max) of ``x`` over ``windows`` equal windows, or with
    ``reduce="mean"`` (mid-times, mean, mean). Short signals come back unchanged."""
    per = len(x) // windows
    if per < 2:
        return t, x, x
    n = per * windows
    times = t[:n].reshape(windows, per).mean(axis=1)
    blocks = x[:n].reshape(windows, per)
    if reduce == "mean":
        mean = blocks.mean(axis=1)
        return times, mean, mean
    return times, blocks.min(axis=1), blocks.max(axis=1)


def window_label(t: np.ndarray, windows: int = WINDOWS) -> str:
    """The envelope's window length, for axis labels ("0.1 s window", "1 sample")."""
    per = len(t) // windows
    if per < 2:
        return "sample"
    return f"{per * float(t[1] - t[0]):.2g} s window"
