"""First-harmonic extraction by least squares over whole periods (docs/frequency.md §2).

The output over a window of whole periods of the input sin(2π f t) is fitted by

    y(t) ≈ a sin(2π f t) + b cos(2π f t) + c + d (t − t̄)

(scipy.linalg.lstsq). The phasor Y = a + j b is the first harmonic relative to the input's
phase; c and d absorb a bias (the operating point) and a drift (presliding creep, slow
adaptation), which are neither response nor distortion. Without d a drift leaks into Y
(t − t̄ is not orthogonal to sin over whole periods): on the rig NFTSM loop at 0.1 N m
the creep moved |Y| by 2 dB. The price: higher harmonics, orthogonal to sin, cos and 1
over whole periods but not to t − t̄, leak into Y at second order, 5e-4 of |Y| for a
3rd harmonic of a quarter of the fundamental over 10 periods (tests/test_freqresp.py).
The distortion is the fraction of the AC energy (y − c − d(t − t̄)) the first harmonic
leaves unexplained: 0 for a linear loop, towards 1 when the response is mostly other
frequencies.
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
    centred = t - t.mean()
    basis = np.column_stack([np.sin(w * t), np.cos(w * t), np.ones_like(t), centred])
    coef, *_ = lstsq(basis, y)
    a, b, c, d = coef
    residual = y - basis @ coef
    ac = y - c - d * centred
    ac_energy = float(ac @ ac)
    residual_energy = float(residual @ residual)
    distortion = residual_energy / ac_energy if ac_energy > 0 else 0.0
    dof = max(t.size - 4, 1)
    standard_error = math.sqrt(2.0 * residual_energy / dof / t.size)
    return Harmonic(complex(a, b), standard_error, min(1.0, distortion))
