"""Az-el gimbal kernels (docs/gimbal.md §3–4) against the vector reference (gimbal_reference)."""

from __future__ import annotations

import math

import numpy as np
import pytest
from gimbal_reference import (
    Params,
    accelerations,
    body_rates,
    energy,
    los_direction,
    mass_matrix_and_coupling,
    pointing_error,
    rot_y,
    rot_z,
)
from scipy.integrate import solve_ivp
from scipy.spatial.transform import Rotation

from eots.config.gimbal import Gimbal
from eots.model.gimbal import (
    GIMBAL_DTYPE,
    attitude_rates,
    azel_coupling,
    azel_inertia,
    gimbal_record,
    gyro_rates,
    los_error,
    los_rates,
)

N_STATES = 1000


def record(p: Params) -> np.void:
    rec = np.zeros(1, GIMBAL_DTYPE)[0]
    for name, value in (("az_inertia_x", p.jax), ("az_inertia_y", p.jay), ("az_inertia_z", p.jaz),
                        ("el_inertia_x", p.jex), ("el_inertia_y", p.jey), ("el_inertia_z", p.jez),
                        ("imbalance_mass", p.mass), ("imbalance_x", p.lx),
                        ("imbalance_z", p.lz), ("gravity", p.gravity)):
        rec[name] = value
    return rec


def principal(rng: np.random.Generator) -> np.ndarray:
    while True:
        j = rng.uniform(0.05, 2.0, 3)
        if np.all(j <= j.sum() - j):
            return j


def random_params(rng: np.random.Generator) -> Params:
    return Params(*principal(rng), *principal(rng), mass=rng.uniform(0, 20),
                  lx=rng.uniform(-0.05, 0.05), lz=rng.uniform(-0.05, 0.05))


def random_state(rng: np.random.Generator):
    theta = np.array([rng.uniform(-math.pi, math.pi), rng.uniform(-1.5, 1.5)])
    return theta, rng.normal(0, 1.0, 2), rng.normal(0, 0.5, 3), rng.normal(0, 2.0, 3)


def torque_scale(p: Params, rates, w, wd) -> float:
    """A magnitude the coupling torques are measured against (inertia × rate² etc.)."""
    j = max(p.jax, p.jay, p.jaz, p.jex, p.jey, p.jez)
    return j * ((np.abs(rates).sum() + np.abs(w).sum()) ** 2 + np.abs(wd).sum()) \
        + p.mass * p.gravity * (abs(p.lx) + abs(p.lz))


def test_kernels_match_the_rigid_body_reference_at_random_states() -> None:
    """J_a, J_e and τ from the closed forms equal Newton–Euler from vectors to 1e-10
    relative; the mass matrix is diagonal (no inertial coupling of the accelerations)."""
    rng = np.random.default_rng(8)
    worst = 0.0
    for _ in range(N_STATES):
        p = random_params(rng)
        theta, rates, w, wd = random_state(rng)
        G = record(p)
        m, tau = mass_matrix_and_coupling(theta, rates, w, wd, p)
        j_a, j_e, _ = azel_inertia(theta[1], G)
        tau_a, tau_e = azel_coupling(*theta, *rates, *w, *wd, G)
        scale = torque_scale(p, rates, w, wd)
        worst = max(worst, abs(tau_a - tau[0]) / scale, abs(tau_e - tau[1]) / scale)
        assert abs(m[0, 1]) < 1e-14 * scale and abs(m[1, 0]) < 1e-14 * scale
        assert j_a == pytest.approx(m[0, 0], rel=1e-12)
        assert j_e == pytest.approx(m[1, 1], rel=1e-12)
    assert worst < 1e-10, worst


def test_accelerations_match_the_reference_with_motor_torques() -> None:
    rng = np.random.default_rng(9)
    for _ in range(200):
        p = random_params(rng)
        theta, rates, w, wd = random_state(rng)
        torques = rng.normal(0, 5, 2)
        G = record(p)
        j_a, j_e, _ = azel_inertia(theta[1], G)
        tau_a, tau_e = azel_coupling(*theta, *rates, *w, *wd, G)
        got = np.array([(torques[0] + tau_a) / j_a, (torques[1] + tau_e) / j_e])
        want = accelerations(theta, rates, w, wd, torques, p)
        np.testing.assert_allclose(got, want, rtol=0, atol=1e-10 * torque_scale(p, rates, w, wd))


