"""Line-of-sight metrics of a stabilisation run (issue 8 item 5; docs/gimbal.md §7).

Pure functions on arrays in SI (rad, rad/s, s). The LOS error is the pair (err_el,
err_xel) of :func:`eots.model.gimbal.los_error`; "total" is the angle between LOS and
target, √(err_el² + err_xel²) to first order. The isolation ratio compares the base rate
about an LOS axis (the LOS rate the locked gimbal would have, ``los_rates`` with zero
gimbal rates) with the LOS's inertial rate about the same axis.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from eots.analysis.metrics import rms

URAD = 1e6  # µrad per rad
#: A base-motion component below this fraction of the largest one counts as absent.
ABSENT_FRACTION = 1e-9
#: A base frequency whose base-rate amplitude about the LOS axis is below this fraction of
#: the largest one about that axis is "not excited": left out of the isolation headline.
EXCITED_FRACTION = 0.05
#: Isolation beyond this is at the numerical floor of the fit and is not reported.
FLOOR_DB = 300.0


def _pair(err_el: np.ndarray, err_xel: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    el, xel = np.asarray(err_el, float), np.asarray(err_xel, float)
    if el.shape != xel.shape or el.ndim != 1 or el.size == 0:
        raise ValueError(f"err_el and err_xel must be 1-D arrays of one length; got shapes "
                         f"{el.shape} and {xel.shape}")
    return el, xel


def los_rms_urad(t: np.ndarray, err_el: np.ndarray, err_xel: np.ndarray) -> dict[str, float]:
    """Time-weighted RMS (trapezoid) of the LOS error in µrad: ``el``, ``xel``, ``total``
    (total² = el² + xel²)."""
    el, xel = _pair(err_el, err_xel)
    t = np.asarray(t, float)
    out = {"el": rms(t, el) * URAD, "xel": rms(t, xel) * URAD}
    out["total"] = math.hypot(out["el"], out["xel"])
    return out


def los_peak_urad(err_el: np.ndarray, err_xel: np.ndarray) -> dict[str, float]:
    """Peak |error| in µrad per axis, and the peak of √(el² + xel²) as ``total``."""
    el, xel = _pair(err_el, err_xel)
    return {"el": float(np.abs(el).max() * URAD), "xel": float(np.abs(xel).max() * URAD),
            "total": float(np.hypot(el, xel).max() * URAD)}


@dataclass(frozen=True)
class Isolation:
    """Disturbance isolation of one LOS axis: 10 log10(base power / LOS power) in dB.

    ``db`` is the headline, ``None`` when undefined (then ``reason`` says why): for sines,
    the ratio of the base-rate power to the LOS-rate power summed over the *excited* base
    frequencies (the base-coherent power ratio); for a band, the Welch value.
    ``by_frequency`` maps each base frequency (Hz) to its own value (``None`` where it is
    not excited, absent, or beyond the numerical floor); ``share`` maps it to the base-rate
    amplitude about this axis over the largest one; ``not_excited`` lists the frequencies
    whose share is below :data:`EXCITED_FRACTION`, left out of the headline.
    """

    db: float | None
    by_frequency: dict[float, float | None] = field(default_factory=dict)
    reason: str | None = None
    share: dict[float, float] = field(default_factory=dict)
    not_excited: tuple[float, ...] = ()

    @property
    def amplifies(self) -> bool:
        """True if the LOS moves more than the locked gimbal would (headline below 0 dB)."""
        return self.db is not None and self.db < 0


def isolation_db(t: np.ndarray, base_rate: np.ndarray, los_rate: np.ndarray, *,
                 frequencies: tuple[float, ...] | None = None,
                 band: tuple[float, float] | None = None,
                 excited_fraction: float = EXCITED_FRACTION) -> Isolation:
    """Isolation ratio in dB of ``los_rate`` against ``base_rate`` (same axis, same samples).

    With ``frequencies`` (sine base motion): both signals are fitted jointly by least
    squares with an offset, a linear trend and a sine/cosine pair per frequency, giving
    the powers P_b(f), P_l(f) of each sine. A frequency whose base amplitude about this axis
    is below ``excited_fraction`` of the largest one is "not excited" (its ratio says
    nothing about the gimbal: the base hardly moves that axis there). The headline is
    10 log10(Σ P_b / Σ P_l) over the excited frequencies, the power ratio of the
    base-coherent LOS rate, as the band version; each frequency's own
    10 log10(P_b / P_l) is kept in ``by_frequency``. With ``band`` (random or table base
    motion): Welch spectra, H = S_base,los / S_base,base, and the value is
    10 log10(∫ S_bb df / ∫ |H|² S_bb df) over the band. Needs uniform samples and at least
    one period of the lowest frequency.
    """
    if (frequencies is None) == (band is None):
        raise ValueError("give exactly one of frequencies (sine base motion) or band (random)")
    if not 0 <= excited_fraction < 1:
        raise ValueError(f"excited_fraction must lie in [0, 1); got {excited_fraction}")
    t = np.asarray(t, float)
    base, los = np.asarray(base_rate, float), np.asarray(los_rate, float)
    if not (t.shape == base.shape == los.shape and t.ndim == 1):
        raise ValueError(f"t, base_rate and los_rate must be 1-D arrays of one length; got "
                         f"{t.shape}, {base.shape}, {los.shape}")
    if t.size < 4 or not np.all(np.diff(t) > 0):
        return Isolation(None, reason="needs at least 4 samples at increasing times")
    duration = float(t[-1] - t[0])
    nyquist = 0.5 / float(np.median(np.diff(t)))
    if frequencies is not None:
        return _by_sines(t, base, los, tuple(frequencies), duration, nyquist, excited_fraction)
    return _by_welch(t, base, los, band, duration, nyquist)


def _db(base_power: float, los_power: float) -> float | None:
    if los_power <= base_power * 10 ** (-FLOOR_DB / 10):
        return None
    return 10 * math.log10(base_power / los_power)


def _sine_powers(t: np.ndarray, signals: np.ndarray, frequencies: np.ndarray) -> np.ndarray:
    """Squared amplitude a² + b² of the sine a sin + b cos of each column of ``signals`` at
    each frequency: one least-squares fit with an offset, a linear trend and a sine/cosine
    pair per frequency. Rows: frequencies; columns: the signals."""
    tc = t - t.mean()
    arg = 2 * math.pi * np.outer(tc, frequencies)
    design = np.column_stack([np.ones_like(tc), tc, np.sin(arg), np.cos(arg)])
    coef, *_ = np.linalg.lstsq(design, signals, rcond=None)
    n = frequencies.size
    return coef[2:2 + n] ** 2 + coef[2 + n:] ** 2


def _by_sines(t, base, los, freqs, duration, nyquist, excited_fraction) -> Isolation:
    if not freqs:
        return Isolation(None, reason="no base-motion frequencies (constant or no base motion): "
                                      "isolation is defined at the base frequencies")
    f = np.array(sorted(set(freqs)), float)
    if f[0] * duration < 1:
        return Isolation(None, reason=f"the record ({duration:g} s) is shorter than one period "
                                      f"of the lowest base frequency {f[0]:g} Hz")
    if f.size > 1 and np.diff(f).min() * duration < 1:
        return Isolation(None, reason=f"base frequencies closer than 1/duration = "
                                      f"{1 / duration:g} Hz cannot be separated")
    if f[-1] >= nyquist:
        return Isolation(None, reason=f"base frequency {f[-1]:g} Hz is at or above the Nyquist "
                                      f"rate {nyquist:g} Hz of the samples")
    power = _sine_powers(t, np.column_stack([base, los]), f)
    largest = power[:, 0].max()
    if largest == 0:
        return Isolation(None, {float(x): None for x in f},
                         reason="no base motion at the base frequencies")
    share = {float(x): math.sqrt(pb / largest) for x, pb in zip(f, power[:, 0], strict=True)}
    threshold = max(excited_fraction, ABSENT_FRACTION)
    excited = np.array([share[float(x)] >= threshold for x in f])
    values = {float(x): _db(pb, pl) if on else None
              for x, (pb, pl), on in zip(f, power, excited, strict=True)}
    not_excited = tuple(float(x) for x, on in zip(f, excited, strict=True) if not on)
    headline = _db(float(power[excited, 0].sum()), float(power[excited, 1].sum()))
    if headline is None:
        return Isolation(None, values, f"isolation beyond the numerical floor ({FLOOR_DB:g} dB) "
                                       "at the excited base frequencies", share, not_excited)
    return Isolation(headline, values, None, share, not_excited)


def _by_welch(t, base, los, band, duration, nyquist) -> Isolation:
    from scipy import signal

    low, high = float(band[0]), float(band[1])
    if not 0 <= low < high:
        raise ValueError(f"band must be (low, high) with 0 <= low < high; got {band}")
    high = min(high, nyquist)
    if high <= low:
        return Isolation(None, reason=f"band {band} lies above the Nyquist rate {nyquist:g} Hz")
    resolution = max((high - low) / 20, 1 / duration)
    fs = 2 * nyquist
    nperseg = min(t.size, int(2 ** math.ceil(math.log2(fs / resolution))))
    f, s_bb = signal.welch(base, fs=fs, nperseg=nperseg)
    _, s_bl = signal.csd(base, los, fs=fs, nperseg=nperseg)
    keep = (f >= low) & (f <= high) & (s_bb > 0)
    if not keep.any() or s_bb[keep].sum() == 0:
        return Isolation(None, reason=f"no base motion in the band {low:g}–{high:g} Hz")
    coherent = float(np.sum(np.abs(s_bl[keep]) ** 2 / s_bb[keep]))
    value = _db(float(s_bb[keep].sum()), coherent)
    if value is None:
        return Isolation(None, reason=f"isolation beyond the numerical floor ({FLOOR_DB:g} dB)")
    return Isolation(value)
