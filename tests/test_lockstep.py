"""The lockstep rig batch (docs/numerics.md "Lockstep batch"): every run of a lockstep
group gives the bits it gives alone, with shared or per-lane disturbances and
references, at one or several plant steps per sample; a lane that diverges drops out
with the status, time and state it has alone, and the others go on unchanged."""

from __future__ import annotations

import warnings
from types import SimpleNamespace

import numpy as np
import pytest

from eots import load_scenario, simulate
from eots.campaigns import monte_carlo, with_values
from eots.sim.batch import _stack, lockstep_groups, simulate_batch
from eots.sim.lanes import LANES, same_disturbance_shape
from eots.sim.lockstep import MIN_LANES, same_reference
from eots.sim.simulate import prepare

pytestmark = pytest.mark.filterwarnings("ignore::UserWarning")
#: two plant steps per 1 ms sample, each step's start logged and measured (the records
#: between samples)
HALF_SAMPLE = {"step": "5e-4 s", "log_period": "5e-4 s"}


def _same_trace(a, b) -> None:
    assert a.signals.keys() == b.signals.keys()
    for name in a.signals:
        assert np.array_equal(a.signals[name], b.signals[name]), name


def _scenarios(name: str, controller: str, count: int, **overrides):
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", UserWarning)
        base = load_scenario(name, controller, overrides={"duration": "1 s", **overrides})
        return [c.scenario for c in monte_carlo(base, count, seed=11)]


def _in_lockstep(scenarios) -> None:
    """The batch of ``scenarios`` on one thread is one lockstep group (not per run)."""
    _, sizes = lockstep_groups([prepare(s) for s in scenarios], 1)
    assert list(sizes) == [len(scenarios)] and len(scenarios) >= MIN_LANES


def _shared(scenarios) -> tuple[bool, bool]:
    """Whether the group evaluates its disturbance sines and table row, and its
    reference, once for every lane (the shared paths of eots.sim.lanes, lockstep)."""
    signals = _stack([prepare(s) for s in scenarios]).signals
    runs = np.arange(len(scenarios), dtype=np.int64)
    return (bool(same_disturbance_shape(runs, signals.dist_params, signals.dist_table)),
            bool(same_reference(runs, signals)))


def _one_group_as_alone(cases, shared: tuple[bool, bool]) -> list:
    """``cases`` as one lockstep group with these sharing paths: every run ends ok with
    every logged signal equal to its run alone. Returns the batch runs."""
    _in_lockstep(cases)
    assert _shared(cases) == shared
    runs = simulate_batch(cases, traces=True, threads=1)
    for scenario, run in zip(cases, runs, strict=True):
        assert run.status == "ok"
        _same_trace(run.result, simulate(scenario))
    return runs


def test_monte_carlo_family_shares_its_signals_and_keeps_every_runs_bits() -> None:
    """A Monte Carlo family (drawn μ, ν, J, amplitudes and noise seeds; one reference and
    one disturbance shape: both evaluated once for the group) with NFTSM's states."""
    cases = _scenarios("sine", "nftsm", 6)
    cases[1] = with_values(cases[1], {"rig.computation_delay": False})
    cases[4] = with_values(cases[4], {"rig.rate_estimator": {"kind": "backward-difference",
                                                             "window": 4}})
    runs = _one_group_as_alone(cases, shared=(True, True))
    assert len({r.measures["rms_error_deg"] for r in runs}) == len(cases)


def test_a_shared_reference_between_samples_keeps_every_runs_bits() -> None:
    """Two plant steps per sample with a shared reference and disturbance: the records
    between samples take the group's one evaluation of the reference."""
    _one_group_as_alone(_scenarios("sine", "pid", 4, solver=HALF_SAMPLE),
                        shared=(True, True))


def test_lanes_with_their_own_signals_and_substeps_keep_every_runs_bits() -> None:
    """Per-lane disturbance sines and references (no sharing), two plant steps per
    sample (the record's reference between samples), a frictionless axis (σ0 = 0:
    no relaxation) among them, PID on a step."""
    cases = _scenarios("step", "pid", 5, solver=HALF_SAMPLE)
    cases[0] = with_values(cases[0], {"disturbance.sines.0.frequency": 0.7})
    cases[2] = with_values(cases[2], {"reference.amplitude": 0.2})
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", UserWarning)
        cases[3] = load_scenario("step", "pid", overrides={
            "duration": "1 s", "axis": "frictionless", "solver": HALF_SAMPLE})
    _one_group_as_alone(cases, shared=(False, False))


def test_a_diverging_lane_drops_out_as_it_would_alone() -> None:
    """Two lanes stop at different times (|ω| limit); their status, time and final state
    (in the message) are those of the run alone, and the other lanes keep their bits.
    Lane 4 drops first (the last lane moves into its place), then lane 1, which is not
    the last active lane then: both drops swap lanes."""
    cases = _scenarios("sine", "aibsm", 6)
    cases[1] = with_values(cases[1], {"solver.max_rate": 0.012})
    cases[4] = with_values(cases[4], {"solver.max_rate": 0.004})
    _in_lockstep(cases)
    runs = simulate_batch(cases, traces=True, threads=1)
    assert [r.status for r in runs] == ["ok", "diverged", "ok", "ok", "diverged", "ok"]
    assert runs[4].time < runs[1].time < 1.0
    for scenario, run in zip(cases, runs, strict=True):
        alone = simulate(scenario, throw=False)
        _same_trace(run.result, alone)
        if run.status == "diverged":
            assert run.message == alone.message and "max_rate" in run.message


def test_groups_keep_families_apart_and_spread_them_over_the_threads() -> None:
    def run(ts=1e-3, substeps=1, count=1000):
        return SimpleNamespace(rig=SimpleNamespace(ts=ts, substeps=substeps),
                               steps=SimpleNamespace(count=count))

    family = [run() for _ in range(40)]
    groups, sizes = lockstep_groups(family, 2)
    assert list(sizes) == [10, 10, 10, 10]  # a multiple of the threads, as even as can be
    assert sorted(groups[groups >= 0]) == list(range(40))
    mixed = [run(), run(count=500), run(), run(substeps=2), run(), run(), run()]
    groups, sizes = lockstep_groups(mixed, 1)
    members = [set(groups[g, :n]) for g, n in enumerate(sizes)]
    assert sorted(map(sorted, members)) == [[0, 2, 4, 5, 6], [1], [3]]
    _, sizes = lockstep_groups([run() for _ in range(6)], 2)
    assert list(sizes) == [3, 3]  # too few for lockstep on both threads: per run on each
    _, sizes = lockstep_groups([run() for _ in range(3 * LANES + 1)], 1)
    assert max(sizes) <= LANES and sum(sizes) == 3 * LANES + 1


def test_signed_zeros_are_not_the_same_bits() -> None:
    """The sharing checks compare bits: 0.0 and −0.0 are equal floats, not the same bits."""
    from eots.sim.lanes import same_bits

    assert same_bits(0.25, 0.25) and same_bits(0.0, 0.0) and same_bits(-0.0, -0.0)
    assert not same_bits(0.0, -0.0) and not same_bits(0.25, 0.5)
