"""Engine benchmark (issue 2 item 7): 60 s of closed loop on ``paper-2019``, run by ``make bench``.

Scenario: ``sim-sine`` (1° sine at 0.3 Hz, true μ = 1.2, ν = 0.8, Δ = 0.5 N m, ideal
loop) with NFTSM at the docs/model.md §3 starting gains (k1 = 10, k2 = 0.3, φ1 = 2.2, φ2 = 1.5,
k3 = 5, k4 = 50, γ = 1, η = 1000/100/100, tanh layer 1e-4), fixed here so that the
figures do not move when the presets are retuned; and, for a smooth law, the same
scenario with a PID + friction feed-forward (docs/baselines.md §2).

Measured in one run, on one machine:
- the engine through the public ``simulate(scenario)``: wall time (median of ``--runs``
  warm runs, logging every 1 ms), steps/s, and the RMS deviation of the angle from a
  fine-step reference of the same engine (h = 1e-5 s), for a range of steps; also for
  the NFTSM gains of the ``sim-sine`` preset as they currently stand;
- a plain-Python RK4 of the same closed loop (``plain_model.py``, written from docs/model.md
  without the package's kernels) at the same step over a shorter span, scaled to 60 s;
- ``scipy.integrate.solve_ivp(method="LSODA")`` on the same plain-Python equations.

The target of the issue is ≤ 30 ms for the 60 s run at ≤ 1e-6 rad deviation.
"""

from __future__ import annotations

import argparse
import math
import os
import platform
import statistics
import sys
import time
import warnings
from pathlib import Path

import numba
import numpy as np
from scipy import integrate

sys.path.insert(0, str(Path(__file__).resolve().parent))

from plain_model import PlainLoop, rk4

from eots import load_scenario, simulate
from eots.config.controllers import NFTSMGains, PIDGains
from eots.config.plant import StribeckWarning
from eots.sim import engine
from eots.sim.engine import N_LOG, N_PLANT
from eots.sim.packing import pack, pack_steps
from eots.sim.running_metrics import NO_MEASURES

DURATION = 60.0
STEP = 1e-3
REFERENCE_STEP = 1e-5
TARGET_TIME, TARGET_DEVIATION = 30e-3, 1e-6
SPEC_NFTSM = NFTSMGains(k1=10.0, k2=0.3, phi1=2.2, phi2=1.5, k3=5.0, k4=50.0,
                        estimation={"gamma": 1.0, "eta1": 1000.0, "eta2": 100.0, "eta3": 100.0},
                        boundary_layer={"kind": "tanh", "width": 1e-4})
PID_FF = PIDGains(kp=2700.0, ki=27000.0, kd=90.0, coulomb_ff=4.78, viscous_ff=0.1432,
                  ff_width=1e-3)


def preset_nftsm():
    """The NFTSM gains of the ``sim-sine`` preset as they stand (they move when retuned)."""
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", StribeckWarning)
        return load_scenario("sim-sine").controller


def scenario(gains, step: float, duration: float = DURATION):
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", StribeckWarning)
        base = load_scenario("sim-sine")
    return base.with_(controller=gains, controller_id="", duration=duration,
                      solver={"step": step, "log_period": max(step, 1e-3)})


class Timing:
    """Wall-clock median and minimum, and CPU-time median, of repeated calls."""

    def __init__(self, fn, runs: int) -> None:
        walls, cpus = [], []
        for _ in range(runs):
            w0, c0 = time.perf_counter(), time.process_time()
            self.result = fn()
            cpus.append(time.process_time() - c0)
            walls.append(time.perf_counter() - w0)
        self.median, self.min = statistics.median(walls), min(walls)
        self.cpu = statistics.median(cpus)


