"""The two-axis engine (docs/gimbal.md) through ``eots.simulate``: issue 8 item 6 (b)–(e), item 8.

(b) decoupled axes equal the single-axis engine; (c) the engine against an independent
Radau integration of the equations (``tests/gimbal_reference.py``) on a moving base;
(d) a locked gimbal's LOS rate is the projected base rate, a stabilising loop holds the
LOS; (e) the power balance G11 on a fixed base; bad scenario files are one-line errors.
Tolerances are stated in each test with the measured values they leave room for.
"""

from __future__ import annotations

import itertools
import math
import re
import warnings
from pathlib import Path

import numpy as np
import pytest
from gimbal_reference import Drive, Params, body_rates, plant_rhs
from scipy.integrate import cumulative_trapezoid, solve_ivp
from typer.testing import CliRunner

import eots
from eots.cli.main import app
from eots.config.gimbal import base_motion_table
from eots.config.gimbal_scenario import GimbalScenario
from eots.config.plant import StribeckWarning
from eots.config.presets import load_axis, preset_root
from eots.config.scenario import Scenario
from eots.control.stepper import DigitalController
from eots.sim.simulate import CoarseEncoderWarning

CONTROLLERS = ("pid", "nftsm", "aibsm")
ATTITUDE = np.eye(3).ravel()  # the R_IB plant_rhs takes; the reference loop drops its rate


def quiet_load(name: str, controller: str) -> dict:
    """A preset scenario as SI data (``model_dump``), without the paper axis's Stribeck
    and coarse-encoder warnings."""
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", StribeckWarning)
        return eots.load_scenario(name, controller).model_dump()


def run(scenario):
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", CoarseEncoderWarning)
        return eots.simulate(scenario)


def stab_ship(controller: str, duration: float, step: float = 1e-4, log: float = 1e-3) -> dict:
    """``stab-ship`` in ideal mode (no drive limit), zero disturbances: SI data to edit."""
    d = quiet_load("stab-ship", controller)
    d["rig"] = {"mode": "ideal", "drive_limit": None}
    d["solver"] = {"step": step, "log_period": log}
    d["duration"] = duration
    for axis in d["axes"]:
        axis["disturbance"] = {}
    return d


# --- (b) two decoupled axes = the single-axis engine --------------------------------------

# J_Az + J_Ez = 0.375 + 1 = 1.375 = the single axis's J, all exact in binary.
EXACT_GIMBAL = {"name": "exact", "azimuth": {"x": 0.25, "y": 0.2, "z": 0.375},
                "elevation": {"x": 0.75, "y": 1.32, "z": 1.0}}
SINGLE_INERTIA = 1.375


def single_axis(controller: str, mode: str, angle_noise: float) -> Scenario:
    """The paper's ``sine`` / ``sine-ideal`` run (20° at 0.01 Hz, Δ = 0.3 N m + 0.2 N m at
    0.5 Hz + seeded noise) for 10 s on an axis of inertia 1.375 kg m²."""
    d = quiet_load("sine" if mode == "rig" else "sine-ideal", controller)
    d["axis"]["motor"]["inertia"] = SINGLE_INERTIA
    d["duration"] = 10.0
    if mode == "rig":
        d["rig"]["angle_noise_std"] = angle_noise
    return Scenario.model_validate(d)


def twin(single: Scenario, symmetric: bool) -> GimbalScenario:
    """The same azimuth axis (plant, gains, reference, disturbance, rig, solver) on a
    fixed base; the elevation axis the same plant and gains, reference 0, no disturbance,
    both controllers reading the encoder-derived rate on the rig."""
    s = single.model_dump()
    d = quiet_load("stab-ship", single.controller.kind)
    d["gimbal"] = EXACT_GIMBAL
    if symmetric:
        d["gimbal"] = EXACT_GIMBAL | {"elevation": {"x": 1.0, "y": 1.32, "z": 1.0}}
    d["base_motion"] = {"kind": "constant"}
    d["sensors"] = {"rate_source": "encoder"}
    d["rig"], d["solver"], d["duration"] = s["rig"], s["solver"], s["duration"]
    az, el = d["axes"]
    for key in ("axis", "controller", "reference", "disturbance"):
        az[key] = s[key]
    el.update(axis=s["axis"], controller=s["controller"],
              reference={"kind": "step", "amplitude": 0.0}, disturbance={})
    return GimbalScenario.model_validate(d)