def test_inertia_derivative_matches_a_central_difference() -> None:
    rng = np.random.default_rng(10)
    h = 1e-5
    for _ in range(100):
        p = random_params(rng)
        theta_e = rng.uniform(-1.5, 1.5)
        _, _, dj = azel_inertia(theta_e, record(p))
        fd = [mass_matrix_and_coupling((0.0, theta_e + s), (0, 0), np.zeros(3), np.zeros(3),
                                       p)[0][0, 0] for s in (h, -h)]
        assert dj == pytest.approx((fd[0] - fd[1]) / (2 * h), abs=1e-9)


def test_gyro_and_los_rates_are_the_body_rates() -> None:
    """ω_Az = (ω_A)_z, ω_Ey = (ω_E)_y, LOS rates = ((ω_E)_y, (ω_E)_z) (docs/gimbal.md §4)."""
    rng = np.random.default_rng(11)
    for _ in range(N_STATES):
        theta, rates, w, _ = random_state(rng)
        omega_a, omega_e = body_rates(theta, rates, w)
        np.testing.assert_allclose(gyro_rates(*theta, *rates, *w), [omega_a[2], omega_e[1]],
                                   atol=1e-14)
        np.testing.assert_allclose(los_rates(*theta, *rates, *w), [omega_e[1], omega_e[2]],
                                   atol=1e-14)


def test_los_error_matches_arcsines_of_the_target_in_the_los_frame() -> None:
    """Random attitudes, gimbal angles and targets 1e-7 … 0.3 rad off the LOS; quaternions
    deliberately not normalised."""
    rng = np.random.default_rng(12)
    for _ in range(N_STATES):
        rot = Rotation.random(random_state=rng)
        theta = np.array([rng.uniform(-math.pi, math.pi), rng.uniform(-1.4, 1.4)])
        x, y, z, w = rot.as_quat() * rng.uniform(0.5, 2.0)
        offset = rng.normal(size=3) * 10 ** rng.uniform(-7, -0.5)
        target = (los_direction(rot.as_matrix(), theta) + offset) * rng.uniform(0.1, 10)
        got = los_error(w, x, y, z, *theta, *target)
        np.testing.assert_allclose(got, pointing_error(rot.as_matrix(), theta, target),
                                   rtol=1e-9, atol=1e-15)


def test_los_error_signs() -> None:
    """LOS above the target → err_el > 0; LOS right of it (more azimuth) → err_xel > 0."""
    target = los_direction(np.eye(3), (0.2, 0.3))
    el, xel = los_error(1.0, 0.0, 0.0, 0.0, 0.2, 0.3 + 1e-6, *target)
    assert el == pytest.approx(1e-6, rel=1e-6) and abs(xel) < 1e-15
    el, xel = los_error(1.0, 0.0, 0.0, 0.0, 0.2 + 1e-6, 0.3, *target)
    assert xel == pytest.approx(1e-6 * math.cos(0.3), rel=1e-6) and abs(el) < 1e-12


def test_quaternion_rate_is_the_matrix_kinematics() -> None:
    """d/dt R(q) along q' = attitude_rates equals R [ω]× (R_IB' = R_IB [ω_B]×)."""
    rng = np.random.default_rng(13)
    h = 1e-6
    for _ in range(100):
        x, y, z, w = Rotation.random(random_state=rng).as_quat()
        q = np.array([w, x, y, z])
        omega = rng.normal(size=3)
        qd = np.array(attitude_rates(*q, *omega))
        mat = [Rotation.from_quat(np.roll(q + s * h * qd, -1)).as_matrix() for s in (1, -1)]
        r = Rotation.from_quat(np.roll(q, -1)).as_matrix()
        skew = np.array([[0, -omega[2], omega[1]], [omega[2], 0, -omega[0]],
                         [-omega[1], omega[0], 0]])
        np.testing.assert_allclose((mat[0] - mat[1]) / (2 * h), r @ skew, atol=1e-8)
        assert q @ qd == pytest.approx(0.0, abs=1e-15)  # |q| is conserved


def ship_rates(t: float) -> tuple[np.ndarray, np.ndarray]:
    """Base rates (rad/s) and their derivatives: roll, pitch and yaw sines."""
    amp = np.array([0.06, 0.03, 0.01])
    freq = 2 * math.pi * np.array([0.12, 0.17, 0.05])
    phase = np.array([0.0, 1.0, 2.0])
    return amp * np.sin(freq * t + phase), amp * freq * np.cos(freq * t + phase)


