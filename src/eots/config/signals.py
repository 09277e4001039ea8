"""Reference trajectories and disturbance torques (DESIGN "Reference", "Disturbance").

A reference is a sum of sines, a (pre-filtered) step, a ramp, or a table from CSV; a
disturbance Δ(t) is a constant + sines + seeded band-limited noise + a table. Values
are SI radians / N m; TOML strings carry units.
"""

from __future__ import annotations

from pathlib import Path
from typing import Literal

from pydantic import Field, model_validator

from eots.config._base import Dimensional, Model, Unit


class Sine(Model):
    """amplitude · sin(2π f t + phase)."""

    amplitude: Dimensional("rad")
    frequency: Dimensional("Hz") = Field(gt=0)
    phase: Dimensional("rad") = 0.0


class SineReference(Model):
    """yd = offset + Σ sines; ``multisine`` is this with several components."""

    kind: Literal["sine"] = "sine"
    offset: Dimensional("rad") = 0.0
    components: tuple[Sine, ...] = Field(min_length=1)

    @property
    def amplitude(self) -> float:
        """Sum of component amplitudes (an upper bound of |yd − offset|)."""
        return sum(abs(c.amplitude) for c in self.components)


class StepReference(Model):
    """A step of ``amplitude`` at ``time``; optionally pre-filtered.

    ``prefilter = "none"`` is the raw step (yd' = yd'' = 0 except at the jump);
    ``"minimum-jerk"`` replaces the jump by the quintic y = A(10τ³ − 15τ⁴ + 6τ⁵),
    τ = (t − time)/rise_time, so yd, yd', yd'' are continuous.
    """

    kind: Literal["step"] = "step"
    amplitude: Dimensional("rad")
    time: Dimensional("s") = Field(default=0.0, ge=0)
    initial: Dimensional("rad") = 0.0
    prefilter: Literal["none", "minimum-jerk"] = "none"
    rise_time: Dimensional("s") = Field(default=0.0, ge=0)

    @model_validator(mode="after")
    def _rise(self) -> StepReference:
        if self.prefilter == "minimum-jerk" and self.rise_time <= 0:
            raise ValueError("a minimum-jerk step needs rise_time > 0")
        return self


class RampReference(Model):
    """yd = initial + rate · (t − time) after ``time`` (a constant-speed move)."""

    kind: Literal["ramp"] = "ramp"
    rate: Dimensional("rad/s")
    time: Dimensional("s") = Field(default=0.0, ge=0)
    initial: Dimensional("rad") = 0.0


class TableReference(Model):
    """yd from a CSV with columns ``time`` and ``angle`` (yd', yd'' by splines).

    The table must cover the run, 0 … duration, unless ``hold_last`` (then its first
    and last values are held beyond its ends); checked by the Scenario.
    """

    kind: Literal["table"] = "table"
    file: Path
    time_unit: Unit("s") = "s"
    angle_unit: Unit("rad") = "rad"
    hold_last: bool = False


Reference = SineReference | StepReference | RampReference | TableReference


class Noise(Model):
    """Gaussian torque noise, low-pass filtered to ``bandwidth``, reproducible by ``seed``."""

    std: Dimensional("N*m") = Field(ge=0)
    bandwidth: Dimensional("Hz") = Field(gt=0)
    seed: int = 0


class TorqueTable(Model):
    """Δ(t) from a CSV with columns ``time`` and ``torque``, linearly interpolated; must
    cover the run unless ``hold_last`` (as :class:`TableReference`)."""

    file: Path
    time_unit: Unit("s") = "s"
    torque_unit: Unit("N*m") = "N*m"
    hold_last: bool = False


class TorqueSine(Model):
    """amplitude · sin(2π f t + phase) in N m."""

    amplitude: Dimensional("N*m")
    frequency: Dimensional("Hz") = Field(gt=0)
    phase: Dimensional("rad") = 0.0


class Disturbance(Model):
    """Lumped disturbance torque Δ(t) of eq. 1, the sum of all parts given."""

    constant: Dimensional("N*m") = 0.0
    sines: tuple[TorqueSine, ...] = ()
    noise: Noise | None = None
    table: TorqueTable | None = None

    @property
    def bound(self) -> float:
        """A deterministic bound of |Δ| (noise counted at 4σ; table not counted)."""
        b = abs(self.constant) + sum(abs(s.amplitude) for s in self.sines)
        if self.noise is not None:
            b += 4 * self.noise.std
        return b
