"""Metrics of a two-axis run (docs/gimbal.md §7): LOS error in µrad, isolation in dB.

``los_rms_urad`` and ``los_peak_urad`` (per LOS axis ``el``, ``xel`` and ``total``);
``drift_urad`` and ``jitter_urad`` (below and above the corner, and the exposure jitter
per exposure; :mod:`eots.analysis.jitter`) and ``los_psd`` (decimated Welch PSD); the
disturbance isolation ratio ``isolation_db`` per LOS axis (the base rate the LOS would
see with the gimbal locked, over the LOS inertial rate; excitation-weighted over the
base-motion sine frequencies, each of them in ``isolation_by_frequency``, or over the
random motion's band), each gimbal axis's RMS error in its inertial angle and RMS
voltage. The first ``transient`` seconds are left out (the start-up transient of the
estimators and of the rate filters): 1 s, stated in the output.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from typing import Any

import numpy as np

from eots.analysis import jitter
from eots.analysis.los import (
    EXCITED_FRACTION,
    URAD,
    Isolation,
    isolation_db,
    los_peak_urad,
    los_rms_urad,
)

TRANSIENT_S = 1.0


def _isolation_args(base_motion: dict[str, Any]) -> dict[str, Any] | None:
    kind = base_motion.get("kind")
    if kind == "sines":
        freqs = sorted({s["frequency"] for axis in ("roll", "pitch", "yaw")
                        for s in base_motion.get(axis, ())})
        return {"frequencies": tuple(freqs)} if freqs else None
    if kind == "random":
        return {"band": (max(base_motion["low"], 1e-3), base_motion["high"])}
    if kind == "table":
        return None
    return None


def measured_record_s(duration: float, transient: float = TRANSIENT_S) -> float:
    """Length of the record the metrics measure: the run less its start-up transient (at
    most half the run is left out)."""
    return duration - min(transient, 0.5 * duration)


def exposure_label(exposure: float) -> str:
    """``"10 ms"`` for 0.01 s: the key of an exposure in ``jitter_urad["exposure"]``."""
    return f"{exposure * 1e3:g} ms"


def _pair(values: tuple[float, float]) -> dict[str, float]:
    return {"el": values[0], "xel": values[1], "total": math.hypot(*values)}


def jitter_metrics(t: np.ndarray, el: np.ndarray, xel: np.ndarray, *,
                   exposures: Sequence[float] | None = None,
                   corner: float = jitter.CORNER_HZ) -> dict[str, Any]:
    """``drift_urad``, ``jitter_urad`` (with its ``exposure`` entries) and ``los_psd`` of
    the LOS error (el, xel): per axis and ``total`` = √(el² + xel²). ``exposures`` (s):
    ValueError if one does not fit the record; ``None``: the defaults
    (:data:`~eots.analysis.jitter.EXPOSURES_S`) that fit, the others named in
    ``jitter_note``."""
    dt = float(np.median(np.diff(t)))
    record = float(t[-1] - t[0]) + dt
    out: dict[str, Any] = {"jitter_corner_hz": corner}
    if exposures is None:
        exposures = [x for x in jitter.EXPOSURES_S if 2 * dt <= x <= record]
        if skipped := [x for x in jitter.EXPOSURES_S if x not in exposures]:
            out["jitter_note"] = (f"no exposure jitter at {', '.join(map(exposure_label, skipped))}"
                                  f": the measured record is {record:g} s at {dt:g} s samples")
    exposures = jitter.check_exposures(exposures, record, dt) if exposures else ()
    split = [jitter.drift_jitter_urad(t, e, corner) for e in (el, xel)]
    out["drift_urad"] = _pair((split[0][0], split[1][0]))
    out["jitter_urad"] = _pair((split[0][1], split[1][1]))
    out["jitter_urad"]["exposure"] = {
        exposure_label(x): _pair(tuple(jitter.exposure_jitter_urad(t, e, x) for e in (el, xel)))
        for x in exposures}
    psd = {}
    for name, e in (("el", el), ("xel", xel)):
        f, p = jitter.decimate_psd(*jitter.los_psd(t, e))
        psd["frequency_hz"] = [float(f"{x:.4g}") for x in f]
        psd[f"{name}_urad2_per_hz"] = [float(f"{x:.4g}") for x in p]
    out["los_psd"] = psd
    return out


def _by_frequency(iso: Isolation) -> list[dict[str, Any]]:
    return [{"frequency_hz": f, "base_share": round(iso.share[f], 6), "db": db,
             "excited": f not in iso.not_excited} for f, db in iso.by_frequency.items()]


def measured_window(t: np.ndarray, transient: float = TRANSIENT_S) -> np.ndarray:
    """The samples the two-axis metrics are taken over: from ``transient`` s on, or the
    second half of a run shorter than twice that (a boolean mask over ``t``)."""
    return t >= min(transient, 0.5 * t[-1])


def gimbal_summary(result, *, transient: float = TRANSIENT_S,
                   exposures: Sequence[float] | None = None,
                   corner: float = jitter.CORNER_HZ) -> dict[str, Any]:
    """The two-axis metrics of ``result`` (µrad, dB, V); ``exposures`` (s) and ``corner``
    (Hz) as :func:`jitter_metrics`."""
    s = result.signals
    keep = measured_window(s["t"], transient)
    t = s["t"][keep]
    el, xel = s["los_el"][keep], s["los_xel"][keep]
    out: dict[str, Any] = {
        "los_rms_urad": los_rms_urad(t, el, xel),
        "los_peak_urad": los_peak_urad(el, xel),
        "transient_excluded_s": float(t[0] - s["t"][0]),
    }
    out |= jitter_metrics(t, el, xel, exposures=exposures, corner=corner)
    args = _isolation_args(result.scenario.get("base_motion", {}))
    isolation: dict[str, Any] = {}
    by_frequency: dict[str, list[dict[str, Any]]] = {}
    reasons: dict[str, str] = {}
    for axis in ("el", "xel"):
        if args is None:
            isolation[axis], reasons[axis] = None, "no periodic or random base motion"
            continue
        iso = isolation_db(t, s[f"locked_rate_{axis}"][keep], s[f"los_rate_{axis}"][keep],
                           **args)
        isolation[axis] = iso.db
        if iso.share:
            by_frequency[axis] = _by_frequency(iso)
        if iso.reason:
            reasons[axis] = iso.reason
    out["isolation_db"] = isolation
    if by_frequency:
        out["isolation_by_frequency"] = by_frequency
        out["isolation_excited_fraction"] = EXCITED_FRACTION
    if reasons:
        out["isolation_note"] = reasons
    floor = gyro_drift_floor(result.scenario)
    if floor is not None:
        out["gyro_drift_floor_urad"] = floor
    for axis in ("az", "el"):
        e = s[f"error_{axis}"][keep]
        out[f"rms_error_urad_{axis}"] = float(np.sqrt(np.mean(e * e)) * URAD)
        out[f"rms_control_V_{axis}"] = float(np.sqrt(np.mean(s[f"voltage_{axis}"][keep] ** 2)))
    return out


def gyro_drift_floor(scenario: dict[str, Any]) -> dict[str, dict[str, float]] | None:
    """What a gyro-held angle (``sensors.angle_source = "gyro"``) drifts by over the run,
    per LOS axis (el: the elevation gyro; xel: the azimuth one, cross-elevation), in µrad:
    ``random_walk`` = N √(T/4), the RMS over [0, T] of the integral of white rate noise of
    one-sided density N, and ``bias`` = |b| T/√3, the RMS of the ramp b t. None unless the
    run holds gyro angles on the rig."""
    sensors = scenario.get("sensors", {})
    if sensors.get("angle_source") != "gyro" or scenario.get("rig", {}).get("mode") != "rig":
        return None
    duration = float(scenario["duration"])
    out = {}
    for los_axis, axis in (("el", 1), ("xel", 0)):
        gyro = scenario["axes"][axis].get("gyro") or {}
        out[los_axis] = {
            "random_walk": float(gyro.get("noise_density", 0.0) * np.sqrt(duration / 4) * URAD),
            "bias": float(abs(gyro.get("bias", 0.0)) * duration / np.sqrt(3) * URAD)}
    return out
