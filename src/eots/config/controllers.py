"""Controller gains, validated against the theory's ranges (docs/model.md §2–3, docs/baselines.md).

Gains are in SI (radians): a bare number is SI, and a gain with a fixed unit may carry
it (``kp = "2500 1/s**2"``, ``coulomb_ff = "0.5 N*m"``; docs/configuration.md). A gain
outside the range the stability proof needs is an error, not a warning. Defaults are
*not* the paper's (it gives none): presets state where each value comes from.
"""

from __future__ import annotations

from typing import Annotated, Literal, Union

from pydantic import Field, model_validator

from eots.config._base import Gain, Model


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


Gains = NFTSMGains | AIBSMGains | PIDGains

#: gains models by ``kind``; :func:`eots.control.registry.register` adds new kinds here
_GAINS_MODELS: dict[str, type[Model]] = {"nftsm": NFTSMGains, "aibsm": AIBSMGains,
                                         "pid": PIDGains}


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
