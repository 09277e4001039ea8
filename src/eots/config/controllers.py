"""Controller gains, validated against the theory's ranges (docs/model.md §2–3, docs/baselines.md).

Gains are in SI (radians): a bare number is SI, and a gain with a fixed unit may carry
it (``kp = "2500 1/s**2"``, ``coulomb_ff = "0.5 N*m"``; docs/configuration.md). A gain
outside the range the stability proof needs is an error, not a warning. Defaults are
*not* the paper's (it gives none): presets state where each value comes from.
"""

from __future__ import annotations

import math
from typing import Annotated, Literal, Union

from pydantic import Field, model_validator

from eots.config._base import Dimensional, Gain, Model


class BoundaryLayer(Model):
    """Replace sgn(x) by sat(x/width) or tanh(x/width); ``none`` keeps sgn (paper)."""

    kind: Literal["none", "sat", "tanh"] = "none"
    width: float = Field(default=0.0, ge=0)

    @model_validator(mode="after")
    def _width(self) -> BoundaryLayer:
        if self.kind != "none" and self.width <= 0:
            raise ValueError(f"a {self.kind} boundary layer needs width > 0")
        return self


class Estimation(Model):
    """Friction observer and adaptive laws shared by NFTSM and AIBSM (docs/model.md §3, §3a).

    ``compensation = false`` removes the observer and all estimates (ablation);
    ``adaptation = false`` freezes μ̂, ν̂, Δ̂ at their initial values (ablation).
    ``projection`` keeps μ̂, ν̂ within the axis's bounds, |Δ̂| ≤ delta_bound and
    |ẑ| ≤ max(Fs, Fc)/σ0 (docs/model.md §3a.2).
    """

    gamma: float = Field(default=1.0, gt=0, description="observer gain γ")
    eta1: float = Field(default=1000.0, gt=0, description="Δ̂ adaptation gain")
    eta2: float = Field(default=100.0, gt=0, description="μ̂ adaptation gain")
    eta3: float = Field(default=100.0, gt=0, description="ν̂ adaptation gain")
    compensation: bool = True
    adaptation: bool = True
    projection: bool = False
    delta_bound: Gain("N*m") = Field(default=2.0, gt=0, description="δ, N m")
    mu0: float = Field(default=1.0, ge=0)
    nu0: float = Field(default=1.0, ge=0)
    delta0: float = 0.0


class NFTSMGains(Model):
    """Robust adaptive NFTSM (docs/model.md §2–3): surface k1, k2, φ1, φ2; reaching law k3, k4."""

    kind: Literal["nftsm"] = "nftsm"
    k1: float = Field(gt=0)
    k2: float = Field(gt=0)
    phi1: float
    phi2: float
    k3: float = Field(gt=0)
    k4: float = Field(gt=0)
    estimation: Estimation = Estimation()
    boundary_layer: BoundaryLayer = BoundaryLayer()

    @model_validator(mode="after")
    def _theory(self) -> NFTSMGains:
        if not 1.0 < self.phi2 < 2.0:
            raise ValueError(f"phi2 must lie in (1, 2); got {self.phi2}")
        if not self.phi1 > self.phi2:
            raise ValueError(f"phi1 must exceed phi2 = {self.phi2}; got {self.phi1}")
        return self


class AIBSMGains(Model):
    """AIBSM baseline derived after [3] (docs/baselines.md §1): c1, c2, λ, k > 0."""

    kind: Literal["aibsm"] = "aibsm"
    c1: float = Field(gt=0)
    c2: float = Field(gt=0)
    lam: float = Field(gt=0, description="λ, integral gain of the virtual rate command")
    k: float = Field(gt=0, description="switching gain")
    estimation: Estimation = Estimation()
    boundary_layer: BoundaryLayer = BoundaryLayer()