@pytest.mark.parametrize("controller", CONTROLLERS)
@pytest.mark.parametrize(("mode", "symmetric", "angle_noise"), [
    ("ideal", False, 0.0),  # J_Ex ≠ J_Ez: decoupled because θe stays exactly 0
    ("rig", False, 0.0),  # no angle noise: the elevation reads 0 and is never driven
    ("rig", True, 5e-5),  # noise moves θe (~40 µrad): decoupled by J_Ex = J_Ez
])
def test_decoupled_two_axes_equal_the_single_axis_engine(controller, mode, symmetric,
                                                         angle_noise) -> None:
    """Issue 8 (b): no base motion, balanced payload, elevation held at 0 (reference 0, no
    disturbance): the azimuth equals a single-axis run of the same axis to 1e-12 (angle
    rad, rate rad/s, voltage V). Measured: bit-identical (0.0) in all cases.

    Why the symmetric payload with angle noise: the elevation's own encoder noise (seed
    rig.seed + 1) drives θe to ~4e-5 rad; with J_Ex ≠ J_Ez that is real coupling (J_a(θe)
    and −J_a′ θe′ θa′, eq. G8–G9): measured 7e-12 rad/s on the rate (nftsm, J_Ex = 0.75),
    so the issue's exact equality needs J_Ex = J_Ez once θe moves."""
    one = single_axis(controller, mode, angle_noise)
    two = twin(one, symmetric)
    r1, r2 = run(one), run(two)
    assert r1.success and r2.success
    np.testing.assert_array_equal(r1.t, r2.t)
    for name in ("angle", "rate", "voltage"):
        diff = np.abs(r1[name] - r2[f"{name}_az"]).max()
        assert diff <= 1e-12, f"{name}: {diff:.3e}"
    if mode == "rig":
        assert np.abs(r1["angle_meas"] - r2["angle_meas_az"]).max() <= 1e-12
    moved = np.abs(r2["angle_el"]).max()
    assert (moved > 1e-6) if angle_noise > 0 else (moved == 0.0)


# --- (c) the engine against an independent Radau integration -------------------------------

def drive_of(axis) -> Drive:
    m, f = axis.motor, axis.friction
    return Drive(m.torque_constant, m.back_emf_constant, m.resistance, f.sigma0, f.sigma1,
                 f.sigma2, f.coulomb, f.stiction, f.stribeck_velocity, f.mu, f.nu)


def sine_value(offset: float, components, t: float) -> tuple[float, float, float]:
    """Σ A sin(2π f t + φ) and its first two derivatives."""
    y, y1, y2 = offset, 0.0, 0.0
    for c in components:
        w = 2 * math.pi * c.frequency
        s, co = math.sin(w * t + c.phase), math.cos(w * t + c.phase)
        y, y1, y2 = y + c.amplitude * s, y1 + c.amplitude * w * co, y2 - c.amplitude * w * w * s
    return y, y1, y2


