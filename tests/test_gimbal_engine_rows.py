"""The two-axis engine's base-motion look-up (docs/gimbal.md §10 "Speed"): one row search
for the six columns, interpolated and held beyond the ends as ``np.interp`` does."""

from __future__ import annotations

import numpy as np
import pytest

from eots.sim.engine_azel import _base_at


def times(rng: np.random.Generator, nodes: np.ndarray) -> np.ndarray:
    """Forward in small steps, then at random (large jumps both ways), then on the nodes,
    all from before the first row to beyond the last."""
    return np.concatenate([np.linspace(-1.0, 11.0, 400), rng.uniform(-1.0, 11.0, 400), nodes])


@pytest.mark.parametrize("rows", [1, 2, 7, 300])
@pytest.mark.parametrize("even", [True, False])
def test_base_motion_equals_numpy_interpolation(rows: int, even: bool) -> None:
    """Evenly spaced tables (found by the linear guess) and uneven ones (by bisection):
    each column within 2e-16 of ``np.interp`` (the two interpolation formulas round
    differently), exactly at the nodes and beyond the ends."""
    rng = np.random.default_rng(rows)
    t = np.linspace(0.0, 10.0, rows) if even else np.sort(rng.uniform(0.0, 10.0, rows))
    table = np.ascontiguousarray(np.column_stack([t, rng.normal(0.0, 0.1, (rows, 6))]))
    for tt in times(rng, t):
        got = np.array(_base_at(table, tt))
        want = np.array([np.interp(tt, t, table[:, c]) for c in range(1, 7)])
        exact = tt <= t[0] or tt >= t[-1] or tt in t
        if exact:
            assert np.array_equal(got, want), (rows, tt)
        else:
            np.testing.assert_allclose(got, want, rtol=0, atol=2e-16)
