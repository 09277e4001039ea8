"""Independent reference of the az-el gimbal (docs/gimbal.md), from vectors, for the tests.

Nothing here calls or transcribes ``eots.model.gimbal``. Every vector is expressed in the
base frame B's basis at the current instant; each body's angular velocity and inertial
angular acceleration come from the transport theorem, its inertia tensor from rotating
the principal one, and Euler's equation about the (inertially fixed) gimbal centre,
M = I α + ω × I ω, gives the torques. The axis components of those torques are affine in
(θa'', θe''); three evaluations give the mass matrix and the coupling torques.
"""

from __future__ import annotations

from dataclasses import dataclass, replace

import numpy as np

EX, EY, EZ = np.eye(3)


@dataclass(frozen=True)
class Params:
    """Principal inertias of the azimuth body (frame A) and elevation body (frame E)."""

    jax: float
    jay: float
    jaz: float
    jex: float
    jey: float
    jez: float
    mass: float = 0.0
    lx: float = 0.0
    lz: float = 0.0
    gravity: float = 9.80665


def rot_z(a: float) -> np.ndarray:
    c, s = np.cos(a), np.sin(a)
    return np.array([[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]])


def rot_y(a: float) -> np.ndarray:
    c, s = np.cos(a), np.sin(a)
    return np.array([[c, 0.0, s], [0.0, 1.0, 0.0], [-s, 0.0, c]])


def cross(a, b) -> np.ndarray:
    """a × b of two 3-vectors, written out: ``np.cross`` costs about 20 µs a call, which
    made it most of a Radau integration's time; the same products and differences."""
    return np.array([a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2],
                     a[0] * b[1] - a[1] * b[0]])


def skew(v: np.ndarray) -> np.ndarray:
    return np.array([[0.0, -v[2], v[1]], [v[2], 0.0, -v[0]], [-v[1], v[0], 0.0]])


@dataclass(frozen=True)
class Kinematics:
    """Body rates, inertial accelerations and inertia tensors, all in B's basis."""

    omega_a: np.ndarray
    omega_e: np.ndarray
    alpha_a: np.ndarray
    alpha_e: np.ndarray
    inertia_a: np.ndarray
    inertia_e: np.ndarray
    azimuth_axis: np.ndarray
    elevation_axis: np.ndarray
    mass_centre: np.ndarray


def kinematics(theta, rates, accels, w, wd, p: Params) -> Kinematics:
    w, wd = np.asarray(w, float), np.asarray(wd, float)
    r_ba = rot_z(theta[0])
    r_be = r_ba @ rot_y(theta[1])
    z_axis = EZ  # azimuth axis: z of both B and A
    y_axis = r_ba @ EY  # elevation axis: y of A (and of E)
    omega_a = w + rates[0] * z_axis
    omega_e = omega_a + rates[1] * y_axis
    # transport theorem: d/dt (θ' u) = θ'' u + θ' (ω_carrier × u) for u fixed in the carrier
    alpha_a = wd + accels[0] * z_axis + rates[0] * cross(w, z_axis)
    alpha_e = alpha_a + accels[1] * y_axis + rates[1] * cross(omega_a, y_axis)
    inertia_a = r_ba @ np.diag([p.jax, p.jay, p.jaz]) @ r_ba.T
    inertia_e = r_be @ np.diag([p.jex, p.jey, p.jez]) @ r_be.T
    centre = r_be @ np.array([p.lx, 0.0, p.lz])
    return Kinematics(omega_a, omega_e, alpha_a, alpha_e, inertia_a, inertia_e, z_axis, y_axis,
                      centre)


def with_accelerations(k: Kinematics, accels) -> Kinematics:
    """``k`` with the gimbal accelerations (θa'', θe'') added to those it was computed
    with: the bodies' inertial accelerations are affine in them (transport theorem)."""
    spin_a = accels[0] * k.azimuth_axis
    return replace(k, alpha_a=k.alpha_a + spin_a,
                   alpha_e=k.alpha_e + spin_a + accels[1] * k.elevation_axis)


def axis_torques(theta, rates, accels, w, wd, p: Params) -> np.ndarray:
    """Net torque (motor − friction − disturbance) each gimbal axis must receive from its
    carrier for the given accelerations: Euler about the centre, gravity level along +z_B."""
    return torques_of(kinematics(theta, rates, accels, w, wd, p), p)


def torques_of(k: Kinematics, p: Params) -> np.ndarray:
    """:func:`axis_torques` of the bodies' motion ``k``."""
    euler_a = k.inertia_a @ k.alpha_a + cross(k.omega_a, k.inertia_a @ k.omega_a)
    euler_e = k.inertia_e @ k.alpha_e + cross(k.omega_e, k.inertia_e @ k.omega_e)
    gravity = cross(k.mass_centre, p.mass * p.gravity * EZ)
    elevation = k.elevation_axis @ (euler_e - gravity)
    azimuth = k.azimuth_axis @ (euler_a + euler_e - gravity)
    return np.array([azimuth, elevation])


