"""The error sources of a two-axis run, each of which can be switched off (issue 21 item 5).

A jitter budget (docs/gimbal.md §7a) runs a scenario with every source on, then once
with each source off in turn, then with all of them off. Switching a source off edits the
scenario, nothing else:

- ``base motion``: a fixed base (:class:`~eots.config.gimbal.ConstantBaseMotion` at zero);
- ``friction``: every LuGre and viscous coefficient of both axes 0, in the plant and so in
  the controllers' nominal model (a frictionless axis, as ``presets/axes/frictionless``);
- ``gyro errors``: the gyros' noise density, bias and quantisation 0 (their bandwidth
  stays: it is dynamics, not an error);
- ``encoder``: no encoder quantisation (``rig.encoder_resolution = 0``) and no angle noise;
- ``disturbance``: no torque disturbance on either axis;
- ``drive limit``: an unlimited drive (``rig.drive_limit`` unset).

What remains with every source off is the run's floor: zero for a scenario that holds the
LOS still, the tracking error of a moving target otherwise.
"""

from __future__ import annotations

from collections.abc import Callable
from typing import Any

from eots.config.gimbal_scenario import GimbalScenario

Data = dict[str, Any]

#: LuGre and viscous coefficients set to 0 by "friction" (ωs, μ, ν stay: they scale zeros)
FRICTION_COEFFICIENTS = ("sigma0", "sigma1", "sigma2", "coulomb", "stiction")


def _axes(data: Data, edit: Callable[[Data], Data]) -> Data:
    return data | {"axes": [edit(dict(a)) for a in data["axes"]]}


def _frictionless(axis: Data) -> Data:
    friction = axis["axis"]["friction"] | dict.fromkeys(FRICTION_COEFFICIENTS, 0.0)
    return axis | {"axis": axis["axis"] | {"friction": friction}}


def _ideal_gyro(axis: Data) -> Data:
    if axis["gyro"] is None:
        return axis
    return axis | {"gyro": axis["gyro"] | {"noise_density": 0.0, "bias": 0.0,
                                           "quantisation": 0.0}}


SOURCES: dict[str, Callable[[Data], Data]] = {
    "base motion": lambda d: d | {"base_motion": {"kind": "constant"}},
    "friction": lambda d: _axes(d, _frictionless),
    "gyro errors": lambda d: _axes(d, _ideal_gyro),
    "encoder": lambda d: d | {"rig": d["rig"] | {"encoder_resolution": 0.0,
                                                  "angle_noise_std": 0.0}},
    "disturbance": lambda d: _axes(d, lambda a: a | {"disturbance": {}}),
    "drive limit": lambda d: d | {"rig": d["rig"] | {"drive_limit": None}},
}
"""Source name -> the edit of a scenario's ``model_dump()`` that switches it off."""


def without(scenario: GimbalScenario, *sources: str) -> GimbalScenario:
    """``scenario`` with ``sources`` (names of :data:`SOURCES`) switched off, validated
    again; ValueError naming the allowed names for an unknown one."""
    unknown = [s for s in sources if s not in SOURCES]
    if unknown:
        raise ValueError(f"unknown error source {unknown[0]!r}; valid: {', '.join(SOURCES)}")
    data = scenario.model_dump()
    for source in sources:
        data = SOURCES[source](data)
    return GimbalScenario.model_validate(data)