class ReferenceLoop:
    """The closed loop of the ideal two-axis engine written from docs/gimbal.md:
    x = (θa, θe, θa′, θe′, z_a, z_e, φa, φe, azimuth controller states, elevation
    controller states). The plant is ``gimbal_reference.plant_rhs`` without its R_IB
    (nothing below reads the base attitude, and its nine states would be most of Radau's
    Jacobian columns); each controller is the continuous law
    (``DigitalController.derivatives``) reading φ and the gyro rate (azimuth r_E / cos θe,
    elevation q_E, from ``body_rates``), φ′ = those rates; the base rates and their
    derivatives interpolated linearly in the engine's table."""

    def __init__(self, scenario: GimbalScenario) -> None:
        g = scenario.gimbal
        self.params = Params(g.azimuth.x, g.azimuth.y, g.azimuth.z, g.elevation.x,
                             g.elevation.y, g.elevation.z)
        self.axes = scenario.axes
        self.drives = tuple(drive_of(a.axis) for a in self.axes)
        self.controllers = [DigitalController(a.controller, a.controller_model,
                                              sample_period=1e-3,
                                              drive_limit=scenario.rig.drive_limit)
                            for a in self.axes]
        self.n = len(self.controllers[0].state_names)
        self.table = base_motion_table(scenario.base_motion, scenario.duration)
        for a in self.axes:  # what rhs() knows how to evaluate
            ref, dist = a.reference, a.disturbance
            assert ref.kind == "sine" or (ref.kind == "step" and ref.time == 0.0
                                          and ref.prefilter == "none")
            assert dist.noise is None and dist.table is None

    def initial(self) -> np.ndarray:
        x = np.zeros(8 + 2 * self.n)
        x[8:] = np.concatenate([c.state_vector for c in self.controllers])
        return x

    def rhs(self, t: float, x: np.ndarray) -> np.ndarray:
        tab = self.table
        w = np.array([np.interp(t, tab[:, 0], tab[:, c]) for c in (1, 2, 3)])
        wd = np.array([np.interp(t, tab[:, 0], tab[:, c]) for c in (4, 5, 6)])
        _, omega_e = body_rates(x[0:2], x[2:4], w)
        gyros = (omega_e[2] / math.cos(x[1]), omega_e[1])
        voltages, disturbances, dstates = [], [], []
        for i, (axis, ctl) in enumerate(zip(self.axes, self.controllers, strict=True)):
            ref = axis.reference
            yd = (sine_value(ref.offset, ref.components, t) if ref.kind == "sine"
                  else (ref.initial + ref.amplitude, 0.0, 0.0))  # a step at t = 0
            ctl.set_state(x[8 + i * self.n:8 + (i + 1) * self.n])
            u, dx = ctl.derivatives(x[6 + i], gyros[i], yd)
            dist = axis.disturbance
            voltages.append(u)
            disturbances.append(sine_value(dist.constant, dist.sines, t)[0])
            dstates.append(dx)
        plant = plant_rhs(np.concatenate([x[:6], ATTITUDE]), voltages, disturbances, w, wd,
                          self.params, self.drives)[:6]
        return np.concatenate([plant, gyros, *dstates])


@pytest.mark.slow
def test_engine_matches_an_independent_radau_integration() -> None:
    """Issue 8 (c): 10 s of ship motion (the stab-ship sines), the paper's axis on both
    gimbals (LuGre, μ = 1.2, ν = 0.8), PID with a smooth feed-forward (tanh width 0.05
    rad/s), azimuth holding 0 and elevation following 0.3 rad sin(2π 0.2 Hz t) (so θe and
    J_a(θe) move, the coupling is exercised), disturbances 0.3 N m + 0.2 N m at 0.5 Hz and
    −0.2 N m, no drive limit (saturation would make the anti-windup discontinuous).

    SciPy Radau, rtol 1e-10, atol 1e-11, restarted at each row of the base table (its
    linear interpolation has a kink there). Gimbal angles and inertial angles within
    1e-8 rad over the 10 s, rates within 1e-6 rad/s (measured: angles 4.0e-12 (az) and
    3.3e-10 (el) rad, rates 4.1e-8 rad/s; about 70 s of Radau on the 2-core machine,
    hence ``slow``)."""
    d = stab_ship("pid", 10.0)
    d["axes"][1]["reference"] = {"kind": "sine", "components": [
        {"amplitude": 0.3, "frequency": 0.2}]}
    disturbances = ({"constant": 0.3, "sines": [{"amplitude": 0.2, "frequency": 0.5}]},
                    {"constant": -0.2})
    for axis, dist in zip(d["axes"], disturbances, strict=True):
        axis["controller"]["ff_width"] = 0.05
        axis["disturbance"] = dist
    scenario = GimbalScenario.model_validate(d)
    result = run(scenario)
    loop = ReferenceLoop(scenario)
    t_log = result.t
    nodes = loop.table[:, 0][loop.table[:, 0] < scenario.duration]
    bounds = np.append(nodes, scenario.duration)
    x = loop.initial()
    states = [x]
    for a, b in itertools.pairwise(bounds):
        sol = solve_ivp(loop.rhs, (a, b), x, method="Radau", rtol=1e-10, atol=1e-11,
                        dense_output=True)
        assert sol.success, f"Radau failed at t = {a:g} s: {sol.message}"
        x = sol.y[:, -1]
        inside = t_log[(t_log > a + 1e-9) & (t_log <= b + 1e-9)]
        states.extend(sol.sol(inside).T)
    ref = np.array(states)
    assert ref.shape[0] == t_log.size
    for i, s in enumerate(("az", "el")):
        assert np.abs(ref[:, i] - result[f"angle_{s}"]).max() <= 1e-8, s
        assert np.abs(ref[:, 6 + i] - result[f"inertial_angle_{s}"]).max() <= 1e-8, s
        assert np.abs(ref[:, 2 + i] - result[f"rate_{s}"]).max() <= 1e-6, s
    assert np.abs(result["angle_el"]).max() > 0.25  # the elevation did move


