"""The benchmark's closed loop written again in plain Python floats, from docs/model.md §1–3.

The same model as the engine runs for ``sim-sine`` with NFTSM (convention e1 = y − yd,
observer and adaptive laws of docs/model.md §3, tanh boundary layer, no projection, no drive
limit, modified LuGre plant), but none of the package's kernels: it is the slow, readable
path the compiled one is measured against. State x = [θ, ω, z, ẑ, μ̂, ν̂, Δ̂].
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from eots.config.controllers import NFTSMGains
from eots.config.scenario import Scenario


@dataclass(frozen=True)
class PlainLoop:
    """Parameters of one scenario, unpacked into plain floats."""

    J: float
    Kt: float
    Ke: float
    R: float
    sigma0: float
    sigma1: float
    sigma2: float
    fc: float
    fs: float
    omega_s: float
    mu: float
    nu: float
    delta: float
    amplitude: float
    w_ref: float
    k1: float
    k2: float
    phi1: float
    phi2: float
    k3: float
    k4: float
    width: float
    gamma: float
    eta1: float
    eta2: float
    eta3: float

    @classmethod
    def from_scenario(cls, sc: Scenario) -> PlainLoop:
        g = sc.controller
        if not isinstance(g, NFTSMGains) or g.boundary_layer.kind != "tanh":
            raise ValueError("the plain model covers NFTSM with a tanh boundary layer only")
        est = g.estimation
        if est.projection or not (est.compensation and est.adaptation):
            raise ValueError("the plain model covers the full estimator without projection")
        (component,) = sc.reference.components
        if sc.disturbance.sines or sc.disturbance.noise or sc.disturbance.table:
            raise ValueError("the plain model covers a constant disturbance only")
        if sc.nominal is not None or sc.rig.mode != "ideal" or sc.rig.drive_limit is not None:
            raise ValueError("the plain model covers the ideal loop, nominal σ's, no drive limit")
        m, f = sc.axis.motor, sc.axis.friction
        return cls(m.inertia, m.torque_constant, m.back_emf_constant, m.resistance,
                   f.sigma0, f.sigma1, f.sigma2, f.coulomb, f.stiction, f.stribeck_velocity,
                   f.mu, f.nu, sc.disturbance.constant, component.amplitude,
                   2 * math.pi * component.frequency, g.k1, g.k2, g.phi1, g.phi2, g.k3, g.k4,
                   g.boundary_layer.width, est.gamma, est.eta1, est.eta2, est.eta3)

    def initial_state(self) -> list[float]:
        return [0.0, 0.0, 0.0, 0.0, 1.0, 1.0, 0.0]

    def rates(self, t: float, x) -> list[float]:
        """x' of the closed loop (docs/model.md §1 plant, §2 surface, §3 law and estimator)."""
        theta, omega, z, zh, muh, nuh, dh = x
        yd = self.amplitude * math.sin(self.w_ref * t)
        yd1 = self.amplitude * self.w_ref * math.cos(self.w_ref * t)
        yd2 = -self.amplitude * self.w_ref ** 2 * math.sin(self.w_ref * t)
        e1, e2 = theta - yd, omega - yd1
        p1, p2 = abs(e1) ** (self.phi1 - 1), abs(e2) ** (self.phi2 - 1)
        s = e1 + self.k1 * e1 * p1 + self.k2 * e2 * p2
        rho = self.k2 * self.phi2 * p2
        g = (self.fc + (self.fs - self.fc) * math.exp(-(omega / self.omega_s) ** 2)) / self.sigma0
        a = abs(omega) / g  # the controller's nominal σ's are the plant's here
        kappa = self.sigma0 - self.sigma1 * a
        f_hat = muh * zh * kappa + (muh * self.sigma1 + nuh * self.sigma2) * omega
        sig_e2 = e2 / p2 if e2 != 0.0 else 0.0
        bracket = (yd2 + self.Kt * self.Ke / (self.J * self.R) * omega + (f_hat + dh) / self.J
                   - sig_e2 * (1 + self.k1 * self.phi1 * p1) / (self.k2 * self.phi2)
                   - self.k3 * math.tanh(s / self.width) - self.k4 * s)
        u = bracket * self.J * self.R / self.Kt
        w = rho * s / self.J
        zdot = omega - a * z
        friction = self.mu * (self.sigma0 * z + self.sigma1 * zdot) + self.nu * self.sigma2 * omega
        return [omega,
                (self.Kt * (u - self.Ke * omega) / self.R - friction - self.delta) / self.J,
                zdot,
                omega - a * zh - self.gamma * w * kappa,
                -self.eta2 * w * (zh * kappa + self.sigma1 * omega),
                -self.eta3 * w * self.sigma2 * omega,
                -self.eta1 * w]


def rk4(loop: PlainLoop, h: float, n_steps: int, log_every: int) -> list[float]:
    """Classical RK4 with plain floats and lists; returns θ every ``log_every`` steps."""
    x = loop.initial_state()
    angles = [x[0]]
    for k in range(n_steps):
        t = k * h
        k1 = loop.rates(t, x)
        k2 = loop.rates(t + h / 2, [xi + h / 2 * ki for xi, ki in zip(x, k1, strict=True)])
        k3 = loop.rates(t + h / 2, [xi + h / 2 * ki for xi, ki in zip(x, k2, strict=True)])
        k4 = loop.rates(t + h, [xi + h * ki for xi, ki in zip(x, k3, strict=True)])
        x = [xi + h / 6 * (a + 2 * b + 2 * c + d)
             for xi, a, b, c, d in zip(x, k1, k2, k3, k4, strict=True)]
        if (k + 1) % log_every == 0:
            angles.append(x[0])
    return angles
