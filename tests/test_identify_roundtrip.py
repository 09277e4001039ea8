"""Round trip (issue 5): simulate tests on a known axis with rig sensor effects, identify,
compare with the truth.

The truth is ``paper-2019-swapped`` (Fs = 4.78 > Fc = 1.52 N m: a real Stribeck dip) with
ωs raised from the published 0.01 °/s to 1 °/s: with a 0.001° encoder a speed loop stiff
enough for the Stribeck region dithers the bristles below ½ q √Kp ≈ 0.05 °/s
(docs/identification.md), so the published ωs is not measurable with this sensor —
``test_published_stribeck_velocity_is_below_the_quantisation_limit`` shows the warning.
"""

from __future__ import annotations

import math
import warnings

import numpy as np
import pytest

from eots.config.presets import load_axis
from eots.identify import (
    IDENTIFICATION_RIG,
    QuantisationLimitWarning,
    StaticExperiment,
    run_static_experiment,
)
from eots.identify.workflow import effective_truth, experiment_job

DEG = math.pi / 180
TOLERANCE = {"Fc": 0.02, "Fs": 0.02, "sigma2": 0.02, "omega_s": 0.10, "sigma0": 0.10,
             "sigma1": 0.25}
FINE_RIG = IDENTIFICATION_RIG.model_copy(update={"encoder_resolution": 0.001 * DEG,
                                                 "angle_noise_std": 0.0002 * DEG, "seed": 11})


@pytest.fixture(scope="module")
def truth(swapped_axis):
    return swapped_axis.with_friction(stribeck_velocity=1.0 * DEG)


@pytest.fixture(scope="module")
def outcome(truth):
    with warnings.catch_warnings():
        warnings.simplefilter("error")  # a clean experiment raises no warning at all
        return experiment_job(truth, rig=FINE_RIG, units={"velocity": "deg/s"})


def test_recovers_every_parameter_within_the_issue_tolerances(outcome) -> None:
    table = outcome.summary["comparison"]
    assert set(table) == set(TOLERANCE)
    for name, tolerance in TOLERANCE.items():
        assert abs(table[name]["relative_error"]) < tolerance, (name, table[name])
    assert outcome.warnings == []


def test_good_data_are_reliable_with_room_to_spare(outcome) -> None:
    assert outcome.unreliable == {}
    assert all(row["reliable"] and row["reason"] is None
               for row in outcome.summary["comparison"].values())
    assert "identified.toml" in outcome.files
    # the misfit checks are not borderline: residuals well inside their limits
    assert outcome.static.rms_ < 0.5 * outcome.static.noise_floor_
    assert outcome.presliding.rms_ < 2.0 * outcome.presliding.noise_floor_


def test_the_two_directions_agree_within_their_standard_errors(outcome) -> None:
    # the truth is symmetric; a systematic bias of the test is shared by both sides, so
    # their difference is noise only, and the per-side standard errors must account for it
    sides = outcome.static.directions_
    for name in ("Fc", "Fs", "omega_s", "sigma2"):
        pos, neg = sides["positive"], sides["negative"]
        spread = math.hypot(pos.stderr_[name], neg.stderr_[name])
        assert abs(pos.params_[name] - neg.params_[name]) < 4 * spread, name


def test_writes_a_preset_that_loads_as_the_identified_axis(outcome, tmp_path) -> None:
    from eots.identify.io import output_folder, write_outputs

    written, _ = write_outputs(output_folder(tmp_path, "experiment"), outcome.files)
    written = {p.name for p in written}
    assert written == {"static.csv", "presliding.csv", "static.png", "presliding.png",
                       "identified.toml", "experiment.json"}
    axis = load_axis(tmp_path / "identified.toml")
    assert axis == outcome.axis
    assert axis.friction.sigma1 == outcome.presliding.params_["sigma1"]
    assert (tmp_path / "static.csv").read_text().splitlines()[0] == "velocity,torque"
    speeds = np.loadtxt(tmp_path / "static.csv", delimiter=",", skiprows=1)[:, 0]
    assert np.max(np.abs(speeds)) == pytest.approx(
        math.degrees(0.5 * 24.0 / axis.motor.back_emf_constant), rel=1e-3)  # deg/s


def test_effective_truth_folds_mu_nu_into_the_parameters(truth) -> None:
    scaled = truth.with_friction(mu=1.2, nu=0.8)
    eff = effective_truth(scaled)
    assert eff["Fc"] == pytest.approx(1.2 * truth.friction.coulomb)
    assert eff["sigma0"] == pytest.approx(1.2 * truth.friction.sigma0)
    assert eff["sigma2"] == pytest.approx(0.8 * truth.friction.sigma2)
    assert eff["omega_s"] == truth.friction.stribeck_velocity


def test_published_stribeck_velocity_is_below_the_quantisation_limit(swapped_axis) -> None:
    design = StaticExperiment(count=5, min_speed=0.5 * swapped_axis.friction.stribeck_velocity,
                              max_speed=0.02)
    with pytest.warns(QuantisationLimitWarning, match="below the quantisation limit"):
        record = run_static_experiment(swapped_axis, FINE_RIG, design)
    # and the warning is earned: the slow runs miss the Stribeck level by far
    slow = np.abs(record.commanded) < 0.001
    assert np.all(np.abs(record.torque[slow]) < 0.5 * swapped_axis.friction.stiction)
