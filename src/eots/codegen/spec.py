"""What one generated controller is made of, taken from the validated configuration.

A :class:`ControllerSpec` holds the pydantic gains, the controller's nominal axis model,
the rig's sample period, drive limit and (optionally) rate estimator, and where each of
them came from. The C constants are read from these objects by name, never from the
engine's packed parameter vector: :func:`motor_constants` here, the rest by the kind's
template module (``ControllerKind.c_template``).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

from eots.config.controllers import Gains
from eots.config.plant import Axis
from eots.config.rig import RateEstimator
from eots.config.scenario import Scenario
from eots.control.registry import codegen_ids, resolve_id

PRECISIONS = ("double", "float")


class CodegenError(ValueError):
    """Input the generator cannot use, in one line (what was wrong, what is allowed)."""


@dataclass(frozen=True)
class ControllerSpec:
    """Everything the C step needs, with a provenance line per group of constants.

    ``provenance`` maps ``gains``, ``axis``, ``rig``, ``rate_estimator``, ``eots`` and
    ``commit`` to human-readable sources; missing keys print as "not recorded".
    """

    controller_id: str
    gains: Gains
    nominal: Axis
    sample_period: float | None
    drive_limit: float | None
    rate_estimator: RateEstimator | None = None
    provenance: dict[str, str] = field(default_factory=dict)

    def __post_init__(self) -> None:
        if self.controller_id not in codegen_ids():
            raise CodegenError(f"no C generator for controller {self.controller_id!r}; "
                               f"valid: {', '.join(codegen_ids())}")
        law = resolve_id(self.controller_id)[0].name
        if self.gains.kind != law:
            raise CodegenError(f"controller {self.controller_id!r} needs {law} gains; got "
                               f"gains of kind {self.gains.kind!r}")
        if self.sample_period is None or not (math.isfinite(self.sample_period)
                                              and self.sample_period > 0):
            raise CodegenError(
                f"sample period missing or not > 0 s (got {self.sample_period}); the C step "
                "runs once per sample: give a rig scenario or set rig.sample_period")
        if self.drive_limit is None or not (math.isfinite(self.drive_limit)
                                            and self.drive_limit > 0):
            raise CodegenError(
                f"drive limit missing or not > 0 V (got {self.drive_limit}); the C step "
                "saturates |U| at it: set rig.drive_limit (e.g. \"24 V\")")

    @property
    def symbol(self) -> str:
        """``<id>`` of ``eots_<id>_step``: the controller id with ``-`` replaced by ``_``."""
        return self.controller_id.replace("-", "_")

    @property
    def kind(self) -> str:
        """The law: the gains' kind (a variant's is its kind's)."""
        return self.gains.kind


Constants = list[tuple[str, float, str]]


def motor_constants(spec: ControllerSpec) -> Constants:
    """J, Kt, Ke, R of the nominal axis: what every law needs to turn torque into volts
    (a kind's template adds the friction values it uses)."""
    m = spec.nominal.motor
    return [("J", m.inertia, "kg m^2"), ("KT", m.torque_constant, "N m/A"),
            ("KE", m.back_emf_constant, "V s/rad"), ("R", m.resistance, "ohm")]


def spec_from_scenario(scenario: Scenario, controller_id: str, *,
                       rate_estimator: RateEstimator | str | None = "scenario",
                       provenance: dict[str, str] | None = None) -> ControllerSpec:
    """The spec of ``scenario``'s controller on its rig.

    ``rate_estimator``: ``"scenario"`` (the rig's), ``None`` (not generated) or a
    validated estimator model. An ideal (continuous) scenario has no sample period.
    """
    rig = scenario.rig
    if rig.mode != "rig":
        raise CodegenError(
            f"scenario {scenario.name!r} has rig.mode = {rig.mode!r} (a continuous "
            "controller): no sample period to generate for; use a sampled scenario "
            "(sine, multisine, step) or set rig.mode = 'rig' and rig.sample_period")
    est = rig.rate_estimator if rate_estimator == "scenario" else rate_estimator
    return ControllerSpec(controller_id, scenario.controller, scenario.controller_model,
                          rig.sample_period, rig.drive_limit, est, dict(provenance or {}))