# --- (d) locked gimbal, perfect stabilisation ---------------------------------------------

def base_acceleration_rate_bound(scenario: GimbalScenario) -> float:
    """Σ over axes and sines of A (2π f)²: a bound on |ω̈_B| (rad/s³)."""
    bm = scenario.base_motion
    return sum(s.amplitude * (2 * math.pi * s.frequency) ** 2
               for axis in ("roll", "pitch", "yaw") for s in getattr(bm, axis))


def test_locked_gimbal_sees_the_projected_base_rate() -> None:
    """Issue 8 (d), locked: zero drive (PID with kp = kd = ki = 0 and no feed-forward, the
    drive limited to 1e-12 V, so U = 0 and only back-EMF damping acts) and the paper's
    friction, which holds (Fc = 4.78 N m against ~0.05 N m of inertial torque), on the
    ship for 10 s. The logged ``locked_rate_*`` equal the base rate projected on the
    LOS axes by the independent vector reference (q_E, r_E of ``body_rates`` with zero
    gimbal rates) to 1e-15 rad/s, and so does ``los_rate_*`` with the logged gimbal
    rates. The gimbal moves only by bristle compliance: after the start-up ring (1 s)
    |LOS rate − locked rate| ≤ |θ′| ≤ 2 J |ω̈_B| / (μ σ0) (the torque that carries the
    payload, J ω̇_B, divided by the bristle stiffness, differentiated once) = 4.8e-6
    rad/s, about 1e-4 of the base rate; measured 1.5e-6 (el) and 8e-8 (xel) rad/s."""
    d = stab_ship("pid", 10.0)
    d["rig"]["drive_limit"] = 1e-12
    for axis in d["axes"]:
        axis["controller"] = {"kind": "pid", "kp": 0.0, "kd": 0.0, "ki": 0.0}
    scenario = GimbalScenario.model_validate(d)
    r = run(scenario)
    assert np.abs(r["voltage_az"]).max() <= 1e-12 and np.abs(r["voltage_el"]).max() <= 1e-12
    w = np.column_stack([r["base_rate_x"], r["base_rate_y"], r["base_rate_z"]])
    for k in range(0, r.t.size, 37):
        theta = (r["angle_az"][k], r["angle_el"][k])
        _, locked = body_rates(theta, (0.0, 0.0), w[k])
        _, moving = body_rates(theta, (r["rate_az"][k], r["rate_el"][k]), w[k])
        assert abs(r["locked_rate_el"][k] - locked[1]) <= 1e-15
        assert abs(r["locked_rate_xel"][k] - locked[2]) <= 1e-15
        assert abs(r["los_rate_el"][k] - moving[1]) <= 1e-15
        assert abs(r["los_rate_xel"][k] - moving[2]) <= 1e-15
    friction = scenario.azimuth.axis.friction
    inertia = max(scenario.gimbal.azimuth_inertia(0.0), scenario.gimbal.elevation.y)
    bound = 2 * inertia * base_acceleration_rate_bound(scenario) / (friction.mu * friction.sigma0)
    late = r.t >= 1.0
    for c in ("el", "xel"):
        residual = np.abs(r[f"los_rate_{c}"] - r[f"locked_rate_{c}"])[late].max()
        assert residual <= bound, (c, residual, bound)
        assert np.abs(r[f"locked_rate_{c}"]).max() > 1e3 * bound  # the base does move


