"""The three identification jobs, each returning its results and the files to write.

Nothing here touches the disk except reading the input CSV: every output is built in
memory first (``Outcome.files``), so a caller writes all of them or none
(``eots.identify.io.write_outputs``). An axis preset (``identified.toml``) is built only
when every identified parameter is reliable, or when the caller accepts unreliable ones
(``accept_unreliable``; the preset's description then names them).
"""

from __future__ import annotations

import contextlib
import math
import warnings
from collections.abc import Iterator
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

from eots.config.plant import Axis
from eots.config.rig import Rig
from eots.identify import reliability
from eots.identify.diagnostics import IdentificationError
from eots.identify.excitation import PreslidingExcitation
from eots.identify.experiments import (
    IDENTIFICATION_RIG,
    StaticExperiment,
    StaticRecord,
    run_presliding_experiment,
    run_static_experiment,
)
from eots.identify.io import (
    CSV_FIRST_ROW,
    PRESLIDING_SI,
    STATIC_SI,
    check_units,
    csv_bytes,
    figure_bytes,
    read_presliding_csv,
    read_static_csv,
)
from eots.identify.outputs import (
    axis_toml,
    comparison,
    not_identified,
    presliding_entries,
    presliding_figure,
    presliding_summary,
    static_entries,
    static_summary,
    stribeck_figure,
)
from eots.identify.presliding import MAX_SAMPLES, PreslidingFit
from eots.identify.static import FRICTION_FIELDS, StaticFrictionFit
from eots.identify.validation import Where
from eots.io.jsonout import dumps_finite


@dataclass
class Outcome:
    """Fits, a JSON-able summary, the files to write (name → bytes) and the warnings."""

    summary: dict[str, Any]
    files: dict[str, bytes] = field(default_factory=dict)
    warnings: list[str] = field(default_factory=list)
    static: StaticFrictionFit | None = None
    presliding: PreslidingFit | None = None
    axis: Axis | None = None
    #: parameter → reasons, for every identified parameter that is not reliable
    unreliable: dict[str, list[str]] = field(default_factory=dict)
    #: an axis preset could be built but was not, because of ``unreliable``
    preset_withheld: bool = False

    def add_preset(self, axis: Axis, accept_unreliable: bool) -> None:
        """Keep ``axis`` as ``identified.toml`` unless it holds unreliable values not accepted."""
        if self.unreliable and not accept_unreliable:
            self.preset_withheld = True
            return
        if self.unreliable:
            names = ", ".join(self.unreliable)
            axis = axis.model_copy(update={"description": f"{axis.description}. UNRELIABLE "
                                           f"(accepted by the user): {names}"})
        self.axis = axis
        self.files["identified.toml"] = axis_toml(axis)


def _unreliable(*verdicts: dict[str, list[str]]) -> dict[str, list[str]]:
    return {name: why for name, why in reliability.merge(*verdicts).items() if why}


@contextlib.contextmanager
def _collecting(messages: list[str]) -> Iterator[None]:
    """Record the warnings raised inside, then raise them again for the caller."""
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        yield
    for w in caught:
        messages.append(f"{w.category.__name__}: {w.message}")
    for w in caught:
        warnings.warn_explicit(w.message, w.category, w.filename, w.lineno)


def _json(data: dict[str, Any]) -> bytes:
    """``data`` as indented JSON; a NaN or infinity is a one-line error naming its key."""
    return (dumps_finite(data, indent=2) + "\n").encode()


def identified_axis(base: Axis, name: str, description: str, **friction: float) -> Axis:
    """``base`` with identified friction values and μ = ν = 1 (identified values are the
    effective ones: what the plant shows, whatever its μ, ν)."""
    axis = base.with_friction(**friction, mu=1.0, nu=1.0)
    return axis.model_copy(update={"name": name, "description": description})


def static_job(path: Path, *, velocity_unit: str = "rad/s", torque_unit: str = "N*m",
               direction: str = "both", preset: Axis | None = None, name: str = "identified",
               plot_velocity_unit: str = "deg/s", torque_noise: float | None = None,
               accept_unreliable: bool = False) -> Outcome:
    """Fit a static-test CSV; files: static.json, static.png, identified.toml (with a preset,
    when reliable or accepted). With ``direction="each"`` the joint fit decides."""
    check_units({"velocity": plot_velocity_unit}, STATIC_SI)
    outcome = Outcome(summary={})
    with _collecting(outcome.warnings):
        velocity, torque = read_static_csv(path, velocity_unit=velocity_unit,
                                           torque_unit=torque_unit, direction=direction)
        fit = StaticFrictionFit(direction, torque_noise=torque_noise).fit(
            velocity, torque, where=_where(path))
        outcome.static = fit
        outcome.unreliable = _unreliable(fit.reliability_)
        outcome.summary = static_summary(fit, str(path)) | {
            "file_units": {"velocity": velocity_unit, "torque": torque_unit}}
        outcome.files["static.png"] = figure_bytes(
            stribeck_figure(fit, velocity, torque, velocity_unit=plot_velocity_unit))
        if preset is not None:
            outcome.add_preset(identified_axis(
                preset, name, f"Fc, Fs, ωs, σ2 identified from {path} (static test); motor "
                f"and σ0, σ1 from preset {preset.name!r}", **_checked(fit.friction_fields())),
                accept_unreliable)
    outcome.summary |= {"warnings": outcome.warnings, "preset_written": outcome.axis is not None}
    outcome.files["static.json"] = _json(outcome.summary)
    return outcome


