"""The peers of benchmarks/bench_peers.py integrate the loop eots integrates.

Each peer runs 1 s of the PID + friction feed-forward loop on ``sim-sine`` and its angle is
compared on the 1 ms grid with eots at h = 1e-5 s, so that the benchmark's time ratios
compare like with like. Tolerances, from measured deviations over this 1 s (max |Δθ|):

- fixed-step RK4 at h = 1e-4 s (eots, numba, plain Python): 4.2e-9 rad measured, 1e-8 asserted;
- the adaptive peers at the benchmark's tolerances (rtol 1e-4, atol 1e-7): ≤ 9.6e-7 rad
  measured, 2e-6 asserted (the ≤ ~1e-6 rad the benchmark states);
- the adaptive peers at rtol 1e-9, atol 1e-12: 1e-8 asserted.

For scale, the same loop with one parameter changed moves θ by: μ × 0.83 5.9e-4 rad,
σ1 × 1.1 1.6e-5, J × 1.01 1.0e-5, Δ × 0.9 1.1e-5, ν × 1.25 2.0e-7, ωs × 2 6e-8 rad,
all above 1e-8 rad. The numba and plain-Python RK4 evaluate one function, ``pid_ff_rates``
(compiled and not), and must agree to rounding (1e-13 rad asserted).
"""

from __future__ import annotations

import sys
from collections.abc import Callable
from pathlib import Path

import numpy as np
import pytest

sys.path.insert(0, str(Path(__file__).parents[1] / "benchmarks"))
import bench_peers as peers
from bench_engine import SPEC_NFTSM

SPAN = 1.0
H = peers.PRESET_STEP
TIGHT = (1e-9, 1e-12)

PEERS: dict[str, tuple[Callable[[], np.ndarray], float]] = {
    "eots h=1e-4": (lambda: peers.run_eots(H, SPAN), 1e-8),
    "numba RK4": (lambda: peers.run_numba(H, SPAN), 1e-8),
    "plain Python RK4": (lambda: peers.run_python(H, SPAN), 1e-8),
    "LSODA": (lambda: peers.run_solve_ivp("LSODA", SPAN), 2e-6),
    "Radau": (lambda: peers.run_solve_ivp("Radau", SPAN), 2e-6),
    "python-control": (lambda: peers.run_control(SPAN), 2e-6),
    "LSODA tight": (lambda: peers.run_solve_ivp("LSODA", SPAN, TIGHT), 1e-8),
    "Radau tight": (lambda: peers.run_solve_ivp("Radau", SPAN, TIGHT), 1e-8),
    "python-control tight": (lambda: peers.run_control(SPAN, TIGHT), 1e-8),
}


@pytest.fixture(scope="module")
def reference() -> np.ndarray:
    return peers.reference(SPAN)


@pytest.mark.parametrize("name", PEERS)
def test_peer_follows_the_eots_reference(reference: np.ndarray, name: str) -> None:
    run, tolerance = PEERS[name]
    angle = run()
    assert angle.shape == reference.shape == (round(SPAN / peers.GRID) + 1,)
    assert np.abs(angle - reference).max() <= tolerance


def test_numba_and_python_rk4_are_one_computation() -> None:
    compiled, plain = peers.run_numba(H, SPAN), peers.run_python(H, SPAN)
    assert np.abs(compiled - plain).max() <= 1e-13


def test_loop_parameters_refuse_another_law() -> None:
    with pytest.raises(ValueError, match="PID"):
        peers.loop_parameters(peers.scenario(SPEC_NFTSM, H, SPAN))