def test_locked_gimbal_los_moves_with_the_projected_base_rate() -> None:
    """Issue 8 (d): θ' = 0; the LOS direction from the integrated attitude moves at
    R_IE (ω_E × e_x) with ω_E the base rate projected into E; the gyros read the base
    rate projected on their axes."""
    theta = (0.7, 0.4)

    def rhs(t, q):
        return attitude_rates(*q, *ship_rates(t)[0])

    sol = solve_ivp(rhs, (0, 10), [1.0, 0, 0, 0], method="DOP853", rtol=1e-12, atol=1e-14,
                    dense_output=True)

    def los(t):
        q = sol.sol(t)
        return los_direction(Rotation.from_quat(np.roll(q, -1)).as_matrix(), theta)

    h = 1e-4
    for t in np.linspace(0.5, 9.5, 19):
        w = ship_rates(t)[0]
        q_e, r_e = los_rates(*theta, 0.0, 0.0, *w)
        r_ie = Rotation.from_quat(np.roll(sol.sol(t), -1)).as_matrix() @ rot_z(theta[0]) \
            @ rot_y(theta[1])
        expected = r_ie @ np.array([0.0, r_e, -q_e])
        np.testing.assert_allclose((los(t + h) - los(t - h)) / (2 * h), expected, atol=1e-9)
        w_az, w_ey = gyro_rates(*theta, 0.0, 0.0, *w)
        assert w_az == w[2]
        assert w_ey == pytest.approx((rot_z(theta[0]).T @ w)[1], abs=1e-15)


def stabilising_rates(theta: np.ndarray, w: np.ndarray) -> tuple[float, float]:
    """θa' = −ωz − tan θe p_A, θe' = −q_A: the gimbal rates that null the LOS's rates."""
    p_a = w[0] * math.cos(theta[0]) + w[1] * math.sin(theta[0])
    q_a = -w[0] * math.sin(theta[0]) + w[1] * math.cos(theta[0])
    return -w[2] - math.tan(theta[1]) * p_a, -q_a


@pytest.mark.parametrize("stabilised", [True, False])
def test_perfect_stabilisation_holds_the_los_fixed(stabilised: bool) -> None:
    """Issue 8 (d): with the gimbal rates that null (q_E, r_E), the integrated LOS stays on
    its initial inertial direction to 1e-9 rad over 10 s of ship motion; locked, it
    wanders by degrees (the check can fail)."""
    theta0 = np.array([0.7, 0.4])

    def rhs(t, x):
        w = ship_rates(t)[0]
        rates = stabilising_rates(x[4:], w) if stabilised else (0.0, 0.0)
        return [*attitude_rates(*x[:4], *w), *rates]

    sol = solve_ivp(rhs, (0, 10), [1.0, 0, 0, 0, *theta0], method="DOP853", rtol=1e-12,
                    atol=1e-14, dense_output=True)
    target = los_direction(np.eye(3), theta0)
    errors = np.array([los_error(*sol.sol(t)[:4], *sol.sol(t)[4:], *target)
                       for t in np.linspace(0, 10, 201)])
    worst = np.abs(errors).max()
    if stabilised:
        assert worst < 1e-9
        x = sol.sol(7.3)
        rates = stabilising_rates(x[4:], ship_rates(7.3)[0])
        np.testing.assert_allclose(los_rates(*x[4:], *rates, *ship_rates(7.3)[0]), 0,
                                   atol=1e-15)
    else:
        assert worst > 0.01


def test_axes_decouple_at_zero_elevation_without_base_motion() -> None:
    """θe = 0, balanced payload, ω_B = 0: τ_a = τ_e = 0 exactly, whatever the rates; with a
    symmetric payload (J_Ex = J_Ez) at any elevation too."""
    rng = np.random.default_rng(14)
    for _ in range(N_STATES):
        p = random_params(rng)
        G = record(p)
        G["imbalance_mass"] = 0.0
        rates = rng.normal(0, 2, 2)
        theta_a = rng.uniform(-math.pi, math.pi)
        assert azel_coupling(theta_a, 0.0, *rates, 0, 0, 0, 0, 0, 0, G) == (0.0, 0.0)
        G["el_inertia_z"] = G["el_inertia_x"]
        tau = azel_coupling(theta_a, rng.uniform(-1.5, 1.5), *rates, 0, 0, 0, 0, 0, 0, G)
        assert tau == (0.0, 0.0)


