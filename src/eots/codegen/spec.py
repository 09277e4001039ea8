"""What one generated controller is made of, taken from the validated configuration.

A :class:`ControllerSpec` holds the pydantic gains, the controller's nominal axis model,
the rig's sample period, drive limit and (optionally) rate estimator, and where each of
them came from. The C constants are read from these objects by name, never from the
engine's packed parameter vector.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

from eots.config.controllers import AIBSMGains, Gains, NFTSMGains, PIDGains
from eots.config.plant import Axis
from eots.config.rig import RateEstimator
from eots.config.scenario import Scenario
from eots.control.registry import codegen_ids, resolve_id

PRECISIONS = ("double", "float")
STATE_FIELDS = ("zhat", "muhat", "nuhat", "deltahat", "integral")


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

    @property
    def has_estimator(self) -> bool:
        """Whether the friction observer and adaptive laws run (docs/model.md §3)."""
        return isinstance(self.gains, NFTSMGains | AIBSMGains) and \
            self.gains.estimation.compensation


def initial_state(gains: Gains) -> dict[str, float]:
    """ẑ = 0, μ̂ = μ0, ν̂ = ν0, Δ̂ = Δ0, χ = 0; all zero without compensation
    (docs/model.md §3a.7), as ``DigitalController.reset()``."""
    state = dict.fromkeys(STATE_FIELDS, 0.0)
    if isinstance(gains, NFTSMGains | AIBSMGains) and gains.estimation.compensation:
        est = gains.estimation
        state.update(muhat=est.mu0, nuhat=est.nu0, deltahat=est.delta0)
    return state


def law_constants(gains: Gains) -> list[tuple[str, float, str]]:
    """(name, value, unit) of the law's own gains."""
    if isinstance(gains, NFTSMGains):
        return [("K1", gains.k1, "rad^(1-phi1)"), ("K2", gains.k2, "s^phi2 rad^(1-phi2)"),
                ("PHI1", gains.phi1, "-"), ("PHI2", gains.phi2, "-"),
                ("K3", gains.k3, "rad/s^2"), ("K4", gains.k4, "1/s^2")]
    if isinstance(gains, AIBSMGains):
        return [("C1", gains.c1, "1/s"), ("C2", gains.c2, "1/s"), ("LAMBDA", gains.lam, "1/s^2"),
                ("K", gains.k, "rad/s^2")]
    if isinstance(gains, PIDGains):
        return [("KP", gains.kp, "1/s^2"), ("KI", gains.ki, "1/s^3"), ("KD", gains.kd, "1/s"),
                ("COULOMB_FF", gains.coulomb_ff, "N m"),
                ("VISCOUS_FF", gains.viscous_ff, "N m s/rad"),
                ("FF_WIDTH", gains.ff_width, "rad/s")]
    raise CodegenError(f"no C generator for gains of kind {type(gains).__name__}")


def estimation_constants(spec: ControllerSpec) -> list[tuple[str, float, str]]:
    """Observer, adaptation, boundary-layer and projection constants (NFTSM, AIBSM)."""
    g = spec.gains
    if not isinstance(g, NFTSMGains | AIBSMGains):
        return []
    out = []
    if g.boundary_layer.kind != "none":
        unit = "rad" if isinstance(g, NFTSMGains) else "rad/s"
        out.append(("BL_WIDTH", g.boundary_layer.width, unit))
    if not g.estimation.compensation:
        return out
    est, f = g.estimation, spec.nominal.friction
    out.append(("GAMMA", est.gamma, "-"))
    if est.adaptation:
        out += [("ETA1", est.eta1, "-"), ("ETA2", est.eta2, "-"), ("ETA3", est.eta3, "-")]
    if est.projection:
        out += [("MU_LOW", f.mu_bounds.low, "-"), ("MU_HIGH", f.mu_bounds.high, "-"),
                ("NU_LOW", f.nu_bounds.low, "-"), ("NU_HIGH", f.nu_bounds.high, "-"),
                ("DELTA_BOUND", est.delta_bound, "N m"),
                ("Z_BOUND", f.bristle_bound, "rad, max(Fs, Fc)/sigma0")]
    return out


def axis_constants(spec: ControllerSpec) -> list[tuple[str, float, str]]:
    """The nominal axis values the law uses (friction only where the observer runs)."""
    m, f = spec.nominal.motor, spec.nominal.friction
    out = [("J", m.inertia, "kg m^2"), ("KT", m.torque_constant, "N m/A"),
           ("KE", m.back_emf_constant, "V s/rad"), ("R", m.resistance, "ohm")]
    if spec.has_estimator:
        out += [("SIGMA0", f.sigma0, "N m/rad"), ("SIGMA1", f.sigma1, "N m s/rad"),
                ("SIGMA2", f.sigma2, "N m s/rad"), ("FC", f.coulomb, "N m"),
                ("FS", f.stiction, "N m"), ("OMEGA_S", f.stribeck_velocity, "rad/s")]
    return out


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
