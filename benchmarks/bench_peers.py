"""Peer benchmark (issue 13 items 3–4): eots against the tools a user would pick instead.

One closed loop, the same for every peer: the smooth PID + friction feed-forward law
(docs/baselines.md §2, gains ``PID_FF`` of ``bench_engine.py``) on the ``sim-sine`` scenario
(docs/model.md §1 plant with modified LuGre friction, true μ = 1.2, ν = 0.8, Δ = 0.5 N m,
1° sine at 0.3 Hz), 60 s, ideal (continuous) loop, no drive limit. Peers, in one run:

1. eots ``simulate(scenario)`` at the preset step h = 1e-4 s (ratio 1.00) and at the
   largest step of a short sweep whose deviation is ≤ 1e-6 rad;
2. ``scipy.integrate.solve_ivp`` LSODA and Radau on a plain-Python right-hand side;
3. python-control ``input_output_response`` with the loop as one ``NonlinearIOSystem``
   (no inputs, output θ), SciPy's RK45 underneath with the stated tolerances;
4. a plain numba RK4 of the same equations (``@njit`` here, none of eots's kernels), at
   h = 1e-4 s and at the step of eots's second row;
5. the plain-Python RK4 of ``plain_model.rk4`` on the same equations.

``plain_model.PlainLoop`` is the NFTSM loop; the PID loop is written here once, in
``pid_ff_rates`` (plain floats, from docs/model.md §1 and docs/baselines.md §2), and that one
function is the right-hand side of peers 2–5 (compiled by numba for peer 4). Each peer's
angle is compared on the 1 ms grid with a converged reference, the eots engine at
h = 1e-5 s over the same span. Times are wall-clock medians over ``--runs`` rounds, each
round running every peer once (a change of load falls on all alike); compiled code is
warmed up first and no timing includes building the scenario. The plain-Python RK4 runs
a shorter span (``--python-span``), scaled to 60 s (the note says so). The tolerances of
the adaptive peers (``TOLERANCES``) are the loosest of a scan (rtol 1e-3 … 1e-6) that keep
the deviation ≤ ~1e-6 rad with margin: at rtol 1e-3, atol 1e-6 LSODA and Radau exceed it
(1.4e-6 and 2.7e-6 rad over 10 s).
"""

from __future__ import annotations

import argparse
import functools
import math
import os
import platform
import statistics
import sys
import time
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path

import control
import numba
import numpy as np
import scipy
from numba import njit
from scipy import integrate

sys.path.insert(0, str(Path(__file__).resolve().parent))

from bench_engine import PID_FF, scenario
from plain_model import rk4

from eots import simulate
from eots.config.controllers import PIDGains
from eots.config.scenario import Scenario

DURATION = 60.0
PRESET_STEP = 1e-4
REFERENCE_STEP = 1e-5
GRID = 1e-3  # the common comparison grid (the engine's log period)
TARGET_DEVIATION = 1e-6
EOTS_SWEEP = (1e-3, 5e-4, 2e-4, 1e-4)  # steps tried for TARGET_DEVIATION (≤ the 1 ms grid)
#: solve_ivp tolerances (rtol, atol), chosen so that the deviation is ≤ ~1e-6 rad.
TOLERANCES = {"LSODA": (1e-4, 1e-7), "Radau": (1e-4, 1e-7), "RK45": (1e-4, 1e-7)}


@functools.cache
def pid_scenario(step: float, duration: float = DURATION) -> Scenario:
    """``sim-sine`` with the PID + friction feed-forward gains, at ``step``; built once
    (about 9 ms of TOML and validation), so that no timing includes it."""
    return scenario(PID_FF, step, duration)


def loop_parameters(sc: Scenario) -> tuple[float, ...]:
    """The floats ``pid_ff_rates`` reads, unpacked from one scenario (in its order)."""
    g = sc.controller
    if not isinstance(g, PIDGains):
        raise ValueError("the peer loop is the PID + friction feed-forward law")
    (component,) = sc.reference.components
    if sc.disturbance.sines or sc.disturbance.noise or sc.disturbance.table:
        raise ValueError("the peer loop covers a constant disturbance only")
    if sc.nominal is not None or sc.rig.mode != "ideal" or sc.rig.drive_limit is not None:
        raise ValueError("the peer loop covers the ideal loop, nominal = true, no drive limit")
    m, f = sc.axis.motor, sc.axis.friction
    return (m.inertia, m.torque_constant, m.back_emf_constant, m.resistance,
            f.sigma0, f.sigma1, f.sigma2, f.coulomb, f.stiction, f.stribeck_velocity,
            f.mu, f.nu, sc.disturbance.constant, component.amplitude,
            2 * math.pi * component.frequency,
            g.kp, g.ki, g.kd, g.coulomb_ff, g.viscous_ff, g.ff_width)


