"""Finite-time bounds of the NFTSM controller (docs/model.md §4, corrected paper eq. 47–49).

Sliding phase: on s = 0 the error obeys e1' = −sgn(e1) ((|e1| + k1|e1|^φ1)/k2)^(1/φ2),
and reaches 0 in the closed-form time of :func:`sliding_time` (``scipy.special.hyp2f1``);
:func:`sliding_time_quadrature` integrates the same dynamics with ``scipy.integrate.quad``.

Reaching phase: with Vs = s²/2, Vs' ≤ −√2 k3 ρ Vs^½ − 2 k4 ρ Vs, and Lemma 1 (θ = ½)
bounds the time to s = 0 by :func:`reaching_time_bound` — but only where ρ(e2) ≥ ρmin > 0
along the trajectory. ρ = k2 φ2 |e2|^(φ2−1) vanishes at e2 = 0, so ρmin is an assumption
about the run, to be checked on it (:func:`rho`), and the measured reaching time
(:func:`first_time_within` on the logged s) reported next to the bound.
"""

from __future__ import annotations

import math

import numpy as np
from scipy.integrate import quad
from scipy.special import hyp2f1


def _positive(**values: float) -> None:
    for name, value in values.items():
        if not (math.isfinite(value) and value > 0):
            raise ValueError(f"{name} must be a finite number > 0; got {value}")


def _finite(what: str, compute, **inputs: float) -> float:
    """``compute()`` as a float, or a one-line ValueError naming the inputs when it is not
    finite (overflow of intermediate powers, hyp2f1 out of range)."""
    try:
        with np.errstate(all="ignore"):
            value = float(compute())
    except (OverflowError, ZeroDivisionError):
        value = math.inf
    if not math.isfinite(value):
        given = ", ".join(f"{name} = {v:g}" for name, v in inputs.items())
        raise ValueError(f"{what} is not a finite number for {given}: the inputs are beyond "
                         "the range this bound can be computed in floating point")
    return value


def check_surface(k1: float, k2: float, phi1: float, phi2: float) -> None:
    """The surface's theory ranges (docs/model.md §2): k1, k2 > 0, 1 < φ2 < 2, φ1 > φ2."""
    _positive(k1=k1, k2=k2)
    if not 1.0 < phi2 < 2.0:
        raise ValueError(f"phi2 must lie in (1, 2); got {phi2}")
    if not (math.isfinite(phi1) and phi1 > phi2):
        raise ValueError(f"phi1 must be finite and exceed phi2 = {phi2}; got {phi1}")


def _primitive(k1: float, k2: float, phi1: float, phi2: float, e: float) -> float:
    """Time from |e1| = e to 0 on s = 0 (docs/model.md §4 closed form)."""
    if e == 0.0:
        return 0.0
    beta = (phi2 - 1.0) / ((phi1 - 1.0) * phi2)
    prefactor = phi2 * k2 ** (1.0 / phi2) * e ** (1.0 - 1.0 / phi2) / (phi2 - 1.0)
    return prefactor * hyp2f1(1.0 / phi2, beta, 1.0 + beta, -k1 * e ** (phi1 - 1.0))


def _error_range(e1_0: float, e1_end: float) -> tuple[float, float]:
    if not math.isfinite(e1_0):
        raise ValueError(f"e1_0 must be finite; got {e1_0}")
    start = abs(e1_0)
    if not 0.0 <= e1_end <= start:
        raise ValueError(f"e1_end must lie in [0, |e1_0|] = [0, {start:g}] rad; got {e1_end}")
    return start, e1_end


