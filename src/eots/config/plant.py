"""Axis and friction parameters (docs/model.md §1, paper Table 1), validated and in SI radians."""

from __future__ import annotations

import math
import warnings

from pydantic import Field, PositiveFloat, field_validator, model_validator

from eots.config._base import Dimensional, Model


class StribeckWarning(UserWarning):
    """Stiction below Coulomb friction: the Stribeck curve has no dip (docs/model.md §1)."""


class Motor(Model):
    """DC motor and load of one gimbal axis (paper eq. 1)."""

    inertia: Dimensional("kg*m**2") = Field(gt=0, description="J, gimbal + payload")
    torque_constant: Dimensional("N*m/A") = Field(gt=0, description="Kt")
    back_emf_constant: Dimensional("V*s/rad") = Field(ge=0, description="Ke")
    resistance: Dimensional("ohm") = Field(gt=0, description="R, armature resistance")

    @property
    def input_gain(self) -> float:
        """b = Kt / (J R): rad/s² per volt (docs/model.md §3)."""
        return self.torque_constant / (self.inertia * self.resistance)


class Bounds(Model):
    """A closed interval [low, high] for a friction-scaling factor."""

    low: float = Field(ge=0)
    high: PositiveFloat

    @model_validator(mode="after")
    def _ordered(self) -> Bounds:
        if not self.low <= self.high:
            raise ValueError(f"low must not exceed high; got [{self.low}, {self.high}]")
        return self


class Friction(Model):
    """LuGre friction (eq. 2–4) with the μ, ν modification of eq. 5.

    ``mu`` and ``nu`` are the *true* plant's scale factors; the controllers only know
    the nominal σ's. Their bounds are the interval the paper states and the one the
    projection of μ̂, ν̂ uses.
    """

    sigma0: Dimensional("N*m/rad") = Field(ge=0, description="bristle stiffness; 0: none")
    sigma1: Dimensional("N*m*s/rad") = Field(ge=0, description="bristle damping")
    sigma2: Dimensional("N*m*s/rad") = Field(ge=0, description="viscous friction")
    coulomb: Dimensional("N*m") = Field(ge=0, description="Fc")
    stiction: Dimensional("N*m") = Field(ge=0, description="Fs")
    stribeck_velocity: Dimensional("rad/s") = Field(gt=0, description="ωs")
    mu: float = Field(default=1.0, gt=0, description="true bristle-term scale μ")
    nu: float = Field(default=1.0, ge=0, description="true viscous-term scale ν")
    mu_bounds: Bounds = Bounds(low=0.5, high=2.0)
    nu_bounds: Bounds = Bounds(low=0.5, high=2.0)

    @model_validator(mode="after")
    def _check(self) -> Friction:
        lugre = (self.sigma0, self.coulomb, self.stiction)
        if min(lugre) == 0 and (max(lugre) > 0 or self.sigma1 > 0):
            raise ValueError("LuGre needs sigma0, coulomb, stiction > 0; no LuGre friction needs "
                             "sigma0 = sigma1 = coulomb = stiction = 0; got (sigma0, coulomb, "
                             f"stiction, sigma1) = {(*lugre, self.sigma1)}")
        for name in ("mu", "nu"):
            value, b = getattr(self, name), getattr(self, f"{name}_bounds")
            if not b.low <= value <= b.high:
                raise ValueError(f"{name} = {value} lies outside {name}_bounds [{b.low}, {b.high}]")
        return self

    def warn_if_no_stribeck_dip(self, source: str = "friction") -> None:
        """Warn (do not fix) when Fs < Fc, as in the published Table 1 (docs/model.md §1)."""
        if self.stiction < self.coulomb:
            warnings.warn(
                f"{source}: stiction Fs = {self.stiction:g} N m is below Coulomb Fc = "
                f"{self.coulomb:g} N m, so the Stribeck curve has no dip (Table 1 as "
                "published; the preset 'paper-2019-swapped' exchanges them)",
                StribeckWarning,
                stacklevel=3,
            )

    @property
    def bristle_bound(self) -> float:
        """max(Fs, Fc)/σ0: the largest physical bristle deflection (docs/model.md §3a.2)."""
        return max(self.stiction, self.coulomb) / self.sigma0 if self.sigma0 > 0 else 0.0

    @field_validator("stribeck_velocity")
    @classmethod
    def _finite(cls, v: float) -> float:
        if not math.isfinite(v):
            raise ValueError("must be finite")
        return v


class Axis(Model):
    """One gimbal axis: motor + friction (DESIGN "Axis")."""

    name: str = "custom"
    description: str = ""
    motor: Motor
    friction: Friction

    def with_friction(self, *, require_units: bool = False, **changes: float | str) -> Axis:
        """A copy with friction fields changed (validated again); ``require_units``: the
        changed dimensional fields must be text with a unit, as from a CLI or TOML."""
        data = self.friction.model_dump() | changes
        context = {"require_units": set(changes) if require_units else False}
        friction = Friction.model_validate(data, context=context)
        return self.model_copy(update={"friction": friction})
