"""How the loop is closed (DESIGN "Rig"; docs/model.md §6 and §3a.6).

``ideal``: continuous controller integrated with the plant. ``rig``: the controller
runs at ``sample_period`` with zero-order hold, reads an encoder quantised to
``encoder_resolution`` plus noise, estimates the rate from it, and its drive
saturates at ``drive_limit``.
"""

from __future__ import annotations

from typing import Any, Literal

from pydantic import Field, field_validator, model_validator

from eots.config._base import Dimensional, Model


class BackwardDifference(Model):
    """ω̂ = (θ_k − θ_{k−N}) / (N Ts), then a first-order low-pass at ``cutoff``."""

    kind: Literal["backward-difference"] = "backward-difference"
    window: int = Field(default=1, ge=1, le=1000)  # le = sim.rate_estimators.MAX_WINDOW
    cutoff: Dimensional("Hz") | None = Field(default=None, gt=0)


class TrackingObserver(Model):
    """Third-order linear extended-state observer of (θ, ω, a) from the quantised angle.

    e = θ_m − θ̂;  θ̂' = ω̂ + l1 e;  ω̂' = â + m (b U − (Kt Ke/(J R)) ω̂) + l2 e;  â' = l3 e,
    with the error polynomial (s + ω_b)(s² + 2ζω_b s + ω_b²), ω_b = 2π·bandwidth,
    ζ = ``damping`` (all poles at −ω_b for ζ = 1), and m = 1 when ``use_model``; advanced
    by forward Euler once per sample (``eots.sim.rate_estimators``). â absorbs friction
    and disturbance, so a constant torque leaves no rate bias.
    """

    kind: Literal["tracking-observer"] = "tracking-observer"
    bandwidth: Dimensional("Hz") = Field(default=20.0, gt=0)
    damping: float = Field(default=1.0, gt=0)
    use_model: bool = True


RateEstimator = BackwardDifference | TrackingObserver
MAX_SUBSTEPS = 1000


class Rig(Model):
    """Loop closure. Every value here is an assumption the report prints."""

    mode: Literal["ideal", "rig"] = "ideal"
    sample_period: Dimensional("s") = Field(default=1e-3, gt=0)
    encoder_resolution: Dimensional("rad") = Field(default=0.0, ge=0)
    angle_noise_std: Dimensional("rad") = Field(default=0.0, ge=0)
    rate_estimator: RateEstimator = Field(default_factory=BackwardDifference, discriminator="kind")
    drive_limit: Dimensional("V") | None = Field(default=None, gt=0)
    computation_delay: bool = False
    seed: int = 0

    @model_validator(mode="after")
    def _ideal_is_ideal(self) -> Rig:
        if self.mode == "ideal" and (self.encoder_resolution > 0 or self.angle_noise_std > 0):
            raise ValueError(
                "encoder_resolution and angle_noise_std apply to mode = 'rig' only; "
                "the ideal loop measures the true state"
            )
        return self


class Refinement(Model):
    """Substeps where the velocity error is near zero (ideal loop; docs/numerics.md "NFTSM
    ideal: refinement at e2 = 0"): a step that starts with |ω − yd'| below
    ``rate_error_below`` is taken as ``substeps`` steps of ``step / substeps``."""

    rate_error_below: Dimensional("rad/s") = Field(gt=0)
    substeps: int = Field(ge=2, le=MAX_SUBSTEPS)

    @field_validator("substeps", mode="before")
    @classmethod
    def _whole_number(cls, value: Any) -> Any:
        if isinstance(value, bool):
            raise ValueError(f"expected a whole number of substeps (2 … {MAX_SUBSTEPS}), got "
                             f"the boolean {str(value).lower()}")
        return value


class Solver(Model):
    """Fixed-step integration settings (docs/model.md §1 "Numerics"); ``refine``: none
    by default (every step the same), see :class:`Refinement`."""

    step: Dimensional("s") = Field(default=1e-4, gt=0, le=1e-2)
    log_period: Dimensional("s") = Field(default=1e-3, gt=0)
    max_rate: Dimensional("rad/s") = Field(default=50.0, gt=0)
    refine: Refinement | None = None
