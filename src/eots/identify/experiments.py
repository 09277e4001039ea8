"""Simulated identification tests on the project's own rig (docs/model.md §5, issue 5).

Static test: one closed-loop run per speed ω_j through the engine (rig mode: sampled,
quantised, noisy angle, estimated rate, drive limit), a PID position loop on the ramp
yd = ω_j t (a constant-speed loop), no friction feed-forward. After a settling time the
steady motor torque is averaged over a window: T_m = (Kt/R)(mean U − Ke ω̄) with ω̄ the
encoder displacement over the window divided by its duration, i.e. only measured data.

Presliding test: a current-mode (torque) drive, so no loop closes around the friction;
the torque profile (``excitation``) stays below min(Fc, Fs), the smallest steady
friction, so no sliding can be sustained; the angle goes through the same encoder model
as the rig (noise, then mid-tread quantisation).
"""

from __future__ import annotations

import math
import warnings
from dataclasses import dataclass
from typing import Literal

import numpy as np
from pydantic import Field, model_validator

from eots.config._base import Dimensional, Model
from eots.config.controllers import PIDGains
from eots.config.plant import Axis
from eots.config.rig import Rig, Solver, TrackingObserver
from eots.config.scenario import Scenario
from eots.config.signals import RampReference
from eots.identify.diagnostics import QuantisationLimitWarning, SaturationWarning
from eots.identify.excitation import PreslidingExcitation, presliding_torque
from eots.model.axis import plant_vector
from eots.model.open_loop import run_open_loop, torque_driven
from eots.sim.simulate import simulate

DEG = math.pi / 180.0
#: The rig of the paper's experiments (docs/model.md §6) with a rate observer suited to a speed
#: loop.
IDENTIFICATION_RIG = Rig(mode="rig", sample_period=1e-3, encoder_resolution=0.01 * DEG,
                         rate_estimator=TrackingObserver(bandwidth=50.0), drive_limit=24.0,
                         computation_delay=True)
#: Plant steps per sample, as in the rig scenarios (the engine is exact in steady sliding
#: at any h·|ω|/g(ω), docs/numerics.md).
PLANT_SUBSTEPS = 10
#: Noise stream of the presliding test (the static runs use streams 0, 1, …).
PRESLIDING_STREAM = 1_000_000


class StaticExperiment(Model):
    """Design of the constant-speed test.

    Speeds: ``count`` log-spaced magnitudes per direction from ``min_speed`` (default
    ωs/10 of the axis tested) to ``max_speed`` (default half the no-load speed
    U_max/Ke). Loop: PID with a triple pole at −``loop_bandwidth`` (Kp = 3p², Ki = p³,
    Kd = 3p). Each run starts at the commanded speed, settles for
    max(``min_settle``, ``settle_angle``/|ω|) and averages over
    max(``min_window``, ``window_counts`` encoder counts of travel), each capped at
    ``max_time``.
    """

    count: int = Field(default=16, ge=5, le=200, description="speeds per direction, > 4")
    min_speed: Dimensional("rad/s") | None = Field(default=None, gt=0)
    max_speed: Dimensional("rad/s") | None = Field(default=None, gt=0)
    directions: Literal["both", "positive", "negative"] = "both"
    loop_bandwidth: Dimensional("rad/s") = Field(default=60.0, gt=0)
    settle_angle: Dimensional("rad") = Field(default=0.1 * DEG, gt=0)
    min_settle: Dimensional("s") = Field(default=0.5, gt=0)
    window_counts: int = Field(default=500, ge=1)
    min_window: Dimensional("s") = Field(default=1.0, gt=0)
    max_time: Dimensional("s") = Field(default=30.0, gt=0)

    @model_validator(mode="after")
    def _range(self) -> StaticExperiment:
        if self.min_speed and self.max_speed and not self.min_speed < self.max_speed:
            raise ValueError(f"min_speed ({self.min_speed:g} rad/s) must be below max_speed "
                             f"({self.max_speed:g} rad/s)")
        return self

    def gains(self) -> PIDGains:
        p = self.loop_bandwidth
        return PIDGains(kp=3 * p * p, ki=p ** 3, kd=3 * p)

    def speeds(self, axis: Axis, rig: Rig) -> np.ndarray:
        """The signed speed grid (rad/s): positive magnitudes first, then negative."""
        low = self.min_speed or 0.1 * axis.friction.stribeck_velocity
        if self.max_speed is not None:
            high = self.max_speed
        elif rig.drive_limit is not None and axis.motor.back_emf_constant > 0:
            high = 0.5 * rig.drive_limit / axis.motor.back_emf_constant
        else:
            raise ValueError("max_speed is needed when the rig has no drive limit or Ke = 0")
        if not low < high:
            raise ValueError(f"speed grid: min_speed {low:g} rad/s is not below max_speed "
                             f"{high:g} rad/s")
        grid = np.geomspace(low, high, self.count)
        return {"both": np.concatenate([grid, -grid]), "positive": grid,
                "negative": -grid}[self.directions]

    def quantisation_limit(self, rig: Rig) -> float:
        """½ q √Kp (rad/s): below it each encoder count steps the loop torque by J Kp q
        often enough to dither the bristles (calibrated by simulation, docs/identification.md)."""
        return 0.5 * rig.encoder_resolution * math.sqrt(self.gains().kp)


