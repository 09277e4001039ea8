"""Azimuth-over-elevation gimbal on a moving base (docs/gimbal.md §1–4) as scalar kernels.

Frames: base B (x forward, y starboard, z down), azimuth A = B turned by θa about z,
elevation E = A turned by θe about y, LOS along E's x. ω_B = (wx, wy, wz) is the base's
inertial angular rate in B, its derivative (wxd, wyd, wzd). Every kernel takes plain
floats and the parameter record ``G`` (:data:`GIMBAL_DTYPE`), allocates nothing and is
inlined, so it can sit in kernels compiled with ``_nrt=False``. The equations are

    J_a(θe) θa'' = T_a − F_a − Δ_a + τ_a,     J_e θe'' = T_e − F_e − Δ_e + τ_e

with J_a, J_e from :func:`azel_inertia` and τ from :func:`azel_coupling` (docs/gimbal.md §3).

The kernels of θa, θe each have a twin taking the angles' sines and cosines instead
(``*_sc``: :func:`inertia_sc`, :func:`coupling_sc`, :func:`gyro_rates_sc`,
:func:`los_rates_sc`, :func:`los_error_sc`), so that the engine computes them once per
stage; the θ forms evaluate the same expressions.
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit

from eots.config.gimbal import Gimbal
from eots.model.records import float_dtype, make_record

#: Fields of the gimbal record: principal inertias (kg m²) of the azimuth body in A
#: (J_Ax, J_Ay, J_Az) and of the elevation body in E (J_Ex, J_Ey = J_e, J_Ez); the
#: elevation body's imbalance mass m (kg, 0 = balanced), its mass-centre offsets l_x, l_z
#: (m) along E's x and z, and gravity g (m/s²) along B's z (docs/gimbal.md §3).
GIMBAL_FIELDS = ("az_inertia_x", "az_inertia_y", "az_inertia_z",
                 "el_inertia_x", "el_inertia_y", "el_inertia_z",
                 "imbalance_mass", "imbalance_x", "imbalance_z", "gravity")
GIMBAL_DTYPE = float_dtype(GIMBAL_FIELDS)


def gimbal_record(gimbal: Gimbal) -> np.void:
    """Pack a :class:`Gimbal` into one :data:`GIMBAL_DTYPE` record (a numba Record)."""
    values = {f"{prefix}_inertia_{axis}": getattr(body, axis)
              for body, prefix in ((gimbal.azimuth, "az"), (gimbal.elevation, "el"))
              for axis in "xyz"}
    imb = gimbal.imbalance
    values |= {"imbalance_mass": imb.mass if imb else 0.0,
               "imbalance_x": imb.offset_x if imb else 0.0,
               "imbalance_z": imb.offset_z if imb else 0.0,
               "gravity": imb.gravity if imb else 9.80665}
    return make_record(GIMBAL_DTYPE, values)


@njit(cache=True, inline="always")
def azel_inertia(theta_e: float, G):
    """(J_a, J_e, dJ_a/dθe): J_a = J_Az + J_Ex sin²θe + J_Ez cos²θe, J_e = J_Ey (§3)."""
    return inertia_sc(math.sin(theta_e), math.cos(theta_e), G)


@njit(cache=True, inline="always")
def inertia_sc(s: float, c: float, G):
    """:func:`azel_inertia` from s = sin θe, c = cos θe."""
    j_a = G.az_inertia_z + G.el_inertia_x * s * s + G.el_inertia_z * c * c
    return j_a, G.el_inertia_y, 2.0 * s * c * (G.el_inertia_x - G.el_inertia_z)


@njit(cache=True, inline="always")
def azel_coupling(theta_a: float, theta_e: float, rate_a: float, rate_e: float,
                  wx: float, wy: float, wz: float, wxd: float, wyd: float, wzd: float, G):
    """(τ_a, τ_e): every torque but motor, friction and disturbance (docs/gimbal.md §3, eq. G7–G8).

    τ_e = −J_Ey q_A' − (J_Ex − J_Ez) p_E r_E − m g (l_x cos θe + l_z sin θe)
    τ_a = −J_a ω_z' − J_a' θe' r_A + (J_Ex − J_Ez)[cos 2θe θe' p_A + ½ sin 2θe p_A']
          − (J_Ay − J_Ax) p_A q_A − J_Ey p_A q_E + q_A (J_Ex cos θe p_E + J_Ez sin θe r_E)
    with ω_A = (p_A, q_A, r_A), ω_E = (p_E, q_E, r_E) the bodies' inertial rates (eq. G2–G3).
    """
    return coupling_sc(math.sin(theta_a), math.cos(theta_a), math.sin(theta_e),
                       math.cos(theta_e), rate_a, rate_e, wx, wy, wz, wxd, wyd, wzd, G)


@njit(cache=True, inline="always")
def coupling_sc(sa: float, ca: float, s: float, c: float, rate_a: float, rate_e: float,
                wx: float, wy: float, wz: float, wxd: float, wyd: float, wzd: float, G):
    """:func:`azel_coupling` from sa, ca = sin θa, cos θa and s, c = sin θe, cos θe."""
    p_a = wx * ca + wy * sa
    q_a = -wx * sa + wy * ca
    r_a = wz + rate_a
    p_e = c * p_a - s * r_a
    q_e = q_a + rate_e
    r_e = s * p_a + c * r_a
    p_a_dot = wxd * ca + wyd * sa + rate_a * q_a
    q_a_dot = -wxd * sa + wyd * ca - rate_a * p_a
    jex = G.el_inertia_x
    jey = G.el_inertia_y
    jez = G.el_inertia_z
    dj = jex - jez
    j_a = G.az_inertia_z + jex * s * s + jez * c * c
    gravity = G.imbalance_mass * G.gravity * (G.imbalance_x * c + G.imbalance_z * s)
    tau_e = -jey * q_a_dot - dj * p_e * r_e - gravity
    tau_a = (-j_a * wzd - 2.0 * s * c * dj * rate_e * r_a
             + dj * ((c * c - s * s) * rate_e * p_a + s * c * p_a_dot)
             - (G.az_inertia_y - G.az_inertia_x) * p_a * q_a - jey * p_a * q_e
             + q_a * (jex * c * p_e + jez * s * r_e))
    return tau_a, tau_e


@njit(cache=True, inline="always")
def gyro_rates(theta_a: float, theta_e: float, rate_a: float, rate_e: float,
               wx: float, wy: float, wz: float):
    """(ω_Az, ω_Ey): inertial rates about the azimuth axis z_A and the elevation axis y_E (§4).

    ω_Az = θa' + ωz;  ω_Ey = θe' − ωx sin θa + ωy cos θa. θe does not enter (kept for a
    uniform signature).
    """
    return gyro_rates_sc(math.sin(theta_a), math.cos(theta_a), rate_a, rate_e, wx, wy, wz)


@njit(cache=True, inline="always")
def gyro_rates_sc(sa: float, ca: float, rate_a: float, rate_e: float, wx: float, wy: float,
                  wz: float):
    """:func:`gyro_rates` from sa, ca = sin θa, cos θa."""
    return rate_a + wz, rate_e - wx * sa + wy * ca


@njit(cache=True, inline="always")
def los_rates(theta_a: float, theta_e: float, rate_a: float, rate_e: float,
              wx: float, wy: float, wz: float):
    """(q_E, r_E): the LOS's inertial rates about E's y (elevation) and E's z (cross-elevation).

    For a fixed target these are the rates of the LOS errors (err_el' = q_E, err_xel' = r_E
    to first order, §4); with rate_a = rate_e = 0 they are the base rates the LOS would
    see with the gimbal locked.
    """
    return los_rates_sc(math.sin(theta_a), math.cos(theta_a), math.sin(theta_e),
                        math.cos(theta_e), rate_a, rate_e, wx, wy, wz)


@njit(cache=True, inline="always")
def los_rates_sc(sa: float, ca: float, s: float, c: float, rate_a: float, rate_e: float,
                 wx: float, wy: float, wz: float):
    """:func:`los_rates` from sa, ca = sin θa, cos θa and s, c = sin θe, cos θe."""
    p_a = wx * ca + wy * sa
    q_a = -wx * sa + wy * ca
    return q_a + rate_e, s * p_a + c * (wz + rate_a)


@njit(cache=True, inline="always")
def attitude_rates(q0: float, q1: float, q2: float, q3: float, wx: float, wy: float, wz: float):
    """q' = ½ q ⊗ (0, ω_B): Hamilton quaternion, scalar first, rotating B into inertial (§4)."""
    return (0.5 * (-q1 * wx - q2 * wy - q3 * wz),
            0.5 * (q0 * wx + q2 * wz - q3 * wy),
            0.5 * (q0 * wy - q1 * wz + q3 * wx),
            0.5 * (q0 * wz + q1 * wy - q2 * wx))


