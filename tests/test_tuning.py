"""Fair tuning: objective on known signals, theory-respecting spaces, seeded studies."""

from __future__ import annotations

import dataclasses
import math
import shutil

import numpy as np
import optuna
import pytest
from typer.testing import CliRunner

from eots.analysis.metrics import rms, total_variation
from eots.campaigns.gainsfile import family_path, write_outcomes
from eots.campaigns.objective import Objective
from eots.campaigns.spaces import SPACES
from eots.campaigns.tuning import Plan, PlanMismatch, _violations, tune
from eots.cli.main import app
from eots.config.controllers import AIBSMGains, NFTSMGains, PIDGains, RateLoopGains
from eots.config.presets import ConfigError, gains_data, load_scenario, tuning_info
from eots.sim.running_metrics import series_measures

DEG = math.pi / 180
MODELS = {"nftsm": NFTSMGains, "aibsm": AIBSMGains, "pid": PIDGains, "rate-loop": RateLoopGains}


pytestmark = pytest.mark.usefixtures("quiet_tuning")


def tiny_plan(trials: int = 4, seed: int = 5) -> Plan:
    return Plan(family="tracking", scenario="sine-ideal", check_scenario="sine",
                duration="0.3 s", objective=Objective("rms", 1e-6), trials=trials, seed=seed,
                fixed={"projection": True, "boundary_layer": "tanh"},
                rig_max_late_saturation=0.05, rig_max_late_rms_error=0.1,
                rig_max_late_control_variation=1e5)  # loose: the start chatters on 0.3 s


def test_error_measures_on_known_signals() -> None:
    t = np.linspace(0.0, 2.0, 2001)
    e0 = 0.01 * DEG
    u = np.zeros_like(t)
    constant = series_measures(t, np.full_like(t, -e0), u, None)
    assert constant["rms_error_deg"] == pytest.approx(0.01, rel=1e-12)
    # a constant error scores itself under the normalised ITAE
    assert constant["itae_deg"] == pytest.approx(0.01, rel=1e-9)
    # e = e0·t/T: ∫ t·(e0 t/T) dt / ∫ t dt = (2/3) e0
    assert series_measures(t, e0 * t / 2.0, u, None)["itae_deg"] == pytest.approx(
        0.01 * 2 / 3, rel=1e-5)
    # RMS of a sine of amplitude A over whole periods is A/√2
    sine = series_measures(t, DEG * np.sin(2 * np.pi * t), u, None)
    assert sine["rms_error_deg"] == pytest.approx(1 / math.sqrt(2), rel=1e-6)
    assert sine["max_error_deg"] == pytest.approx(1.0, rel=1e-6)


def test_chattering_and_saturation_on_known_signals() -> None:
    t = np.arange(11) * 0.1  # 1 s
    square = np.where(np.arange(11) % 2 == 0, 5.0, -5.0)  # ten jumps of 10 V
    e = np.zeros_like(t)
    assert series_measures(t, e, square, 5.0)["control_variation_V_per_s"] == pytest.approx(100.0)
    # the late half: the rows at t ≥ 0.5 s, 0.5 s with five jumps
    assert series_measures(t, e, square, 5.0)["late_control_variation_V_per_s"] == \
        pytest.approx(100.0)
    assert series_measures(t, e, square, 5.0)["late_saturation_fraction"] == 1.0
    assert series_measures(t, e, square, 24.0)["late_saturation_fraction"] == 0.0
    assert series_measures(t, e, square, None)["late_saturation_fraction"] == 0.0


def test_running_measures_agree_with_the_report_metrics() -> None:
    """The row-by-row sums equal eots.analysis.metrics' (pairwise numpy) to rounding."""
    rng = np.random.default_rng(3)
    t = np.cumsum(rng.uniform(0.5e-3, 1.5e-3, 4001))
    e, u = rng.normal(0.0, 1e-3, t.size), rng.normal(0.0, 5.0, t.size)
    m = series_measures(t, e, u, None)
    late = t >= 0.5 * (t[0] + t[-1])
    assert m["rms_error_deg"] == pytest.approx(math.degrees(rms(t, e)), rel=1e-12)
    assert m["late_rms_error_deg"] == pytest.approx(math.degrees(rms(t[late], e[late])),
                                                    rel=1e-12)
    assert m["rms_control_V"] == pytest.approx(rms(t, u), rel=1e-12)
    assert m["control_variation_V_per_s"] == pytest.approx(
        total_variation(u) / (t[-1] - t[0]), rel=1e-12)
    assert m["max_error_deg"] == math.degrees(np.max(np.abs(e)))