@dataclass(frozen=True)
class StaticRecord:
    """Measured (velocity, torque) pairs plus what each run looked like."""

    velocity: np.ndarray
    torque: np.ndarray
    commanded: np.ndarray
    duration: np.ndarray
    saturated: np.ndarray  # fraction of the averaging window at the drive limit


def _seed(seed: int, stream: int) -> int:
    """An independent, reproducible seed for run ``stream`` of an experiment seeded ``seed``."""
    return int(np.random.SeedSequence([seed, stream]).generate_state(1)[0])


def _static_run(axis: Axis, rig: Rig, design: StaticExperiment, omega: float, stream: int
                ) -> tuple[float, float, float, float]:
    """(velocity, torque, duration, saturated fraction) of one constant-speed run."""
    ts, q = rig.sample_period, rig.encoder_resolution
    settle = min(design.max_time, max(design.min_settle, design.settle_angle / abs(omega)))
    window = min(design.max_time, max(design.min_window, design.window_counts * q / abs(omega)))
    samples = math.ceil((settle + window) / ts)
    gains = design.gains()
    scenario = Scenario(
        name=f"static {omega:+.4g} rad/s", axis=axis, controller=gains,
        controller_id=gains.kind, reference=RampReference(rate=omega), initial_rate=omega,
        rig=rig.model_copy(update={"seed": _seed(rig.seed, stream)}),
        solver=Solver(step=ts / PLANT_SUBSTEPS, log_period=ts, max_rate=max(50.0, 4 * abs(omega))),
        duration=samples * ts)
    result = simulate(scenario)
    steady = result.t >= samples * ts - window - 0.5 * ts
    t, angle, volts = result.t[steady], result.angle_meas[steady], result.voltage[steady]
    velocity = (angle[-1] - angle[0]) / (t[-1] - t[0])
    m = axis.motor
    torque = m.torque_constant * (volts.mean() - m.back_emf_constant * velocity) / m.resistance
    limit = rig.drive_limit or math.inf
    saturated = float(np.mean(np.abs(volts) >= limit * (1 - 1e-9)))
    return velocity, torque, samples * ts, saturated


def run_static_experiment(axis: Axis, rig: Rig = IDENTIFICATION_RIG,
                          design: StaticExperiment | None = None) -> StaticRecord:
    """Constant-speed runs on ``axis`` (the truth) through ``rig``; warns on doubtful runs."""
    design = design or StaticExperiment()
    _require_rig(rig)
    speeds = design.speeds(axis, rig)
    limit = design.quantisation_limit(rig)
    slow = speeds[np.abs(speeds) < limit]
    if slow.size:
        warnings.warn(
            f"static test: {slow.size} of {speeds.size} speeds are below the quantisation limit "
            f"½q√Kp = {limit:.3g} rad/s ({limit / DEG:.3g} deg/s) of a "
            f"{rig.encoder_resolution / DEG:g}° encoder under a {design.loop_bandwidth:g} rad/s "
            "loop: each count steps the "
            "torque and dithers the bristles, so their steady torque is not the Stribeck curve",
            QuantisationLimitWarning, stacklevel=2)
    runs = np.array([_static_run(axis, rig, design, w, j) for j, w in enumerate(speeds)])
    record = StaticRecord(velocity=runs[:, 0], torque=runs[:, 1], commanded=speeds,
                          duration=runs[:, 2], saturated=runs[:, 3])
    hit = speeds[record.saturated > 0]
    if hit.size:
        warnings.warn(
            f"static test: the drive saturated while averaging at {hit.size} speeds (e.g. "
            f"{hit[0]:+.3g} rad/s); their torque is biased: lower max_speed",
            SaturationWarning, stacklevel=2)
    return record


def run_presliding_experiment(axis: Axis, rig: Rig = IDENTIFICATION_RIG,
                              design: PreslidingExcitation | None = None, *,
                              reference_torque: float | None = None, substeps: int = 10
                              ) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """(time, torque, measured angle) of a presliding test on ``axis`` (the truth).

    ``reference_torque`` scales the excitation (default min(Fc, Fs) of ``axis``; pass the
    static fit's value to design the test from measured data). The plant is integrated
    with ``substeps`` steps per sample.
    """
    design = design or PreslidingExcitation()
    _require_rig(rig)
    f = axis.friction
    level = reference_torque if reference_torque is not None else min(f.coulomb, f.stiction)
    time, torque = presliding_torque(design, level, rig.sample_period)
    states = run_open_loop(torque_driven(plant_vector(axis)), time, torque, np.zeros(3),
                           substeps)
    if not np.all(np.isfinite(states)):
        raise RuntimeError("presliding simulation became non-finite")
    rng = np.random.default_rng(_seed(rig.seed, PRESLIDING_STREAM))
    angle = states[:, 0] + rng.normal(0.0, rig.angle_noise_std, time.size)
    q = rig.encoder_resolution
    if q > 0:
        angle = q * np.floor(angle / q + 0.5)
    return time, torque, angle


def _require_rig(rig: Rig) -> None:
    if rig.mode != "rig":
        raise ValueError("identification experiments simulate the sensors: rig.mode must be "
                         "'rig'")