def sliding_time(k1: float, k2: float, phi1: float, phi2: float, e1_0: float,
                 e1_end: float = 0.0) -> float:
    """Time (s) on s = 0 for |e1| to fall from |e1_0| to ``e1_end`` (rad), docs/model.md §4:

    Ts = φ2 k2^(1/φ2) |e1|^(1−1/φ2)/(φ2 − 1) · 2F1(1/φ2, β; 1 + β; −k1|e1|^(φ1−1)),
    β = (φ2 − 1)/((φ1 − 1) φ2), taken between the two errors (``e1_end = 0``: to rest).
    """
    check_surface(k1, k2, phi1, phi2)
    start, end = _error_range(e1_0, e1_end)
    return _finite("the sliding time",
                   lambda: _primitive(k1, k2, phi1, phi2, start)
                   - _primitive(k1, k2, phi1, phi2, end),
                   k1=k1, k2=k2, phi1=phi1, phi2=phi2, e1_0=e1_0)


def sliding_time_quadrature(k1: float, k2: float, phi1: float, phi2: float, e1_0: float,
                            e1_end: float = 0.0) -> float:
    """:func:`sliding_time` by quadrature of dt = de / ((e + k1 e^φ1)/k2)^(1/φ2), as
    ∫₀^|e1_0| − ∫₀^e1_end; the integrable e^(−1/φ2) singularity at 0 is QUADPACK's
    ``alg`` weight."""
    check_surface(k1, k2, phi1, phi2)
    start, end = _error_range(e1_0, e1_end)

    def regular_part(e: float) -> float:
        return k2 ** (1.0 / phi2) * (1.0 + k1 * e ** (phi1 - 1.0)) ** (-1.0 / phi2)

    def from_rest(e: float) -> float:
        if e == 0.0:
            return 0.0
        return quad(regular_part, 0.0, e, weight="alg", wvar=(-1.0 / phi2, 0.0),
                    epsabs=0.0, epsrel=1e-12, limit=200)[0]

    return from_rest(start) - from_rest(end)


def reaching_time_bound(k3: float, k4: float, s0: float, rho_min: float) -> float:
    """Upper bound (s) on the time to reach s = 0 from s(0) = ``s0`` (docs/model.md §4, Lemma 1):

    Tr ≤ (2/τ1) ln((τ1 Vs(0)^½ + τ2)/τ2),  Vs(0) = s0²/2, τ1 = 2 k4 ρmin, τ2 = √2 k3 ρmin.

    Valid only while ρ(e2) ≥ ``rho_min`` > 0 along the trajectory.
    """
    _positive(k3=k3, k4=k4, rho_min=rho_min)
    if not math.isfinite(s0):
        raise ValueError(f"s0 must be finite; got {s0}")
    tau1, tau2 = 2.0 * k4 * rho_min, math.sqrt(2.0) * k3 * rho_min

    def bound() -> float:
        # (2/τ1) ln(1 + τ1 x) written as 2x · ln(1 + y)/y, y = τ1 x: finite as τ1 → 0
        x = abs(s0) / math.sqrt(2.0) / tau2
        y = tau1 * x
        return 2.0 * x * (math.log1p(y) / y if y > 0 else 1.0)

    return _finite("the reaching-time bound", bound, k3=k3, k4=k4, s0=s0, rho_min=rho_min)


def rho(e2: np.ndarray | float, k2: float, phi2: float) -> np.ndarray | float:
    """ρ(e2) = k2 φ2 |e2|^(φ2−1) (docs/model.md §2): the factor in every s-driven rate."""
    return k2 * phi2 * np.abs(e2) ** (phi2 - 1.0)


def first_time_within(t: np.ndarray, x: np.ndarray, threshold: float) -> float:
    """First time |x| ≤ ``threshold``, linearly interpolated between samples.

    The measured counterpart of the bounds: reaching time from the logged s, sliding
    time from the logged e1. Raises ``ValueError`` if |x| never gets that small.
    """
    _positive(threshold=threshold)
    size = np.abs(np.asarray(x, dtype=float))
    inside = np.flatnonzero(size <= threshold)
    if inside.size == 0:
        raise ValueError(f"|x| never falls to {threshold:g} (smallest: {size.min():.3g})")
    i = int(inside[0])
    if i == 0:
        return float(t[0])
    frac = (size[i - 1] - threshold) / (size[i - 1] - size[i])
    return float(t[i - 1] + frac * (t[i] - t[i - 1]))
