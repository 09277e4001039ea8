"""Packing controllers for the kernels: one float vector of parameters, five states.

Every controller shares the same layout so that one engine serves all of them
(DESIGN "Layers"): the nominal model the controller knows, the drive limit, the
estimation options (docs/model.md §3, §3a), then the law's own gains from ``LAW``.
State vector: [ẑ, μ̂, ν̂, Δ̂, χ] (χ = ∫e1 for AIBSM and PID).
"""

from __future__ import annotations

import math

import numpy as np

from eots.config.controllers import AIBSMGains, Gains, NFTSMGains, PIDGains
from eots.config.plant import Axis

NFTSM, AIBSM, PID = 0, 1, 2
KIND_CODES = {"nftsm": NFTSM, "aibsm": AIBSM, "pid": PID}

# nominal model
J, KT, KE, R, SIGMA0, SIGMA1, SIGMA2, FC, FS, OMEGA_S = range(10)
# drive and estimation
UMAX, MU_LO, MU_HI, NU_LO, NU_HI, DELTA_BOUND, Z_BOUND = range(10, 17)
PROJECTION, COMPENSATION, ADAPTATION, GAMMA, ETA1, ETA2, ETA3 = range(17, 24)
BL_KIND, BL_WIDTH = 24, 25
LAW = 26  # first law-specific gain
# NFTSM: k1, k2, phi1, phi2, k3, k4; AIBSM: c1, c2, lam, k; PID: kp, ki, kd, Fc, sigma2, eps
PARAM_SIZE = LAW + 6

ZHAT, MUHAT, NUHAT, DELTAHAT, CHI = range(5)
STATE_SIZE = 5
STATE_NAMES = ("zhat", "muhat", "nuhat", "deltahat", "integral")
BL_CODES = {"none": 0, "sat": 1, "tanh": 2}


def controller_vector(gains: Gains, nominal: Axis, drive_limit: float | None) -> np.ndarray:
    """Pack ``gains`` with the controller's ``nominal`` axis model (μ = ν = 1)."""
    p = np.zeros(PARAM_SIZE)
    m, f = nominal.motor, nominal.friction
    p[:10] = [m.inertia, m.torque_constant, m.back_emf_constant, m.resistance,
              f.sigma0, f.sigma1, f.sigma2, f.coulomb, f.stiction, f.stribeck_velocity]
    p[UMAX] = math.inf if drive_limit is None else drive_limit
    p[MU_LO], p[MU_HI] = f.mu_bounds.low, f.mu_bounds.high
    p[NU_LO], p[NU_HI] = f.nu_bounds.low, f.nu_bounds.high
    p[Z_BOUND] = f.bristle_bound
    if isinstance(gains, NFTSMGains | AIBSMGains):
        est = gains.estimation
        p[DELTA_BOUND] = est.delta_bound
        p[PROJECTION] = float(est.projection)
        p[COMPENSATION] = float(est.compensation)
        p[ADAPTATION] = float(est.adaptation)
        p[GAMMA], p[ETA1], p[ETA2], p[ETA3] = est.gamma, est.eta1, est.eta2, est.eta3
        p[BL_KIND] = BL_CODES[gains.boundary_layer.kind]
        p[BL_WIDTH] = gains.boundary_layer.width
    if isinstance(gains, NFTSMGains):
        p[LAW:LAW + 6] = [gains.k1, gains.k2, gains.phi1, gains.phi2, gains.k3, gains.k4]
    elif isinstance(gains, AIBSMGains):
        p[LAW:LAW + 4] = [gains.c1, gains.c2, gains.lam, gains.k]
    elif isinstance(gains, PIDGains):
        p[LAW:LAW + 6] = [gains.kp, gains.ki, gains.kd, gains.coulomb_ff, gains.viscous_ff,
                          gains.ff_width]
    return p


def initial_state(gains: Gains) -> np.ndarray:
    """ẑ = 0, μ̂ = μ0, ν̂ = ν0, Δ̂ = Δ0, χ = 0 (docs/model.md §3a.7).

    Zero estimates without compensation.
    """
    x = np.zeros(STATE_SIZE)
    if isinstance(gains, NFTSMGains | AIBSMGains) and gains.estimation.compensation:
        x[MUHAT], x[NUHAT], x[DELTAHAT] = (gains.estimation.mu0, gains.estimation.nu0,
                                           gains.estimation.delta0)
    return x
