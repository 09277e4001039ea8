"""A Scenario: Axis + Controller + Reference + Rig + duration (DESIGN "Scenario")."""

from __future__ import annotations

from typing import Annotated

from pydantic import Field, model_validator

from eots.config._base import Dimensional, Model
from eots.config.controllers import gains_field, holds_gains
from eots.config.plant import Axis
from eots.config.rig import Rig, Solver
from eots.config.sampling import check_scenario_sampling
from eots.config.signals import (
    Disturbance,
    RampReference,
    SineReference,
    StepReference,
    TableReference,
)
from eots.config.stability import start_limit_error
from eots.io.tables import TableError, check_coverage, time_span

GainsField = gains_field()
ReferenceField = Annotated[SineReference | StepReference | RampReference | TableReference,
                           Field(discriminator="kind")]


@holds_gains
class Scenario(Model):
    """Everything one simulation needs.

    ``nominal`` is the axis the controller believes in (default: ``axis`` with μ = ν = 1:
    the controller knows the nominal σ's, not the true scale factors).
    """

    name: str = "custom"
    axis: Axis
    controller: GainsField
    controller_id: str = ""
    reference: ReferenceField
    disturbance: Disturbance = Disturbance()
    rig: Rig = Rig()
    solver: Solver = Solver()
    duration: Dimensional("s") = Field(gt=0)
    initial_angle: Dimensional("rad") = 0.0
    initial_rate: Dimensional("rad/s") = 0.0
    nominal: Axis | None = None

    @model_validator(mode="after")
    def _steps(self) -> Scenario:
        if self.rig.mode == "rig" and self.rig.sample_period < self.solver.step * (1 - 1e-9):
            raise ValueError(
                f"rig.sample_period ({self.rig.sample_period:g} s) must not be shorter than "
                f"solver.step ({self.solver.step:g} s)"
            )
        if self.solver.log_period > self.duration:
            raise ValueError("solver.log_period exceeds the duration")
        if self.rig.mode == "rig" and self.solver.refine is not None:
            raise ValueError("solver.refine applies to rig.mode = 'ideal' only (the rig's "
                             "controller is sampled); remove it")
        self._tables_cover_the_run()
        check_scenario_sampling(self)
        message = start_limit_error(self)
        if message is not None:
            raise ValueError(message)
        return self

    def _tables_cover_the_run(self) -> None:
        """Reference and disturbance tables span 0 … duration unless ``hold_last``."""
        tables = []
        if isinstance(self.reference, TableReference):
            ref = self.reference
            tables.append(("reference.file", ref, {"time": ref.time_unit, "angle": ref.angle_unit},
                           {"time": "s", "angle": "rad"}))
        if self.disturbance.table is not None:
            tab = self.disturbance.table
            tables.append(("disturbance.table.file", tab,
                           {"time": tab.time_unit, "torque": tab.torque_unit},
                           {"time": "s", "torque": "N*m"}))
        for field, table, units, si_units in tables:
            try:
                span = time_span(table.file, units, si_units)
            except TableError as exc:
                raise ValueError(f"{field}: {exc}") from None
            check_coverage(table.file, span, self.duration, hold_last=table.hold_last,
                           field=field)

    @property
    def controller_model(self) -> Axis:
        """The axis the controller uses: ``nominal`` or the true axis with μ = ν = 1."""
        if self.nominal is not None:
            return self.nominal
        return self.axis.with_friction(mu=1.0, nu=1.0)
