"""The base-motion rejection curve of a two-axis scenario (issue 21 item 6; docs/frequency.md §9).

A sine stream of one base rate, ω_B,k(t) = A sin(2π f t) about the base's roll, pitch or
yaw axis, the other base rates off. At each frequency the run is measured as the one-axis
sweep is (:class:`~eots.analysis.freqresp.excitation.SettleRule`, two windows of whole
periods, :func:`~eots.analysis.freqresp.harmonic.first_harmonic`): the response is the
first harmonic of the LOS inertial rate about the output axis (``los_rate_el`` or
``los_rate_xel``) over that of the rate the locked gimbal would see about it
(``locked_rate_*``, docs/gimbal.md §7), and the isolation is −20 log10 |response| dB.
``background = "quiet"`` holds each axis's reference at its initial angle and keeps only
the disturbance's constant part (the operating point); ``"scenario"`` keeps them and
replaces the scenario's base motion by the test sine. The rig is kept either way.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from concurrent.futures import ThreadPoolExecutor
from typing import Any

from eots.analysis.freqresp.excitation import (
    BASE_INPUTS,
    DEFAULT_RULE,
    LOS_OUTPUTS,
    SAMPLES_PER_PERIOD,
    Background,
    FrequencyResponseError,
    SettleRule,
    plant_step,
)
from eots.analysis.freqresp.point import Point, _windows, agree
from eots.analysis.freqresp.sweep import MAX_RUNS, FrequencyResponse, check_test_sines
from eots.analysis.los import EXCITED_FRACTION
from eots.config.gimbal_scenario import GimbalScenario
from eots.model.gimbal import los_rates
from eots.thread_warnings import recorded_here, thread_recording


def locked_share(scenario: GimbalScenario, input: str, output: str) -> float:
    """|locked-gimbal LOS rate about ``output``| per unit base rate ``input``, at the
    scenario's initial gimbal angles (docs/gimbal.md §4)."""
    axis = BASE_INPUTS[input]
    rates = {k: float(k == axis) for k in ("roll", "pitch", "yaw")}
    q, r = los_rates(scenario.azimuth.initial_angle, scenario.elevation.initial_angle,
                     0.0, 0.0, rates["roll"], rates["pitch"], rates["yaw"])
    return abs(q if LOS_OUTPUTS[output] == "el" else r)


def check_isolation_sweep(scenario: Any, input: str, output: str,
                          frequencies: Sequence[float], amplitudes: Sequence[float],
                          rule: SettleRule) -> None:
    """One-line errors for a base-motion sweep that cannot be run (docs/frequency.md §9)."""
    if input not in BASE_INPUTS:
        raise FrequencyResponseError(f"unknown base-motion input {input!r}; valid: "
                                     f"{', '.join(BASE_INPUTS)}")
    if not isinstance(scenario, GimbalScenario):
        raise FrequencyResponseError(
            f"--input {input}: a base-motion input needs a two-axis scenario (stab-ship, "
            f"stab-vehicle, track-ship or a TOML with [[axes]]); "
            f"{getattr(scenario, 'name', '?')!r} is a single-axis scenario")
    if output not in LOS_OUTPUTS:
        raise FrequencyResponseError(f"--output {output!r}: a base-motion input is measured "
                                     f"on the LOS rate; valid: {', '.join(LOS_OUTPUTS)}")
    check_test_sines(scenario, frequencies, amplitudes, "rad/s")
    if (runs := len(frequencies) * len(amplitudes)) > MAX_RUNS:
        raise FrequencyResponseError(f"{runs} runs (limit {MAX_RUNS}); give fewer frequencies")
    share = locked_share(scenario, input, output)
    if share < EXCITED_FRACTION:
        moved = [o for o in LOS_OUTPUTS if locked_share(scenario, input, o) >= EXCITED_FRACTION]
        raise FrequencyResponseError(
            f"--input {input} does not move the LOS {LOS_OUTPUTS[output]} axis at the "
            f"scenario's initial gimbal angles (locked-gimbal share {share:.2g}, under "
            f"{EXCITED_FRACTION:g}); it moves "
            + (f"the LOS {', '.join(moved)} axis" if moved else "neither LOS axis there"))
    need = rule.shortest_run(min(frequencies))
    if need > rule.max_duration:
        raise FrequencyResponseError(
            f"{min(frequencies):g} Hz needs a run of at least {need:g} s, longer than the "
            f"maximum run length {rule.max_duration:g} s; raise it or the lowest frequency")


