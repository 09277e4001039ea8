"""Metrics of a two-axis run (docs/gimbal.md §7): LOS error in µrad, isolation in dB.

``los_rms_urad`` and ``los_peak_urad`` (per LOS axis ``el``, ``xel`` and ``total``), the
disturbance isolation ratio ``isolation_db`` per LOS axis (the base rate the LOS would
see with the gimbal locked, over the LOS inertial rate; at the base-motion sine
frequencies, or over the random motion's band), each gimbal axis's RMS error in its
inertial angle and RMS voltage. The first ``transient`` seconds are left out (the
start-up transient of the estimators and of the rate filters): 1 s, stated in the output.
"""

from __future__ import annotations

from typing import Any

import numpy as np

from eots.analysis.los import URAD, isolation_db, los_peak_urad, los_rms_urad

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


def gimbal_summary(result, *, transient: float = TRANSIENT_S) -> dict[str, Any]:
    """The two-axis metrics of ``result`` (µrad, dB, V)."""
    s = result.signals
    keep = s["t"] >= min(transient, 0.5 * s["t"][-1])
    t = s["t"][keep]
    el, xel = s["los_el"][keep], s["los_xel"][keep]
    out: dict[str, Any] = {
        "los_rms_urad": los_rms_urad(t, el, xel),
        "los_peak_urad": los_peak_urad(el, xel),
        "transient_excluded_s": float(t[0] - s["t"][0]),
    }
    args = _isolation_args(result.scenario.get("base_motion", {}))
    isolation: dict[str, Any] = {}
    reasons: dict[str, str] = {}
    for axis in ("el", "xel"):
        if args is None:
            isolation[axis], reasons[axis] = None, "no periodic or random base motion"
            continue
        iso = isolation_db(t, s[f"locked_rate_{axis}"][keep], s[f"los_rate_{axis}"][keep],
                           **args)
        isolation[axis] = iso.db
        if iso.reason:
            reasons[axis] = iso.reason
    out["isolation_db"] = isolation
    if reasons:
        out["isolation_note"] = reasons
    for axis in ("az", "el"):
        e = s[f"error_{axis}"][keep]
        out[f"rms_error_urad_{axis}"] = float(np.sqrt(np.mean(e * e)) * URAD)
        out[f"rms_control_V_{axis}"] = float(np.sqrt(np.mean(s[f"voltage_{axis}"][keep] ** 2)))
    return out
