"""The presliding test's torque profile (docs/model.md §5: "torque ramps below breakaway").

Three parts, each scaled by a reference torque F_ref = min(Fc, Fs) (the smallest steady
friction: a torque below it cannot sustain sliding whatever the speed):

1. a slow triangle 0 → +a_r → −a_r → 0: quasi-static, gives ΔT/Δθ for eq. 11;
2. a logarithmic chirp of amplitude a_c through the presliding resonance √(σ0/J): its
   peak height is set by the damping, so σ1 becomes observable;
3. torque steps 0 → ±a_s held ``step_hold``: their ringing decays at (σ1 + σ2)/(2J).

Levels are fractions of F_ref. Rests of zero torque separate the parts.
"""

from __future__ import annotations

import numpy as np
from pydantic import Field, model_validator
from scipy.signal import chirp

from eots.config._base import Dimensional, Model


class PreslidingExcitation(Model):
    """Torque profile of the presliding test (levels are fractions of min(Fc, Fs))."""

    ramp_level: float = Field(default=0.8, gt=0, lt=1)
    ramp_time: Dimensional("s") = Field(default=4.0, gt=0)
    chirp_level: float = Field(default=0.25, ge=0, lt=1)
    chirp_time: Dimensional("s") = Field(default=4.0, gt=0)
    chirp_start: Dimensional("Hz") = Field(default=2.0, gt=0)
    chirp_stop: Dimensional("Hz") = Field(default=80.0, gt=0)
    step_level: float = Field(default=0.5, ge=0, lt=1)
    step_hold: Dimensional("s") = Field(default=0.3, gt=0)
    steps: int = Field(default=4, ge=0, description="number of +/− step pairs")
    rest: Dimensional("s") = Field(default=0.5, gt=0)

    @model_validator(mode="after")
    def _band(self) -> PreslidingExcitation:
        if not self.chirp_start < self.chirp_stop:
            raise ValueError(f"chirp_start ({self.chirp_start:g} Hz) must be below chirp_stop "
                             f"({self.chirp_stop:g} Hz)")
        return self


def presliding_torque(design: PreslidingExcitation, reference_torque: float,
                      sample_period: float) -> tuple[np.ndarray, np.ndarray]:
    """(time, torque) sampled every ``sample_period``; torque in N m."""
    if not reference_torque > 0:
        raise ValueError(f"reference torque must be > 0 N m; got {reference_torque}")
    if design.chirp_level > 0 and design.chirp_stop >= 0.25 / sample_period:
        raise ValueError(f"chirp_stop ({design.chirp_stop:g} Hz) must stay below a quarter of "
                         f"the sample rate ({0.25 / sample_period:g} Hz)")

    def samples(duration: float) -> int:
        return max(1, round(duration / sample_period))

    rest = np.zeros(samples(design.rest))
    quarter = samples(design.ramp_time / 4)
    up = np.arange(quarter) / quarter
    a_r = design.ramp_level * reference_torque
    parts = [rest, a_r * up, a_r * (1 - 2 * np.arange(2 * quarter) / (2 * quarter)),
             a_r * (up - 1), rest]
    if design.chirp_level > 0:
        t = np.arange(samples(design.chirp_time)) * sample_period
        sweep = chirp(t, design.chirp_start, t[-1], design.chirp_stop, method="logarithmic",
                      phi=-90)
        parts += [design.chirp_level * reference_torque * sweep, rest]
    a_s = design.step_level * reference_torque
    for _ in range(design.steps if design.step_level > 0 else 0):
        hold = samples(design.step_hold)
        parts += [np.full(hold, a_s), np.zeros(hold), np.full(hold, -a_s), np.zeros(hold)]
    torque = np.concatenate(parts)
    return np.arange(torque.size) * sample_period, torque
