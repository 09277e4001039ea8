"""Static friction identification: the Stribeck curve of eq. 7 fitted to {ωj, Tmj}
(docs/model.md §5).

Bounded nonlinear least squares of eq. 9–10: ``scipy.optimize.curve_fit`` with bounds,
which runs ``least_squares`` (trust-region reflective) on the residuals
e_j = T_mj − F_ss(X_s, ω_j) with the analytic Jacobian below, and returns
pcov = s² (JᵀJ)⁻¹ from the Jacobian at the optimum and the residual variance
s² = Σe²/(N − 4). Standard errors are √diag(pcov). Each parameter gets a reliability verdict
(``eots.identify.reliability``): on a bound or widely spread, a misfit above the torque
noise floor, an ill-conditioned Jacobian, or (``flag_rows``) resting on runs the test
flagged.
"""

from __future__ import annotations

import math
import warnings
from typing import Self

import numpy as np
from scipy.optimize import curve_fit

from eots.identify import reliability
from eots.identify.diagnostics import UNDETERMINED, IdentificationError, UndeterminedWarning
from eots.identify.validation import ARRAYS, Where, check_static
from eots.model.friction import steady_state_friction

PARAMETERS = ("Fc", "Fs", "omega_s", "sigma2")
UNITS = {"Fc": "N*m", "Fs": "N*m", "omega_s": "rad/s", "sigma2": "N*m*s/rad"}
#: The eots.config.plant.Friction field of each parameter.
FRICTION_FIELDS = {"Fc": "coulomb", "Fs": "stiction", "omega_s": "stribeck_velocity",
                   "sigma2": "sigma2"}
#: Default noise floor of a steady torque: this fraction of the median |T| (a typical
#: repeatability of constant-speed tests); ``torque_noise`` states a measured one.
DEFAULT_NOISE_FLOOR = 0.01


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
    *and* each side alone (``directions_``), to show asymmetry. ``torque_noise`` (N m) is
    the standard deviation of one measured steady torque (default ``DEFAULT_NOISE_FLOOR``
    of the median |T|). Learned attributes: ``params_``, ``stderr_`` (dicts keyed by
    ``PARAMETERS``, SI), ``residuals_`` (N m, in the order of the data used), ``rms_``,
    ``n_``, ``undetermined_`` (parameters on a bound or with a relative standard error above
    ``UNDETERMINED``), ``noise_floor_`` (N m), ``jacobian_`` (at the optimum, one row per
    point used), ``reliability_`` (parameter → reasons against it, empty when reliable),
    ``directions_`` (``"each"`` only).
    """

    def __init__(self, direction: str = "both", *, torque_noise: float | None = None) -> None:
        if torque_noise is not None and not torque_noise > 0:
            raise ValueError(f"torque_noise must be > 0 N m; got {torque_noise}")
        self.direction, self.torque_noise = direction, torque_noise

    def fit(self, velocity, torque, *, where: Where = ARRAYS) -> Self:
        """Fit to ``velocity`` (rad/s, nonzero) and ``torque`` (N m); returns self."""
        velocity, torque = check_static(velocity, torque, self.direction, where)
        self._rows = np.ones(velocity.size, dtype=bool)
        if self.direction in ("positive", "negative"):
            self._rows = velocity > 0 if self.direction == "positive" else velocity < 0
            velocity, torque = np.abs(velocity[self._rows]), np.abs(torque[self._rows])
        self._solve(velocity, torque)
        if self.direction == "each":
            self.directions_ = {side: StaticFrictionFit(side, torque_noise=self.torque_noise)
                                .fit(velocity, torque, where=where)
                                for side in ("positive", "negative")}
        return self

    def flag_rows(self, flagged, condition: str) -> Self:
        """Mark parameters that rest on the ``flagged`` rows of the data (a boolean mask over
        the rows passed to ``fit``) as unreliable, the reason ending in ``condition``."""
        flagged = np.asarray(flagged, dtype=bool)
        values = np.array([self.params_[n] for n in PARAMETERS])
        self.reliability_ = reliability.merge(self.reliability_, reliability.leaning_on(
            PARAMETERS, self.jacobian_, values, flagged[self._rows], condition))
        for side in getattr(self, "directions_", {}).values():
            side.flag_rows(flagged, condition)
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
        self.jacobian_ = stribeck_jacobian(velocity, *popt)
        self.noise_floor_, source = (
            (self.torque_noise, "stated torque noise") if self.torque_noise is not None else
            (DEFAULT_NOISE_FLOOR * float(np.median(np.abs(torque))),
             f"the default, {DEFAULT_NOISE_FLOOR:.0%} of the median |T|"))
        self.reliability_ = reliability.merge(
            reliability.spread(PARAMETERS, popt, np.sqrt(np.abs(np.diag(pcov))),
                               (popt - lower <= scale) | (upper - popt <= scale)),
            reliability.misfit(PARAMETERS, self.rms_, self.noise_floor_, "N m", source),
            reliability.ill_conditioned(PARAMETERS, self.jacobian_, popt))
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
