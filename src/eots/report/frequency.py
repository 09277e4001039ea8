"""The frequency-response page (``eots report frequency``; docs/frequency.md §7).

For each controller on a rig scenario (default ``sine``: paper-2019 axis, 1 kHz, 0.01°
encoder, 24 V drive) and two test amplitudes, the tracking response (reference → angle)
and the disturbance rejection (disturbance → error) are measured by sine streams; the
table gives the −3 dB bandwidth of the tracking response and |E/Δ| at 1 Hz. A linear
check closes the page: the frictionless PID loop against its closed forms.
Writes ``frequency.md``, ``frequency.html`` (figures embedded), ``frequency.json`` and
``figures/frequency-*.png`` into the output folder.
"""

from __future__ import annotations

import base64
import datetime as dt
import math
import time
import warnings
from collections.abc import Callable, Sequence
from dataclasses import dataclass
from pathlib import Path

import jinja2
import numpy as np

from eots.analysis.freqresp import FrequencyResponse, frequency_response, log_frequencies
from eots.analysis.freqresp.analytic import pid_disturbance_to_error
from eots.analysis.freqresp.plot import bode
from eots.config.controllers import PIDGains
from eots.config.plant import StribeckWarning
from eots.config.presets import load_axis, load_scenario
from eots.config.scenario import Scenario
from eots.io.jsonout import dumps_finite
from eots.report.frequency_templates import HTML, MARKDOWN, PROSE
from eots.reproduction.plan import KINDS

REJECTION_HZ = 1.0
#: the linear check's PID: all three closed-loop poles at −2π·10 rad/s
CHECK_POLE_HZ = 10.0


@dataclass(frozen=True)
class Plan:
    """What the page measures."""

    scenario: str = "sine"
    controllers: tuple[str, ...] = KINDS
    reference_amplitudes: tuple[float, float] = (math.radians(0.1), math.radians(1.0))
    disturbance_amplitudes: tuple[float, float] = (0.1, 2.0)
    fmin: float = 0.1
    fmax: float = 200.0
    points: int = 20
    jobs: int = 1

    def frequencies(self) -> list[float]:
        grid = set(np.round(log_frequencies(self.fmin, self.fmax, self.points), 12))
        if self.fmin <= REJECTION_HZ <= self.fmax:
            grid.add(REJECTION_HZ)
        return sorted(grid)


def check_pid() -> PIDGains:
    """Kp, Ki, Kd of (s + ω0)³ = s³ + 3ω0 s² + 3ω0² s + ω0³, ω0 = 2π·CHECK_POLE_HZ."""
    w0 = 2 * math.pi * CHECK_POLE_HZ
    return PIDGains(kp=3 * w0**2, kd=3 * w0, ki=w0**3)


def linear_check_scenarios(base: Scenario) -> tuple[Scenario, Scenario]:
    """The frictionless PID loop, ideal and on an exact rig (no encoder, no drive limit,
    backward-difference rate, one-sample delay), with ``base``'s sample period."""
    axis, gains = load_axis("frictionless"), check_pid()
    ideal = base.with_(axis=axis, nominal=None, controller=gains, controller_id=gains.kind,
                       rig={"mode": "ideal"})
    rig = ideal.with_(rig={"mode": "rig", "sample_period": base.rig.sample_period,
                           "computation_delay": True,
                           "rate_estimator": {"kind": "backward-difference"}})
    return ideal, rig


def _row_cells(track: FrequencyResponse, reject: FrequencyResponse) -> list[str]:
    bw = track.bandwidth_hz()
    bandwidth = f"> {track.frequency_hz[-1]:g}" if bw is None else f"{bw:.3g}"
    r1 = abs(reject.at(REJECTION_HZ))
    unsettled = int((~track.settled).sum() + (~reject.settled).sum())
    distortion = reject.points[list(reject.frequency_hz).index(REJECTION_HZ)].distortion
    return [track.controller, f"{math.degrees(track.amplitude):.3g}°", bandwidth,
            f"{np.nanmax(track.magnitude_db):.2f}", f"{reject.amplitude:.3g} N m",
            f"{20 * math.log10(r1):.1f}", f"{math.degrees(r1):.3g}", f"{100 * distortion:.1f}",
            str(unsettled)]


HEADER = ["controller", "reference amplitude", "bandwidth (−3 dB) [Hz]",
          "peak |θ/yd| [dB]", "disturbance amplitude",
          f"|e/Δ| at {REJECTION_HZ:g} Hz [dB re 1 rad/(N m)]",
          f"|e/Δ| at {REJECTION_HZ:g} Hz [°/(N m)]",
          f"distortion of e at {REJECTION_HZ:g} Hz [%]",
          "points not settled"]