def kernel_only(sc):
    """The compiled kernel alone (what ``simulate`` adds: packing and the Result)."""
    k = pack(sc)
    n = round(sc.duration / sc.solver.step)
    every = round(sc.solver.log_period / sc.solver.step)
    logs = np.empty((N_LOG + k.state0.size, n // every + 1))
    steps = pack_steps(sc.solver.step, n, every, sc.solver.max_rate)
    run_ideal = engine.run_ideal

    def run():
        X = np.zeros(N_PLANT + k.state0.size)
        X[N_PLANT:] = k.state0
        return run_ideal(X, k.plant, k.controller, k.signals, steps, logs, NO_MEASURES)

    return run


def rms(a: np.ndarray, b: np.ndarray) -> float:
    return float(np.sqrt(np.mean((np.asarray(a) - np.asarray(b)) ** 2)))


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--runs", type=int, default=7, help="warm runs per timing (≥ 5)")
    parser.add_argument("--python-span", type=float, default=6.0,
                        help="seconds simulated by the plain-Python RK4 (scaled to 60 s)")
    parser.add_argument("--quick", action="store_true",
                        help="fewer steps in the sweep, no check of the reference")
    args = parser.parse_args()
    if args.runs < 5:
        parser.error("--runs must be at least 5")

    print(f"eots engine benchmark — {platform.processor() or platform.machine()}, "
          f"{os.cpu_count()} CPUs, Python {platform.python_version()}, numba {numba.__version__}")
    print(f"load average at start: {os.getloadavg()[0]:.2f} (other work on the machine "
          "inflates wall times)")

    t0 = time.perf_counter()
    controllers = {"nftsm": SPEC_NFTSM, "pid": PID_FF, "nftsm-preset": preset_nftsm()}
    sweeps = {"nftsm": [2e-3, 1e-3, 2.5e-4, 5e-5] if args.quick else
              [2e-3, 1e-3, 5e-4, 2.5e-4, 1e-4, 5e-5, 2.5e-5],
              "pid": [2e-3, 1e-3, 5e-4], "nftsm-preset": [1e-3, 5e-4, 2e-4, 1e-4]}
    for gains in controllers.values():
        simulate(scenario(gains, STEP, 0.01))
    print(f"first call (compile or load the numba cache): {time.perf_counter() - t0:.1f} s\n")

    # fine-step references of the same engine
    refs = {}
    for name, gains in controllers.items():
        timing = Timing(lambda g=gains: simulate(scenario(g, REFERENCE_STEP)), 1)
        refs[name] = timing.result
        print(f"reference {name}: h = {REFERENCE_STEP:g} s, {DURATION / REFERENCE_STEP:.0f} "
              f"steps, {timing.median:.2f} s")
    if not args.quick:
        finer = simulate(scenario(SPEC_NFTSM, REFERENCE_STEP / 2))
        print(f"  check: nftsm reference vs h = {REFERENCE_STEP / 2:g} s: RMS "
              f"{rms(finer.angle, refs['nftsm'].angle):.1e} rad, max "
              f"{np.abs(finer.angle - refs['nftsm'].angle).max():.1e} rad")

    # the step sweep
    print("\nnftsm: docs/model.md §3 starting gains; pid: PID + friction feed-forward; "
          "nftsm-preset: the gains of the sim-sine preset")
    print(f"\n{'controller':12s} {'step [s]':>9s} {'steps':>9s} {'wall [ms]':>10s} "
          f"{'(min)':>7s} {'cpu [ms]':>9s} {'steps/s':>10s} {'RMS dev [rad]':>14s} "
          f"{'max dev [rad]':>14s}  target")
    main_row = {}
    for name, gains in controllers.items():
        for h in sweeps[name]:
            sc = scenario(gains, h)
            runs = args.runs if h >= 5e-4 else 3
            timing = Timing(lambda sc=sc: simulate(sc), runs)
            r, t = timing.result, timing.median
            ref = refs[name].angle[::round(sc.solver.log_period / 1e-3)]
            dev, worst = rms(r.angle, ref), float(np.abs(r.angle - ref).max())
            n = round(DURATION / h)
            ok = "met" if t <= TARGET_TIME and dev <= TARGET_DEVIATION else "-"
            print(f"{name:12s} {h:9.2g} {n:9d} {t * 1e3:10.1f} {timing.min * 1e3:7.1f} "
                  f"{timing.cpu * 1e3:9.1f} {n / t:10.3g} {dev:14.2e} {worst:14.2e}  {ok}")
            if name == "nftsm" and h == STEP:
                main_row = {"timing": timing, "dev": dev, "result": r}

    # plain-Python RK4 of the same model, same step, shorter span
    loop = PlainLoop.from_scenario(scenario(SPEC_NFTSM, STEP))
    n_py = round(args.python_span / STEP)
    python = Timing(lambda: rk4(loop, STEP, n_py, 1), 1)
    t_py, angles = python.median, python.result
    t_py_60 = t_py * DURATION / args.python_span
    span = slice(0, n_py + 1)
    dev_py = rms(angles, refs["nftsm"].angle[span])
    dev_eng_span = rms(main_row["result"].angle[span], refs["nftsm"].angle[span])

    # LSODA on the same plain-Python equations
    t_grid = np.minimum(refs["nftsm"].t, DURATION)  # k·h may overshoot 60 s by an ulp
    lsoda = Timing(lambda: integrate.solve_ivp(loop.rates, (0.0, DURATION),
                                               loop.initial_state(), method="LSODA",
                                               rtol=1e-8, atol=1e-12, t_eval=t_grid), 1)
    t_ls, sol = lsoda.median, lsoda.result
    dev_ls = rms(sol.y[0], refs["nftsm"].angle) if sol.success else math.nan

    engine = main_row["timing"]
    t_eng = engine.median
    kernel = Timing(kernel_only(scenario(SPEC_NFTSM, STEP)), args.runs)
    print(f"\n60 s of sim-sine NFTSM, h = {STEP:g} s unless stated (wall-clock medians):")
    print(f"  engine (simulate)         {t_eng * 1e3:9.1f} ms   RMS dev {main_row['dev']:.2e} rad"
          f"; min {engine.min * 1e3:.1f} ms, CPU {engine.cpu * 1e3:.1f} ms; kernel alone "
          f"{kernel.median * 1e3:.1f} ms (CPU {kernel.cpu * 1e3:.1f} ms)")
    print(f"  plain-Python RK4          {t_py_60 * 1e3:9.1f} ms   (measured {t_py:.2f} s over "
          f"{args.python_span:g} s, scaled) RMS dev over that span {dev_py:.2e} rad "
          f"(engine: {dev_eng_span:.2e})")
    print(f"  solve_ivp LSODA           {t_ls * 1e3:9.1f} ms   rtol 1e-8, atol 1e-12, "
          f"{sol.nfev} evaluations, RMS dev {dev_ls:.2e} rad ({sol.message})")
    print(f"  ratios: plain-Python RK4 / engine = {t_py_60 / t_eng:.0f}x, "
          f"LSODA / engine = {t_ls / t_eng:.0f}x")
    met_time = t_eng <= TARGET_TIME
    met_dev = main_row["dev"] <= TARGET_DEVIATION
    print(f"  target ≤ {TARGET_TIME * 1e3:.0f} ms: {'met' if met_time else 'NOT met'}; "
          f"≤ {TARGET_DEVIATION:g} rad at that step: {'met' if met_dev else 'NOT met'} "
          "(see the sweep for the step that meets it)")
    print(f"load average at end: {os.getloadavg()[0]:.2f}")


if __name__ == "__main__":
    main()
