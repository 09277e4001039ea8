"""Two-axis tuning (the stabilization family, docs/gains.md): the plan, its refusals, the
measures against the report's, a tiny `eots tune --write` into a copy of the presets, and
the stored gains against their recorded objective."""

from __future__ import annotations

import math
import shutil

import optuna
import pytest
from typer.testing import CliRunner

import eots.catalog
from eots.analysis.metrics import summary
from eots.campaigns.gainsfile import table_comments
from eots.campaigns.stabilization_objective import (
    StabilizationObjective,
    evaluate_all,
    gimbal_measures,
)
from eots.campaigns.tuning import Plan, _azel_violations, _margin_violations, with_gains
from eots.cli.main import app
from eots.config.presets import ConfigError, gains_data, load_scenario, tuning_info
from eots.sim.simulate import simulate

SCENARIOS = ("stab-ship", "stab-vehicle", "track-ship")
CONTROLLERS = ("nftsm", "aibsm", "pid", "rate-loop")


pytestmark = pytest.mark.usefixtures("quiet_tuning")


PLAN = """\
[tuning]
scenarios = ["stab-ship", "stab-vehicle"]
error_measure = "exposure_jitter"
exposure = "10 ms"
drift_weight = 0.02
max_rms_voltage = 12.0
max_control_variation = 1000.0
trials = 2
seed = 3
projection = true
boundary_layer = "tanh"
duration = "2 s"
"""


def test_the_stabilization_plan_sums_over_the_three_two_axis_scenarios() -> None:
    plan = Plan.from_preset("stabilization")
    assert plan.two_axis and plan.scenarios == SCENARIOS
    assert plan.duration is None  # each at its preset length
    assert plan.check_scenario is None
    assert isinstance(plan.objective, StabilizationObjective)
    assert plan.objective.exposure == pytest.approx(0.010)
    assert set(SCENARIOS) <= set(plan.validation)
    assert "10 ms exposure jitter" in plan.objective.describe()
    runs = {"diverged": False} | {
        name: {"exposure_jitter_total_urad": 3.0, "drift_total_urad": 50.0}
        for name in SCENARIOS}
    assert plan.objective(runs) == pytest.approx(3 * (3.0 + 0.02 * 50.0))
    assert plan.objective({"diverged": True}) == math.inf


@pytest.mark.parametrize(("change", "message"), [
    ({"error_measure": '"rms"'}, "error_measure must be 'exposure_jitter'"),
    ({"scenarios": '["stab-ship", "sine"]'}, "'sine' is a one-axis scenario"),
    ({"scenarios": "[]"}, "scenarios must be a non-empty list"),
    ({"scenarios": '["stab-ship", "stab-ship"]'}, "lists one twice"),
    ({"scenarios": '["stab-sea"]'}, "unknown scenario preset 'stab-sea'"),
    ({"exposure": "0.01"}, "exposure needs a unit"),
    ({"exposure": '"0.8 s"', "duration": '"1 s"'}, r"exposure on 'stab-ship' = 0.8 s is "
                                                   r"longer than the measured record \(0.5 s"),
    ({"exposure": '"1 ms"'}, r"exposure on 'stab-ship' = 0.001 s is shorter than two samples"),
    ({"drift_weight": "-1.0"}, "drift_weight must be ≥ 0"),
    ({"max_rms_voltage": "0.0"}, "max_rms_voltage must be > 0"),
    ({"max_control_variation": "nan"}, "max_control_variation must be > 0"),
    ({"check_scenario": '"stab-ship"'}, "has no rig check"),
    ({"scenario": '"stab-ship"'}, "has both 'scenarios'"),
    ({"max_rms_voltage": None}, "lacks max_rms_voltage"),
    ({"validation_scenarios": '["sine"]'}, "validation_scenarios: 'sine' is a one-axis"),
])
def test_two_axis_plan_refuses(tmp_path, change, message) -> None:
    lines = [line for line in PLAN.splitlines()
             if line.split(" = ")[0] not in change]
    lines += [f"{k} = {v}" for k, v in change.items() if v is not None]
    path = tmp_path / "plan.toml"
    path.write_text("\n".join(lines) + "\n")
    with pytest.raises(ConfigError, match=message):
        Plan.from_preset(str(path))


