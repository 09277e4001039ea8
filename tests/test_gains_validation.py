"""Gains outside the theory's ranges are errors naming the gain (docs/model.md §2–3,
docs/baselines.md): k1..k4 > 0, 1 < φ2 < 2, φ1 > φ2; c1, c2, λ, k > 0; γ, η1..η3 > 0;
a boundary layer needs a width > 0; PID gains ≥ 0."""

from __future__ import annotations

import math
import warnings

import pytest
from pydantic import ValidationError

from eots.config.controllers import AIBSMGains, BoundaryLayer, Estimation, NFTSMGains, PIDGains
from eots.config.plant import StribeckWarning
from eots.config.presets import ConfigError, load_scenario

NFTSM = {"k1": 10.0, "k2": 0.3, "phi1": 2.2, "phi2": 1.5, "k3": 5.0, "k4": 50.0}
AIBSM = {"c1": 30.0, "c2": 30.0, "lam": 100.0, "k": 0.05}
PID = {"kp": 2700.0, "ki": 27000.0, "kd": 90.0}


def test_valid_gains_are_accepted() -> None:
    NFTSMGains(**NFTSM)
    AIBSMGains(**AIBSM)
    PIDGains(**PID)


@pytest.mark.parametrize(("change", "message"), [
    ({"k1": 0.0}, "k1"), ({"k2": -0.3}, "k2"), ({"k3": 0.0}, "k3"), ({"k4": -1.0}, "k4"),
    ({"k1": math.nan}, "k1"),
    ({"phi2": 1.0}, "phi2 must lie in (1, 2)"), ({"phi2": 2.0}, "phi2 must lie in (1, 2)"),
    ({"phi2": 0.5, "phi1": 2.2}, "phi2 must lie in (1, 2)"),
    ({"phi2": math.nan}, "phi2"),
    ({"k1": math.inf}, "k1"),
    ({"k4": -math.inf}, "k4"),
    ({"phi1": 1.5}, "phi1 must exceed phi2"), ({"phi1": 1.2}, "phi1 must exceed phi2"),
])
def test_nftsm_out_of_range(change, message) -> None:
    with pytest.raises(ValidationError, match=message.replace("(", r"\(").replace(")", r"\)")):
        NFTSMGains(**(NFTSM | change))


@pytest.mark.parametrize("name", ["c1", "c2", "lam", "k"])
@pytest.mark.parametrize("value", [0.0, -1.0])
def test_aibsm_out_of_range(name: str, value: float) -> None:
    with pytest.raises(ValidationError, match=name):
        AIBSMGains(**(AIBSM | {name: value}))


@pytest.mark.parametrize("name", ["gamma", "eta1", "eta2", "eta3"])
@pytest.mark.parametrize("value", [0.0, -1e-3])
def test_estimation_gains_must_be_positive(name: str, value: float) -> None:
    with pytest.raises(ValidationError, match=name):
        Estimation(**{name: value})
    for gains, cls in ((NFTSM, NFTSMGains), (AIBSM, AIBSMGains)):
        with pytest.raises(ValidationError, match=name):
            cls(**gains, estimation={name: value})


@pytest.mark.parametrize("kind", ["sat", "tanh"])
def test_boundary_layer_needs_width(kind: str) -> None:
    with pytest.raises(ValidationError, match=f"{kind} boundary layer needs width > 0"):
        BoundaryLayer(kind=kind, width=0.0)
    with pytest.raises(ValidationError, match="width"):
        BoundaryLayer(kind=kind, width=-1e-4)
    with pytest.raises(ValidationError, match="boundary layer needs width"):
        NFTSMGains(**NFTSM, boundary_layer={"kind": kind})


def test_unknown_boundary_layer_kind() -> None:
    with pytest.raises(ValidationError, match="kind"):
        BoundaryLayer(kind="sign", width=1e-4)


@pytest.mark.parametrize("name", ["kp", "ki", "kd", "coulomb_ff", "viscous_ff", "ff_width"])
def test_pid_out_of_range(name: str) -> None:
    with pytest.raises(ValidationError, match=name):
        PIDGains(**(PID | {name: -1.0}))


def test_unknown_gain_is_an_error() -> None:
    with pytest.raises(ValidationError, match="k5"):
        NFTSMGains(**NFTSM, k5=1.0)


@pytest.mark.parametrize(("controller", "override", "message"), [
    ("nftsm", {"phi2": 2.5}, "phi2 must lie in (1, 2); got 2.5"),
    ("nftsm", {"k3": -5.0}, "controller.nftsm.k3"),
    ("aibsm", {"estimation": {"gamma": 0.0}}, "controller.aibsm.estimation.gamma"),
])
def test_preset_overrides_are_validated(controller, override, message) -> None:
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", StribeckWarning)
        with pytest.raises(ConfigError) as info:
            load_scenario("sim-sine", controller, overrides={"controller": override})
    assert message in str(info.value)


def test_pid_unstable_integral_gain_raises() -> None:
    with pytest.raises(ValidationError, match="ki must be below kp·kd"):
        PIDGains(kp=100.0, ki=2000.0, kd=10.0)
    assert PIDGains(kp=100.0, ki=999.0, kd=10.0).ki == 999.0
