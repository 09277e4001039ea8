"""Bode plots of measured frequency responses: magnitude, phase and harmonic distortion
against frequency, one line per response (e.g. per amplitude: the describing-function
spread of a nonlinear loop). Points that did not settle are drawn hollow. For a
base-motion input the top panel is the isolation, −|response| in dB (higher is better)."""

from __future__ import annotations

from collections.abc import Sequence

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np

from eots.analysis.freqresp.excitation import BASE_INPUTS, INPUT_UNITS, OUTPUT_UNITS
from eots.analysis.freqresp.sweep import FrequencyResponse


def bode(responses: Sequence[FrequencyResponse], *, labels: Sequence[str] | None = None,
         overlays: Sequence[tuple[np.ndarray, np.ndarray, str]] = (), title: str | None = None):
    """A 3-panel figure; ``overlays`` are (frequency_hz, complex response, label) curves
    (e.g. a closed form) drawn in black, dashed, dotted, dash-dotted. Returns the figure."""
    fig, (mag, ph, dist) = plt.subplots(3, 1, sharex=True, figsize=(8, 7.5),
                                        gridspec_kw={"height_ratios": [3, 3, 1.6]})
    first = responses[0]
    isolation = first.input in BASE_INPUTS
    sign = -1.0 if isolation else 1.0
    labels = labels or [_amplitude_label(r) for r in responses]
    for r, label in zip(responses, labels, strict=True):
        f, ok = r.frequency_hz, r.settled
        (line,) = mag.semilogx(f, sign * r.magnitude_db, "-", lw=1.2, label=label)
        colour = line.get_color()
        ph.semilogx(f, r.phase_deg, "-", lw=1.2, color=colour)
        dist.semilogx(f, 100 * r.harmonic_distortion, "-", lw=1.0, color=colour)
        for ax, y in ((mag, sign * r.magnitude_db), (ph, r.phase_deg),
                      (dist, 100 * r.harmonic_distortion)):
            ax.plot(f[ok], y[ok], "o", ms=3.5, color=colour)
            ax.plot(f[~ok], y[~ok], "o", ms=5, mfc="none", color=colour)
    for (f, g, label), style in zip(overlays, ("--", ":", "-."), strict=False):
        mag.semilogx(f, sign * 20 * np.log10(np.abs(g)), "k" + style, lw=0.9, label=label)
        ph.semilogx(f, np.degrees(np.unwrap(np.angle(g))), "k" + style, lw=0.9)
    unit = f"{OUTPUT_UNITS[first.output]}/({INPUT_UNITS[first.input]})"
    mag.set_ylabel(f"isolation: locked-gimbal rate / {first.output} rate [dB]" if isolation
                   else f"|{first.output}/{first.input}| [dB re 1 {unit}]", fontsize=8)
    ph.set_ylabel("phase [deg]", fontsize=8)
    dist.set_ylabel("outside 1st\nharmonic [%]", fontsize=8)
    dist.set_xlabel("frequency [Hz]")
    for ax in (mag, ph, dist):
        ax.grid(alpha=0.3, which="both")
    mag.legend(fontsize=7)
    fig.suptitle(title or f"{first.scenario} / {first.controller} ({first.mode}): "
                 f"{first.input} → {first.output}; hollow = not settled", fontsize=10)
    fig.tight_layout()
    return fig


def _amplitude_label(r: FrequencyResponse) -> str:
    if r.input == "reference":
        return f"{np.degrees(r.amplitude):.3g}°"
    if r.input in BASE_INPUTS:
        return f"{np.degrees(r.amplitude):.3g}°/s"
    return f"{r.amplitude:.3g} N m"
