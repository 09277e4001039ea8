"""Static friction identification: the Stribeck curve of eq. 7 fitted to {ωj, Tmj}
(docs/model.md §5).

Bounded nonlinear least squares of eq. 9–10: ``scipy.optimize.curve_fit`` with bounds,
which runs ``least_squares`` (trust-region reflective) on the residuals
e_j = T_mj − F_ss(X_s, ω_j) with the analytic Jacobian below, and returns
pcov = s² (JᵀJ)⁻¹ from the Jacobian at the optimum and the residual variance
s² = Σe²/(N − 4). Standard errors are √diag(pcov).
"""

from __future__ import annotations

import math
import warnings
from typing import Self

import numpy as np
from scipy.optimize import curve_fit

from eots.identify.diagnostics import UNDETERMINED, IdentificationError, UndeterminedWarning
from eots.identify.validation import ARRAYS, Where, check_static
from eots.model.friction import steady_state_friction

PARAMETERS = ("Fc", "Fs", "omega_s", "sigma2")
UNITS = {"Fc": "N*m", "Fs": "N*m", "omega_s": "rad/s", "sigma2": "N*m*s/rad"}
#: The eots.config.plant.Friction field of each parameter.
FRICTION_FIELDS = {"Fc": "coulomb", "Fs": "stiction", "omega_s": "stribeck_velocity",
                   "sigma2": "sigma2"}


def stribeck_jacobian(omega: np.ndarray, fc: float, fs: float, omega_s: float,
                      sigma2: float) -> np.ndarray:
    """∂F_ss/∂(Fc, Fs, ωs, σ2) of eq. 7, one row per speed."""
    sign = np.sign(omega)
    r2 = (omega / omega_s) ** 2
    decay = np.exp(-r2)
    return np.column_stack([(1.0 - decay) * sign, decay * sign,
                            (fs - fc) * sign * decay * 2.0 * r2 / omega_s, omega])


def _first_guess(speed: np.ndarray, level: np.ndarray) -> np.ndarray:
    """[Fc, Fs, ωs, σ2] from |ω|, |T|: a line through the faster half, the slowest level, and
    the speed where the excess over the line falls to 1/e of Fs − Fc."""
    order = np.argsort(speed)
    speed, level = speed[order], level[order]
    fast = speed >= np.median(speed)
    sigma2, fc = np.polyfit(speed[fast], level[fast], 1)
    sigma2, fc = max(sigma2, 0.0), max(fc, 1e-3 * np.max(level))
    fs = max(level[0] - sigma2 * speed[0], fc)
    excess = level - fc - sigma2 * speed
    below = np.flatnonzero(excess < (fs - fc) / math.e)
    has_dip = fs > 1.02 * fc and below.size > 0
    omega_s = speed[below[0]] if has_dip else math.sqrt(speed[0] * speed[-1])
    return np.array([fc, fs, omega_s, sigma2])


class StaticFrictionFit:
    """Fit [Fc, Fs, ωs, σ2] (eq. 8) of F_ss(ω) (eq. 7) to steady (velocity, torque) pairs.

    ``direction``: ``"both"`` fits one odd curve to both directions; ``"positive"`` or
    ``"negative"`` fits that side only (|ω|, |T|); ``"each"`` fits both sides together
    *and* each side alone (``directions_``), to show asymmetry. Learned attributes:
    ``params_``, ``stderr_`` (dicts keyed by ``PARAMETERS``, SI), ``residuals_`` (N m, in
    the order of the data used), ``rms_``, ``n_``, ``undetermined_`` (parameters on a bound or
    with a relative standard error above ``UNDETERMINED``), ``directions_`` (``"each"`` only).
    """

    def __init__(self, direction: str = "both") -> None:
        self.direction = direction

    def fit(self, velocity, torque, *, where: Where = ARRAYS) -> Self:
        """Fit to ``velocity`` (rad/s, nonzero) and ``torque`` (N m); returns self."""
        velocity, torque = check_static(velocity, torque, self.direction, where)
        if self.direction in ("positive", "negative"):
            keep = velocity > 0 if self.direction == "positive" else velocity < 0
            velocity, torque = np.abs(velocity[keep]), np.abs(torque[keep])
        self._solve(velocity, torque)
        if self.direction == "each":
            self.directions_ = {side: StaticFrictionFit(side).fit(velocity, torque, where=where)
                                for side in ("positive", "negative")}
        return self

    def _solve(self, velocity: np.ndarray, torque: np.ndarray) -> None:
        speed = np.abs(velocity)
        level = torque * np.sign(velocity)
        if np.median(level) <= 0:
            raise IdentificationError(
                "the torque does not oppose the motion (its median times sgn(ω) is "
                f"{np.median(level):.3g} N m); check the sign convention of the data")
        p0 = _first_guess(speed, level)
        lower = np.array([0.0, 0.0, 1e-2 * speed.min(), 0.0])
        upper = np.array([np.inf, np.inf, speed.max(), np.inf])
        p0 = np.clip(p0, lower, upper)
        try:
            popt, pcov = curve_fit(
                lambda w, *p: steady_state_friction(w, *p), velocity, torque, p0=p0,
                bounds=(lower, upper), jac=lambda w, *p: stribeck_jacobian(w, *p),
                x_scale="jac", method="trf")
        except (RuntimeError, ValueError) as exc:
            raise IdentificationError(f"the Stribeck fit did not converge ({exc})") from None
        self.params_ = dict(zip(PARAMETERS, map(float, popt), strict=True))
        self.stderr_ = dict(zip(PARAMETERS, map(float, np.sqrt(np.abs(np.diag(pcov)))),
                                strict=True))
        self.residuals_ = torque - self.predict(velocity)
        self.rms_ = float(np.sqrt(np.mean(self.residuals_ ** 2)))
        self.n_ = int(velocity.size)
        scale = 1e-6 * np.maximum(np.abs(popt), np.abs(p0))
        loose = (popt - lower <= scale) | (upper - popt <= scale) | \
            ~(np.sqrt(np.abs(np.diag(pcov))) <= UNDETERMINED * np.abs(popt))
        self.undetermined_ = [name for name, bad in zip(PARAMETERS, loose, strict=True) if bad]
        if self.undetermined_:
            warnings.warn(
                f"static fit: {', '.join(self.undetermined_)} ended on a bound or has a standard "
                f"error above {UNDETERMINED:.0%} of its value; the data does not determine it "
                "(does the speed range span the Stribeck region?)",
                UndeterminedWarning, stacklevel=3)

    def friction_fields(self) -> dict[str, float]:
        """The fitted values keyed by ``Friction`` field, for ``Axis.with_friction``."""
        return {FRICTION_FIELDS[name]: value for name, value in self.params_.items()}

    def predict(self, velocity) -> np.ndarray:
        """F_ss(ω) of eq. 7 with the fitted parameters (N m)."""
        p = self.params_
        return steady_state_friction(np.asarray(velocity, dtype=float), p["Fc"], p["Fs"],
                                     p["omega_s"], p["sigma2"])