def test_one_axis_plan_refuses_a_two_axis_scenario(tmp_path) -> None:
    path = tmp_path / "plan.toml"
    path.write_text('[tuning]\nscenario = "stab-ship"\nduration = "2 s"\nerror_measure = "rms"\n'
                    'chatter_weight = 1e-6\ntrials = 2\nseed = 1\nprojection = true\n'
                    'boundary_layer = "tanh"\n')
    with pytest.raises(ConfigError, match="'stab-ship' is a two-axis scenario; name two-axis "
                                          "scenarios in 'scenarios'"):
        Plan.from_preset(str(path))


def test_measures_agree_with_the_report_summary() -> None:
    sc = load_scenario("stab-ship", "pid", overrides={"duration": "3 s"})
    result = simulate(sc)
    m, ref = gimbal_measures(result, 0.010), summary(result)
    for axis in ("el", "xel", "total"):
        assert m[f"exposure_jitter_{axis}_urad"] == pytest.approx(
            ref["jitter_urad"]["exposure"]["10 ms"][axis], rel=1e-12)
        assert m[f"drift_{axis}_urad"] == pytest.approx(ref["drift_urad"][axis], rel=1e-12)
    for axis in ("az", "el"):
        assert m[f"rms_control_V_{axis}"] == pytest.approx(ref[f"rms_control_V_{axis}"],
                                                           rel=1e-12)


def test_both_axes_take_the_gains_and_violations_bound_every_axis() -> None:
    sc = load_scenario("stab-ship", "pid", overrides={"duration": "2 s"})
    gains = gains_data("tracking", "pid") | {"kp": 1234.0}
    tuned = with_gains(sc, gains)
    assert tuned.azimuth.controller.kp == tuned.elevation.controller.kp == 1234.0
    plan = Plan.from_preset("stabilization")
    ok = {"rms_control_V_az": 5.0, "rms_control_V_el": 6.0,
          "control_variation_V_per_s_az": 300.0, "control_variation_V_per_s_el": 400.0}
    runs = {"diverged": False} | {name: dict(ok) for name in SCENARIOS}
    assert all(v <= 0 for v in _azel_violations(plan, runs).values())
    runs["track-ship"]["rms_control_V_el"] = 13.0
    assert _azel_violations(plan, runs)["rms_voltage"] == pytest.approx(1.0)
    runs["track-ship"]["control_variation_V_per_s_az"] = 2000.0
    assert _azel_violations(plan, runs)["control_variation"] == pytest.approx(1.0)
    assert _azel_violations(plan, {"diverged": True})["diverged"] > 0


@pytest.fixture
def presets_copy(tmp_path, monkeypatch):
    """A copy of the shipped presets, found by the package instead of its own; the
    stabilization plan cut to 2 trials of 2 s runs, a comment above its rate-loop."""
    root = tmp_path / "pkg"
    shutil.copytree(eots.catalog.preset_root(), root / "presets")
    family = root / "presets" / "controllers" / "stabilization.toml"
    text = family.read_text()
    head, tail = text.split("[tuning]\n", 1)
    tuning, rest = tail.split("\n[", 1)
    tuning = "\n".join(line for line in tuning.splitlines()
                       if not line.startswith(("trials", "seed", "duration")))
    rest = "[" + rest
    rest = rest.replace("[rate-loop]\n", "# kept: a note on the rate loop\n[rate-loop]\n", 1)
    family.write_text(f"{head}[tuning]\n{tuning}\ntrials = 2\nseed = 3\nduration = \"2 s\"\n\n"
                      f"{rest}")
    monkeypatch.setattr(eots.catalog, "files", lambda _: root)
    return family


