"""``DigitalController`` (the DSP-style step API) reproduces the engine's rig mode.

A full 6 s ``step`` run (1 kHz, 0.01° encoder, tracking-observer rate estimate, 24 V
drive, noisy disturbance) is logged once per sample; its measured angle, estimated rate
and reference are fed to ``update`` and the returned U compared with the logged voltage.
With ``computation_delay`` the engine applies the previous sample's U.
"""

from __future__ import annotations

import math
import warnings

import numpy as np
import pytest

from eots.config.plant import StribeckWarning
from eots.config.presets import CONTROLLER_IDS, load_scenario
from eots.control.stepper import DigitalController, Reference
from eots.sim.simulate import simulate


def rig_run(controller: str, delay: bool):
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", StribeckWarning)
        sc = load_scenario("step", controller, overrides={
            "rig": {"computation_delay": delay}, "solver": {"log_period": "1 ms"}})
    assert sc.rig.mode == "rig" and sc.solver.log_period == sc.rig.sample_period
    return sc, simulate(sc)


def controller_for(sc) -> DigitalController:
    return DigitalController(sc.controller, sc.controller_model,
                             sample_period=sc.rig.sample_period, drive_limit=sc.rig.drive_limit)


def replay(ctl: DigitalController, r, n: int | None = None):
    """U, s and the states U was computed from, for each logged sample."""
    n = len(r.t) if n is None else n
    u, s = np.empty(n), np.empty(n)
    states = np.empty((n, len(ctl.kind.states)))
    for k in range(n):
        states[k] = list(ctl.state.values())
        u[k] = ctl.update(r.t[k], r.angle_meas[k], r.rate_meas[k],
                          Reference(r.yd[k], r.yd_rate[k], r.yd_accel[k]))
        s[k] = ctl.last_sliding
    return u, s, states


@pytest.mark.parametrize("delay", [True, False])
@pytest.mark.parametrize("controller", CONTROLLER_IDS)
def test_full_run_voltages_match_engine(controller: str, delay: bool) -> None:
    sc, r = rig_run(controller, delay)
    n = round(sc.duration / sc.rig.sample_period)
    assert len(r.t) == n  # one logged row per sample
    np.testing.assert_allclose(np.diff(r.t), sc.rig.sample_period, rtol=1e-9)
    u, s, states = replay(controller_for(sc), r)
    applied = np.concatenate([[0.0], u[:-1]]) if delay else u
    print(f"{controller} delay={delay}: max |ΔU| = {np.abs(applied - r.voltage).max():.3g} V "
          f"over {n} samples, |U| up to {np.abs(u).max():.3g} V")
    np.testing.assert_allclose(applied, r.voltage, rtol=1e-12, atol=1e-12)
    np.testing.assert_allclose(s, r.sliding, rtol=1e-12, atol=1e-15)
    # a logged row holds the controller states at t_k, before that sample's update
    logged = np.column_stack([r[name] for name in controller_for(sc).kind.states])
    np.testing.assert_allclose(states, logged, rtol=1e-12, atol=1e-15)
    assert np.abs(u).max() <= sc.rig.drive_limit
    assert np.ptp(r.voltage) > 1.0  # a real run, not a constant


def test_reset_restores_initial_state() -> None:
    sc, r = rig_run("nftsm", True)
    ctl = controller_for(sc)
    initial = ctl.state
    assert initial == {"zhat": 0.0, "muhat": 1.0, "nuhat": 1.0, "deltahat": 0.0,
                       "integral": 0.0}
    first, _, _ = replay(ctl, r, 500)
    moved = ctl.state
    assert any(not math.isclose(moved[k], initial[k]) for k in initial)
    ctl.reset()
    assert ctl.state == initial
    again, _, _ = replay(ctl, r, 500)
    np.testing.assert_array_equal(again, first)


def test_rejects_non_positive_sample_period(paper_axis) -> None:
    sc, _ = rig_run("pid", False)
    with pytest.raises(ValueError, match="sample_period"):
        DigitalController(sc.controller, paper_axis, sample_period=0.0)