def test_objective_adds_weighted_chattering_and_fails_divergence() -> None:
    run = {"diverged": False, "rms_error_deg": 0.002, "itae_deg": 0.5,
           "control_variation_V_per_s": 1000.0}
    assert Objective("rms", 1e-6)(run) == pytest.approx(0.003)
    assert Objective("itae", 0.0)(run) == pytest.approx(0.5)
    assert Objective("rms", 1e-6)({"diverged": True}) == math.inf
    with pytest.raises(ValueError, match="error_measure must be one of"):
        Objective("max", 1e-6)


@pytest.mark.parametrize("controller", sorted(SPACES))
def test_search_space_stays_inside_the_theory(controller: str, paper_axis) -> None:
    space = SPACES[controller]
    for p in space.params:
        assert p.low <= space.start[p.name] <= p.high, p.name
    study = optuna.create_study(sampler=optuna.samplers.RandomSampler(seed=1))
    for _ in range(300):
        gains = space.build(space.suggest(study.ask()), {"projection": True,
                                                         "boundary_layer": "tanh"}, paper_axis)
        MODELS[controller].model_validate(gains)  # φ2 ∈ (1, 2), φ1 > φ2, gains > 0
        if controller == "pid":  # Routh: s³ + Kd s² + Kp s + Ki Hurwitz
            assert 0 < gains["ki"] < gains["kd"] * gains["kp"]


def test_tiny_tuning_is_seeded_repeatable_and_stored(tmp_path) -> None:
    first = tune(tiny_plan(), "nftsm", tmp_path / "a.db")
    second = tune(tiny_plan(), "nftsm", tmp_path / "b.db")
    study = optuna.load_study(study_name=first.study_name, storage=first.storage)
    again = optuna.load_study(study_name=second.study_name, storage=second.storage)
    values = [t.value for t in study.trials]
    assert len(values) == 4
    assert values == [t.value for t in again.trials]
    assert [t.params for t in study.trials] == [t.params for t in again.trials]
    assert study.trials[0].params == pytest.approx(SPACES["nftsm"].start)  # the start point
    feasible = [t.value for t in study.trials if all(v <= 0 for v in t.constraints.values())]
    assert first.value == min(feasible)
    assert first.gains == second.gains
    NFTSMGains.model_validate(first.gains)
    # a rerun of the same plan resumes: its budget is met, nothing is added or lost
    tune(tiny_plan(trials=2), "nftsm", tmp_path / "a.db")
    assert len(optuna.load_study(study_name=first.study_name, storage=first.storage).trials) == 4
    # a larger budget continues the study; --fresh replaces it
    tune(tiny_plan(trials=5), "nftsm", tmp_path / "a.db")
    assert len(optuna.load_study(study_name=first.study_name, storage=first.storage).trials) == 5
    tune(tiny_plan(trials=2), "nftsm", tmp_path / "a.db", fresh=True)
    assert len(optuna.load_study(study_name=first.study_name, storage=first.storage).trials) == 2
    # another plan (seed) is refused, naming what differs, and the study is kept
    with pytest.raises(PlanMismatch, match=r"differs in seed \(5 stored, 6 now\)"):
        tune(tiny_plan(trials=2, seed=6), "nftsm", tmp_path / "a.db")
    assert len(optuna.load_study(study_name=first.study_name, storage=first.storage).trials) == 2


def test_other_seed_explores_other_points(tmp_path) -> None:
    a = optuna.load_study(study_name="tracking-pid",
                          storage=tune(tiny_plan(3, seed=1), "pid", tmp_path / "a.db").storage)
    b = optuna.load_study(study_name="tracking-pid",
                          storage=tune(tiny_plan(3, seed=2), "pid", tmp_path / "b.db").storage)
    assert a.trials[0].params == b.trials[0].params  # both start from the same guess
    assert a.trials[1].params != b.trials[1].params