def presliding_job(path: Path, preset: Axis, *, time_unit: str = "s", torque_unit: str = "N*m",
                   angle_unit: str = "rad", c1: float = 1.0, c2: float = 0.0,
                   resolution: float | None = None, name: str = "identified",
                   plot_angle_unit: str = "deg", angle_noise: float = 0.0,
                   max_samples: int | None = MAX_SAMPLES,
                   accept_unreliable: bool = False) -> Outcome:
    """Fit a presliding CSV with ``preset``'s J and static friction; files: presliding.json,
    presliding.png, identified.toml (when reliable or accepted)."""
    check_units({"angle": plot_angle_unit}, PRESLIDING_SI)
    outcome = Outcome(summary={})
    with _collecting(outcome.warnings):
        time, torque, angle = read_presliding_csv(path, time_unit=time_unit,
                                                  torque_unit=torque_unit, angle_unit=angle_unit,
                                                  max_rows=max_samples)
        fit = PreslidingFit(preset, c1=c1, c2=c2, resolution=resolution,
                            angle_noise=angle_noise, max_samples=max_samples).fit(
            time, torque, angle, where=_where(path))
        outcome.presliding = fit
        outcome.unreliable = _unreliable(fit.reliability_)
        outcome.summary = presliding_summary(fit, str(path)) | {
            "file_units": {"time": time_unit, "torque": torque_unit, "angle": angle_unit}}
        outcome.files["presliding.png"] = figure_bytes(
            presliding_figure(fit, time, torque, angle, angle_unit=plot_angle_unit))
        outcome.add_preset(identified_axis(
            preset, name, f"σ0, σ1 identified from {path} (presliding test); motor and Fc, Fs, "
            f"ωs, σ2 from {preset.name!r}", **_static_fields(preset), **fit.params_),
            accept_unreliable)
    outcome.summary |= {"warnings": outcome.warnings, "preset_written": outcome.axis is not None}
    outcome.files["presliding.json"] = _json(outcome.summary)
    return outcome


def effective_truth(axis: Axis) -> dict[str, float]:
    """What a perfect identification of ``axis`` returns: the μ, ν scalings folded into
    the parameters (F = μ(σ0 z + σ1 z') + ν σ2 ω with g = (Fc + …)/σ0 unchanged)."""
    f = axis.friction
    return {"Fc": f.mu * f.coulomb, "Fs": f.mu * f.stiction, "omega_s": f.stribeck_velocity,
            "sigma2": f.nu * f.sigma2, "sigma0": f.mu * f.sigma0, "sigma1": f.mu * f.sigma1}


