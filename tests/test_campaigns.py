"""Campaigns: seeded Monte Carlo, grids, and the same numbers locally and on Dask."""

from __future__ import annotations

import math
import warnings

import numpy as np
import pandas as pd
import pytest
from typer.testing import CliRunner

from eots.campaigns import evaluate, grid, monte_carlo, run_cases, summarize, with_values
from eots.campaigns.montecarlo import Spread
from eots.cli.main import app
from eots.config.presets import load_scenario

DEG = math.pi / 180


@pytest.fixture(autouse=True)
def _quiet():
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", UserWarning)
        yield


@pytest.fixture(scope="module")
def short_step():
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", UserWarning)
        return load_scenario("step", "nftsm", overrides={"duration": "0.3 s"})


def test_monte_carlo_is_seeded_and_stays_in_bounds(short_step) -> None:
    a = monte_carlo(short_step, 5, seed=11)
    b = monte_carlo(short_step, 5, seed=11)
    c = monte_carlo(short_step, 5, seed=12)
    assert [x.params for x in a] == [x.params for x in b]
    assert [x.params for x in a] != [x.params for x in c]
    J = short_step.axis.motor.inertia
    for case in a:
        f = case.scenario.axis.friction
        assert f.mu_bounds.low <= f.mu <= f.mu_bounds.high
        assert f.nu_bounds.low <= f.nu <= f.nu_bounds.high
        assert abs(case.scenario.axis.motor.inertia / J - 1) <= 0.1
        assert case.scenario.axis.friction.mu == case.params["axis.friction.mu"]
        # the controller keeps the nominal model it was designed on
        assert case.scenario.controller_model.motor.inertia == J
        assert case.scenario.controller_model.friction.mu == 1.0
    with pytest.raises(ValueError, match="must lie within"):
        monte_carlo(short_step, 2, seed=0, spread=Spread(mu=(0.1, 3.0)))


def test_same_numbers_in_process_on_a_pool_and_on_dask(short_step) -> None:
    from distributed import Client, LocalCluster

    cases = monte_carlo(short_step, 3, seed=4)
    here = run_cases(cases)
    pooled = run_cases(cases, processes=2)
    with LocalCluster(n_workers=1, threads_per_worker=2, processes=False,
                      dashboard_address=None) as cluster, Client(cluster) as client:
        distributed = run_cases(cases, client=client)
    pd.testing.assert_frame_equal(here, pooled)
    pd.testing.assert_frame_equal(here, distributed)
    assert list(here["case"]) == [0, 1, 2]
    assert not here["diverged"].any()
    assert here["rms_error_deg"].nunique() == 3  # the perturbations change the runs


def test_grid_covers_the_product_in_order(short_step) -> None:
    cases = grid(short_step, {"axis.friction.mu": [0.8, 1.2], "rig.drive_limit": ["12 V", 24.0]})
    assert [c.params for c in cases] == [
        {"axis.friction.mu": 0.8, "rig.drive_limit": "12 V"},
        {"axis.friction.mu": 0.8, "rig.drive_limit": 24.0},
        {"axis.friction.mu": 1.2, "rig.drive_limit": "12 V"},
        {"axis.friction.mu": 1.2, "rig.drive_limit": 24.0},
    ]
    assert [c.scenario.rig.drive_limit for c in cases] == [12.0, 24.0, 12.0, 24.0]
    with pytest.raises(ValueError, match="has no values"):
        grid(short_step, {"axis.friction.mu": []})


def test_with_values_names_what_is_wrong(short_step) -> None:
    sine = load_scenario("sine", "pid")
    half = with_values(sine, {"reference.components.0.amplitude": "10 deg"})
    assert half.reference.components[0].amplitude == pytest.approx(10 * DEG)
    with pytest.raises(ValueError, match=r"axis\.friction has no 'muu'; valid: coulomb"):
        with_values(short_step, {"axis.friction.muu": 1.0})
    with pytest.raises(ValueError, match=r"is a list of 1; use an index 0\.\.0"):
        with_values(sine, {"reference.components.2.amplitude": 1.0})
    with pytest.raises(ValueError, match=r"mu = 3\.0 lies outside mu_bounds"):
        with_values(short_step, {"axis.friction.mu": 3.0})


