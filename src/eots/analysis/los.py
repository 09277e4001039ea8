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
    """Disturbance isolation of one LOS axis: 20 log10(base rate / LOS rate).

    ``db`` is the worst (smallest) value over the base frequencies or the band value,
    ``None`` when undefined, and then ``reason`` says why; ``by_frequency`` maps each base
    frequency (Hz) to its value (``None`` where that frequency has no base motion).
    """

    db: float | None
    by_frequency: dict[float, float | None] = field(default_factory=dict)
    reason: str | None = None


def isolation_db(t: np.ndarray, base_rate: np.ndarray, los_rate: np.ndarray, *,
                 frequencies: tuple[float, ...] | None = None,
                 band: tuple[float, float] | None = None) -> Isolation:
    """Isolation ratio in dB of ``los_rate`` against ``base_rate`` (same axis, same samples).

    With ``frequencies`` (sine base motion): both signals are fitted jointly by least
    squares with an offset, a linear trend and a sine/cosine pair per frequency; the value
    at f is 20 log10(|base amplitude| / |LOS amplitude|). With ``band`` (random or table
    base motion): Welch spectra, H = S_base,los / S_base,base, and the value is
    10 log10(∫ S_bb df / ∫ |H|² S_bb df) over the band — the base-coherent part of the LOS
    rate, as the sine fit. Needs uniform samples and at least one period of the lowest
    frequency.
    """
    if (frequencies is None) == (band is None):
        raise ValueError("give exactly one of frequencies (sine base motion) or band (random)")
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
        return _by_sines(t, base, los, tuple(frequencies), duration, nyquist)
    return _by_welch(t, base, los, band, duration, nyquist)


def _db(base_power: float, los_power: float) -> float | None:
    if los_power <= base_power * 10 ** (-FLOOR_DB / 10):
        return None
    return 10 * math.log10(base_power / los_power)


def _by_sines(t, base, los, freqs, duration, nyquist) -> Isolation:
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
    tc = t - t.mean()
    arg = 2 * math.pi * np.outer(tc, f)
    design = np.column_stack([np.ones_like(tc), tc, np.sin(arg), np.cos(arg)])
    coef, *_ = np.linalg.lstsq(design, np.column_stack([base, los]), rcond=None)
    n = f.size
    power = coef[2:2 + n] ** 2 + coef[2 + n:] ** 2  # rows: frequencies; columns: base, LOS
    largest = power[:, 0].max()
    if largest == 0:
        return Isolation(None, {float(x): None for x in f},
                         reason="no base motion at the base frequencies")
    values: dict[float, float | None] = {}
    floor = False
    for freq, (pb, pl) in zip(f, power, strict=True):
        if pb <= largest * ABSENT_FRACTION**2:
            values[float(freq)] = None
            continue
        values[float(freq)] = _db(pb, pl)
        floor = floor or values[float(freq)] is None
    defined = [v for v in values.values() if v is not None]
    if not defined:
        return Isolation(None, values, reason=f"isolation beyond the numerical floor "
                                              f"({FLOOR_DB:g} dB) at every base frequency")
    return Isolation(min(defined), values,
                     reason=f"beyond {FLOOR_DB:g} dB at some frequencies" if floor else None)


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