def base_excited(base: GimbalScenario, input: str, frequency: float, amplitude: float,
                 duration: float, background: Background = "quiet") -> GimbalScenario:
    """``base`` with the test base rate, lasting at least ``duration`` (whole samples) and
    logged at ≥ ``SAMPLES_PER_PERIOD`` samples per period."""
    data = base.model_dump()
    if background == "quiet":
        data["axes"] = [a | {"reference": {"kind": "ramp", "rate": 0.0,
                                           "initial": a["initial_angle"]},
                             "disturbance": {"constant": a["disturbance"]["constant"]}}
                        for a in data["axes"]]
    data["base_motion"] = {"kind": "sines", BASE_INPUTS[input]: [
        {"amplitude": amplitude, "frequency": frequency}]}
    quantum = base.rig.sample_period if base.rig.mode == "rig" else base.solver.step
    h = plant_step(base)
    per_log = max(1, min(math.floor(1.0 / (frequency * SAMPLES_PER_PERIOD * h) + 1e-9),
                         math.floor(1e-3 / h + 1e-9)))
    data["solver"] = data["solver"] | {"log_period": per_log * h}
    data["duration"] = math.ceil(duration / quantum - 1e-9) * quantum
    data["name"] = f"{base.name}@{frequency:g}Hz"
    return GimbalScenario.model_validate(data)


def _measure(base: GimbalScenario, input: str, output: str, frequency: float,
             amplitude: float, rule: SettleRule, background: Background) -> Point:
    """One frequency, run until its two windows agree (settle time doubled each time)."""
    from eots.sim.simulate import simulate

    ax = LOS_OUTPUTS[output]
    periods = rule.window_periods(frequency)
    settle = rule.first_settle(frequency)
    seen: set[tuple[str, str]] = set()
    while True:
        scenario = base_excited(base, input, frequency, amplitude,
                                settle + 2 * periods / frequency, background)
        with recorded_here() as caught:  # a thread of isolation_response's pool
            result = simulate(scenario, throw=False)
        seen |= {(w.category.__name__, str(w.message)) for w in caught}
        if not result.success:
            return Point(frequency, amplitude, complex("nan"), math.nan, False,
                         scenario.duration, result.message, tuple(sorted(seen)))
        t = result.signals["t"]
        locked = _windows(t, result.signals[f"locked_rate_{ax}"], frequency, periods,
                          scenario.duration)
        los = _windows(t, result.signals[f"los_rate_{ax}"], frequency, periods,
                       scenario.duration)
        settled = agree(*los, rule.tolerance) and agree(*locked, rule.tolerance)
        if settled or 2 * settle + 2 * periods / frequency > rule.max_duration:
            return Point(frequency, amplitude, los[1].phasor / locked[1].phasor,
                         los[1].distortion, settled, scenario.duration, "",
                         tuple(sorted(seen)))
        settle *= 2


def isolation_response(scenario: GimbalScenario, *, input: str = "base-pitch",
                       output: str = "los-el", frequencies: Sequence[float],
                       amplitudes: Sequence[float], rule: SettleRule = DEFAULT_RULE,
                       background: Background = "quiet", jobs: int = 1
                       ) -> list[FrequencyResponse]:
    """The LOS-rate response to one base rate at every frequency, per amplitude (rad/s):
    ``response`` is LOS rate over locked-gimbal rate, ``isolation_db`` its inverse in dB.
    ``jobs`` threads share the runs (the engine releases the GIL)."""
    frequencies = [float(f) for f in frequencies]
    amplitudes = [float(a) for a in amplitudes]
    check_isolation_sweep(scenario, input, output, frequencies, amplitudes, rule)
    tasks = [(scenario, input, output, f, a, rule, background)
             for a in amplitudes for f in frequencies]
    with thread_recording():
        first = _measure(*tasks[0])  # alone: a first use compiles (eots.thread_warnings)
        with ThreadPoolExecutor(max_workers=max(1, jobs)) as pool:
            points = [first, *pool.map(lambda task: _measure(*task), tasks[1:])]
    n = len(frequencies)
    controller = scenario.controller_id or scenario.azimuth.controller.kind
    return [FrequencyResponse(scenario.name, controller, scenario.rig.mode, input, output, a,
                              tuple(points[i * n:(i + 1) * n]))
            for i, a in enumerate(amplitudes)]