def test_stabilised_los_error_shrinks_as_the_gain_grows() -> None:
    """Issue 8 (d), stabilised: frictionless axes, ship motion, both axes holding their
    inertial angles at 0 with a PID of triple pole ωn (kp = 3ωn², kd = 3ωn, ki = ωn³),
    ideal loop (exact gyros), 10 s. The residual LOS motion comes from the back-EMF the
    law compensates with the gyro rate while the motor sees the relative rate: a torque
    (Kt Ke/R) ω_B, rejected by the integral action, so after the start-up transient
    (t ≥ 1 s; the gimbal starts at rest on a base already turning) the LOS error
    (angle to the initial LOS) is below (Kt Ke/R) |ω̇_B| / (J ωn³): ~1e-5 rad at ωn = 25
    down to ~2e-8 rad at 200 (measured: 1.16e-5, 1.45e-6, 1.81e-7, 2.26e-8 rad, 0.56 of
    the bound each), shrinking 8× per doubling of ωn (asserted ≥ 6×)."""
    frictionless = load_axis("frictionless").model_dump()
    late_errors = []
    for wn in (25.0, 50.0, 100.0, 200.0):
        d = stab_ship("pid", 10.0)
        for axis in d["axes"]:
            axis["axis"] = frictionless
            axis["controller"] = {"kind": "pid", "kp": 3 * wn**2, "kd": 3 * wn, "ki": wn**3}
        scenario = GimbalScenario.model_validate(d)
        r = run(scenario)
        motor = scenario.azimuth.axis.motor
        drag = motor.torque_constant * motor.back_emf_constant / motor.resistance
        accel = sum(s.amplitude * 2 * math.pi * s.frequency
                    for axis in ("roll", "pitch", "yaw")
                    for s in getattr(scenario.base_motion, axis))
        bound = drag * accel / (motor.inertia * wn**3)
        late = r.t >= 1.0
        error = np.hypot(r["los_el"], r["los_xel"])[late].max()
        assert error <= bound, (wn, error, bound)
        late_errors.append(error)
    ratios = np.array(late_errors[:-1]) / np.array(late_errors[1:])
    assert np.all(ratios >= 6.0), ratios


# --- (e) power balance on a fixed base ----------------------------------------------------

def power_balance(step: float) -> tuple[float, float, float]:
    """(max |ΔK − ∫P dt|, ∫|P| dt, the same error with J_a frozen at J_a(0)) for 4 s of
    both axes tracking sines (azimuth 0.5 rad at 0.1 Hz, elevation 0.4 rad at 0.15 Hz)
    on a fixed base, eots-2axis gimbal (J_Ex ≠ J_Ez), paper friction, PID, disturbances,
    logged at every step ``step``."""
    d = stab_ship("pid", 4.0, step=step, log=step)
    d["base_motion"] = {"kind": "constant"}
    d["rig"]["drive_limit"] = 24.0
    refs = ({"amplitude": 0.5, "frequency": 0.1}, {"amplitude": 0.4, "frequency": 0.15})
    for axis, ref in zip(d["axes"], refs, strict=True):
        axis["controller"]["ff_width"] = 0.05
        axis["reference"] = {"kind": "sine", "components": [ref]}
        axis["disturbance"] = {"constant": 0.3, "sines": [{"amplitude": 0.2, "frequency": 0.5}]}
    scenario = GimbalScenario.model_validate(d)
    r = run(scenario)
    power = np.zeros_like(r.t)
    for s, axis in zip(("az", "el"), scenario.axes, strict=True):
        m, rate = axis.axis.motor, r[f"rate_{s}"]
        motor = m.torque_constant * (r[f"voltage_{s}"] - m.back_emf_constant * rate) / m.resistance
        power += (motor - r[f"friction_{s}"] - r[f"disturbance_{s}"]) * rate
    work = cumulative_trapezoid(power, r.t, initial=0.0)
    g = scenario.gimbal
    j_a = np.array([g.azimuth_inertia(e) for e in r["angle_el"]])
    kinetic = 0.5 * j_a * r["rate_az"] ** 2 + 0.5 * g.elevation.y * r["rate_el"] ** 2
    frozen = 0.5 * j_a[0] * r["rate_az"] ** 2 + 0.5 * g.elevation.y * r["rate_el"] ** 2
    throughput = float(np.trapezoid(np.abs(power), r.t))
    return (float(np.abs(kinetic - kinetic[0] - work).max()), throughput,
            float(np.abs(frozen - frozen[0] - work).max()))


