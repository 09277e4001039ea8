"""Linearisation of the ideal loop at a stated operating point (docs/frequency.md §6).

python-control's ``linearize`` of :func:`eots.interop.to_nlsys` (a numerical Jacobian).
The point is stated by the caller: at rest (ω = yd' = 0) or on a constant-velocity
sliding point (ω = yd' = v ≠ 0, the bristle at its steady deflection). Only the error
dynamics need be stationary there (θ − yd constant), so θ' = v is allowed; any other
non-zero derivative is a warning, since the linear model then describes a passing state.
"""

from __future__ import annotations

import math
import warnings
from dataclasses import dataclass, field

import control
import numpy as np

from eots.config.plant import Axis
from eots.config.scenario import Scenario
from eots.interop.nlsys import controller_of, to_nlsys


class NotStationaryWarning(UserWarning):
    """The operating point is not an equilibrium of the error dynamics."""


def steady_bristle(axis: Axis, rate: float) -> float:
    """z where z' = 0 at constant ω: g(ω) sgn(ω) (eq. 3–4); 0 at rest or without bristles."""
    f = axis.friction
    if rate == 0.0 or f.sigma0 == 0.0:
        return 0.0
    g = (f.coulomb + (f.stiction - f.coulomb) * math.exp(-(rate / f.stribeck_velocity) ** 2))
    return math.copysign(g / f.sigma0, rate)


@dataclass(frozen=True)
class OperatingPoint:
    """Where to linearise: angle θ (rad), rate ω = yd' (rad/s), disturbance Δ (N m),
    the reference yd (default: θ, no error), the bristle z (default: its steady value at
    ω) and controller states by name (default: the controller's initial states)."""

    angle: float = 0.0
    rate: float = 0.0
    disturbance: float = 0.0
    reference: float | None = None
    bristle: float | None = None
    controller: dict[str, float] = field(default_factory=dict)

    def vectors(self, scenario: Scenario) -> tuple[np.ndarray, np.ndarray]:
        """(x, u) for :func:`to_nlsys`'s states and inputs."""
        ctl = controller_of(scenario)
        unknown = set(self.controller) - set(ctl.state_names)
        if unknown:
            raise ValueError(f"unknown controller states {sorted(unknown)}; valid: "
                             f"{', '.join(ctl.state_names)}")
        states = dict(zip(ctl.state_names, ctl.state_vector, strict=True)) | self.controller
        z = steady_bristle(scenario.axis, self.rate) if self.bristle is None else self.bristle
        x = np.array([self.angle, self.rate, z, *(states[n] for n in ctl.state_names)])
        yd = self.angle if self.reference is None else self.reference
        u = np.array([yd, self.rate, 0.0, self.disturbance])
        return x, u


def linearize(scenario: Scenario, operating_point: OperatingPoint = OperatingPoint(), *,
              tolerance: float = 1e-6) -> control.StateSpace:
    """The linear model of the ideal loop at ``operating_point``, with to_nlsys's names.

    Warns (:class:`NotStationaryWarning`) when a derivative other than θ' = yd' exceeds
    ``tolerance`` (SI) at the point.
    """
    sys = to_nlsys(scenario)
    x, u = operating_point.vectors(scenario)
    rates = np.asarray(sys.dynamics(0.0, x, u), dtype=float)
    rates[0] -= u[1]
    worst = int(np.argmax(np.abs(rates)))
    if abs(rates[worst]) > tolerance:
        warnings.warn(f"the operating point is not stationary: d({sys.state_labels[worst]})/dt "
                      f"= {rates[worst]:.3g}; the linear model describes a passing state",
                      NotStationaryWarning, stacklevel=2)
    return control.linearize(sys, x, u, copy_names=True, name=f"{sys.name}-linear")
