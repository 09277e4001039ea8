"""The batch kernel (docs/numerics.md "Batch runs"): every run gives the bits it gives
alone, with or without traces, in any company, on one thread or several."""

from __future__ import annotations

import math
import warnings

import numpy as np
import pytest

from eots import load_scenario, simulate
from eots.campaigns import evaluate, monte_carlo, with_values
from eots.campaigns.objective import evaluate_batch
from eots.campaigns.runner import chunks
from eots.sim.batch import ragged, simulate_batch

pytestmark = pytest.mark.filterwarnings("ignore::UserWarning")


@pytest.fixture(scope="module")
def rig_cases():
    """Four seeded Monte Carlo variants of the rig sine (μ, ν, J, disturbance, noise seeds)."""
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", UserWarning)
        base = load_scenario("sine", "pid", overrides={"duration": "2 s",
                                                       "rig": {"angle_noise_std": "0.002 deg"}})
        return [c.scenario for c in monte_carlo(base, 4, seed=5)]


def _same_trace(a, b) -> None:
    assert a.signals.keys() == b.signals.keys()
    for name in a.signals:
        assert np.array_equal(a.signals[name], b.signals[name]), name


def test_rig_runs_equal_single_runs_bit_for_bit(rig_cases) -> None:
    runs = simulate_batch(rig_cases, traces=True, threads=2)
    for scenario, run in zip(rig_cases, runs, strict=True):
        alone = simulate(scenario)
        assert run.status == "ok"
        _same_trace(run.result, alone)
        single = evaluate(scenario)
        for key, value in run.measures.items():
            assert value == single[key], key
    # the perturbations reach the kernel: four different runs
    assert len({r.measures["rms_error_deg"] for r in runs}) == 4


def test_measures_without_traces_equal_those_with(rig_cases) -> None:
    bare = simulate_batch(rig_cases, traces=False, threads=1)
    full = simulate_batch(rig_cases, traces=True, threads=2)
    assert all(r.result is None for r in bare)
    assert [r.measures for r in bare] == [r.measures for r in full]


def test_ideal_runs_and_mixed_batches_keep_order_and_bits() -> None:
    ideal = load_scenario("sim-sine", "pid", overrides={"duration": "0.5 s"})
    rig = load_scenario("sine", "pid", overrides={"duration": "0.5 s"})
    mixed = [ideal, rig, with_values(ideal, {"axis.friction.mu": 1.4})]
    rows = evaluate_batch(mixed, threads=2)
    for scenario, row in zip(mixed, rows, strict=True):
        assert row == evaluate(scenario)
    assert rows[0]["rms_error_deg"] != rows[2]["rms_error_deg"]


def test_a_diverging_run_is_reported_and_leaves_the_others_alone() -> None:
    base = load_scenario("sim-sine", "pid", overrides={"duration": "0.5 s"})
    cases = [base, with_values(base, {"solver.max_rate": 1e-4}), base]
    runs = simulate_batch(cases, threads=2)
    assert [r.status for r in runs] == ["ok", "diverged", "ok"]
    assert runs[1].measures is None and "max_rate" in runs[1].message
    alone = simulate(cases[1], throw=False)
    assert runs[1].time == pytest.approx(alone.t[-1], abs=1e-3)
    assert runs[0].measures == runs[2].measures
    row = evaluate_batch(cases[1:2])[0]
    assert row["diverged"] and math.isnan(row["rms_error_deg"])


def test_ragged_and_chunks() -> None:
    r = ragged([np.zeros((2, 4)), np.zeros((0, 4)), np.ones((3, 4))])
    assert r.values.shape == (5, 4) and list(r.at) == [0, 2, 2, 5]
    assert chunks([3, 4, 5, 6, 7], 2) == [[3, 4], [5, 6], [7]]
    assert simulate_batch([]) == []
