"""Dynamic friction identification from a presliding test: σ0, σ1 (docs/model.md §5, eq. 11–15).

First guess: σ0' = ΔT/Δθ (eq. 11), taken as the inverse least-squares slope of angle on
torque over the record (the errors are in the angle, so the angle is the regressand);
σ1' = 2√(σ0' J) − σ2 (eq. 12, the axis inertia J in place of the mass M).

Refinement (eq. 13–15): the measured angle is compared with the open-loop LuGre model
(``eots.model.open_loop``) driven by the recorded torque, starting at rest in equilibrium
(z = T(0)/σ0); the angle offset is the least-squares one for each candidate. The
objective is I = c1·mean(ê²) + c2·max|ê| with ê = e/span(θ): eq. 15 with its weights
rescaled by N and by the angle span so that the defaults do not depend on units or
record length. It is minimised over (ln σ0, ln σ1) by Nelder–Mead: derivative-free,
because the max term is not differentiable; in logarithms, because the first guess of σ1
(critical damping) can be an order of magnitude high. That guess lies on a plateau (the
response of an overdamped bristle hardly depends on σ1), so the search starts from the
best of a log-spaced scan of σ1 at σ0'.

Standard errors: Gauss–Newton at the optimum, s²(AᵀA)⁻¹ with A = ∂θ/∂(σ0, σ1, offset)
by finite differences and s² = Σe²/(N − 3), inflated by (1 + ρ)/(1 − ρ) for the lag-one
correlation ρ of the residuals (quantisation makes them a staircase, far from white).

Reliability (``eots.identify.reliability``): a span below ``MIN_COUNTS`` encoder steps,
a bound or a wide spread, an RMS residual far above the sensor's noise floor
√(q²/12 + noise²), or an ill-conditioned ∂θ/∂(σ0, σ1) mark σ0, σ1 unreliable.
"""

from __future__ import annotations

import math
import warnings
from typing import Self

import numpy as np
from scipy.optimize import approx_fprime, minimize

from eots.config.plant import Axis
from eots.identify import reliability
from eots.identify.diagnostics import (
    UNDETERMINED,
    BreakawayWarning,
    IdentificationError,
    PreslidingResolutionWarning,
    UndeterminedWarning,
)
from eots.identify.io import too_long
from eots.identify.validation import ARRAYS, PRESLIDING_PARAMETERS, Where, check_presliding
from eots.model.axis import plant_vector
from eots.model.open_loop import run_open_loop, torque_driven
from eots.model.records import with_fields

PARAMETERS = ("sigma0", "sigma1")
UNITS = {"sigma0": "N*m/rad", "sigma1": "N*m*s/rad"}
#: Fewer encoder counts than this across the record: presliding is below the resolution.
MIN_COUNTS = 4
#: Longest record fitted by default: each of the ~100 model runs of a fit integrates every
#: sample, ~0.2 ms per sample in all on a 2-core machine, so 100 000 samples take ~20 s
#: (docs/identification.md, "Record length"); longer records are refused, not cut.
MAX_SAMPLES = 100_000
#: Search box around the first guess, as factors: σ0' / 10 … 10 σ0', σ1 ∈ [1e-4, 10]·2√(σ0'J).
SIGMA0_RANGE, SIGMA1_RANGE = 10.0, (1e-4, 10.0)
#: Start scan of σ1 (factors of 2√(σ0'J), number of points).
SIGMA1_SCAN = (1e-3, 2.0, 12)


def encoder_step(angle: np.ndarray) -> float | None:
    """The quantisation step of a recorded angle (smallest gap between distinct values),
    or None when the values are not on a grid (gaps much finer than the span)."""
    levels = np.unique(angle)
    if levels.size < 2:
        return None
    step = float(np.min(np.diff(levels)))
    return step if step > 1e-6 * (levels[-1] - levels[0]) else None