class PIDGains(Model):
    """PID with friction feed-forward and anti-windup (docs/baselines.md §2).

    ``coulomb_ff`` (F̂c, N m) and ``viscous_ff`` (σ̂2, N m s/rad) come from
    identification; 0 gives a plain PID. ``ff_width`` is ε of tanh(ω/ε), rad/s.
    """

    kind: Literal["pid"] = "pid"
    kp: Gain("1/s**2") = Field(ge=0, description="1/s²")
    ki: Gain("1/s**3") = Field(ge=0, description="1/s³")
    kd: Gain("1/s") = Field(ge=0, description="1/s")
    coulomb_ff: Gain("N*m") = Field(default=0.0, ge=0)
    viscous_ff: Gain("N*m*s/rad") = Field(default=0.0, ge=0)
    ff_width: Gain("rad/s") = Field(default=1e-3, gt=0)

    @model_validator(mode="after")
    def _routh(self) -> PIDGains:
        # nominal closed loop J(s³ + Kd s² + Kp s + Ki): Routh needs Kd Kp > Ki when Ki > 0
        if self.ki > 0 and not (self.kp > 0 and self.kd > 0 and self.kp * self.kd > self.ki):
            raise ValueError(
                f"ki must be below kp·kd = {self.kp * self.kd:g} for a stable nominal loop "
                f"s³ + kd s² + kp s + ki (Routh); got ki = {self.ki:g}"
            )
        return self


class LeadLag(Model):
    """(s/ωz + 1)/(s/ωp + 1) on the rate loop's output (docs/rate_loop.md §1, eq. R4):
    a lead for ``pole`` > ``zero``, a lag for ``pole`` < ``zero``; both in Hz, > 0."""

    zero: Dimensional("Hz") = Field(gt=0)
    pole: Dimensional("Hz") = Field(gt=0)

    @model_validator(mode="after")
    def _distinct(self) -> LeadLag:
        if math.isclose(self.pole, self.zero, rel_tol=1e-9):
            raise ValueError(f"lead.pole must differ from lead.zero = {self.zero:g} Hz "
                             "(equal, the filter is 1: remove the table)")
        return self


class Notch(Model):
    """(s² + 2ζz ωn s + ωn²)/(s² + 2ζp ωn s + ωn²), ωn = 2π·``frequency`` (eq. R5):
    ``damping`` is ζp (the width, in (0, 1]), ``depth`` = ζz/ζp the gain at ωn, in [0, 1)."""

    frequency: Dimensional("Hz") = Field(gt=0)
    damping: float = Field(gt=0, le=1)
    depth: float = Field(default=0.0, ge=0, lt=1)


#: a notch runs on the rig if ωn·Ts ≤ NOTCH_STEP_FRACTION · 2ζp: half the forward-Euler
#: stability limit ωn·Ts < 2ζp of its state pair (docs/rate_loop.md §2)
NOTCH_STEP_FRACTION = 0.5


class RateLoopGains(Model):
    """Rate-loop stabilizer (docs/rate_loop.md): outer angle loop K_θ, K_iθ around an inner
    PI rate loop K_p, K_i, with optional ``lead`` and ``notch`` filters and the nominal
    friction feed-forward (``friction_ff``; ε = ``ff_width``, rad/s)."""

    kind: Literal["rate-loop"] = "rate-loop"
    k_theta: Gain("1/s") = Field(gt=0, description="outer-loop gain K_θ, 1/s")
    ki_theta: Gain("1/s**2") = Field(default=0.0, ge=0, description="outer integral, 1/s²")
    kp_rate: Gain("1/s") = Field(gt=0, description="rate-loop gain K_p, 1/s")
    ki_rate: Gain("1/s**2") = Field(default=0.0, ge=0, description="rate integral, 1/s²")
    lead: LeadLag | None = None
    notch: Notch | None = None
    friction_ff: bool = False
    ff_width: Gain("rad/s") = Field(default=1e-3, gt=0)

    @model_validator(mode="after")
    def _hurwitz(self) -> RateLoopGains:
        # nominal loop without filters: s⁴ + Kp s³ + (Kp Kθ + Ki) s² + (Kp Kiθ + Ki Kθ) s + Ki Kiθ
        kp, ki, kt, kit = self.kp_rate, self.ki_rate, self.k_theta, self.ki_theta
        a3, a2, a1, a0 = kp, kp * kt + ki, kp * kit + ki * kt, ki * kit
        if a0 > 0:  # quartic: a3 a2 > a1 and a3 a2 a1 > a1² + a3² a0
            stable = a3 * a2 > a1 and a3 * a2 * a1 > a1 * a1 + a3 * a3 * a0
        else:  # an integrator off: s·(s³ + a3 s² + a2 s + a1)
            stable = a1 == 0 or a3 * a2 > a1
        if not stable:
            raise ValueError(
                f"k_theta: the nominal loop s⁴ + {a3:g} s³ + {a2:g} s² + {a1:g} s + {a0:g} is "
                "not Hurwitz (Routh); keep the outer loop (k_theta, ki_theta) well inside the "
                "rate loop (kp_rate, ki_rate)")
        return self

    def check_sample_period(self, ts: float, prefix: str = "") -> None:
        """Refuse filters the rig cannot run at sample period ``ts`` (docs/rate_loop.md §2)."""
        nyquist = 0.5 / ts
        for name, f in (("lead.zero", self.lead and self.lead.zero),
                        ("lead.pole", self.lead and self.lead.pole),
                        ("notch.frequency", self.notch and self.notch.frequency)):
            if f and f >= nyquist:
                raise ValueError(f"{prefix}{name}: {f:g} Hz is at or above the Nyquist rate "
                                 f"{nyquist:g} Hz of the {ts * 1e3:g} ms sample period")
        if self.notch is not None:
            limit = NOTCH_STEP_FRACTION * 2 * self.notch.damping / (2 * math.pi * ts)
            if self.notch.frequency > limit:
                raise ValueError(
                    f"{prefix}notch.frequency: {self.notch.frequency:g} Hz is above "
                    f"{limit:.3g} Hz, the most a notch of damping {self.notch.damping:g} runs "
                    f"at on a {ts * 1e3:g} ms sample (ωn·Ts ≤ ζp, per-sample Euler); widen "
                    "it or sample faster")

    # the parameter record's fields (rad/s; 0/1 flags), read by name
    @property
    def lead_on(self) -> float:
        return float(self.lead is not None)

    @property
    def lead_zero(self) -> float:
        return 2 * math.pi * self.lead.zero if self.lead else 0.0

    @property
    def lead_pole(self) -> float:
        return 2 * math.pi * self.lead.pole if self.lead else 0.0

    @property
    def notch_on(self) -> float:
        return float(self.notch is not None)

    @property
    def notch_omega(self) -> float:
        return 2 * math.pi * self.notch.frequency if self.notch else 0.0

    @property
    def notch_zeta_pole(self) -> float:
        return self.notch.damping if self.notch else 0.0

    @property
    def notch_zeta_zero(self) -> float:
        return self.notch.depth * self.notch.damping if self.notch else 0.0


