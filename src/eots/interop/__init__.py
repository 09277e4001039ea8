"""python-control interoperability (docs/frequency.md §6).

>>> import control
>>> from eots.interop import to_nlsys, linearize, OperatingPoint
>>> sys = to_nlsys(scenario)                       # control.NonlinearIOSystem
>>> lin = linearize(scenario, OperatingPoint())     # control.StateSpace, at rest
>>> control.frequency_response(lin[lin.find_output("error"), lin.find_input("disturbance")])

Two axes (docs/frequency.md §10): ``axis_loop(gimbal_scenario, "elevation", "rig")`` is
one gimbal axis's open loop at the zero state, ``axis_margins`` its margins.
"""

from eots.interop.axis_margins import Margins, axis_loop, axis_margins
from eots.interop.linearize import (
    NotStationaryWarning,
    OperatingPoint,
    linearize,
    steady_bristle,
)
from eots.interop.nlsys import (
    INPUTS,
    OUTPUTS,
    ProjectionIgnoredWarning,
    initial_state,
    to_nlsys,
)

__all__ = [
    "INPUTS",
    "OUTPUTS",
    "Margins",
    "NotStationaryWarning",
    "OperatingPoint",
    "ProjectionIgnoredWarning",
    "axis_loop",
    "axis_margins",
    "initial_state",
    "linearize",
    "steady_bristle",
    "to_nlsys",
]