class PreslidingFit:
    """Fit σ0, σ1 of ``axis``'s LuGre model to a presliding record (time, torque, angle).

    ``axis`` supplies J and the static parameters Fc, Fs, ωs, σ2 (identify those first);
    its σ0, σ1 are not used. ``resolution`` is the encoder step in rad (default: read
    from the data). Learned: ``params_``, ``stderr_`` (dicts keyed by ``PARAMETERS``),
    ``initial_guess_`` (eq. 11–12), ``offset_`` (rad), ``residuals_``, ``rms_`` (rad),
    ``objective_``, ``nfev_``, ``resolution_``, ``counts_`` (angle span in encoder steps),
    ``residual_correlation_``, ``undetermined_``, ``noise_floor_`` (rad, None when neither
    the encoder step nor ``angle_noise`` is known), ``reliability_`` (parameter → reasons
    against it), ``axis_`` (``axis`` with the fitted σ0, σ1). ``angle_noise`` (rad) is the
    angle noise before quantisation, for the noise floor (default 0). A record longer than
    ``max_samples`` (None: no limit) is refused.
    """

    def __init__(self, axis: Axis, *, c1: float = 1.0, c2: float = 0.0, substeps: int = 4,
                 resolution: float | None = None, angle_noise: float = 0.0,
                 max_samples: int | None = MAX_SAMPLES) -> None:
        if c1 < 0 or c2 < 0 or c1 + c2 == 0:
            raise ValueError(f"weights c1, c2 must be ≥ 0 and not both 0; got {c1}, {c2}")
        if substeps < 1:
            raise ValueError(f"substeps must be ≥ 1; got {substeps}")
        if resolution is not None and not resolution > 0:
            raise ValueError(f"resolution must be > 0 rad; got {resolution}")
        if not angle_noise >= 0:
            raise ValueError(f"angle_noise must be ≥ 0 rad; got {angle_noise}")
        self.axis, self.c1, self.c2 = axis, c1, c2
        if max_samples is not None and max_samples < PRESLIDING_PARAMETERS + 1:
            raise ValueError(f"max_samples must be ≥ {PRESLIDING_PARAMETERS + 1}; got "
                             f"{max_samples}")
        self.substeps, self.resolution, self.angle_noise = substeps, resolution, angle_noise
        self.max_samples = max_samples
        self._plant = torque_driven(plant_vector(axis, nominal=True))

    def simulate(self, time, torque, sigma0: float, sigma1: float,
                 initial_angle: float = 0.0) -> np.ndarray:
        """Model angle (rad) under ``torque`` held between samples, from rest at T(0)."""
        plant = with_fields(self._plant, sigma0=sigma0, sigma1=sigma1)
        time, torque = np.asarray(time, dtype=float), np.asarray(torque, dtype=float)
        start = np.array([initial_angle, 0.0, torque[0] / sigma0])
        return run_open_loop(plant, time, torque, start, self.substeps)[:, 0]

    def fit(self, time, torque, angle, *, where: Where = ARRAYS) -> Self:
        """Fit σ0, σ1 to the record; returns self."""
        time, torque, angle = check_presliding(time, torque, angle, where)
        if self.max_samples is not None and time.size > self.max_samples:
            raise IdentificationError(f"{where.source}: {time.size} samples; "
                                      f"{too_long(self.max_samples)}")
        self._check_sensor(angle, torque, where)
        if np.ptp(angle) == 0.0:
            raise IdentificationError(
                f"{where.column('angle')}: the angle never changes ({angle[0]:.9g} throughout): "
                "no presliding motion is visible; it lies below the sensor resolution")
        guess = self._first_guess(torque, angle, where)
        self.initial_guess_ = dict(zip(PARAMETERS, guess, strict=True))
        critical = 2.0 * math.sqrt(guess[0] * self.axis.motor.inertia)
        lower = np.log([guess[0] / SIGMA0_RANGE, SIGMA1_RANGE[0] * critical])
        upper = np.log([guess[0] * SIGMA0_RANGE, SIGMA1_RANGE[1] * critical])
        span = float(np.ptp(angle))

        def residuals(u: np.ndarray) -> np.ndarray:
            model = self.simulate(time, torque, math.exp(u[0]), math.exp(u[1]))
            e = angle - model
            return e - e.mean()

        def objective(u: np.ndarray) -> float:
            e = residuals(u) / span
            if not np.all(np.isfinite(e)):
                return math.inf
            return self.c1 * float(np.mean(e * e)) + self.c2 * float(np.max(np.abs(e)))

        # the objective is flat for overdamped σ1, where eq. 12's guess lies: start from the
        # best of a log-spaced scan of σ1 at σ0' instead
        scan = np.log(guess[0]), np.log(critical * np.geomspace(*SIGMA1_SCAN))
        start = min(scan[1], key=lambda v: objective(np.array([scan[0], v])))
        u0 = np.clip([scan[0], start], lower, upper)
        step = np.where(u0 + math.log(2.0) <= upper, math.log(2.0), -math.log(2.0))
        simplex = np.vstack([u0, u0 + np.diag(step)])  # factors of 2 in σ0 and in σ1
        result = minimize(objective, u0, method="Nelder-Mead", bounds=list(zip(lower, upper,
                                                                             strict=True)),
                          options={"initial_simplex": simplex,
                                   "xatol": 1e-4, "fatol": 1e-12, "maxfev": 800})
        if not np.isfinite(result.fun):
            raise IdentificationError(f"{where.source}: the presliding model diverged for every "
                                      "candidate σ0, σ1")
        u = result.x
        self.params_ = {"sigma0": math.exp(u[0]), "sigma1": math.exp(u[1])}
        self.residuals_ = residuals(u)
        self.offset_ = float(np.mean(angle - self.simulate(time, torque, *self.params_.values())))
        self.rms_ = float(np.sqrt(np.mean(self.residuals_ ** 2)))
        self.objective_, self.nfev_ = float(result.fun), int(result.nfev)
        self.stderr_ = self._stderr(u, residuals, time.size)
        self.axis_ = self.axis.with_friction(**self.params_)
        self.undetermined_ = [
            name for name, x, lo, hi in zip(PARAMETERS, u, lower, upper, strict=True)
            if min(x - lo, hi - x) < 1e-3
            or not self.stderr_[name] <= UNDETERMINED * self.params_[name]]
        if self.undetermined_:
            warnings.warn(
                f"presliding fit: {', '.join(self.undetermined_)} ended on its search bound (a "
                f"factor around the eq. 11–12 guess) or has a standard error above "
                f"{UNDETERMINED:.0%} of its value; the data does not determine it",
                UndeterminedWarning, stacklevel=2)
        self.reliability_ = self._reliability(u, lower, upper)
        return self

    def _reliability(self, u: np.ndarray, lower: np.ndarray, upper: np.ndarray
                     ) -> reliability.Reliability:
        values = np.array([self.params_[n] for n in PARAMETERS])
        stderr = np.array([self.stderr_[n] for n in PARAMETERS])
        resolution: reliability.Reliability = {n: [] for n in PARAMETERS}
        if self.counts_ is not None and self.counts_ < MIN_COUNTS:
            for name in PARAMETERS:
                resolution[name].append(
                    f"presliding below the sensor resolution: the angle spans "
                    f"{self.counts_:.0f} encoder step(s), fewer than {MIN_COUNTS}")
        quantisation = self.resolution_ / math.sqrt(12.0) if self.resolution_ else 0.0
        floor = math.hypot(quantisation, self.angle_noise)
        self.noise_floor_ = floor if floor > 0 else None
        source = (f"encoder step {math.degrees(self.resolution_ or 0.0):.3g}° / √12 and "
                  f"{math.degrees(self.angle_noise):.3g}° noise")
        return reliability.merge(
            resolution,
            reliability.spread(PARAMETERS, values, stderr,
                               np.minimum(u - lower, upper - u) < 1e-3),
            reliability.misfit(PARAMETERS, self.rms_, floor, "rad", source),
            reliability.ill_conditioned(PARAMETERS, self.jacobian_, values))

    def predict(self, time, torque, initial_angle: float | None = None) -> np.ndarray:
        """The fitted model's angle (rad); ``initial_angle`` defaults to the fitted offset."""
        start = self.offset_ if initial_angle is None else initial_angle
        return self.simulate(time, torque, self.params_["sigma0"], self.params_["sigma1"], start)

    def _check_sensor(self, angle: np.ndarray, torque: np.ndarray, where: Where) -> None:
        span = float(np.ptp(angle))
        step = self.resolution if self.resolution is not None else encoder_step(angle)
        self.resolution_ = step
        self.counts_ = span / step if step else (0.0 if span == 0.0 else None)
        if self.counts_ is not None and self.counts_ < MIN_COUNTS:
            of = f" of {step:.3g} rad ({math.degrees(step):.3g}°)" if step else ""
            warnings.warn(
                f"{where.source}: the presliding angle spans {self.counts_:.0f} encoder step(s)"
                f"{of}: presliding lies below the sensor resolution; σ0 and σ1 are not reliably "
                "identifiable", PreslidingResolutionWarning, stacklevel=3)
        f = self.axis.friction
        reference = min(f.coulomb, f.stiction)
        peak = float(np.max(np.abs(torque)))
        if peak >= reference:
            warnings.warn(
                f"{where.source}: the torque reaches {peak:.3g} N m ≥ min(Fc, Fs) = "
                f"{reference:.3g} N m, so the axis may slide; the fit still uses the full "
                "LuGre model, but eq. 11 assumes presliding", BreakawayWarning, stacklevel=3)

    def _first_guess(self, torque: np.ndarray, angle: np.ndarray, where: Where) -> np.ndarray:
        slope = np.polyfit(torque, angle, 1)[0]
        if not slope > 0:
            raise IdentificationError(
                f"{where.column('angle')}: the angle does not increase with the torque (slope "
                f"{slope:.3g} rad/(N m)); check the sign convention of the data")
        sigma0 = 1.0 / slope
        critical = 2.0 * math.sqrt(sigma0 * self.axis.motor.inertia)
        sigma1 = critical - self.axis.friction.sigma2
        return np.array([sigma0, sigma1 if sigma1 > 0 else 0.5 * critical])

    def _stderr(self, u: np.ndarray, residuals, n: int) -> dict[str, float]:
        e = residuals(u)
        # ∂e/∂ln σ; e is centred, so the offset column is already projected out
        jac = approx_fprime(u, residuals, 1e-4)
        a = -jac / np.exp(u)  # ∂θ/∂σ
        self.jacobian_ = a
        s2 = float(e @ e) / max(n - 3, 1)
        rho = float(np.clip(np.corrcoef(e[:-1], e[1:])[0, 1], 0.0, 0.99))
        self.residual_correlation_ = rho
        cov = s2 * (1 + rho) / (1 - rho) * np.linalg.pinv(a.T @ a)
        return dict(zip(PARAMETERS, map(float, np.sqrt(np.abs(np.diag(cov)))), strict=True))