Gains = NFTSMGains | AIBSMGains | PIDGains | RateLoopGains

#: gains models by ``kind``; :func:`eots.control.registry.register` adds new kinds here
_GAINS_MODELS: dict[str, type[Model]] = {"nftsm": NFTSMGains, "aibsm": AIBSMGains,
                                         "pid": PIDGains, "rate-loop": RateLoopGains}


#: the models holding gains, in definition order (:func:`holds_gains`)
_HOLDERS: list[type[Model]] = []


def register_gains(model: type[Model]) -> bool:
    """Make ``model`` (a gains model with a ``kind`` literal) acceptable in every scenario
    model (one and two axes); True if that changed anything."""
    field = model.model_fields.get("kind")
    if field is None or not isinstance(field.default, str):
        raise TypeError(f"{model.__name__} needs a field `kind: Literal[...] = \"<name>\"`")
    changed = _GAINS_MODELS.get(field.default) is not model
    _GAINS_MODELS[field.default] = model
    if changed:
        _rebuild_holders()
    return changed


def unregister_gains(kind: str) -> bool:
    """Stop accepting gains of ``kind``; True if it was accepted."""
    changed = _GAINS_MODELS.pop(kind, None) is not None
    if changed:
        _rebuild_holders()
    return changed


def _gains_union():
    models = gains_models()
    return models[0] if len(models) == 1 else Union[models]  # noqa: UP007


def gains_field():
    """The annotation of a ``controller`` field: any accepted gains model, by ``kind``."""
    return Annotated[_gains_union(), Field(discriminator="kind")]


def holds_gains(model: type[Model]) -> type[Model]:
    """Class decorator of a model whose ``controller`` field holds gains, or that holds such
    a model: rebuilt now and after every (un)registration, so that it accepts every
    registered kind whatever the import order."""
    _HOLDERS.append(model)
    _rebuild(model)
    return model


def _rebuild(model: type[Model]) -> None:
    if "controller" in model.model_fields:
        model.model_fields["controller"].annotation = _gains_union()
    model.model_rebuild(force=True)


def _rebuild_holders() -> None:
    for model in _HOLDERS:  # containers after what they contain (definition order)
        _rebuild(model)


def gains_models() -> tuple[type[Model], ...]:
    """Every accepted gains model."""
    return tuple(_GAINS_MODELS.values())
