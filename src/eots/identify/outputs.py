"""What identification hands on: an axis preset TOML, JSON summaries, figures.

The TOML is an axis file in the preset format (every dimensional value a string with
its unit), so ``eots.config.presets.load_axis(path)`` and every command taking
``--preset`` load it directly. Figures use matplotlib's object API (no global state).
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np
import tomli_w
from matplotlib.figure import Figure

from eots.config.plant import Axis
from eots.identify.presliding import UNITS as PRESLIDING_UNITS
from eots.identify.presliding import PreslidingFit
from eots.identify.reliability import Reliability, reason
from eots.identify.static import UNITS as STATIC_UNITS
from eots.identify.static import StaticFrictionFit
from eots.units import from_si

MOTOR_UNITS = {"inertia": "kg*m**2", "torque_constant": "N*m/A",
               "back_emf_constant": "V*s/rad", "resistance": "ohm"}
FRICTION_UNITS = {"sigma0": "N*m/rad", "sigma1": "N*m*s/rad", "sigma2": "N*m*s/rad",
                  "coulomb": "N*m", "stiction": "N*m", "stribeck_velocity": "rad/s"}


def axis_toml(axis: Axis) -> bytes:
    """The axis as a preset TOML (units on every dimensional value)."""
    m, f = axis.motor, axis.friction
    data = {
        "name": axis.name,
        "description": axis.description,
        "motor": {k: f"{float(getattr(m, k))!r} {u}" for k, u in MOTOR_UNITS.items()},
        "friction": {k: f"{float(getattr(f, k))!r} {u}" for k, u in FRICTION_UNITS.items()}
        | {"mu": float(f.mu), "nu": float(f.nu),
           "mu_bounds": {"low": float(f.mu_bounds.low), "high": float(f.mu_bounds.high)},
           "nu_bounds": {"low": float(f.nu_bounds.low), "high": float(f.nu_bounds.high)}},
    }
    return tomli_w.dumps(data).encode()


def _number(value: float) -> float | None:
    return float(value) if math.isfinite(value) else None


def parameter_entries(params: dict[str, float], stderr: dict[str, float],
                      verdicts: Reliability) -> dict[str, dict[str, Any]]:
    """``{name: {"value", "stderr", "reliable", "reason"}}`` in SI; a non-finite stderr
    becomes null, ``reason`` is null for a reliable parameter."""
    return {name: {"value": float(v), "stderr": _number(stderr[name]),
                   "reliable": not verdicts[name], "reason": reason(verdicts, name)}
            for name, v in params.items()}


def not_identified(names: tuple[str, ...], why: str) -> dict[str, dict[str, Any]]:
    """Entries of parameters the data could not give at all (value and stderr null)."""
    return {name: {"value": None, "stderr": None, "reliable": False,
                   "reason": f"not identified: {why}"} for name in names}


def static_entries(fit: StaticFrictionFit) -> dict[str, Any]:
    """The ``--json`` object of a static fit: Fc, Fs, omega_s, sigma2 (+ per direction)."""
    out: dict[str, Any] = parameter_entries(fit.params_, fit.stderr_, fit.reliability_)
    if fit.direction == "each":
        out["directions"] = {side: parameter_entries(d.params_, d.stderr_, d.reliability_)
                             for side, d in fit.directions_.items()}
    return out


def presliding_entries(fit: PreslidingFit) -> dict[str, Any]:
    """The ``--json`` object of a presliding fit: sigma0, sigma1."""
    return parameter_entries(fit.params_, fit.stderr_, fit.reliability_)


def static_summary(fit: StaticFrictionFit, source: str) -> dict[str, Any]:
    """Everything about a static fit, for ``static.json``."""
    return {"source": source, "method": "eq. 7-10: bounded least squares (scipy curve_fit / "
            "least_squares trf), stderr from the Jacobian and the residuals",
            "direction": fit.direction, "parameters": static_entries(fit), "units": STATIC_UNITS,
            "n_points": fit.n_, "rms_residual_N_m": fit.rms_, "noise_floor_N_m": fit.noise_floor_,
            "undetermined": fit.undetermined_}


def presliding_summary(fit: PreslidingFit, source: str) -> dict[str, Any]:
    """Everything about a presliding fit, for ``presliding.json``."""
    return {"source": source, "method": "eq. 11-12 first guess, eq. 15 refined by Nelder-Mead "
            "on (ln sigma0, ln sigma1); stderr Gauss-Newton with AR(1) inflation",
            "parameters": presliding_entries(fit), "units": PRESLIDING_UNITS,
            "initial_guess": fit.initial_guess_, "weights": {"c1": fit.c1, "c2": fit.c2},
            "rms_residual_rad": fit.rms_, "noise_floor_rad": fit.noise_floor_,
            "angle_offset_rad": fit.offset_,
            "objective": fit.objective_, "evaluations": fit.nfev_,
            "encoder_step_rad": fit.resolution_, "span_in_steps": fit.counts_,
            "residual_correlation": fit.residual_correlation_,
            "undetermined": fit.undetermined_,
            "static_parameters_used": {k: float(getattr(fit.axis.friction, k)) for k in
                                       ("coulomb", "stiction", "stribeck_velocity", "sigma2")},
            "inertia_kg_m2": fit.axis.motor.inertia}


def comparison(estimates: dict[str, dict[str, Any]], truth: dict[str, float]
               ) -> dict[str, dict[str, Any]]:
    """Per parameter: truth, the estimate's entry (value, stderr, reliable, reason) and the
    relative error (estimate/truth − 1; null when not identified)."""
    return {name: {"truth": truth[name], **est,
                   "relative_error": None if est["value"] is None
                   else est["value"] / truth[name] - 1.0}
            for name, est in estimates.items() if name in truth}


def _mark_unreliable(fig: Figure, verdicts: Reliability) -> None:
    """A red headline naming the unreliable parameters (the reasons are in the JSON)."""
    names = [name for name, why in verdicts.items() if why]
    if names:
        fig.suptitle(f"UNRELIABLE: {', '.join(names)} (reasons in the JSON summary)",
                     color="tab:red", fontsize=10)


def stribeck_figure(fit: StaticFrictionFit, velocity: np.ndarray, torque: np.ndarray, *,
                    velocity_unit: str = "deg/s") -> Figure:
    """Friction magnitude against speed (log axis) with the fit, and the residuals."""
    scale = from_si(1.0, "rad/s", velocity_unit)
    fig = Figure(figsize=(7.5, 6.0), layout="constrained")
    top, bottom = fig.subplots(2, 1, sharex=True, height_ratios=[3, 1])
    speed = np.abs(velocity)
    grid = np.geomspace(speed.min(), speed.max(), 400)
    residual = torque - fit.predict(velocity)
    for sign, marker, label in ((1, "o", "ω > 0"), (-1, "s", "ω < 0")):
        side = np.sign(velocity) == sign
        if side.any():
            top.plot(speed[side] * scale, sign * torque[side], marker, ms=4, mfc="none",
                     label=f"data, {label}")
            bottom.plot(speed[side] * scale, residual[side], marker, ms=4, mfc="none")
    top.plot(grid * scale, fit.predict(grid), "k-", lw=1.2, label="fit, eq. 7")
    if fit.direction == "each":
        for side_name, style in (("positive", "--"), ("negative", ":")):
            top.plot(grid * scale, fit.directions_[side_name].predict(grid), "k" + style, lw=0.8,
                     label=f"fit, {side_name} side only")
    p = fit.params_
    top.set_title(f"Stribeck curve: Fc = {p['Fc']:.4g} N m, Fs = {p['Fs']:.4g} N m, "
                  f"ωs = {p['omega_s'] * scale:.4g} {velocity_unit}, "
                  f"σ2 = {p['sigma2']:.4g} N m s/rad", fontsize=9)
    _mark_unreliable(fig, fit.reliability_)
    top.set_ylabel("steady torque |T_m| [N m]")
    top.legend(fontsize=8)
    bottom.axhline(0.0, color="k", lw=0.6)
    bottom.set_ylabel("residual [N m]")
    bottom.set_xlabel(f"speed |ω| [{velocity_unit}]")
    bottom.set_xscale("log")
    for ax in (top, bottom):
        ax.grid(alpha=0.3, which="both")
    return fig


def presliding_figure(fit: PreslidingFit, time: np.ndarray, torque: np.ndarray,
                      angle: np.ndarray, *, angle_unit: str = "deg") -> Figure:
    """Angle against torque (the presliding loops) and against time, data and fit."""
    scale = from_si(1.0, "rad", angle_unit)
    model = fit.predict(time, torque)
    fig = Figure(figsize=(7.5, 8.0), layout="constrained")
    loops, trace, residual = fig.subplots(3, 1, height_ratios=[3, 2, 1])
    loops.plot(torque, angle * scale, ".", ms=2, alpha=0.4, label="measured")
    loops.plot(torque, model * scale, "k-", lw=0.4, alpha=0.7, label="fit")
    loops.set_xlabel("motor torque [N m]")
    loops.set_ylabel(f"angle [{angle_unit}]")
    p = fit.params_
    loops.set_title(f"Presliding: σ0 = {p['sigma0']:.4g} N m/rad, σ1 = {p['sigma1']:.4g} "
                    "N m s/rad", fontsize=9)
    _mark_unreliable(fig, fit.reliability_)
    loops.legend(fontsize=8)
    trace.plot(time, angle * scale, lw=0.6, label="measured")
    trace.plot(time, model * scale, "k-", lw=0.6, label="fit")
    trace.set_ylabel(f"angle [{angle_unit}]")
    residual.plot(time, (angle - model) * scale, lw=0.5)
    residual.set_ylabel(f"residual [{angle_unit}]")
    residual.set_xlabel("time [s]")
    for ax in (loops, trace, residual):
        ax.grid(alpha=0.3)
    return fig
