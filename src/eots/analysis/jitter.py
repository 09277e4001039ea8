"""Jitter, drift and exposure jitter of the LOS error (issue 21 item 2; docs/gimbal.md §7).

Pure functions on one LOS error axis sampled uniformly (rad in, µrad out):

- :func:`drift_jitter_urad`: the error's power split at a corner frequency, drift below
  (the mean included), jitter above, by the orthonormal discrete cosine transform (DCT-II)
  of the record. The DCT is the Fourier series of the record's even extension, which has
  no jump at the ends, so a large slow error does not leak above the corner as a periodic
  FFT's wrap-around would; being orthonormal, drift² + jitter² is the mean square exactly
  (Parseval). Coefficient k lies at k / (2 T_rec).
- :func:`exposure_jitter_urad`: the image blur of an exposure of length T_exp, the RMS
  about each window's own mean over consecutive windows of round(T_exp / dt) samples from
  the record's start (the remainder is dropped): √(mean over windows of the variance).
- :func:`los_psd`: the one-sided Welch PSD (``scipy.signal.welch``, Hann, 50 % overlap,
  segments of 2^k samples resolving 0.1 Hz, at most a quarter of the record) and
  :func:`decimate_psd`, its mean in log-spaced bands, for the JSON.
"""

from __future__ import annotations

import math
from collections.abc import Sequence

import numpy as np

from eots.analysis.los import URAD

CORNER_HZ = 1.0
"""Default drift/jitter corner."""
EXPOSURES_S = (0.010, 0.033)
"""Default exposures: 10 ms and 33 ms (one frame at 30 Hz)."""
PSD_RESOLUTION_HZ = 0.1
"""Welch segments are the shortest power of two of samples resolving this, and at most a
quarter of the record (so that at least 7 half-overlapping segments are averaged)."""
PSD_BANDS_PER_DECADE = 10


def _uniform(t: np.ndarray, e: np.ndarray) -> tuple[np.ndarray, np.ndarray, float]:
    t, e = np.asarray(t, float), np.asarray(e, float)
    if t.shape != e.shape or t.ndim != 1 or t.size < 2:
        raise ValueError(f"t and the error must be 1-D arrays of one length ≥ 2; got shapes "
                         f"{t.shape} and {e.shape}")
    steps = np.diff(t)
    dt = float(np.median(steps))
    if not dt > 0 or np.max(np.abs(steps - dt)) > 1e-6 * dt:
        raise ValueError("jitter metrics need uniform samples at increasing times")
    return t, e, dt


def check_exposures(exposures: Sequence[float], record_s: float, sample_period: float,
                    field: str = "exposure") -> tuple[float, ...]:
    """The exposures (s) as a sorted tuple; ValueError naming ``field`` if one is shorter
    than two samples or longer than the measured record."""
    out = tuple(sorted({float(x) for x in exposures}))
    if not out:
        raise ValueError(f"{field}: give at least one exposure time")
    for x in out:
        if not math.isfinite(x) or x < 2 * sample_period * (1 - 1e-9):
            raise ValueError(f"{field} = {x:g} s is shorter than two samples "
                             f"({2 * sample_period:g} s at the {sample_period:g} s log period)")
        if x > record_s:
            raise ValueError(f"{field} = {x:g} s is longer than the measured record "
                             f"({record_s:g} s: the run less its start-up transient)")
    return out


def drift_jitter_urad(t: np.ndarray, err: np.ndarray, corner: float = CORNER_HZ
                      ) -> tuple[float, float]:
    """(drift, jitter) RMS in µrad of ``err`` below and above ``corner`` Hz (DCT split)."""
    from scipy import fft

    t, e, dt = _uniform(t, err)
    if not corner > 0:
        raise ValueError(f"corner must be > 0 Hz; got {corner}")
    power = fft.dct(e, norm="ortho") ** 2 / e.size
    above = np.arange(e.size) / (2 * e.size * dt) >= corner
    return (math.sqrt(float(power[~above].sum())) * URAD,
            math.sqrt(float(power[above].sum())) * URAD)


def exposure_jitter_urad(t: np.ndarray, err: np.ndarray, exposure: float) -> float:
    """RMS in µrad of ``err`` about each window's mean, windows of ``exposure`` s."""
    t, e, dt = _uniform(t, err)
    (exposure,) = check_exposures((exposure,), float(t[-1] - t[0]) + dt, dt)
    n = round(exposure / dt)
    windows = e[: e.size // n * n].reshape(-1, n)
    return math.sqrt(float(np.mean(np.var(windows, axis=1)))) * URAD


def los_psd(t: np.ndarray, err: np.ndarray, resolution: float = PSD_RESOLUTION_HZ
            ) -> tuple[np.ndarray, np.ndarray]:
    """(f in Hz, one-sided Welch PSD in µrad²/Hz) of ``err``: Hann segments of
    :data:`PSD_RESOLUTION_HZ`'s rule, 50 % overlap."""
    from scipy import signal

    t, e, dt = _uniform(t, err)
    nperseg = min(2 ** math.ceil(math.log2(1 / (dt * resolution))),
                  2 ** math.floor(math.log2(max(e.size / 4, 2))))
    f, p = signal.welch(e * URAD, fs=1 / dt, nperseg=nperseg)
    return f, p


def decimate_psd(f: np.ndarray, psd: np.ndarray,
                 per_decade: int = PSD_BANDS_PER_DECADE) -> tuple[np.ndarray, np.ndarray]:
    """The PSD's mean in log-spaced bands (``per_decade`` a decade) from its first nonzero
    frequency; returns each non-empty band's geometric centre and mean value."""
    keep = f > 0
    f, psd = f[keep], psd[keep]
    exponents = np.arange(math.floor(math.log10(f[0]) * per_decade),
                          math.ceil(math.log10(f[-1]) * per_decade) + 2)
    edges = 10.0 ** (exponents / per_decade)
    index = np.digitize(f, edges) - 1
    bands = np.unique(index)
    centres = np.sqrt(edges[bands] * edges[bands + 1])
    return centres, np.array([psd[index == b].mean() for b in bands])
