"""Where a run's friction estimate is furthest from the true friction, and why.

The compensated friction is F̂ = μ̂ ẑ κ + (μ̂ σ1 + ν̂ σ2) ω (docs/model.md §3); the true
one is F_f = μ z κ + (μ σ1 + ν σ2) ω. At slew speed |κ| ~ 1e5 N m/rad, so both are the
small difference of two terms of ~100 N m each (docs/model.md §1): when ẑ or μ̂ is off,
the two terms of F̂ stop cancelling. :func:`friction_peak` takes both sums apart at the
instant of the largest |F̂ − F_f| so the report can say which factor was off.
"""

from __future__ import annotations

from typing import Any

import numpy as np

from eots.config.scenario import Scenario
from eots.model.friction import stribeck_g
from eots.sim.result import Result


def friction_peak(result: Result, scenario: Scenario) -> dict[str, Any] | None:
    """The terms of F̂ and F_f at the largest |F̂ − F_f|; ``None`` without compensation."""
    estimation = getattr(scenario.controller, "estimation", None)
    if estimation is None or not estimation.compensation:
        return None
    error = result.friction_est - result.friction
    i = int(np.argmax(np.abs(error)))
    # the controller's κ uses the rate it sees: the estimate on the rig
    rate = result.signals.get("rate_meas", result.rate)
    nominal, true = scenario.controller_model.friction, scenario.axis.friction
    omega = float(rate[i])
    g = stribeck_g(omega, nominal.sigma0, nominal.coulomb, nominal.stiction,
                   nominal.stribeck_velocity)
    kappa = nominal.sigma0 - nominal.sigma1 * abs(omega) / g
    true_omega = float(result.rate[i])
    true_g = stribeck_g(true_omega, true.sigma0, true.coulomb, true.stiction,
                        true.stribeck_velocity)
    true_kappa = true.sigma0 - true.sigma1 * abs(true_omega) / true_g
    mu_hat, z_hat, nu_hat = (float(result[k][i]) for k in ("muhat", "zhat", "nuhat"))
    after = result.t > result.t[-1] * 0.5
    return {
        "t_s": float(result.t[i]), "error_Nm": float(error[i]),
        "friction_est_Nm": float(result.friction_est[i]),
        "friction_Nm": float(result.friction[i]),
        "max_abs_friction_Nm": float(np.abs(result.friction).max()),
        "rate_rad_s": omega, "kappa_Nm_rad": kappa,
        "zhat_rad": z_hat, "z_rad": float(result.bristle[i]),
        "z_bound_rad": nominal.bristle_bound,
        "muhat": mu_hat, "mu": true.mu, "mu_high": true.mu_bounds.high,
        "projection": bool(estimation.projection), "gamma": float(estimation.gamma),
        "est_bristle_term_Nm": mu_hat * z_hat * kappa,
        "est_rate_term_Nm": (mu_hat * nominal.sigma1 + nu_hat * nominal.sigma2) * omega,
        "true_bristle_term_Nm": true.mu * float(result.bristle[i]) * true_kappa,
        "true_rate_term_Nm": (true.mu * true.sigma1 + true.nu * true.sigma2) * true_omega,
        "voltage_V": float(result.voltage[i]),
        "rms_error_second_half_Nm": float(np.sqrt(np.mean(error[after] ** 2))),
    }