def test_power_balance_on_a_fixed_base() -> None:
    """Issue 8 (e): d/dt (kinetic + potential energy) = Σ (T_motor − F) θ' on a fixed base;
    integrated, E(t) − E(0) equals the net work within 1e-9 relative (DOP853, rtol 1e-12),
    energies from the vector reference, dynamics from the kernels."""
    p = Params(0.25, 0.2, 0.32, 0.8, 1.32, 1.0, mass=8.0, lx=0.01, lz=-0.02)
    G = record(p)
    damping = np.array([0.3, 0.5])

    def torque(t):
        return np.array([2.0 * math.sin(1.3 * t), 1.5 * math.cos(0.7 * t) + 0.5])

    def rhs(t, x):
        theta, rates = x[:2], x[2:4]
        net = torque(t) - damping * rates
        j_a, j_e, _ = azel_inertia(theta[1], G)
        tau_a, tau_e = azel_coupling(*theta, *rates, 0, 0, 0, 0, 0, 0, G)
        return [*rates, (net[0] + tau_a) / j_a, (net[1] + tau_e) / j_e, net @ rates]

    x0 = [0.1, 0.2, 1.0, -0.5, 0.0]
    sol = solve_ivp(rhs, (0, 10), x0, method="DOP853", rtol=1e-12, atol=1e-12,
                    t_eval=np.linspace(0, 10, 51))
    e0 = energy(x0[:2], x0[2:4], p)
    scale = max(abs(e0), np.abs(sol.y[4]).max())
    for x in sol.y.T:
        assert energy(x[:2], x[2:4], p) - e0 == pytest.approx(x[4], abs=1e-9 * scale)
    assert np.abs(sol.y[4]).max() > 0.1  # the motors did real work


def test_momentum_form_equals_the_acceleration_form() -> None:
    """p = J θ' + μ σ1 z; p' = T − μ σ0 z − ν σ2 θ' − Δ + τ + J' θ' (docs/gimbal.md §3, G10)
    equals d/dt (J θ' + μ σ1 z) computed from J θ'' = T − F − Δ + τ and the LuGre z'."""
    from eots.model.friction import bristle_rate

    rng = np.random.default_rng(15)
    sigma0, sigma1, sigma2, fc, fs, ws, mu, nu = 2.7e4, 49.8, 0.14, 4.78, 1.52, 1.7e-4, 1.2, 0.8
    p = random_params(rng)
    G = record(p)
    for _ in range(100):
        theta, rates, w, wd = random_state(rng)
        z = rng.uniform(-1e-4, 1e-4, 2)
        torque, delta = rng.normal(0, 5, 2), rng.normal(0, 1, 2)
        j_a, j_e, dj = azel_inertia(theta[1], G)
        tau = np.array(azel_coupling(*theta, *rates, *w, *wd, G))
        zd = np.array([bristle_rate(z[i], rates[i], sigma0, fc, fs, ws) for i in range(2)])
        friction = mu * (sigma0 * z + sigma1 * zd) + nu * sigma2 * rates
        accel = (torque - friction - delta + tau) / np.array([j_a, j_e])
        j_dot = np.array([dj * rates[1], 0.0])
        direct = np.array([j_a, j_e]) * accel + j_dot * rates + mu * sigma1 * zd
        momentum = torque - mu * sigma0 * z - nu * sigma2 * rates - delta + tau + j_dot * rates
        np.testing.assert_allclose(momentum, direct, rtol=1e-12, atol=1e-12 * np.abs(direct).max())


def test_gimbal_record_packs_the_config() -> None:
    g = Gimbal(azimuth={"x": 0.25, "y": 0.2, "z": 0.32}, elevation={"x": 0.8, "y": 1.32, "z": 1},
               imbalance={"mass": 10, "offset_x": 0.001})
    rec = gimbal_record(g)
    assert rec.dtype == GIMBAL_DTYPE
    assert (rec["az_inertia_z"], rec["el_inertia_y"], rec["imbalance_mass"]) == (0.32, 1.32, 10)
    assert rec["imbalance_x"] == 0.001 and rec["gravity"] == 9.80665
    assert azel_inertia(0.0, rec)[0] == pytest.approx(1.32)
    balanced = gimbal_record(g.model_copy(update={"imbalance": None}))
    assert balanced["imbalance_mass"] == 0.0 and balanced["gravity"] == 9.80665


