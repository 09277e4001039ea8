"""Switching error sources off in a two-axis scenario (issue 21 item 5;
eots.config.error_sources) and the budget's arithmetic (eots.report.stabilization_budget)."""

from __future__ import annotations

import math

import pytest

import eots
from eots.config.error_sources import SOURCES, without
from eots.report.stabilization_budget import ALL, NONE, contribution, quadrature_ratio


@pytest.fixture(scope="module")
def ship():
    return eots.load_scenario("stab-ship", "aibsm")


def test_each_source_off_removes_what_it_names(ship) -> None:
    assert ship.base_motion.kind == "sines"
    assert without(ship, "base motion").base_motion.frequencies == ()
    for a in without(ship, "friction").axes:
        f = a.axis.friction
        assert (f.sigma0, f.sigma1, f.sigma2, f.coulomb, f.stiction) == (0, 0, 0, 0, 0)
        assert a.controller_model.friction.coulomb == 0  # the nominal model too
    for a in without(ship, "gyro errors").axes:
        assert (a.gyro.noise_density, a.gyro.bias, a.gyro.quantisation) == (0, 0, 0)
        assert a.gyro.bandwidth == 100.0  # dynamics stay
    assert without(ship, "encoder").rig.encoder_resolution == 0
    assert all(a.disturbance.bound == 0 for a in without(ship, "disturbance").axes)
    assert without(ship, "drive limit").rig.drive_limit is None
    bare = without(ship, *SOURCES)
    assert bare.rig.mode == "rig" and bare.duration == ship.duration
    # the others are untouched
    assert without(ship, "encoder").axes == ship.axes


def test_unknown_source_is_named_with_the_valid_ones(ship) -> None:
    with pytest.raises(ValueError, match=r"unknown error source 'wind'; valid: base motion, "):
        without(ship, "wind")


def test_contribution_and_quadrature_arithmetic() -> None:
    assert contribution(5.0, 3.0) == pytest.approx(4.0)
    assert contribution(3.0, 5.0) == pytest.approx(-4.0)  # switching off made it worse
    title = "m"
    runs = {ALL: {title: 5.0}, NONE: {title: 0.0}} | {s: {title: 5.0} for s in SOURCES}
    runs["friction"] = {title: 3.0}  # friction carries 4 of the 5 in quadrature
    runs["encoder"] = {title: 4.0}   # the encoder the other 3
    assert quadrature_ratio(runs, title) == pytest.approx(1.0)
    runs["base motion"] = {title: 0.0}  # base motion also carries all 5: they interact
    assert quadrature_ratio(runs, title) == pytest.approx(math.sqrt(50) / 5)
    runs["drive limit"] = None
    assert quadrature_ratio(runs, title) is None
