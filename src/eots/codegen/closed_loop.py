"""The rig loop of a scenario closed by a compiled controller (issue 11 item 3).

The same sample loop as the engine's rig mode (``eots.sim.engine``): quantised, noisy
angle at each sample, rate estimate, reference, controller, optional one-sample delay,
then the plant advanced over the sample by the engine's own plant step
(``eots.sim.engine.advance_sample``) with the voltage held. Only the controller (and,
when generated, the rate estimator) is the C code. With the double-precision C code
this reproduces ``eots.simulate`` (tested), so a float run differs from the engine's
by the precision alone.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from eots.codegen.build import CompiledController
from eots.config.scenario import Scenario
from eots.sim import engine
from eots.sim.packing import pack, pack_rig
from eots.sim.rate_estimators import MEMORY, estimate_rate
from eots.sim.status import OK
from eots.sim.waveforms import reference_sample


@dataclass(frozen=True)
class LoopRun:
    """Signals at the sample instants (SI); ``diverged_at`` is None for a complete run."""

    t: np.ndarray
    yd: np.ndarray
    angle: np.ndarray
    voltage: np.ndarray
    diverged_at: float | None

    @property
    def error(self) -> np.ndarray:
        return self.angle - self.yd


def close_loop(scenario: Scenario, ctl: CompiledController) -> LoopRun:
    """Run ``scenario``'s rig with ``ctl`` as the controller (its C rate estimator too,
    when it has one; else the engine's)."""
    rig, solver = scenario.rig, scenario.solver
    if rig.mode != "rig":
        raise ValueError(f"scenario {scenario.name!r} is not a sampled rig (rig.mode = "
                         f"{rig.mode!r})")
    k = pack(scenario)
    ts = rig.sample_period
    substeps = max(1, math.ceil(ts / solver.step - 1e-9))
    n = round(scenario.duration / ts)
    h = ts / substeps
    r = pack_rig(scenario.rig, scenario.controller_model, substeps, n)
    memory = np.zeros(MEMORY)
    sig = k.signals
    X = np.array([scenario.initial_angle, scenario.initial_rate, 0.0])
    t_log, yd_log, angle_log, u_log = (np.empty(n) for _ in range(4))
    ctl.reset()
    u_apply = u_pending = 0.0
    for i in range(n):
        t = i * ts
        t_log[i], angle_log[i] = t, X[0]
        angle = X[0] + r.noise[i]
        if r.resolution > 0.0:
            angle = r.resolution * math.floor(angle / r.resolution + 0.5)
        if ctl.has_rate_estimator:
            rate = ctl.rate_step(angle, u_apply)
        else:
            rate = estimate_rate(r.est_kind, r.est_params, memory, i, angle, ts, u_apply)
        yd, yd1, yd2 = reference_sample(sig.ref_kind, sig.ref_params, sig.ref_table, t)
        yd_log[i] = yd
        u_new = ctl.step(t, angle, rate, yd, yd1, yd2)
        if r.delay:
            u_apply, u_pending = u_pending, u_new
        else:
            u_apply = u_new
        u_log[i] = u_apply
        status, t_end = engine.advance_sample(X, t, h, substeps, u_apply, k.plant, sig,
                                              solver.max_rate)
        if status != OK:
            m = i + 1
            return LoopRun(t_log[:m], yd_log[:m], angle_log[:m], u_log[:m], t_end)
    return LoopRun(t_log, yd_log, angle_log, u_log, None)
