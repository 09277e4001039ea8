"""Closed forms of the PID loop on a frictionless axis, for checking the sweep
(docs/frequency.md §5; docs/baselines.md §2).

With U = (R/Kt)[J(yd'' − Kp e − Ki ∫e − Kd e') + (Kt Ke/R) ω] (no feed-forward, no drive
limit) and J ω' = (Kt/R) U − (Kt Ke/R) ω − Δ, the back-EMF cancels and

    E/Δ = −s / (J (s³ + Kd s² + Kp s + Ki))                       (ideal loop)

On the rig the controller samples θ every Ts, estimates ω by the backward difference
(1 − z⁻¹)/Ts, integrates by forward Euler (χ_k = Ts Σ_{j<k} e_j), optionally waits one
sample, and holds U (ZOH). Ignoring the aliases the sampler folds back (their size is of
order (f Ts)²), the first harmonic of the error at f is that of the ideal loop with the
ZOH (1 − e^(−sTs))/(sTs) and the delay z⁻¹ inserted at the drive:

    E/Δ = −1 / (J s² + (Kt Ke/R) s + H(s) z^(−d) [J (Kp + Ki Ts z⁻¹/(1 − z⁻¹)
                 + Kd (1 − z⁻¹)/Ts) − (Kt Ke/R)(1 − z⁻¹)/Ts])

with z = e^(sTs), s = j 2π f and d = 1 with ``computation_delay``.
"""

from __future__ import annotations

import numpy as np

from eots.config.controllers import PIDGains
from eots.config.plant import Axis


def pid_disturbance_to_error(gains: PIDGains, axis: Axis, frequency_hz,
                             sample_period: float | None = None,
                             delay: bool = False) -> np.ndarray:
    """E/Δ (rad/(N m)) at ``frequency_hz``: the ideal loop, or with ``sample_period`` the
    sampled loop's first-harmonic form (module docstring)."""
    s = 2j * np.pi * np.asarray(frequency_hz, dtype=float)
    m = axis.motor
    J, emf = m.inertia, m.torque_constant * m.back_emf_constant / m.resistance
    kp, ki, kd = gains.kp, gains.ki, gains.kd
    if sample_period is None:
        return -s / (J * (s**3 + kd * s**2 + kp * s + ki))
    ts = sample_period
    zinv = np.exp(-s * ts)
    hold = (1 - zinv) / (s * ts)
    rate = (1 - zinv) / ts
    integral = ts * zinv / (1 - zinv)
    law = J * (kp + ki * integral + kd * rate) - emf * rate
    return -1.0 / (J * s**2 + emf * s + hold * zinv ** int(delay) * law)