def pid_ff_rates(t: float, x, p: tuple[float, ...]) -> tuple[float, float, float, float]:
    """x' of the closed loop, x = (θ, ω, z, χ), χ = ∫e1 dt.

    Plant docs/model.md §1 (eq. 1, 3–5), law docs/baselines.md §2; with no drive limit the
    anti-windup never acts, so χ' = e1.
    """
    (J, Kt, Ke, R, sigma0, sigma1, sigma2, fc, fs, omega_s, mu, nu, delta, amplitude, w_ref,
     kp, ki, kd, fc_ff, s2_ff, eps) = p
    theta, omega, z, chi = x[0], x[1], x[2], x[3]
    yd = amplitude * math.sin(w_ref * t)
    yd1 = amplitude * w_ref * math.cos(w_ref * t)
    yd2 = -w_ref * w_ref * yd
    e1, e2 = theta - yd, omega - yd1
    torque = (J * (yd2 - kp * e1 - ki * chi - kd * e2) + Kt * Ke / R * omega
              + fc_ff * math.tanh(omega / eps) + s2_ff * omega)
    u = torque * R / Kt
    g = (fc + (fs - fc) * math.exp(-(omega / omega_s) ** 2)) / sigma0
    zdot = omega - abs(omega) / g * z
    friction = mu * (sigma0 * z + sigma1 * zdot) + nu * sigma2 * omega
    return omega, (Kt * (u - Ke * omega) / R - friction - delta) / J, zdot, e1


INITIAL_STATE = (0.0, 0.0, 0.0, 0.0)
_rates_numba = njit(cache=True)(pid_ff_rates)


