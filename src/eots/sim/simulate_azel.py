"""``simulate`` for a :class:`GimbalScenario`: the two-axis engine (docs/gimbal.md)."""

from __future__ import annotations

import math

import numpy as np

from eots.config.budget import check_run_size
from eots.config.gimbal_scenario import GimbalScenario
from eots.control.registry import controller_kind
from eots.sim import engine_azel
from eots.sim.engine_azel import AXIS_COLUMNS, AZEL_SHARED_COLUMNS, AZEL_STATES, N_AZEL
from eots.sim.interrupt import run_interruptibly
from eots.sim.packing import pack_steps
from eots.sim.packing_azel import pack_azel, pack_azel_rig
from eots.sim.result import Result
from eots.sim.status import OK, STATUS_NAMES

SUFFIX = {"azimuth": "az", "elevation": "el"}


def column_names(states: tuple[str, ...]) -> tuple[str, ...]:
    """The two-axis log's signal names: shared, then per axis with suffix _az / _el."""
    per_axis = [f"{c}_{s}" for s in ("az", "el") for c in (*AXIS_COLUMNS, *states)]
    return (*AZEL_SHARED_COLUMNS, *per_axis)


def simulate_azel(scenario: GimbalScenario, steps_of, throw: bool,
                  allow_large: bool = False) -> Result:
    """Run the two-axis engine (``steps_of(span, step, what)`` checks whole multiples)."""
    from eots.sim.simulate import divergence, finish

    states = controller_kind(scenario.azimuth.controller.kind).states
    n_c = len(states)
    rows_total = len(AZEL_SHARED_COLUMNS) + 2 * (len(AXIS_COLUMNS) + n_c)
    check_run_size(scenario, log_columns=rows_total, allow_large=allow_large)  # before packing
    k = pack_azel(scenario)
    X = np.zeros(N_AZEL + 2 * n_c)
    X[8] = 1.0  # base attitude: identity quaternion
    axes = scenario.azimuth, scenario.elevation
    X[0:2] = [a.initial_angle for a in axes]
    X[2:4] = [a.initial_rate for a in axes]
    X[6:8] = X[0:2]  # φ(0) = θ(0): the base frame is the inertial frame at t = 0
    X[N_AZEL:] = k.state0
    solver, rig = scenario.solver, scenario.rig
    if rig.mode == "ideal":
        h = solver.step
        n = steps_of(scenario.duration, h, "duration / solver.step")
        every = max(1, steps_of(solver.log_period, h, "solver.log_period / solver.step"))
        logs = np.empty((rows_total, n // every + 1))
        steps = pack_steps(h, n, every, solver.max_rate)
        (rows, status, t_end), _ = run_interruptibly(
            engine_azel.run_azel_ideal, (X, k.plant, k.controllers, k.signals, steps, logs),
            steps.stop)
    else:
        ts = rig.sample_period
        substeps = max(1, math.ceil(ts / solver.step - 1e-9))
        n = steps_of(scenario.duration, ts, "duration / rig.sample_period")
        h = ts / substeps
        every = max(1, steps_of(solver.log_period, h, "solver.log_period / plant step"))
        logs = np.empty((rows_total, n * substeps // every + 1))
        rig_a, rig_e, sensors = pack_azel_rig(scenario, substeps, n)
        steps = pack_steps(h, n, every, solver.max_rate)
        (rows, status, t_end), _ = run_interruptibly(
            engine_azel.run_azel_rig,
            (X, k.plant, k.controllers, k.signals, steps, rig_a, rig_e, sensors, logs),
            steps.stop)
    message = ""
    if status != OK:
        names = (*AZEL_STATES, *(f"{s}_{a}" for a in ("az", "el") for s in states))
        message = divergence(f"scenario {scenario.name!r} ({k.kind.name}, two axes)", status,
                             t_end, names, X, solver.max_rate, throw)
    signals = dict(zip(column_names(states), logs[:, :rows], strict=True))
    if scenario.sensors.angle_source == "tracker":  # what the track loop holds: the LOS error
        signals["error_az"] = signals["los_xel"] / np.cos(signals["angle_el"])
        signals["error_el"] = signals["los_el"].copy()
    else:  # what the controllers hold: their inertial angles
        for a in ("az", "el"):
            signals[f"error_{a}"] = signals[f"inertial_angle_{a}"] - signals[f"yd_{a}"]
    result = Result(signals, scenario.model_dump(mode="json"),
                  {"step_s": h, "mode": rig.mode, "axes": 2,
                   "controller": scenario.controller_id or k.kind.name,
                   "status": STATUS_NAMES[status]},
                  success=status == OK, message=message)
    return finish(result, status, throw)