def test_divergence_is_recorded_not_raised(short_step) -> None:
    runaway = with_values(short_step, {"solver.max_rate": 0.01})  # the slew exceeds it at once
    run = evaluate(runaway)
    assert run["diverged"] is True
    assert 0 < run["diverged_at_s"] < 0.3
    assert math.isnan(run["rms_error_deg"])
    frame = run_cases([*grid(short_step, {"solver.max_rate": [0.01, 50.0]})])
    stats = summarize(frame, ["rms_error_deg"])
    assert stats.loc["rms_error_deg", "runs"] == 2
    assert stats.loc["rms_error_deg", "diverged"] == 1
    assert stats.loc["rms_error_deg", "max"] == frame.loc[1, "rms_error_deg"]


def test_summarize_on_known_numbers() -> None:
    frame = pd.DataFrame({"diverged": [False] * 20 + [True],
                          "x": [*np.arange(1.0, 21.0), np.nan]})
    stats = summarize(frame, ["x"]).loc["x"]
    assert (stats["runs"], stats["diverged"]) == (21, 1)
    assert stats["mean"] == pytest.approx(10.5)
    assert stats["median"] == pytest.approx(10.5)
    assert stats["p95"] == pytest.approx(np.percentile(np.arange(1.0, 21.0), 95))
    assert stats["max"] == 20.0
    assert stats["n"] == 20  # the diverged run has no value


def test_summarize_counts_runs_without_a_value() -> None:
    """A step that never settles has no settling time: ``n`` says how many have one."""
    frame = pd.DataFrame({"diverged": [False] * 4, "settling_time_s": [0.5, np.nan, 0.7, np.nan]})
    stats = summarize(frame, ["settling_time_s"]).loc["settling_time_s"]
    assert (stats["runs"], stats["n"]) == (4, 2)
    assert stats["mean"] == pytest.approx(0.6)


def test_finished_cases_are_not_rerun_and_each_run_is_reported(short_step) -> None:
    cases = grid(short_step, {"axis.friction.mu": [0.8, 1.2]})
    sentinel = {"diverged": False, "rms_error_deg": -1.0}
    seen = []
    frame = run_cases(cases, finished={0: sentinel}, on_run=lambda i, run: seen.append(i))
    assert seen == [1]  # case 0 came from the journal
    assert frame.loc[0, "rms_error_deg"] == -1.0
    assert frame.loc[1, "rms_error_deg"] > 0
    assert "settling_time_s" in frame.columns  # a step campaign measures the step


def test_step_metrics_come_from_the_metrics_module(short_step) -> None:
    from eots.analysis.metrics import summary
    from eots.sim.simulate import simulate

    run = evaluate(short_step, step_metrics=True)
    expected = summary(simulate(short_step))
    for key in ("overshoot_pct", "steady_state_error_deg"):
        assert run[key] == pytest.approx(expected[key], rel=1e-12)
    assert "settling_time_s" not in evaluate(short_step)  # tuning keeps its measures


def test_cli_campaigns_write_one_row_per_run(tmp_path) -> None:
    runner = CliRunner()
    out = tmp_path / "mc.csv"
    result = runner.invoke(app, ["campaign", "montecarlo", "step", "--runs", "3", "--seed", "2",
                                 "--duration", "0.2 s", "--out", str(out)])
    assert result.exit_code == 0, result.output
    frame = pd.read_csv(out)
    assert len(frame) == 3
    assert {"axis.friction.mu", "rms_error_deg", "diverged"} <= set(frame.columns)
    grid_out = tmp_path / "grid.csv"
    result = runner.invoke(app, ["campaign", "grid", "step", "--set", "axis.friction.nu=0.6,1.4",
                                 "--controller", "pid", "--duration", "0.2 s",
                                 "--out", str(grid_out)])
    assert result.exit_code == 0, result.output
    assert list(pd.read_csv(grid_out)["axis.friction.nu"]) == [0.6, 1.4]
    bad = runner.invoke(app, ["campaign", "grid", "step", "--set", "axis.friction.nu"])
    assert bad.exit_code == 2
    assert "PATH=V1,V2" in bad.output
    spread = runner.invoke(app, ["campaign", "montecarlo", "step", "--runs", "1", "--inertia",
                                 "1.5"])
    assert spread.exit_code == 2
    assert "inertia: Input should be less than 1" in spread.output
    both = runner.invoke(app, ["campaign", "montecarlo", "step", "--runs", "1", "--dask",
                               "tcp://127.0.0.1:1", "--local-cluster", "1"])
    assert both.exit_code == 2
