"""Step-by-step controller API, as on the target DSP (issue "step-by-step API").

>>> ctl = DigitalController(gains, nominal_axis, sample_period=1e-3, drive_limit=24.0)
>>> ctl.reset()
>>> u = ctl.update(t, angle_meas, rate_meas, Reference(yd, yd_rate, yd_accel))

``update`` calls the same compiled ``sample_update`` as the engine's rig mode (the
controller's kind is looked up in :mod:`eots.control.registry`), so a full run
reproduces the engine's voltages exactly.
"""

from __future__ import annotations

from typing import NamedTuple

import numpy as np

from eots.config.controllers import Gains
from eots.config.plant import Axis
from eots.control.registry import controller_kind


class Reference(NamedTuple):
    """yd (rad), yd' (rad/s), yd'' (rad/s²) at one sample."""

    yd: float
    yd_rate: float = 0.0
    yd_accel: float = 0.0


class DigitalController:
    """One controller instance with its own states, advanced once per sample."""

    def __init__(self, gains: Gains, nominal: Axis, *, sample_period: float,
                 drive_limit: float | None = None) -> None:
        if not sample_period > 0:
            raise ValueError(f"sample_period must be > 0 s; got {sample_period}")
        from eots.sim import engine  # compiled on first use

        self.gains = gains
        self.sample_period = float(sample_period)
        self.kind = controller_kind(gains.kind)
        self._engine = engine
        self._params = self.kind.inputs(gains, nominal, drive_limit)
        n = len(self.kind.states)
        self._dx = np.zeros(n)
        self._relax = np.zeros(n)
        self.reset()

    def reset(self) -> None:
        """Back to the initial states (built-ins: ẑ = 0, μ̂ = μ0, ν̂ = ν0, Δ̂ = Δ0, χ = 0)."""
        self._state = self.kind.initial(self.gains)
        self.last_sliding = 0.0
        self.last_friction_estimate = 0.0
        self.last_unsaturated = 0.0

    @property
    def state(self) -> dict[str, float]:
        """The controller's internal states by name."""
        return dict(zip(self.kind.states, map(float, self._state), strict=True))

    @property
    def state_names(self) -> tuple[str, ...]:
        """Names of the entries of :attr:`state_vector`, in order."""
        return tuple(self.kind.states)

    @property
    def state_vector(self) -> np.ndarray:
        """A copy of the internal states, ordered as :attr:`state_names`."""
        return self._state.copy()

    def set_state(self, values) -> None:
        """Replace the internal states (ordered as :attr:`state_names`)."""
        values = np.asarray(values, dtype=float)
        if values.shape != self._state.shape:
            raise ValueError(f"expected {self._state.size} states {self.state_names}; "
                             f"got shape {values.shape}")
        self._state = values.copy()

    def derivatives(self, angle: float, rate: float,
                    reference: Reference | tuple[float, float, float]) -> tuple[float, np.ndarray]:
        """The continuous-time law at the current states: (U saturated, d(states)/dt).

        What the engine's ideal mode integrates; the states are not changed.
        """
        yd, yd1, yd2 = reference
        u, _u_raw, _s, _f_hat = self._engine.evaluate(
            self._params, self._state.copy(), float(angle), float(rate), float(yd),
            float(yd1), float(yd2), self._dx, self._relax)
        return float(u), self._dx.copy()

    def update(self, t: float, angle_meas: float, rate_meas: float,
               reference: Reference | tuple[float, float, float]) -> float:
        """The drive voltage U for this sample; advances the states by one sample period.

        ``t`` is accepted for logging symmetry with the DSP loop; the law is time-invariant.
        """
        yd, yd1, yd2 = reference
        u, u_raw, s, f_hat = self._engine.sample_update(
            self._params, self._state, float(angle_meas), float(rate_meas), float(yd),
            float(yd1), float(yd2), self.sample_period, self._dx, self._relax)
        self.last_sliding, self.last_friction_estimate, self.last_unsaturated = s, f_hat, u_raw
        return float(u)