def test_power_balance_on_a_fixed_base() -> None:
    """Issue 8 (e), eq. G11: Σ (Kt (U − Ke θ′)/R − F − Δ) θ′ integrated by the trapezoid
    rule equals the change of ½ J_a(θe) θa′² + ½ J_Ey θe′² within 1e-5 of the energy
    throughput ∫|P| dt at a 1e-4 s log (measured 1.9e-6: 1.4e-6 J of 0.74 J, from the
    start-up transient and velocity reversals, where the friction changes within a step),
    and the error falls at least 3× when the step halves (measured 5.7×; the trapezoid's
    h² alone gives 4×), so it is integration error, not a missing term. With J_a frozen at
    J_a(0) the balance fails by ~90× that tolerance (asserted ≥ 30×): the coupling through
    J_a(θe) does work on each axis and cancels only in the sum."""
    err, throughput, frozen = power_balance(1e-4)
    err_half, _, _ = power_balance(5e-5)
    assert err <= 1e-5 * throughput, (err, throughput)
    assert err_half <= err / 3, (err_half, err)
    assert frozen >= 30 * 1e-5 * throughput, frozen


# --- 8. bad scenario files -----------------------------------------------------------------

SHIP = (preset_root() / "scenarios" / "stab-ship.toml").read_text()


def edited(old: str, new: str, text: str | None = None) -> str:
    text = SHIP if text is None else text
    assert text.count(old) >= 1, old
    return text.replace(old, new, 1)


def axes_blocks() -> tuple[str, str, str, str]:
    """stab-ship split as (head, azimuth [[axes]], elevation [[axes]], tail)."""
    i = SHIP.index("[[axes]]")
    j = SHIP.index("[[axes]]", i + 1)
    k = SHIP.index("[sensors]")
    return SHIP[:i], SHIP[i:j], SHIP[j:k], SHIP[k:]


def table_ship(path: Path) -> str:
    return edited('base_motion = "ship"', f'base_motion = {{ kind = "table", file = "{path}" }}')


def write_csv(tmp_path: Path, rows: str) -> Path:
    path = tmp_path / "base.csv"
    path.write_text(rows)
    return path


