"""The ideal closed loop as a python-control ``NonlinearIOSystem`` (docs/frequency.md §6).

States ``angle, rate, bristle`` (θ, ω, z of docs/model.md §1) then the controller's own
(``DigitalController.state_names``); inputs ``yd, yd_rate, yd_accel, disturbance``;
outputs ``angle, rate, voltage, error`` (e = θ − yd). The plant is
:func:`eots.model.axis.axis_rates` (eq. 1, 3, 5), the controller the continuous law of
:meth:`eots.DigitalController.derivatives`, the drive limit ``rig.drive_limit``. The
rig's sampling, encoder and estimator are not modelled (the ideal loop), nor is the
projection of the estimates (a clamp after each engine step, not a term of the ODE):
use it where the projection is off or inactive.
"""

from __future__ import annotations

import warnings

import control
import numpy as np

from eots.config.scenario import Scenario
from eots.control.stepper import DigitalController
from eots.model.axis import axis_rates, plant_vector

PLANT_STATES = ("angle", "rate", "bristle")
INPUTS = ("yd", "yd_rate", "yd_accel", "disturbance")
OUTPUTS = ("angle", "rate", "voltage", "error")


class ProjectionIgnoredWarning(UserWarning):
    """The controller projects its estimates, which the continuous system does not."""


def controller_of(scenario: Scenario) -> DigitalController:
    """The scenario's controller, on its nominal axis and drive limit."""
    return DigitalController(scenario.controller, scenario.controller_model,
                             sample_period=scenario.rig.sample_period,
                             drive_limit=scenario.rig.drive_limit)


def to_nlsys(scenario: Scenario, *, name: str | None = None) -> control.NonlinearIOSystem:
    """The ideal plant + controller of ``scenario`` (module docstring for the signals)."""
    gains = scenario.controller
    estimation = getattr(gains, "estimation", None)  # the built-in observer's settings
    if estimation is not None and estimation.projection:
        warnings.warn(f"scenario {scenario.name!r}: the projection of the estimates is not "
                      "part of the continuous system; results differ from eots.simulate "
                      "wherever it acts", ProjectionIgnoredWarning, stacklevel=2)
    P = plant_vector(scenario.axis)
    ctl = controller_of(scenario)

    def law(x, u):
        ctl.set_state(x[3:])
        return ctl.derivatives(x[0], x[1], (u[0], u[1], u[2]))

    def updfcn(t, x, u, params):
        voltage, dstates = law(x, u)
        domega, dz, _, _ = axis_rates(x[2], x[1], voltage, u[3], P)
        return np.concatenate(((x[1], domega, dz), dstates))

    def outfcn(t, x, u, params):
        voltage, _ = law(x, u)
        return np.array([x[0], x[1], voltage, x[0] - u[0]])

    return control.nlsys(updfcn, outfcn, inputs=list(INPUTS), outputs=list(OUTPUTS),
                         states=[*PLANT_STATES, *ctl.state_names],
                         name=name or f"{scenario.name}-{gains.kind}")


def initial_state(scenario: Scenario) -> np.ndarray:
    """The state vector ``eots.simulate`` starts from: θ0, ω0, z = 0, initial estimates."""
    return np.concatenate(((scenario.initial_angle, scenario.initial_rate, 0.0),
                           controller_of(scenario).state_vector))