def test_cli_tunes_and_writes_a_two_axis_family(presets_copy, tmp_path) -> None:
    db = tmp_path / "stab.db"
    before = tuning_info("stabilization")
    assert before["trials"] == 2  # the copy is what the package reads
    rate_loop = gains_data("stabilization", "rate-loop")
    result = CliRunner().invoke(app, ["tune", "--family", "stabilization", "--controller",
                                      "pid", "--storage", str(db), "--write"])
    assert result.exit_code == 0, result.output
    assert "RMS U ≤ 12 V" in result.output
    study = optuna.load_study(study_name="stabilization-pid", storage=f"sqlite:///{db}")
    assert len(study.trials) == 2
    assert study.user_attrs["plan"]["scenarios"] == list(SCENARIOS)
    info = tuning_info("stabilization")
    record = info["results"]["pid"]
    assert (record["trials"], record["seed"]) == (2, 3)
    assert set(record["run"]) == set(SCENARIOS)
    assert set(record["validation"]) >= set(SCENARIOS)
    gains = gains_data("stabilization", "pid")
    runs = evaluate_all({n: with_gains(load_scenario(n, "pid", overrides={"duration": "2 s"}),
                                       gains) for n in SCENARIOS}, 0.010)
    assert Plan.from_preset("stabilization").objective(runs) == pytest.approx(
        record["objective"], rel=1e-12)
    text = presets_copy.read_text()
    assert "# kept: a note on the rate loop\n[rate-loop]" in text  # untouched table's comment
    assert "(two-axis scenarios)" in text.splitlines()[0]
    assert gains_data("stabilization", "rate-loop") == rate_loop  # not rewritten


def test_table_comments_skip_the_header_and_subtables() -> None:
    text = ("# header\n\n[tuning]\na = 1\n\n# on pid\n[pid]\nkp = 1\n# on sub\n[pid.x]\n"
            "b = 2\n\n# on rate\n# two lines\n[rate-loop]\nk = 3\n")
    assert table_comments(text) == {"pid": "# on pid\n", "rate-loop": "# on rate\n# two lines\n"}


@pytest.mark.parametrize("controller", CONTROLLERS)
def test_stored_stabilization_gains_reproduce_their_recorded_objective(controller) -> None:
    """The family's gains, rerun on the plan's scenarios, give the recorded objective and
    meet the constraints (fails when the engine changed: rerun `eots tune`)."""
    plan = Plan.from_preset("stabilization")
    record = tuning_info("stabilization")["results"][controller]
    gains = gains_data("stabilization", controller)
    runs = evaluate_all({n: with_gains(plan.scenario_for(controller, n), gains)
                         for n in plan.scenarios}, plan.objective.exposure)
    assert plan.objective(runs) == pytest.approx(record["objective"], rel=0.05)
    assert all(v <= 0 for v in _azel_violations(plan, runs).values())
    tuned = {n: with_gains(plan.scenario_for(controller, n), gains) for n in plan.scenarios}
    margins = _margin_violations(plan, tuned)
    # the laws with a linear part at zero (docs/frequency.md §10) have margins to bound
    assert bool(margins) == (controller in ("pid", "rate-loop"))
    assert all(v <= 0 for v in margins.values()), margins


def test_margins_rank_the_shipped_rate_loop_and_refuse_a_bad_bound(tmp_path) -> None:
    from eots.interop.axis_margins import axis_margins

    m = axis_margins(load_scenario("stab-ship", "rate-loop", gains="tracking"), "elevation")
    # docs/rate_loop.md §3: K_p = 160 1/s, crossover ≈ 25 Hz
    assert 24 < m.crossover_hz < 28 and 35 < m.phase_margin_deg < 50 and m.gain_margin_db > 6
    assert axis_margins(load_scenario("stab-ship", "aibsm"), "elevation").phase_margin_deg \
        is None
    path = tmp_path / "plan.toml"
    path.write_text(PLAN + "min_phase_margin = -5.0\n")
    with pytest.raises(ConfigError, match="min_phase_margin must be > 0"):
        Plan.from_preset(str(path))


def test_the_two_axis_presets_run_the_tuned_family_and_the_report_names_it() -> None:
    from eots.report.stabilization_assumptions import assumption_rows

    for name in SCENARIOS:
        sc = load_scenario(name, "aibsm")
        assert sc.azimuth.controller == sc.elevation.controller
        assert sc.elevation.controller.c2 == gains_data("stabilization", "aibsm")["c2"]
        rows = dict(assumption_rows(name, sc))
        assert rows["gains family"] == ("stabilization: tuned, objective on stab-ship + "
                                        "stab-vehicle + track-ship, 300 trials, seed 2019 "
                                        "(docs/gains.md)")