@njit(cache=True, inline="always")
def los_error(q0: float, q1: float, q2: float, q3: float, theta_a: float, theta_e: float,
              target_x: float, target_y: float, target_z: float):
    """(err_el, err_xel) in rad: the LOS's pointing error against an inertial target direction.

    The target, expressed in E, is t_E = R_z(ψ) R_y(ϑ) e_x |t|; the error is LOS − target,
    err_xel = −ψ, err_el = −ϑ (positive: LOS right of / above the target, §4). The
    quaternion need not be normalised (the rotation uses 2/|q|²); the target need not be a
    unit vector.
    """
    return los_error_sc(q0, q1, q2, q3, math.sin(theta_a), math.cos(theta_a),
                        math.sin(theta_e), math.cos(theta_e), target_x, target_y, target_z)


@njit(cache=True, inline="always")
def los_error_sc(q0: float, q1: float, q2: float, q3: float, sa: float, ca: float, s: float,
                 c: float, target_x: float, target_y: float, target_z: float):
    """:func:`los_error` from sa, ca = sin θa, cos θa and s, c = sin θe, cos θe."""
    k = 2.0 / (q0 * q0 + q1 * q1 + q2 * q2 + q3 * q3)
    # u = R_IB^T t (the target in B); R_IB from the quaternion, transposed
    u0 = ((1.0 - k * (q2 * q2 + q3 * q3)) * target_x + k * (q1 * q2 + q0 * q3) * target_y
          + k * (q1 * q3 - q0 * q2) * target_z)
    u1 = (k * (q1 * q2 - q0 * q3) * target_x + (1.0 - k * (q1 * q1 + q3 * q3)) * target_y
          + k * (q2 * q3 + q0 * q1) * target_z)
    u2 = (k * (q1 * q3 + q0 * q2) * target_x + k * (q2 * q3 - q0 * q1) * target_y
          + (1.0 - k * (q1 * q1 + q2 * q2)) * target_z)
    v0 = ca * u0 + sa * u1  # R_z(θa)^T u
    v1 = -sa * u0 + ca * u1
    w0 = c * v0 - s * u2  # R_y(θe)^T v
    w2 = s * v0 + c * u2
    return math.atan2(w2, math.hypot(w0, v1)), math.atan2(-v1, w0)
