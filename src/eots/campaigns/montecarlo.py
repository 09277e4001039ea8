"""Seeded Monte Carlo perturbations of the true plant, for robustness studies.

Each run draws the true friction scales μ, ν (uniform, by default over the axis's
stated bounds — the range the adaptive law of docs/model.md §3 claims to handle), the inertia J
and the disturbance amplitudes (uniform relative spreads), and fresh seeds for the
disturbance noise and the rig's sensor noise. The controller keeps its nominal model
(:func:`eots.campaigns.cases.freeze_nominal`). The same ``seed`` gives the same cases.
"""

from __future__ import annotations

import numpy as np
from pydantic import Field, model_validator

from eots.campaigns.cases import Case, freeze_nominal, with_values
from eots.config._base import Model
from eots.config.scenario import Scenario

SEED_LIMIT = 2**31 - 1


class Spread(Model):
    """How far each run's true plant strays from the scenario's.

    ``mu``/``nu``: ranges of the true μ, ν (``None``: the axis's ``mu_bounds`` /
    ``nu_bounds``; give ``(x, x)`` to hold one fixed). ``inertia`` and ``disturbance``:
    relative half-widths, J·(1 + U(−a, a)) and every disturbance amplitude (constant and
    sines) ·(1 + U(−a, a)). ``reseed_noise``: new noise seeds per run.
    """

    mu: tuple[float, float] | None = None
    nu: tuple[float, float] | None = None
    inertia: float = Field(default=0.1, ge=0, lt=1)
    disturbance: float = Field(default=0.2, ge=0)
    reseed_noise: bool = True

    @model_validator(mode="after")
    def _ordered(self) -> Spread:
        for name in ("mu", "nu"):
            r = getattr(self, name)
            if r is not None and not 0 <= r[0] <= r[1]:
                raise ValueError(f"{name} range must satisfy 0 ≤ low ≤ high; got {r}")
        return self


def monte_carlo(base: Scenario, runs: int, seed: int, spread: Spread | None = None) -> list[Case]:
    """``runs`` perturbed copies of ``base``; each case's params are the values drawn."""
    if runs < 1:
        raise ValueError(f"runs must be ≥ 1; got {runs}")
    spread = spread or Spread()
    base = freeze_nominal(base)
    rng = np.random.default_rng(seed)
    friction = base.axis.friction
    mu_lo, mu_hi = spread.mu or (friction.mu_bounds.low, friction.mu_bounds.high)
    nu_lo, nu_hi = spread.nu or (friction.nu_bounds.low, friction.nu_bounds.high)
    for name, (lo, hi), bounds in (("mu", (mu_lo, mu_hi), friction.mu_bounds),
                                   ("nu", (nu_lo, nu_hi), friction.nu_bounds)):
        if not bounds.low <= lo <= hi <= bounds.high:
            raise ValueError(f"{name} range [{lo:g}, {hi:g}] must lie within the axis's "
                             f"{name}_bounds [{bounds.low:g}, {bounds.high:g}]")
    mu = rng.uniform(mu_lo, mu_hi, runs)
    nu = rng.uniform(nu_lo, nu_hi, runs)
    inertia = base.axis.motor.inertia * (1 + rng.uniform(-spread.inertia, spread.inertia, runs))
    dist_scale = 1 + rng.uniform(-spread.disturbance, spread.disturbance, runs)
    seeds = rng.integers(0, SEED_LIMIT, (runs, 2))
    cases = []
    for i in range(runs):
        values = {"axis.friction.mu": float(mu[i]), "axis.friction.nu": float(nu[i]),
                  "axis.motor.inertia": float(inertia[i])}
        values |= _disturbance_values(base, float(dist_scale[i]))
        if spread.reseed_noise:
            if base.disturbance.noise is not None:
                values["disturbance.noise.seed"] = int(seeds[i, 0])
            values["rig.seed"] = int(seeds[i, 1])
        cases.append(Case(with_values(base, values), values))
    return cases


def _disturbance_values(base: Scenario, scale: float) -> dict[str, float]:
    dist = base.disturbance
    values = {"disturbance.constant": dist.constant * scale}
    for j, sine in enumerate(dist.sines):
        values[f"disturbance.sines.{j}.amplitude"] = sine.amplitude * scale
    return values
