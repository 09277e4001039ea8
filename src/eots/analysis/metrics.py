"""Tracking metrics of a closed-loop run (issue 4 item 2; docs/model.md §6 "Percentage").

Pure functions on time series (SI in, SI out) and :func:`summary`, which applies them
to a :class:`~eots.sim.result.Result` and reports angles in degrees, as the paper does.
Definitions (also in ``docs/reproduction.md``):

- RMS is time-weighted (trapezoid rule over the run), so it does not depend on the
  log period for a smooth signal.
- The reference amplitude of a sine or multisine is measured on the run's own ``yd``:
  its peak |yd − offset| (20° for the sine; 28.64° for the multisine, reached at
  t = 30.6 s, not the 30° sum of its components). A step's is its travel, from the
  scenario (a step at t = 0 has ``yd(0)`` already at the target).
- Step metrics (settling, overshoot, steady state) are measured from the step time;
  they are ``None`` for other references.
- The steady-state window is the last ``STEADY_FRACTION`` (20 %) of the run.
- Settling and reaching times are the first time after which the signal stays within
  its band to the end of the run, provided it stays there for at least the length of
  the steady window; otherwise they are ``None`` ("not settled" — ``summary`` then sets
  ``settled = False`` — or "not reached").
- The reaching time of the sliding variable uses the band |s| < boundary-layer width
  (else ``DEFAULT_REACHING_THRESHOLD``); it applies to NFTSM (s, rad) and AIBSM
  (e2, rad/s), not to the PID.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from typing import Any

import numpy as np

from eots.sim.result import Result

SETTLING_BAND_FRACTION = 0.02
FINE_SETTLING_BAND = math.radians(0.01)
STEADY_FRACTION = 0.2
DEFAULT_REACHING_THRESHOLD = 1e-4

SUMMARY_KEYS = (
    "rms_error_deg", "max_error_deg", "max_error_pct", "peak_to_peak_error_deg",
    "settling_time_s", "settling_time_001deg_s", "overshoot_pct", "steady_state_error_deg",
    "rms_control_V", "control_total_variation_V", "reaching_time_s",
)


def rms(t: np.ndarray, x: np.ndarray) -> float:
    """Time-weighted root mean square of ``x`` over ``t`` (trapezoid rule)."""
    span = float(t[-1] - t[0])
    if span <= 0:
        raise ValueError("rms needs at least two distinct times")
    return math.sqrt(np.trapezoid(np.square(x), t) / span)


def peak_to_peak(x: np.ndarray) -> float:
    """max x − min x."""
    return float(np.max(x) - np.min(x))


def total_variation(u: np.ndarray) -> float:
    """Σ |u_{k+1} − u_k| over the samples given (a chattering measure, units of u)."""
    return float(np.sum(np.abs(np.diff(u))))


def reference_amplitude(yd: np.ndarray, offset: float = 0.0) -> float:
    """The peak |yd − offset| reached during the run."""
    return float(np.max(np.abs(yd - offset)))


def time_to_stay_within(t: np.ndarray, x: np.ndarray, band: float, start: float = 0.0,
                        min_stay: float = 0.0) -> float | None:
    """Time after ``start`` from which |x| ≤ ``band`` for the rest of the run.

    0 if |x| never leaves the band after ``start``; ``None`` if it does not stay in
    the band for at least ``min_stay`` seconds before the run ends.
    """
    if band <= 0:
        raise ValueError(f"band must be > 0; got {band:g}")
    after = t >= start
    tt, outside = t[after], np.abs(x[after]) > band
    if tt.size == 0:
        raise ValueError(f"start = {start:g} s lies after the last sample ({t[-1]:g} s)")
    if outside[-1]:
        return None
    hits = np.nonzero(outside)[0]
    if hits.size == 0:
        return 0.0
    entry = float(tt[hits[-1] + 1])
    return entry - start if t[-1] - entry >= min_stay else None


def settling_time(t: np.ndarray, y: np.ndarray, target: float, band: float,
                  start: float = 0.0, min_stay: float = 0.0) -> float | None:
    """Time after ``start`` from which |y − target| ≤ ``band`` (see ``time_to_stay_within``)."""
    return time_to_stay_within(t, y - target, band, start, min_stay)


def overshoot_pct(t: np.ndarray, y: np.ndarray, initial: float, final: float,
                  start: float = 0.0) -> float:
    """Largest excursion of ``y`` beyond ``final``, in % of the travel; 0 if none."""
    travel = final - initial
    if travel == 0:
        raise ValueError("overshoot needs a step with nonzero travel")
    beyond = (y[t >= start] - final) * math.copysign(1.0, travel)
    return 100.0 * max(0.0, float(np.max(beyond))) / abs(travel)


def steady_window(t: np.ndarray, fraction: float = STEADY_FRACTION) -> np.ndarray:
    """Mask of the last ``fraction`` of the run."""
    if not 0 < fraction <= 1:
        raise ValueError(f"fraction must lie in (0, 1]; got {fraction}")
    return t >= t[-1] - fraction * (t[-1] - t[0])


def summary(result: Result, *, reaching_threshold: float | None = None,
            exposures: Sequence[float] | None = None) -> dict[str, Any]:
    """All metrics of ``result`` (angles in degrees): the ``SUMMARY_KEYS`` and extras.

    Extras: ``reference_amplitude_deg``, ``settled`` (steps), ``steady_state_oscillation_deg``
    (peak-to-peak error in the steady window, steps), ``reaching_threshold``,
    ``friction_estimate_rms_error_Nm`` (RMS of F̂ − F_f) and ``final_error_deg``.
    A two-axis run has the LOS metrics of :func:`eots.analysis.gimbal_metrics.gimbal_summary`
    instead, with its exposure jitter at ``exposures`` (s; default 10 and 33 ms).
    """
    if result.meta.get("axes") == 2:  # a gimbal run: LOS metrics (docs/gimbal.md §7)
        from eots.analysis.gimbal_metrics import gimbal_summary

        return gimbal_summary(result, exposures=exposures)
    if exposures is not None:
        raise ValueError("exposure: the exposure jitter is a metric of two-axis runs; "
                         "this is a one-axis run")
    t, e, yd, u = result.t, result.error, result.yd, result.voltage
    reference = result.scenario.get("reference", {})
    controller = result.scenario.get("controller", {})
    is_step = reference.get("kind") == "step"
    amplitude = (abs(reference["amplitude"]) if is_step
                 else reference_amplitude(yd, reference.get("offset", 0.0)))
    max_error = float(np.max(np.abs(e)))
    out: dict[str, Any] = {
        "rms_error_deg": math.degrees(rms(t, e)),
        "max_error_deg": math.degrees(max_error),
        "max_error_pct": 100.0 * max_error / amplitude if amplitude > 0 else None,
        "peak_to_peak_error_deg": math.degrees(peak_to_peak(e)),
        "settling_time_s": None,
        "settling_time_001deg_s": None,
        "overshoot_pct": None,
        "steady_state_error_deg": None,
        "rms_control_V": rms(t, u),
        "control_total_variation_V": total_variation(u),
        "reaching_time_s": None,
        "reference_amplitude_deg": math.degrees(amplitude),
        "final_error_deg": math.degrees(float(e[-1])),
        "friction_estimate_rms_error_Nm": rms(t, result.friction_est - result.friction),
    }
    start = float(reference.get("time", 0.0)) if is_step else 0.0
    if is_step and amplitude > 0:
        initial = float(reference.get("initial", 0.0))
        out |= _step_metrics(t, result.angle, e, start, initial, reference["amplitude"])
    if _has_sliding(controller.get("kind")):
        threshold = reaching_threshold or _layer_width(controller) or DEFAULT_REACHING_THRESHOLD
        out["reaching_threshold"] = threshold
        out["reaching_time_s"] = time_to_stay_within(t, result.sliding, threshold, start,
                                                     _min_stay(t))
    return out


def _has_sliding(kind: str | None) -> bool:
    """Whether the registered ``kind``'s ``s`` is a sliding variable (False if unknown)."""
    from eots.control.registry import kinds

    return any(k.name == kind and k.sliding for k in kinds())


def _step_metrics(t, y, e, start, initial, travel) -> dict[str, Any]:
    final = initial + travel
    stay = _min_stay(t)
    settle = settling_time(t, y, final, SETTLING_BAND_FRACTION * abs(travel), start, stay)
    steady = e[steady_window(t)]
    return {
        "settling_time_s": settle,
        "settled": settle is not None,
        "settling_time_001deg_s": settling_time(t, y, final, FINE_SETTLING_BAND, start, stay),
        "overshoot_pct": overshoot_pct(t, y, initial, final, start),
        "steady_state_error_deg": math.degrees(float(np.max(np.abs(steady)))),
        "steady_state_oscillation_deg": math.degrees(peak_to_peak(steady)),
    }


def _min_stay(t: np.ndarray) -> float:
    return STEADY_FRACTION * float(t[-1] - t[0])


def _layer_width(controller: dict[str, Any]) -> float | None:
    layer = controller.get("boundary_layer") or {}
    return layer.get("width") if layer.get("kind", "none") != "none" else None
