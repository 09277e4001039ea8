"""First-harmonic extraction by least squares over whole periods (docs/frequency.md §2).

The output over a window of whole periods of the input sin(2π f t) is fitted by

    y(t) ≈ a sin(2π f t) + b cos(2π f t) + c

(scipy.linalg.lstsq). The phasor Y = a + j b is the first harmonic relative to the input's
phase; c absorbs a bias (the operating point). Over whole periods the regressors are
orthogonal to every other harmonic, so harmonics do not leak into Y (a drift regressor
would make them leak; a drift is instead caught by the settle rule's two windows).
The distortion is the fraction of the AC energy (y − c) the first harmonic leaves
unexplained: 0 for a linear loop, towards 1 when the response is mostly other frequencies.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from scipy.linalg import lstsq


@dataclass(frozen=True)
class Harmonic:
    """A first-harmonic fit: ``phasor`` (output units per unit input sine), its standard
    error, and the fraction of AC energy outside the first harmonic."""

    phasor: complex
    standard_error: float
    distortion: float


def first_harmonic(t: np.ndarray, y: np.ndarray, frequency: float) -> Harmonic:
    """Fit the first harmonic of ``y(t)`` at ``frequency`` (Hz), see the module docstring.

    ``standard_error`` is the LSQ standard error of |Y| treating the residual as white
    noise: a scale for what two windows' phasors may differ by.
    """
    if t.size < 8:
        raise ValueError(f"a harmonic fit needs at least 8 samples; got {t.size}")
    w = 2 * math.pi * frequency
    basis = np.column_stack([np.sin(w * t), np.cos(w * t), np.ones_like(t)])
    coef, *_ = lstsq(basis, y)
    a, b, c = coef
    residual = y - basis @ coef
    ac = y - c
    ac_energy = float(ac @ ac)
    residual_energy = float(residual @ residual)
    distortion = residual_energy / ac_energy if ac_energy > 0 else 0.0
    dof = max(t.size - 3, 1)
    standard_error = math.sqrt(2.0 * residual_energy / dof / t.size)
    return Harmonic(complex(a, b), standard_error, min(1.0, distortion))