def experiment_job(truth: Axis, *, rig: Rig = IDENTIFICATION_RIG,
                   static_design: StaticExperiment | None = None,
                   presliding_design: PreslidingExcitation | None = None,
                   units: dict[str, str] | None = None, name: str | None = None,
                   accept_unreliable: bool = False) -> Outcome:
    """Simulate both tests on ``truth``, fit them, compare with the truth, plot.

    The presliding test is designed from the *static fit* (its min(Fc, Fs)), as on a
    real rig; if presliding is not identifiable (e.g. below the encoder resolution) σ0, σ1
    are unreliable (not identified) and an accepted preset keeps ``truth``'s values. Static
    parameters resting on runs below the quantisation limit or with the drive saturated
    are unreliable. ``units`` sets the CSV columns' units (keys velocity, torque, time,
    angle; SI by default).
    """
    units = {"velocity": "rad/s", "torque": "N*m", "time": "s", "angle": "rad"} | (units or {})
    check_units({k: units[k] for k in STATIC_SI}, STATIC_SI)
    check_units({k: units[k] for k in PRESLIDING_SI}, PRESLIDING_SI)
    static_design = static_design or StaticExperiment()
    presliding_design = presliding_design or PreslidingExcitation()
    name = name or f"{truth.name}-identified"
    outcome = Outcome(summary={})
    with _collecting(outcome.warnings):
        record = run_static_experiment(truth, rig, static_design)
        direction = "each" if static_design.directions == "both" else static_design.directions
        static = StaticFrictionFit(direction).fit(record.velocity, record.torque,
                                                  where=Where("simulated static test"))
        _flag_static_runs(static, record, static_design, rig)
        outcome.static = static
        fields = _checked(static.friction_fields())
        after_static = identified_axis(truth, name, "", **fields)
        time, torque, angle = run_presliding_experiment(
            truth, rig, presliding_design, reference_torque=min(fields["coulomb"],
                                                                fields["stiction"]))
        failure = None
        try:
            outcome.presliding = PreslidingFit(after_static, angle_noise=rig.angle_noise_std).fit(
                time, torque, angle, where=Where("simulated presliding test"))
        except IdentificationError as exc:
            failure = str(exc)
            warnings.warn(f"presliding not identified: {exc}", UserWarning, stacklevel=2)
    estimates = static_entries(static)
    estimates.pop("directions", None)
    dynamic = {"sigma0": truth.friction.sigma0, "sigma1": truth.friction.sigma1}
    if outcome.presliding is not None:
        dynamic = outcome.presliding.params_
        estimates |= presliding_entries(outcome.presliding)
        dynamic_verdicts = outcome.presliding.reliability_
    else:
        estimates |= not_identified(tuple(dynamic), failure or "")
        dynamic_verdicts = {n: [e["reason"]] for n, e in estimates.items() if n in dynamic}
    outcome.unreliable = _unreliable(static.reliability_, dynamic_verdicts)
    which = "Fc, Fs, ωs, σ2, σ0, σ1" if outcome.presliding else "Fc, Fs, ωs, σ2 (σ0, σ1 copied)"
    outcome.add_preset(identified_axis(
        truth, name, f"{which} identified by `eots identify experiment` on a simulated rig "
        f"from preset {truth.name!r}", **fields, **dynamic), accept_unreliable)
    static_info = static_summary(static, "simulated static test") | {"file_units": {
        k: units[k] for k in STATIC_SI}}
    outcome.summary = {
        "truth_axis": truth.name, "rig": rig.model_dump(mode="json"),
        "static_design": static_design.model_dump(mode="json"),
        "presliding_design": presliding_design.model_dump(mode="json"),
        "static": static_info,
        "presliding": (presliding_summary(outcome.presliding, "simulated presliding test")
                       if outcome.presliding else {"identified": False}),
        "comparison": comparison(estimates, effective_truth(truth)),
        "static_runs": {"commanded_rad_s": record.commanded.tolist(),
                        "duration_s": record.duration.tolist(),
                        "saturated_fraction": record.saturated.tolist(),
                        "quantisation_limit_rad_s": static_design.quantisation_limit(rig)},
        "warnings": outcome.warnings,
        "preset_written": outcome.axis is not None,
    }
    outcome.files = {
        "static.csv": csv_bytes({"velocity": record.velocity, "torque": record.torque},
                                {k: units[k] for k in STATIC_SI}, STATIC_SI),
        "presliding.csv": csv_bytes({"time": time, "torque": torque, "angle": angle},
                                    {k: units[k] for k in PRESLIDING_SI}, PRESLIDING_SI),
        "static.png": figure_bytes(stribeck_figure(static, record.velocity, record.torque)),
        "experiment.json": _json(outcome.summary),
    } | outcome.files
    if outcome.presliding is not None:
        outcome.files["presliding.png"] = figure_bytes(
            presliding_figure(outcome.presliding, time, torque, angle))
    return outcome


def _flag_static_runs(fit: StaticFrictionFit, record: StaticRecord, design: StaticExperiment,
                      rig: Rig) -> None:
    """Mark the static parameters that rest on quantisation-limited or saturated runs."""
    limit = design.quantisation_limit(rig)
    fit.flag_rows(np.abs(record.commanded) < limit,
                  f"below the quantisation limit ½q√Kp = {limit:.3g} rad/s "
                  f"({math.degrees(limit):.3g} deg/s)")
    fit.flag_rows(record.saturated > 0, "with the drive saturated while averaging")


def _where(path: Path) -> Where:
    return Where(str(path), CSV_FIRST_ROW)


def _static_fields(axis: Axis) -> dict[str, float]:
    return {field_: float(getattr(axis.friction, field_)) for field_ in FRICTION_FIELDS.values()}


def _checked(fields: dict[str, float]) -> dict[str, float]:
    """Fitted static values that an axis preset accepts (Fc, Fs, ωs > 0)."""
    for key in ("coulomb", "stiction", "stribeck_velocity"):
        if not fields[key] > 0:
            raise IdentificationError(f"the fitted {key} is {fields[key]:g}; an axis preset "
                                      "needs it > 0, so no preset can be written")
    return fields
