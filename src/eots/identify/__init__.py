"""Friction identification (docs/model.md §5, paper §II-C): static Stribeck and presliding fits.

>>> static = StaticFrictionFit("both").fit(velocity, torque)      # eq. 7–10
>>> axis = axis.with_friction(**static.friction_fields())
>>> dynamic = PreslidingFit(axis).fit(time, torque, angle)        # eq. 11–15
>>> dynamic.params_, dynamic.stderr_
>>> static.reliability_       # parameter → reasons against it (empty: reliable)

The data can come from CSV files (``eots.identify.io``) or from the project's simulated
rig (``eots.identify.experiments``); ``eots.identify.workflow`` runs whole jobs and
builds the preset TOML, JSON summaries and figures of ``eots.identify.outputs``.
"""

from eots.identify.diagnostics import (
    BreakawayWarning,
    IdentificationError,
    PreslidingResolutionWarning,
    QuantisationLimitWarning,
    SaturationWarning,
    UndeterminedWarning,
)
from eots.identify.excitation import PreslidingExcitation, presliding_torque
from eots.identify.experiments import (
    IDENTIFICATION_RIG,
    StaticExperiment,
    StaticRecord,
    run_presliding_experiment,
    run_static_experiment,
)
from eots.identify.presliding import PreslidingFit
from eots.identify.static import StaticFrictionFit

__all__ = [
    "IDENTIFICATION_RIG",
    "BreakawayWarning",
    "IdentificationError",
    "PreslidingExcitation",
    "PreslidingFit",
    "PreslidingResolutionWarning",
    "QuantisationLimitWarning",
    "SaturationWarning",
    "StaticExperiment",
    "StaticFrictionFit",
    "StaticRecord",
    "UndeterminedWarning",
    "presliding_torque",
    "run_presliding_experiment",
    "run_static_experiment",
]