def test_kernels_inline_into_a_kernel_without_the_numba_runtime() -> None:
    """The engine compiles with _nrt=False: the kernels must not allocate. One step of
    G7/G9 plus the sensors, compiled that way, equals the Python-level calls."""
    from numba import njit

    @njit(_nrt=False)
    def step(x, G):
        j_a, j_e, _ = azel_inertia(x[1], G)
        tau_a, tau_e = azel_coupling(x[0], x[1], x[2], x[3], 0.1, -0.2, 0.05, 0.3, 0.1, -0.4, G)
        g_a, g_e = gyro_rates(x[0], x[1], x[2], x[3], 0.1, -0.2, 0.05)
        l_e, l_x = los_rates(x[0], x[1], x[2], x[3], 0.1, -0.2, 0.05)
        q = attitude_rates(1.0, 0.01, 0.02, 0.03, 0.1, -0.2, 0.05)
        e_el, e_xel = los_error(1.0, 0.01, 0.02, 0.03, x[0], x[1], 1.0, 0.1, -0.1)
        return tau_a / j_a + tau_e / j_e + g_a + g_e + l_e + l_x + q[0] + q[3] + e_el + e_xel

    G = gimbal_record(Gimbal(azimuth={"x": 0.25, "y": 0.2, "z": 0.32},
                             elevation={"x": 0.8, "y": 1.32, "z": 1.0},
                             imbalance={"mass": 5.0, "offset_z": 0.002}))
    x = np.array([0.3, 0.2, 0.5, -0.4])
    j_a, j_e, _ = azel_inertia(x[1], G)
    tau = azel_coupling(*x, 0.1, -0.2, 0.05, 0.3, 0.1, -0.4, G)
    q = attitude_rates(1.0, 0.01, 0.02, 0.03, 0.1, -0.2, 0.05)
    expected = (tau[0] / j_a + tau[1] / j_e + sum(gyro_rates(*x, 0.1, -0.2, 0.05))
                + sum(los_rates(*x, 0.1, -0.2, 0.05)) + q[0] + q[3]
                + sum(los_error(1.0, 0.01, 0.02, 0.03, x[0], x[1], 1.0, 0.1, -0.1)))
    assert step(x, G) == pytest.approx(expected, rel=1e-14)


def test_reference_plant_on_a_fixed_base_at_zero_elevation_is_two_paper_axes(paper_axis) -> None:
    """The reference two-axis RHS (for the engine's independent Radau check), balanced
    eots-2axis gimbal at θe = 0 with no base motion, equals the single-axis kernel
    ``axis_rates`` of each axis to 1e-12 (issue 8 (b) at the level of the equations)."""
    from gimbal_reference import Drive, plant_rhs

    from eots.config.gimbal import load_gimbal
    from eots.model.axis import axis_rates, plant_vector

    g = load_gimbal("eots-2axis")
    p = Params(g.azimuth.x, g.azimuth.y, g.azimuth.z, g.elevation.x, g.elevation.y,
               g.elevation.z)
    m, f = paper_axis.motor, paper_axis.friction
    drive = Drive(m.torque_constant, m.back_emf_constant, m.resistance, f.sigma0, f.sigma1,
                  f.sigma2, f.coulomb, f.stiction, f.stribeck_velocity, 1.2, 0.8)
    P = plant_vector(paper_axis.with_friction(mu=1.2, nu=0.8))
    rng = np.random.default_rng(16)
    for _ in range(100):
        rates = rng.normal(0, 0.5, 2)
        z = rng.uniform(-1e-4, 1e-4, 2)
        u, delta = rng.normal(0, 5, 2), rng.normal(0, 0.5, 2)
        x = [rng.uniform(-3, 3), 0.0, *rates, *z, *np.eye(3).ravel()]
        dx = plant_rhs(x, u, delta, np.zeros(3), np.zeros(3), p, (drive, drive))
        for i in range(2):
            acc, zdot, _, _ = axis_rates(z[i], rates[i], u[i], delta[i], P)
            assert dx[2 + i] == pytest.approx(acc, rel=1e-12, abs=1e-12)
            assert dx[4 + i] == pytest.approx(zdot, rel=1e-12, abs=1e-15)
        np.testing.assert_array_equal(dx[6:], 0.0)