HEAD, AZIMUTH, ELEVATION, TAIL = axes_blocks()
BAD_FILES = {
    "unknown rate source": (edited('rate_source = "gyro"', 'rate_source = "laser"'),
                            r"sensors\.rate_source: Input should be 'encoder', 'gyro' or 'blend'"),
    "unknown azimuth gyro": (edited('azimuth_gyro = "cross-elevation"', 'azimuth_gyro = "mast"'),
                             r"sensors\.azimuth_gyro: Input should be"),
    "unknown base-motion kind": (
        edited('base_motion = "ship"', 'base_motion = { kind = "wobble" }'),
        r"base_motion: kind must be one of constant, sines, random, table"),
    "unknown base-motion preset": (edited('base_motion = "ship"', 'base_motion = "tsunami"'),
                                   r"unknown base-motion preset 'tsunami'; valid: ship"),
    "gyro at Nyquist": (edited('bandwidth = "100 Hz"', 'bandwidth = "500 Hz"'),
                        r"axes\.azimuth\.gyro\.bandwidth: 500 Hz is at or above the Nyquist rate "
                        r"500 Hz of the 1 ms sample period"),
    "gyro above Nyquist": (edited('bandwidth = "100 Hz"', 'bandwidth = "2 kHz"'),
                           r"axes\.azimuth\.gyro\.bandwidth: 2000 Hz is at or above the Nyquist"),
    "one axis": (HEAD + AZIMUTH + TAIL, r"axes: a gimbal scenario has 2 axes"),
    "three axes": (HEAD + AZIMUTH + ELEVATION + ELEVATION + TAIL,
                   r"axes: expected 2 axes named azimuth, elevation in that order; got 3"),
}
BAD_TABLES = {
    "gap": ("time,roll,pitch,yaw\n0,0,0,0\n0.01,0,0,0\n0.02,0,0,0\n0.05,0,0,0\n0.06,0,0,0\n",
            r"base_motion\.file: .*gap between rows 4 and 5"),
    "unsorted": ("time,roll,pitch,yaw\n0,0,0,0\n0.02,0,0,0\n0.01,0,0,0\n0.03,0,0,0\n0.06,0,0,0\n",
                 r"base_motion\.file: .*row 4, column 'time': values must be strictly increasing"),
    "missing column": ("time,roll,pitch\n0,0,0\n0.02,0,0\n0.04,0,0\n0.06,0,0\n",
                       r"base_motion\.file: .*missing column\(s\) \['yaw'\]"),
}


def eots_run(path: Path):
    return CliRunner().invoke(app, ["run", str(path)], prog_name="eots")


def assert_one_line_error(result, pattern: str) -> None:
    """Exit code 2, one ``error:`` line matching ``pattern``, no traceback."""
    assert result.exit_code == 2, result.output
    assert "Traceback" not in result.output
    errors = [line for line in result.stderr.splitlines() if line.startswith("error:")]
    assert len(errors) == 1, result.stderr
    assert re.search(pattern, errors[0]), errors[0]


@pytest.mark.parametrize("case", sorted(BAD_FILES))
def test_bad_two_axis_scenario_file_is_a_one_line_error(tmp_path, case: str) -> None:
    """Issue 8 item 8 at the scenario level: ``eots run FILE.toml`` (stab-ship edited,
    0.05 s) exits 2 with one line naming the field."""
    text, pattern = BAD_FILES[case]
    path = tmp_path / "bad.toml"
    path.write_text(edited('duration = "60 s"', 'duration = "0.05 s"', text))
    assert_one_line_error(eots_run(path), pattern)


@pytest.mark.parametrize("case", sorted(BAD_TABLES))
def test_bad_base_motion_table_in_a_scenario_is_a_one_line_error(tmp_path, case: str) -> None:
    """A base-motion CSV with a gap, unsorted times or a missing column, named by a
    scenario file: ``eots run`` exits 2 with one line naming ``base_motion.file``."""
    rows, pattern = BAD_TABLES[case]
    path = tmp_path / "bad.toml"
    text = table_ship(write_csv(tmp_path, rows))
    path.write_text(edited('duration = "60 s"', 'duration = "0.05 s"', text))
    assert_one_line_error(eots_run(path), pattern)


def test_bad_sensor_override_through_load_scenario_names_the_field() -> None:
    """The same checks through ``eots.load_scenario(..., overrides=...)``: one line."""
    cases = {"sensors": ({"rate_source": "radar"}, r"sensors\.rate_source"),
             "base_motion": ({"kind": "wobble"}, r"base_motion: kind must be one of")}
    for key, (value, pattern) in cases.items():
        with pytest.raises(ValueError, match=pattern) as err:
            eots.load_scenario("stab-ship", "pid", overrides={key: value})
        assert "\n" not in str(err.value)
    with pytest.raises(ValueError, match=r"axes\.elevation\.gyro: missing, but "
                                         r"sensors\.rate_source = 'gyro' reads a gyro"):
        data = quiet_load("stab-ship", "pid")
        data["axes"][1]["gyro"] = None
        GimbalScenario.model_validate(data)