@njit(cache=True)
def rk4_numba(p: tuple[float, ...], h: float, n_steps: int, log_every: int) -> np.ndarray:
    """Classical fixed-step RK4 of ``pid_ff_rates`` compiled by numba; θ every ``log_every``."""
    x, y = np.zeros(4), np.empty(4)
    angles = np.empty(n_steps // log_every + 1)
    angles[0] = x[0]
    for k in range(n_steps):
        t = k * h
        k1 = _rates_numba(t, x, p)
        for i in range(4):
            y[i] = x[i] + h / 2 * k1[i]
        k2 = _rates_numba(t + h / 2, y, p)
        for i in range(4):
            y[i] = x[i] + h / 2 * k2[i]
        k3 = _rates_numba(t + h / 2, y, p)
        for i in range(4):
            y[i] = x[i] + h * k3[i]
        k4 = _rates_numba(t + h, y, p)
        for i in range(4):
            x[i] += h / 6 * (k1[i] + 2 * k2[i] + 2 * k3[i] + k4[i])
        if (k + 1) % log_every == 0:
            angles[(k + 1) // log_every] = x[0]
    return angles


@dataclass(frozen=True)
class PlainPIDLoop:
    """``pid_ff_rates`` behind the interface of ``plain_model.rk4`` (plain floats, lists)."""

    p: tuple[float, ...]

    def initial_state(self) -> list[float]:
        return list(INITIAL_STATE)

    def rates(self, t: float, x) -> tuple[float, float, float, float]:
        return pid_ff_rates(t, x, self.p)


def grid(duration: float) -> np.ndarray:
    """The 1 ms comparison grid over [0, duration] (the engine's logged times)."""
    return np.minimum(np.arange(round(duration / GRID) + 1) * GRID, duration)


# The peers: each returns θ on grid(duration).
def run_eots(step: float, duration: float) -> np.ndarray:
    """eots's public ``simulate`` (packing, compiled ETDRK4 engine, Result)."""
    return simulate(pid_scenario(step, duration)).angle


def run_solve_ivp(method: str, duration: float,
                  tolerances: tuple[float, float] | None = None) -> np.ndarray:
    """``solve_ivp`` on the plain-Python right-hand side, dense output at the grid;
    (rtol, atol) those of ``TOLERANCES`` unless given."""
    rtol, atol = tolerances or TOLERANCES[method]
    loop = PlainPIDLoop(loop_parameters(pid_scenario(PRESET_STEP, duration)))
    sol = integrate.solve_ivp(loop.rates, (0.0, duration), INITIAL_STATE, method=method,
                              rtol=rtol, atol=atol, t_eval=grid(duration))
    if not sol.success:
        raise RuntimeError(f"solve_ivp {method}: {sol.message}")
    return sol.y[0]


def control_system(p: tuple[float, ...]) -> control.NonlinearIOSystem:
    """The closed loop as one python-control system: no inputs, 4 states, output θ."""
    return control.NonlinearIOSystem(
        lambda t, x, u, params: pid_ff_rates(t, x, p), lambda t, x, u, params: x[0],
        inputs=0, outputs=1, states=4, name="pid_ff_loop")


def run_control(duration: float, tolerances: tuple[float, float] | None = None) -> np.ndarray:
    """python-control ``input_output_response`` (its default solve_ivp method, RK45, stated
    explicitly; t_eval = T, the grid); (rtol, atol) those of ``TOLERANCES`` unless given."""
    rtol, atol = tolerances or TOLERANCES["RK45"]
    system = control_system(loop_parameters(pid_scenario(PRESET_STEP, duration)))
    response = control.input_output_response(
        system, grid(duration), 0.0, INITIAL_STATE,
        solve_ivp_method="RK45", solve_ivp_kwargs={"rtol": rtol, "atol": atol})
    return np.asarray(response.outputs).reshape(-1)


def run_numba(step: float, duration: float) -> np.ndarray:
    """The plain numba RK4, logging every 1 ms as the engine does."""
    p = loop_parameters(pid_scenario(step, duration))
    return rk4_numba(p, step, round(duration / step), round(GRID / step))


def run_python(step: float, duration: float) -> np.ndarray:
    """``plain_model.rk4`` on ``pid_ff_rates`` (plain floats and lists)."""
    loop = PlainPIDLoop(loop_parameters(pid_scenario(step, duration)))
    return np.asarray(rk4(loop, step, round(duration / step), round(GRID / step)))


def reference(duration: float) -> np.ndarray:
    """The converged reference: the eots engine at h = 1e-5 s, θ on the 1 ms grid."""
    return run_eots(REFERENCE_STEP, duration)


def sci(x: float) -> str:
    """A power of ten as the docs write it: 1e-4, not 0.0001."""
    return f"{x:.0e}".replace("e-0", "e-")


def rms(a: np.ndarray, b: np.ndarray) -> float:
    return float(np.sqrt(np.mean((np.asarray(a) - np.asarray(b)) ** 2)))


# --- timing and the table -------------------------------------------------------------------
@dataclass(frozen=True)
class Peer:
    """One line of the table before it is measured: ``run`` simulates ``span`` seconds."""

    peer: str
    method: str
    run: Callable[[], np.ndarray]
    span: float
    note: str


@dataclass(frozen=True)
class Row:
    peer: str
    method: str
    time: float  # wall-clock median, scaled to the benchmark's span [s]
    deviation: float  # RMS angle deviation from the reference over the span run [rad]
    note: str


def eots_step_meeting_target(duration: float, ref: np.ndarray) -> tuple[float, str]:
    """The largest step of ``EOTS_SWEEP`` whose RMS deviation is ≤ ``TARGET_DEVIATION``
    (the smallest if none is), and a note saying which."""
    for h in EOTS_SWEEP:
        if rms(run_eots(h, duration), ref) <= TARGET_DEVIATION:
            return h, f"largest of {', '.join(map(sci, EOTS_SWEEP))} s at ≤ " \
                      f"{sci(TARGET_DEVIATION)} rad"
    return EOTS_SWEEP[-1], f"no step of {', '.join(map(sci, EOTS_SWEEP))} s meets " \
                           f"{sci(TARGET_DEVIATION)} rad"


def peer_list(T: float, ref: np.ndarray, python_span: float) -> list[Peer]:
    """The table's lines in order, eots at its preset step first (the ratio base)."""
    h_coarse, note = eots_step_meeting_target(T, ref)
    pid_scenario(PRESET_STEP, T)  # built before the clock runs (the others are already)
    lines = [Peer("eots simulate", f"ETDRK4 h = {sci(h)} s", lambda h=h: run_eots(h, T), T, n)
             for h, n in ((PRESET_STEP, "preset step; ratio base"), (h_coarse, note))]
    for method in ("LSODA", "Radau"):
        rtol, atol = TOLERANCES[method]
        lines.append(Peer("scipy solve_ivp", f"{method}, rtol {sci(rtol)}, atol {sci(atol)}",
                          lambda m=method: run_solve_ivp(m, T), T,
                          "plain-Python RHS, t_eval = 1 ms grid"))
    rtol, atol = TOLERANCES["RK45"]
    lines.append(Peer("python-control",
                      f"input_output_response (RK45, rtol {sci(rtol)}, atol {sci(atol)})",
                      lambda: run_control(T), T,
                      "one NonlinearIOSystem, plain-Python RHS, t_eval = T (1 ms)"))
    lines += [Peer("numba RK4", f"RK4 h = {sci(h)} s", lambda h=h: run_numba(h, T), T,
                   "@njit of the same RHS, θ logged every 1 ms") for h in (PRESET_STEP, h_coarse)]
    span = min(T, python_span)
    lines.append(Peer("plain Python RK4", f"RK4 h = {sci(PRESET_STEP)} s",
                      lambda: run_python(PRESET_STEP, span), span,
                      "plain_model.rk4, floats and lists"))
    return lines


def measure(T: float, runs: int, python_span: float) -> list[Row]:
    """Every peer, ``runs`` rounds in which each peer runs once (so that a change of the
    machine's load between rounds falls on all peers alike); median wall time per peer."""
    t0 = time.perf_counter()
    ref = reference(T)
    print(f"reference: eots at h = {sci(REFERENCE_STEP)} s over {T:g} s, "
          f"{time.perf_counter() - t0:.1f} s")
    lines = peer_list(T, ref, python_span)
    run_numba(PRESET_STEP, 0.01)  # warm-up (compile or load numba's cache)
    walls: list[list[float]] = [[] for _ in lines]
    angles: list[np.ndarray] = [np.empty(0)] * len(lines)
    for _ in range(runs):
        for i, line in enumerate(lines):
            w0 = time.perf_counter()
            angles[i] = line.run()
            walls[i].append(time.perf_counter() - w0)
    rows = []
    for line, wall, angle in zip(lines, walls, angles, strict=True):
        scaled = f"{line.span:g} s run (and deviation), time ×{T / line.span:g}; " \
            if line.span < T else ""
        rows.append(Row(line.peer, line.method, statistics.median(wall) * T / line.span,
                        rms(angle, ref[:angle.size]), scaled + line.note))
    return rows


def print_table(rows: list[Row]) -> None:
    base = rows[0].time
    print("| peer | step/method | time [s] | ratio to eots | RMS deviation [rad] | note |")
    print("|---|---|---|---|---|---|")
    for r in rows:
        print(f"| {r.peer} | {r.method} | {r.time:.3g} | {r.time / base:.2f} | "
              f"{r.deviation:.1e} | {r.note} |")


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--runs", type=int, default=5, help="rounds, one run of each peer "
                        "per round; the median is reported")
    parser.add_argument("--quick", action="store_true", help="a 5 s span (smoke test)")
    parser.add_argument("--python-span", type=float, default=5.0,
                        help="seconds simulated by the plain-Python RK4 (scaled to the span)")
    args = parser.parse_args()
    duration = 5.0 if args.quick else DURATION
    print(f"eots peer benchmark — {platform.platform()}, {platform.machine()}, "
          f"{os.cpu_count()} cores, Python {platform.python_version()}")
    print(f"numpy {np.__version__}, scipy {scipy.__version__}, numba {numba.__version__}, "
          f"control {control.__version__}")
    print(f"load average at start: {' '.join(f'{v:.2f}' for v in os.getloadavg())}")
    t0 = time.perf_counter()
    run_eots(PRESET_STEP, 0.01)
    print(f"first eots call (compile or load numba's cache): {time.perf_counter() - t0:.1f} s")
    rows = measure(duration, args.runs, args.python_span)
    print(f"\nPID + friction FF on sim-sine, {duration:g} s, ideal loop; deviation: RMS of θ "
          f"against eots at h = {sci(REFERENCE_STEP)} s on the 1 ms grid\n")
    print_table(rows)
    print(f"\nload average at end: {' '.join(f'{v:.2f}' for v in os.getloadavg())}; "
          f"total {time.perf_counter() - t0:.0f} s")


if __name__ == "__main__":
    main()