def test_rig_check_rejects_limit_cycles_and_divergence() -> None:
    plan = dataclasses.replace(tiny_plan(), rig_max_late_control_variation=500.0)
    good = {"diverged": False, "late_saturation_fraction": 0.0, "late_rms_error_deg": 0.004,
            "late_control_variation_V_per_s": 300.0}
    cycling = good | {"late_saturation_fraction": 0.6}
    chattering = good | {"late_control_variation_V_per_s": 5000.0}
    assert all(v <= 0 for v in _violations(plan, good, good, True).values())
    assert _violations(plan, good, cycling, True)["rig_late_saturation"] > 0
    assert _violations(plan, good, chattering, True)["rig_late_control_variation"] > 0
    assert _violations(plan, good, good | {"late_rms_error_deg": 0.5},
                       True)["rig_late_rms_error"] > 0
    assert _violations(plan, good, {"diverged": True}, True)["diverged"] > 0
    assert _violations(plan, {"diverged": True}, None, True)["diverged"] > 0
    assert set(_violations(plan, good, None, False)) == {"diverged"}  # no rig variant


def test_written_gains_load_back_with_their_record(tmp_path) -> None:
    plan = tiny_plan(trials=2)
    outcome = tune(plan, "nftsm", tmp_path / "t.db")
    path = tmp_path / "tracking.toml"
    shutil.copy(family_path("tracking"), path)
    before_pid = gains_data(str(path), "pid")
    write_outcomes(plan, [outcome], path)
    assert gains_data(str(path), "nftsm") == outcome.gains
    assert gains_data(str(path), "nftsm-fixed")["estimation"]["adaptation"] is False
    assert gains_data(str(path), "pid") == before_pid  # untouched controller kept
    record = tuning_info(str(path))["results"]["nftsm"]
    assert (record["trials"], record["seed"]) == (2, 5)
    assert record["objective"] == outcome.value
    sc = load_scenario("step-ideal", "nftsm",
                       overrides={"controller": gains_data(str(path), "nftsm")})
    assert sc.controller.k1 == outcome.gains["k1"]


def test_plan_from_preset_needs_its_keys(tmp_path) -> None:
    path = tmp_path / "broken.toml"
    path.write_text('[tuning]\nscenario = "step-ideal"\n')
    with pytest.raises(ConfigError, match="lacks duration"):
        Plan.from_preset(str(path))
    for family in ("sim", "step", "tracking"):  # the shipped presets are complete
        assert Plan.from_preset(family).trials >= 1


def test_cli_tune_runs_and_guards_the_budget(tmp_path) -> None:
    runner = CliRunner()
    db = tmp_path / "cli.db"
    result = runner.invoke(app, ["tune", "--family", "step", "--controller", "pid", "--trials",
                                 "2", "--storage", str(db)])
    assert result.exit_code in (0, 3), result.output  # 3: no feasible trial among 2
    assert db.exists()
    assert len(optuna.load_study(study_name="step-pid", storage=f"sqlite:///{db}").trials) == 2
    refused = runner.invoke(app, ["tune", "--family", "step", "--trials", "2", "--write",
                                  "--storage", str(db)])
    assert refused.exit_code == 2
    assert "own budget" in refused.output
    unknown = runner.invoke(app, ["tune", "--family", "step", "--controller", "nftsm-fixed"])
    assert unknown.exit_code == 2
    assert "nftsm, aibsm, pid" in unknown.output


@pytest.mark.parametrize("family", ["sim", "step", "tracking"])
def test_stored_gains_reproduce_their_recorded_objective(family: str) -> None:
    """The presets' gains, rerun on the plan's scenarios, give the objective recorded with
    them and pass the rig check (fails when the engine changed: rerun `eots tune`)."""
    from eots.campaigns.objective import evaluate

    plan = Plan.from_preset(family)
    results = tuning_info(family)["results"]
    for controller in ("nftsm", "aibsm", "pid"):
        gains = gains_data(family, controller)
        run = evaluate(plan.scenario_for(controller, plan.scenario).with_(controller=gains))
        assert plan.objective(run) == pytest.approx(results[controller]["objective"], rel=0.05)
        if plan.check_scenario:
            check = evaluate(plan.scenario_for(controller, plan.check_scenario)
                             .with_(controller=gains))
            assert all(v <= 0 for v in _violations(plan, run, check, True).values()), controller