def mass_matrix_and_coupling(theta, rates, w, wd, p: Params):
    """(M, τ) with axis_torques = M θ'' − τ, so M θ'' = T + τ (the kinematics computed
    once, at zero acceleration, then each unit acceleration added)."""
    still = kinematics(theta, rates, (0.0, 0.0), w, wd, p)
    zero = torques_of(still, p)
    m = np.column_stack([torques_of(with_accelerations(still, acc), p) - zero
                         for acc in ((1.0, 0.0), (0.0, 1.0))])
    return m, -zero


def accelerations(theta, rates, w, wd, torques, p: Params) -> np.ndarray:
    """(θa'', θe'') under net axis torques ``torques``."""
    m, tau = mass_matrix_and_coupling(theta, rates, w, wd, p)
    return np.linalg.solve(m, np.asarray(torques, float) + tau)


def energy(theta, rates, p: Params) -> float:
    """Kinetic + gravitational potential energy on a fixed base (ω_B = 0)."""
    k = kinematics(theta, rates, (0.0, 0.0), np.zeros(3), np.zeros(3), p)
    kinetic = 0.5 * (k.omega_a @ k.inertia_a @ k.omega_a + k.omega_e @ k.inertia_e @ k.omega_e)
    return kinetic - p.mass * p.gravity * k.mass_centre[2]  # height is −z


def body_rates(theta, rates, w) -> tuple[np.ndarray, np.ndarray]:
    """(ω_A in A's basis, ω_E in E's basis)."""
    r_ba = rot_z(theta[0])
    r_be = r_ba @ rot_y(theta[1])
    omega_a = np.asarray(w, float) + rates[0] * EZ  # as in kinematics()
    omega_e = omega_a + rates[1] * (r_ba @ EY)
    return r_ba.T @ omega_a, r_be.T @ omega_e


def los_direction(r_ib: np.ndarray, theta) -> np.ndarray:
    """d = R_IB R_z(θa) R_y(θe) e_x."""
    return r_ib @ rot_z(theta[0]) @ rot_y(theta[1]) @ EX


def pointing_error(r_ib: np.ndarray, theta, target) -> tuple[float, float]:
    """(err_el, err_xel) from arcsines: the target seen from the LOS frame E is
    (cos ϑ cos ψ, cos ϑ sin ψ, −sin ϑ); the error is (−ϑ, −ψ) (target in front)."""
    r_ie = r_ib @ rot_z(theta[0]) @ rot_y(theta[1])
    t = r_ie.T @ (np.asarray(target, float) / np.linalg.norm(target))
    elevation = np.arcsin(-t[2])
    cross = np.arcsin(t[1] / np.hypot(t[0], t[1]))
    return float(-elevation), float(-cross)


@dataclass(frozen=True)
class Drive:
    """One axis's DC motor and modified LuGre friction (docs/model.md §1), SI radians."""

    kt: float
    ke: float
    r: float
    sigma0: float
    sigma1: float
    sigma2: float
    fc: float
    fs: float
    ws: float
    mu: float = 1.0
    nu: float = 1.0


def lugre(z: float, rate: float, d: Drive) -> tuple[float, float]:
    """(F, z') of the modified LuGre model on the relative rate (docs/model.md §1)."""
    g = (d.fc + (d.fs - d.fc) * np.exp(-((rate / d.ws) ** 2))) / d.sigma0
    zdot = rate - abs(rate) * z / g
    return d.mu * (d.sigma0 * z + d.sigma1 * zdot) + d.nu * d.sigma2 * rate, zdot


def plant_rhs(x, voltages, disturbances, w, wd, p: Params, drives: tuple[Drive, Drive]):
    """d/dt of x = (θa, θe, θa', θe', z_a, z_e, R_IB flattened row-major) for the two-axis
    plant: motors Kt (U − Ke θ') / R on the relative rates, LuGre friction, disturbance,
    Newton–Euler accelerations from :func:`accelerations`, Ṙ_IB = R_IB [ω_B]×."""
    x = np.asarray(x, float)
    theta, rates, z = x[0:2], x[2:4], x[4:6]
    net, zdots = np.zeros(2), np.zeros(2)
    for i, d in enumerate(drives):
        friction, zdots[i] = lugre(z[i], rates[i], d)
        net[i] = d.kt * (voltages[i] - d.ke * rates[i]) / d.r - friction - disturbances[i]
    acc = accelerations(theta, rates, w, wd, net, p)
    r_ib = x[6:15].reshape(3, 3)
    return np.concatenate([rates, acc, zdots, (r_ib @ skew(np.asarray(w, float))).ravel()])