def build(out: Path, plan: Plan = Plan(), *, command: str = "eots report frequency",
          progress: Callable[[str], None] | None = None) -> list[Path]:
    """Measure, draw and write the page; returns the files written."""
    start = time.perf_counter()
    out.mkdir(parents=True, exist_ok=True)
    (out / "figures").mkdir(exist_ok=True)
    freqs = plan.frequencies()
    say = progress or (lambda _: None)
    tracking: dict[str, list[FrequencyResponse]] = {}
    rejection: dict[str, list[FrequencyResponse]] = {}
    base = None
    for ctl in plan.controllers:
        with warnings.catch_warnings():
            warnings.simplefilter("ignore", StribeckWarning)
            sc = load_scenario(plan.scenario, ctl)
        base = base or sc
        say(f"{ctl}: tracking")
        tracking[ctl] = frequency_response(sc, input="reference", output="angle",
                                           frequencies=freqs,
                                           amplitudes=plan.reference_amplitudes,
                                           jobs=plan.jobs)
        say(f"{ctl}: disturbance rejection")
        rejection[ctl] = frequency_response(sc, input="disturbance", output="error",
                                            frequencies=freqs,
                                            amplitudes=plan.disturbance_amplitudes,
                                            jobs=plan.jobs)
    say("linear check")
    ideal, rig = linear_check_scenarios(base)
    check = [frequency_response(s, input="disturbance", output="error", frequencies=freqs,
                                amplitudes=[0.1], jobs=plan.jobs)[0] for s in (ideal, rig)]
    gains = check_pid()
    exact = [pid_disturbance_to_error(gains, ideal.axis, freqs),
             pid_disturbance_to_error(gains, ideal.axis, freqs, rig.rig.sample_period,
                                      delay=True)]
    rows = [_row_cells(t, r) for ctl in plan.controllers
            for t, r in zip(tracking[ctl], rejection[ctl], strict=True)]
    figures = _figures(out, plan, tracking, rejection, check, exact, freqs)
    check_rows = []
    for name, measured, g in zip(("ideal", "rig"), check, exact, strict=True):
        gap_db = np.abs(measured.magnitude_db - 20 * np.log10(np.abs(g)))
        gap_deg = np.abs(np.degrees(np.angle(measured.response / g)))
        check_rows.append([name, f"{gap_db.max():.2e}", f"{gap_deg.max():.2e}"])
    context = {
        "title": f"Frequency response on the rig scenario {plan.scenario!r}",
        "command": command, "date": dt.date.today().isoformat(),
        "elapsed": time.perf_counter() - start, "scenario": plan.scenario,
        "frequencies": f"{len(freqs)} frequencies from {freqs[0]:g} to {freqs[-1]:g} Hz",
        "table": {"header": HEADER, "rows": rows},
        "check": {"header": ["loop", "max |Δ magnitude| [dB]", "max |Δ phase| [°]"],
                  "rows": check_rows},
        "figures": figures, "prose": PROSE, "pole_hz": CHECK_POLE_HZ,
        "sample_period": rig.rig.sample_period,
    }
    written = [out / "frequency.md", out / "frequency.html", out / "frequency.json"]
    written[0].write_text(_env(False).from_string(MARKDOWN).render(**context))
    for f in figures:
        f["base64"] = base64.b64encode((out / f["path"]).read_bytes()).decode()
    written[1].write_text(_env(True).from_string(HTML).render(**context))
    data = {ctl: {"tracking": [r.to_dict() for r in tracking[ctl]],
                  "rejection": [r.to_dict() for r in rejection[ctl]]}
            for ctl in plan.controllers}
    written[2].write_text(dumps_finite(data, indent=1) + "\n")
    return written + [out / f["path"] for f in figures]


def _figures(out: Path, plan: Plan, tracking, rejection, check, exact,
             freqs: Sequence[float]) -> list[dict]:
    import matplotlib.pyplot as plt

    def label(r: FrequencyResponse) -> str:
        a = f"{math.degrees(r.amplitude):.3g}°" if r.input == "reference" \
            else f"{r.amplitude:.3g} N m"
        return f"{r.controller}, {a}"

    specs = [
        ("frequency-tracking.png", [r for c in plan.controllers for r in tracking[c]], (),
         f"Tracking response θ/yd on {plan.scenario!r} (rig), two amplitudes"),
        ("frequency-rejection.png", [r for c in plan.controllers for r in rejection[c]], (),
         f"Disturbance rejection e/Δ on {plan.scenario!r} (rig), two amplitudes"),
        ("frequency-linear-check.png", check,
         [(np.asarray(freqs), exact[0], "closed form, ideal"),
          (np.asarray(freqs), exact[1], "closed form, ZOH + delay")],
         "Linear check: frictionless PID, measured (dots) vs closed forms (black)"),
    ]
    figures = []
    for name, responses, overlays, caption in specs:
        labels = [label(r) for r in responses] if name != "frequency-linear-check.png" \
            else ["measured, ideal", "measured, rig"]
        fig = bode(responses, labels=labels, overlays=overlays, title=caption)
        fig.savefig(out / "figures" / name, dpi=110)
        plt.close(fig)
        figures.append({"path": f"figures/{name}", "caption": caption})
    return figures


def _env(html: bool) -> jinja2.Environment:
    env = jinja2.Environment(autoescape=html, undefined=jinja2.StrictUndefined,
                             keep_trailing_newline=True)
    env.filters["cell"] = lambda value: str(value).replace("|", r"\|")  # Markdown cells
    return env
