"""The two-axis engine's table look-ups (docs/gimbal.md §10 "Speed"): the row found by a
walk from the last one equals NumPy's bisection, and the disturbance read from the two
rows that bracket t equals ``disturbance_at`` over the whole table, bit for bit."""

from __future__ import annotations

import numpy as np

from eots.sim.engine_azel import _axis_signals, _azel_row
from eots.sim.inputs import Signals
from eots.sim.waveforms import disturbance_at


def times(rng: np.random.Generator, nodes: np.ndarray) -> np.ndarray:
    """Forward in small steps, then at random (large jumps both ways), then on the nodes,
    all from before the first row to beyond the last."""
    return np.concatenate([np.linspace(-1.0, 11.0, 400), rng.uniform(-1.0, 11.0, 400), nodes])


def test_walked_row_equals_the_bisection() -> None:
    """Columns with repeated values, empty and one-row columns included: exact equality."""
    rng = np.random.default_rng(5)
    for n in (0, 1, 2, 7, 300):
        column = np.sort(rng.integers(0, 40, n) * 0.25)
        hints = np.full(2, -1)
        for t in times(rng, column):
            assert _azel_row(column, t, hints, 1) == np.searchsorted(column, t, side="right") - 1


def test_disturbance_from_the_bracketing_rows_equals_the_whole_table() -> None:
    """Constant + a sine + the table (empty, one row, two rows, 300 rows): the same float."""
    rng = np.random.default_rng(6)
    for n in (0, 1, 2, 300):
        t = np.sort(rng.choice(np.linspace(0.0, 10.0, 1001), n, replace=False))
        table = np.ascontiguousarray(np.column_stack([t, rng.normal(0.0, 0.1, n)]))
        sig = Signals(ref_kind=0, ref_params=np.zeros(1), ref_table=np.zeros((0, 2)),
                      dist_params=np.array([0.3, 0.2, 3.1, 0.4]), dist_table=table)
        hints = np.full(3, -1)
        for tt in times(rng, t):
            *_, delta = _axis_signals(False, sig, tt, hints, 2)
            assert delta == disturbance_at(sig.dist_params, table, tt), (n, tt)
