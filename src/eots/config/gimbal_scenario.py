"""A two-axis scenario: an az-el gimbal on a moving base, one controller per axis (docs/gimbal.md).

Each axis has its own motor and LuGre friction (an :class:`Axis`), disturbance, gains
and reference. The references are the inertial angles φ about the gimbal axes
(docs/gimbal.md §4): constant zero holds the line of sight still in inertial space
(stabilisation); a moving reference follows a target moving in inertial space (the
LOS error is measured against the direction at the references' azimuth and elevation).
Both axes use the same controller kind (one compiled engine), each with its own gains.
"""

from __future__ import annotations

import math
from typing import Literal

from pydantic import Field, model_validator

from eots.config._base import Dimensional, Model
from eots.config.controllers import holds_gains
from eots.config.gimbal import BaseMotion, ConstantBaseMotion, Gimbal, Gyro, check_gyro
from eots.config.plant import Axis
from eots.config.rig import Rig, Solver
from eots.config.sampling import check_scenario_sampling
from eots.config.scenario import GainsField, ReferenceField
from eots.config.signals import Disturbance

AXIS_NAMES = ("azimuth", "elevation")


@holds_gains
class GimbalAxis(Model):
    """One gimbal axis: plant, controller, reference (inertial angle), disturbance, gyro,
    and its gimbal angle and rate at t = 0 (the inertial angle φ starts at that angle,
    docs/gimbal.md §10)."""

    name: Literal["azimuth", "elevation"]
    axis: Axis
    controller: GainsField
    reference: ReferenceField
    disturbance: Disturbance = Disturbance()
    gyro: Gyro | None = None
    initial_angle: Dimensional("rad") = 0.0
    initial_rate: Dimensional("rad/s") = 0.0

    @model_validator(mode="after")
    def _start(self) -> GimbalAxis:
        if self.name == "elevation" and not abs(self.initial_angle) < math.pi / 2:
            raise ValueError(f"initial_angle: the elevation must start within (-90°, 90°) "
                             f"(the azimuth rate is divided by cos θe); got "
                             f"{math.degrees(self.initial_angle):g}°")
        return self

    @property
    def controller_model(self) -> Axis:
        """The axis the controller believes in: μ = ν = 1 (as for one axis)."""
        return self.axis.with_friction(mu=1.0, nu=1.0)


class Sensors(Model):
    """Which rate each controller reads on the rig: ``encoder`` (the rig's rate estimator
    on the encoder angle), ``gyro`` (the axis's rate gyro) or ``blend`` (``blend`` × gyro
    + (1 − ``blend``) × encoder-derived). ``azimuth_gyro``: ``cross-elevation`` (on the
    elevation gimbal, the LOS cross-elevation rate with the sec θe correction, the usual
    EOTS layout) or ``azimuth-axis`` (on the azimuth gimbal, about its axis; docs/gimbal.md §4)."""

    rate_source: Literal["encoder", "gyro", "blend"] = "gyro"
    azimuth_gyro: Literal["cross-elevation", "azimuth-axis"] = "cross-elevation"
    #: the controllers' angle: ``navigation`` (encoder + the base's share from the vehicle's
    #: navigation, taken as exact), ``gyro`` (the gyro-held angle: the measured gyro rate
    #: integrated from the true angle at t = 0, drifting with the gyro's noise and bias, as
    #: a turret's stabiliser holds it) or ``tracker`` (a video tracker: the reference plus
    #: the LOS pointing error, what a track loop closes on; docs/gimbal.md §4, §10)
    angle_source: Literal["navigation", "gyro", "tracker"] = "navigation"
    blend: float = Field(default=0.5, ge=0, le=1)


@holds_gains
class GimbalScenario(Model):
    """Everything one two-axis simulation needs (``axes``: azimuth, then elevation)."""

    name: str = "custom"
    gimbal: Gimbal
    axes: tuple[GimbalAxis, ...]
    base_motion: BaseMotion = ConstantBaseMotion()
    sensors: Sensors = Sensors()
    rig: Rig = Rig()
    solver: Solver = Solver()
    duration: Dimensional("s") = Field(gt=0)
    controller_id: str = ""

    @model_validator(mode="after")
    def _check(self) -> GimbalScenario:
        names = tuple(a.name for a in self.axes)
        if len(self.axes) == 1:
            raise ValueError("axes: a gimbal scenario has 2 axes (azimuth, elevation); one "
                             "axis is a single-axis scenario ([axis], [controller] tables)")
        if names != AXIS_NAMES:
            raise ValueError(f"axes: expected 2 axes named azimuth, elevation in that order; "
                             f"got {len(self.axes)}: {', '.join(names) or 'none'}")
        kinds = {a.controller.kind for a in self.axes}
        if len(kinds) != 1:
            raise ValueError(f"axes: both axes must use the same controller kind (one compiled "
                             f"engine); got {', '.join(sorted(kinds))}")
        if self.rig.mode == "rig":
            if self.rig.sample_period < self.solver.step * (1 - 1e-9):
                raise ValueError(f"rig.sample_period ({self.rig.sample_period:g} s) must not be "
                                 f"shorter than solver.step ({self.solver.step:g} s)")
            for a in self.axes:
                if a.gyro is not None:
                    check_gyro(a.gyro, self.rig.sample_period, f"axes.{a.name}.gyro")
                elif self.sensors.rate_source != "encoder":
                    raise ValueError(f"axes.{a.name}.gyro: missing, but sensors.rate_source = "
                                     f"{self.sensors.rate_source!r} reads a gyro")
            if self.sensors.angle_source == "gyro" and self.sensors.rate_source == "encoder":
                raise ValueError("sensors.angle_source = 'gyro' integrates the gyro rate; "
                                 "sensors.rate_source must be 'gyro' or 'blend', not 'encoder'")
        elif self.sensors.angle_source == "gyro":
            raise ValueError("sensors.angle_source = 'gyro' is a rig sensor (rig.mode = 'rig'); "
                             "the ideal loop reads the true inertial angles")
        if self.solver.log_period > self.duration:
            raise ValueError("solver.log_period exceeds the duration")
        if self.solver.refine is not None:
            raise ValueError("solver.refine: the two-axis engine takes fixed steps only; "
                             "remove it")
        check_scenario_sampling(self)
        return self

    @property
    def azimuth(self) -> GimbalAxis:
        return self.axes[0]

    @property
    def elevation(self) -> GimbalAxis:
        return self.axes[1]
