"""The plant interface of eots.sim.etdrk4 (docs/numerics.md "One engine"): one ETDRK4 for
every plant, its tuple layout stepping as its array layout does, a third plant built from
the interface alone, and the one-axis plant step the SIL harness drives stepping as the
rig loop does."""

from __future__ import annotations

import math
import warnings

import numpy as np
import pytest
from numba import njit
from numba.core.errors import TypingError

from eots import load_scenario, simulate
from eots.sim import engine
from eots.sim import etdrk4 as etd
from eots.sim.packing import pack
from eots.sim.status import OK
from eots.sim.tuples import tmap

# A third plant, for the test: a damped oscillator driven by u through a relaxing state,
# x' = v, v' = −k x − c v − s z + u, z' = v − a(v) z with a(v) = a0 (1 + v²) (the stiff,
# state-dependent relaxation the bristles have); ctx = (k, c, s, a0), no outside inputs
# but a constant offset d.


@njit(inline="always")
def _toy_inputs(ctx, t):
    return (0.25,)


@njit(inline="always")
def _toy_load(ctx, X, aux):
    return X[0], X[1], X[2]


@njit(inline="always")
def _toy_prepare(ctx, y):
    return 0.0


@njit(inline="always")
def _toy_rates(ctx, y, aux, sig, u):
    k, c, s, a0 = ctx
    a = a0 * (1.0 + y[1] * y[1])
    return (y[1], -k * y[0] - c * y[1] - s * y[2] + u + sig[0], y[1] - a * y[2]), \
        (0.0, 0.0, a), (0.0,)


@njit(inline="always")
def _toy_store(ctx, X, x):
    X[0], X[1], X[2] = x[0], x[1], x[2]
    return 0.0


@njit
def _tuple_run(X, ctx, h, n, u):
    t_sig, sig = math.nan, (0.0,)
    for i in range(n):
        start = etd.plant_start(_toy_inputs, _toy_load, _toy_rates, ctx, X, 0.0, i * h, u,
                                t_sig, sig)
        _, t_sig, sig = etd.plant_advance(_toy_inputs, _toy_prepare, _toy_rates, _toy_store,
                                          ctx, X, i * h, h, start, u)


@njit
def _array_rates(W, ctx, u):
    y = (W[etd.XS, 0], W[etd.XS, 1], W[etd.XS, 2])
    f, lr, _ = _toy_rates(ctx, y, 0.0, (0.25,), u)
    for i in range(3):
        W[etd.F, i], W[etd.RL, i] = f[i], lr[i]


@njit
def _array_run(X, ctx, h, n, u):
    W = np.zeros((etd.ROWS, 3))
    for _ in range(n):
        for i in range(3):
            W[etd.Y, i] = W[etd.XS, i] = X[i]
        _array_rates(W, ctx, u)
        etd.first_stage(W, 3, h)
        for k in range(2, 5):
            _array_rates(W, ctx, u)
            etd.stage(W, 3, k, X)


TOY = (40.0, 0.8, 3.0, 300.0)  # a0 h = 3 at h = 1e-2 s: far from classical RK4's reach


def test_tuple_and_array_layouts_give_the_same_bits() -> None:
    """The two layouts of the one ETDRK4 (tuples for a plant alone, rows of the work array
    for the ideal loops) compute the same operations: 200 steps of the toy plant end in
    the same state, bit for bit."""
    a, b = np.array([0.1, -0.3, 0.002]), np.array([0.1, -0.3, 0.002])
    _tuple_run(a, TOY, 1e-2, 200, 1.5)
    _array_run(b, TOY, 1e-2, 200, 1.5)
    assert not np.array_equal(a, [0.1, -0.3, 0.002])
    assert [v.hex() for v in a] == [v.hex() for v in b]


def test_a_third_plant_converges_at_fourth_order() -> None:
    """Built from the interface alone, the toy plant converges at fourth order: its error
    against a 1/256-step run falls by 16 per halving of the step once a0 h < 1 (measured
    10.8, 13.2, 14.5, 15.2 from h = 1e-2 s down; the last two asserted in 13–19)."""
    ref = np.array([0.1, -0.3, 0.002])
    _tuple_run(ref, TOY, 1e-2 / 256, 256 * 50, 1.5)
    errors = []
    for m in (4, 8, 16):
        x = np.array([0.1, -0.3, 0.002])
        _tuple_run(x, TOY, 1e-2 / m, 50 * m, 1.5)
        errors.append(np.max(np.abs(x - ref)))
    ratios = [errors[i] / errors[i + 1] for i in range(2)]
    assert all(13.0 < r < 19.0 for r in ratios), (errors, ratios)


@pytest.mark.parametrize(("second", "message"), [((1.0,), "tuples of one length"),
                                                 ((0, 2.0), "one type each")])
def test_tmap_refuses_tuples_it_cannot_map(second, message) -> None:
    """Tuples of different lengths, or a tuple of mixed types (an int 0 in L0), are a
    typing error, not a silently wrong map."""
    @njit
    def add(a, b):
        return a + b

    @njit
    def bad(x, y):
        return tmap(add, (x, y))

    with pytest.raises(TypingError, match=message):
        bad((1.0, 2.0), second)


def test_advance_sample_steps_the_plant_as_the_rig_loop() -> None:
    """The plant over a sample that the SIL harness drives (``engine.advance_sample``), fed
    the voltages a rig run applied, retraces that run's plant states bit for bit (PID,
    ``sine``, 0.3 s at 10 plant steps per sample)."""
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        sc = load_scenario("sine", "pid", overrides={
            "duration": "0.3 s", "solver": {"step": "1e-4 s", "log_period": "1e-4 s"}})
        run = simulate(sc)
    k = pack(sc)
    ts, substeps = sc.rig.sample_period, 10
    X = np.array([sc.initial_angle, sc.initial_rate, 0.0])
    for i in range(round(sc.duration / ts)):
        row = i * substeps
        assert [v.hex() for v in X] == [float(run.angle[row]).hex(), float(run.rate[row]).hex(),
                                        float(run.bristle[row]).hex()], f"sample {i}"
        status, _ = engine.advance_sample(X, i * ts, ts / substeps, substeps,
                                          float(run.voltage[row]), k.plant, k.signals,
                                          sc.solver.max_rate)
        assert status == OK

