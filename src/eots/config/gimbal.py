"""Two-axis gimbal, base motion and rate gyros (docs/gimbal.md §2, §5, §6), in SI radians.

``Gimbal`` holds the principal inertias of the azimuth and elevation bodies and an
optional static imbalance of the elevation body; ``BaseMotion`` the base's angular rate
ω_B(t) in the base frame (constant, sines, seeded band-limited random, CSV table);
``Gyro`` one rate gyro. :func:`base_motion_table` samples ω_B and ω_B' for the engine.
"""

from __future__ import annotations

import math
import re
from pathlib import Path
from typing import Annotated, Literal

import numpy as np
from pydantic import BeforeValidator, Discriminator, Field, Tag, model_validator

from eots.config._base import Dimensional, Model
from eots.config.sampling import check_below_nyquist
from eots.io.tables import TableError, read_columns

AXES = ("roll", "pitch", "yaw")  # base rates ω_x, ω_y, ω_z (docs/gimbal.md §1)
SAMPLES_PER_PERIOD = 200  # table spacing rule of base_motion_table (docs/gimbal.md §5)
MIN_TABLE_RATE = 100.0  # Hz: the coarsest table base_motion_table writes
RANDOM_FILTER_ORDER = 4  # Butterworth order of the random base motion (applied forward-backward)


class BaseMotionError(ValueError):
    """Base motion that cannot be sampled (a table with gaps, a band above Nyquist …)."""


# --- gimbal -----------------------------------------------------------------------------


class PrincipalInertias(Model):
    """Principal moments of inertia of one gimbal body about the gimbal centre, in its frame."""

    x: Dimensional("kg*m**2") = Field(gt=0)
    y: Dimensional("kg*m**2") = Field(gt=0)
    z: Dimensional("kg*m**2") = Field(gt=0)

    @model_validator(mode="after")
    def _triangle(self) -> PrincipalInertias:
        values = {"x": self.x, "y": self.y, "z": self.z}
        for name, value in values.items():
            others = sum(v for k, v in values.items() if k != name)
            if value > others * (1 + 1e-12):
                raise ValueError(f"inertia {name} = {value:g} kg m² exceeds the sum of the other "
                                 f"two ({others:g}); no rigid body has these principal moments")
        return self


class Imbalance(Model):
    """Static imbalance of the elevation body: mass ``mass`` with its centre offset from the
    gimbal centre by (``offset_x``, 0, ``offset_z``) in the elevation frame E (x along the
    LOS, z down at zero elevation). The inertias already include it (they are about the
    gimbal centre); only gravity, level in the base frame, acts on it (docs/gimbal.md §3)."""

    mass: Dimensional("kg") = Field(ge=0)
    offset_x: Dimensional("m") = 0.0
    offset_z: Dimensional("m") = 0.0
    gravity: Dimensional("m/s**2") = Field(default=9.80665, ge=0)


class Gimbal(Model):
    """Azimuth-over-elevation gimbal (docs/gimbal.md §1–3).

    ``azimuth``: the outer body (yoke), inertias in frame A; its z is the azimuth axis.
    ``elevation``: the inner body (payload), inertias in frame E; its y is the elevation
    axis, its x the line of sight.
    """

    name: str = "custom"
    description: str = ""
    azimuth: PrincipalInertias
    elevation: PrincipalInertias
    imbalance: Imbalance | None = None

    def azimuth_inertia(self, theta_e: float) -> float:
        """J_a(θe) = J_Az + J_Ex sin²θe + J_Ez cos²θe (docs/gimbal.md §3)."""
        s, c = math.sin(theta_e), math.cos(theta_e)
        return self.azimuth.z + self.elevation.x * s * s + self.elevation.z * c * c


# --- base motion ------------------------------------------------------------------------


class RateSine(Model):
    """amplitude · sin(2π f t + phase), an angular rate (5° at 0.1 Hz is 3.14 deg/s)."""

    amplitude: Dimensional("rad/s")
    frequency: Dimensional("Hz") = Field(gt=0)
    phase: Dimensional("rad") = 0.0


class ConstantBaseMotion(Model):
    """ω_B constant (rad/s in the base frame); all zero is a fixed base."""

    kind: Literal["constant"] = "constant"
    roll: Dimensional("rad/s") = 0.0
    pitch: Dimensional("rad/s") = 0.0
    yaw: Dimensional("rad/s") = 0.0

    @property
    def frequencies(self) -> tuple[float, ...]:
        return ()


class SinesBaseMotion(Model):
    """Each component of ω_B a sum of sines (a ship's roll, pitch and yaw)."""

    kind: Literal["sines"] = "sines"
    roll: tuple[RateSine, ...] = ()
    pitch: tuple[RateSine, ...] = ()
    yaw: tuple[RateSine, ...] = ()

    @property
    def frequencies(self) -> tuple[float, ...]:
        """The distinct base-motion frequencies (Hz), sorted."""
        return tuple(sorted({s.frequency for axis in AXES for s in getattr(self, axis)}))


def _psd_level(value: object) -> object:
    """rad²/s²/Hz has the dimension of rad²/s, so pint alone would take "1 deg**2/s" for a
    PSD: insist on a squared rate per Hz."""
    if isinstance(value, str) and not ("Hz" in value and re.search(r"\*\*\s*2|\^\s*2|²", value)):
        raise ValueError(f"{value!r}: a PSD level is a squared rate per Hz, e.g. "
                         "\"0.01 (deg/s)**2/Hz\"")
    return value


PsdLevel = Annotated[Dimensional("rad**2/s**2/Hz"), BeforeValidator(_psd_level)]


class RandomBaseMotion(Model):
    """Seeded band-limited Gaussian ω_B, flat one-sided PSD in [low, high] (docs/gimbal.md §5).

    ``roll``, ``pitch``, ``yaw`` are PSD levels, e.g. ``"0.01 (deg/s)**2/Hz"``; ``low = 0``
    makes the band a low-pass. Each axis draws from its own stream of ``seed``.
    """

    kind: Literal["random"] = "random"
    roll: PsdLevel = Field(default=0.0, ge=0)
    pitch: PsdLevel = Field(default=0.0, ge=0)
    yaw: PsdLevel = Field(default=0.0, ge=0)
    low: Dimensional("Hz") = Field(default=0.0, ge=0)
    high: Dimensional("Hz") = Field(gt=0)
    seed: int = 0

    @model_validator(mode="after")
    def _band(self) -> RandomBaseMotion:
        if self.low >= self.high:
            raise ValueError(f"low ({self.low:g} Hz) must be below high ({self.high:g} Hz)")
        return self

    @property
    def frequencies(self) -> tuple[float, ...]:
        return ()


class TableBaseMotion(Model):
    """ω_B from a CSV with columns ``time``, ``roll``, ``pitch``, ``yaw`` (rates)."""

    kind: Literal["table"] = "table"
    file: Path
    time_unit: str = "s"
    rate_unit: str = "rad/s"

    @property
    def frequencies(self) -> tuple[float, ...]:
        return ()


BASE_MOTION_KINDS = ("constant", "sines", "random", "table")


def _kind(value: object) -> object:
    return value.get("kind") if isinstance(value, dict) else getattr(value, "kind", None)


BaseMotion = Annotated[
    Annotated[ConstantBaseMotion, Tag("constant")] | Annotated[SinesBaseMotion, Tag("sines")]
    | Annotated[RandomBaseMotion, Tag("random")] | Annotated[TableBaseMotion, Tag("table")],
    Discriminator(_kind, custom_error_type="base_motion_kind",
                  custom_error_message=f"kind must be one of {', '.join(BASE_MOTION_KINDS)}"),
]


def base_motion_table(base_motion: BaseMotion, duration: float) -> np.ndarray:
    """Rows [t, ωx, ωy, ωz, ωx', ωy', ωz'] (SI) from t = 0 to at least ``duration``.

    Spacing (docs/gimbal.md §5): constant, 2 rows; sines, ≥ 200 samples per period of the
    fastest sine (linear interpolation error ≤ (2π/200)²/8 = 1.2e-4 of its amplitude) and
    at most 1/100 s; random, the same rule on the band's upper edge, derivatives from a
    cubic spline through the samples; table, the file's rows, derivatives from a cubic
    spline through them. Sines and constant have exact derivatives.
    """
    if not duration > 0 or not math.isfinite(duration):
        raise BaseMotionError(f"duration must be a positive number of seconds; got {duration!r}")
    if isinstance(base_motion, ConstantBaseMotion):
        w = [base_motion.roll, base_motion.pitch, base_motion.yaw]
        return np.array([[0.0, *w, 0.0, 0.0, 0.0], [duration, *w, 0.0, 0.0, 0.0]])
    if isinstance(base_motion, SinesBaseMotion):
        t = _grid(duration, max(base_motion.frequencies, default=0.0))
        rates, accels = [], []
        for axis in AXES:
            w, wd = np.zeros_like(t), np.zeros_like(t)
            for s in getattr(base_motion, axis):
                arg = 2 * math.pi * s.frequency * t + s.phase
                w += s.amplitude * np.sin(arg)
                wd += s.amplitude * 2 * math.pi * s.frequency * np.cos(arg)
            rates.append(w)
            accels.append(wd)
        return np.column_stack([t, *rates, *accels])
    if isinstance(base_motion, RandomBaseMotion):
        return _random_table(base_motion, duration)
    if isinstance(base_motion, TableBaseMotion):
        return _csv_table(base_motion, duration)
    raise TypeError(f"unknown base motion {type(base_motion).__name__}")


def _grid(duration: float, f_max: float) -> np.ndarray:
    rate = max(SAMPLES_PER_PERIOD * f_max, MIN_TABLE_RATE)
    n = math.ceil(duration * rate)
    return np.arange(n + 1) / rate


def random_rates(level: float, low: float, high: float, fs: float, n: int,
                 rng: np.random.Generator) -> np.ndarray:
    """``n`` samples at ``fs`` of Gaussian noise with one-sided PSD ``level`` in [low, high].

    White noise of variance level·fs/2 (one-sided PSD ``level``) through a Butterworth band
    pass (low-pass when low = 0) of order 4 applied forward and backward (zero phase,
    power gain |H|⁴ = 1 in the pass band); 5 time constants of the lower edge are drawn
    before and after and discarded so that no filter transient remains.
    """
    from scipy import signal

    if high >= fs / 2:
        raise BaseMotionError(f"high = {high:g} Hz must lie below the Nyquist rate {fs / 2:g} Hz")
    if low > 0:
        sos = signal.butter(RANDOM_FILTER_ORDER, [low, high], btype="bandpass", fs=fs,
                            output="sos")
    else:
        sos = signal.butter(RANDOM_FILTER_ORDER, high, fs=fs, output="sos")
    pad = math.ceil(5 * fs / (low if low > 0 else high))
    white = rng.standard_normal(n + 2 * pad) * math.sqrt(level * fs / 2)
    return signal.sosfiltfilt(sos, white)[pad:pad + n]


def _random_table(m: RandomBaseMotion, duration: float) -> np.ndarray:
    from scipy import interpolate

    t = _grid(duration, m.high)
    fs = 1.0 / (t[1] - t[0])
    streams = np.random.default_rng(m.seed).spawn(len(AXES))
    rates = [random_rates(getattr(m, axis), m.low, m.high, fs, t.size, rng)
             for axis, rng in zip(AXES, streams, strict=True)]
    spline = interpolate.CubicSpline(t, np.column_stack(rates))
    return np.column_stack([t, *rates, spline(t, 1)])


def _csv_table(m: TableBaseMotion, duration: float) -> np.ndarray:
    from scipy import interpolate

    units = {"time": m.time_unit} | dict.fromkeys(AXES, m.rate_unit)
    si = {"time": "s"} | dict.fromkeys(AXES, "rad/s")
    try:
        cols = read_columns(m.file, units, si, increasing="time", min_rows=4)
    except TableError as exc:
        raise BaseMotionError(f"base_motion.file: {exc}") from None
    t = cols["time"]
    dt = np.diff(t)
    gap = np.flatnonzero(dt > 1.5 * np.median(dt))
    if gap.size:
        k = int(gap[0])
        raise BaseMotionError(
            f"base_motion.file: {m.file}: gap between rows {k + 2} and {k + 3} (t = {t[k]:g} s "
            f"to {t[k + 1]:g} s, {dt[k]:g} s against a median spacing of {np.median(dt):g} s); "
            "rows must be evenly spaced within 50 %")
    if t[0] > 0 or t[-1] < duration:
        raise BaseMotionError(f"base_motion.file: {m.file}: covers t = {t[0]:g} … {t[-1]:g} s; "
                              f"the run needs 0 … {duration:g} s")
    rates = np.column_stack([cols[a] for a in AXES])
    return np.column_stack([t, rates, interpolate.CubicSpline(t, rates)(t, 1)])


# --- rate gyro --------------------------------------------------------------------------

_SQRT = re.compile(r"sqrt\(\s*([^()]+?)\s*\)")


def _density(value: object) -> object:
    """Accept ``deg/s/sqrt(Hz)`` (pint has no sqrt) and refuse angle-random-walk units."""
    if isinstance(value, str):
        if "Hz" not in value:
            raise ValueError(f"{value!r}: give the rate noise density per sqrt(Hz), e.g. "
                             "\"0.01 deg/s/sqrt(Hz)\" (an angle random walk in deg/sqrt(h) is a "
                             "different convention: convert it, docs/gimbal.md §6)")
        return _SQRT.sub(r"(\1)**0.5", value)
    return value


class Gyro(Model):
    """A rate gyro about one gimbal axis (docs/gimbal.md §6).

    ``bandwidth``: −3 dB frequency of its first-order response. ``noise_density``: one-sided
    amplitude spectral density of the white rate noise (a datasheet's "rate noise density").
    ``bias``: constant offset. ``quantisation``: rate per output count (0: none).
    """

    bandwidth: Dimensional("Hz") = Field(gt=0)
    noise_density: Annotated[Dimensional("rad/s/Hz**0.5"), BeforeValidator(_density)] = Field(
        default=0.0, ge=0)
    bias: Dimensional("rad/s") = 0.0
    quantisation: Dimensional("rad/s") = Field(default=0.0, ge=0)
    seed: int = 0

    def noise_std(self, sample_period: float) -> float:
        """Standard deviation of the white noise per sample: density · sqrt(1/(2 Ts))."""
        return self.noise_density * math.sqrt(0.5 / sample_period)


def check_gyro(gyro: Gyro, sample_period: float, field: str = "gyro") -> None:
    """Raise a one-line ValueError when the gyro bandwidth is at or above Nyquist, 1/(2 Ts)
    (:func:`eots.config.sampling.check_below_nyquist`)."""
    check_below_nyquist(f"{field}.bandwidth", gyro.bandwidth, sample_period, "sample period")


# --- presets ----------------------------------------------------------------------------


def _preset(kind: str, name_or_path: str | Path) -> tuple[Path, dict]:
    """(path, raw TOML data) of a preset name in ``presets/<kind>`` or a TOML file, by the
    rule of docs/decisions.md "Preset names"."""
    from eots.config.presets import read_toml, resolve_preset

    path = resolve_preset(kind, name_or_path)
    return path, read_toml(path)


def load_gimbal(name_or_path: str | Path) -> Gimbal:
    """A :class:`Gimbal` from a preset name (``presets/gimbal``) or a TOML file."""
    from eots.config.presets import validate

    path, data = _preset("gimbal", name_or_path)
    return validate(Gimbal, data, str(path))


class _BaseMotionFile(Model):
    description: str = ""
    base_motion: BaseMotion


def base_motion_data(name_or_path: str | Path) -> dict:
    """The raw ``[base_motion]`` table of a preset (``presets/base``) or TOML file."""
    from eots.config.presets import ConfigError

    path, data = _preset("base", name_or_path)
    if "base_motion" not in data:
        raise ConfigError(f"{path}: needs a [base_motion] table")
    return dict(data["base_motion"])


def load_base_motion(name_or_path: str | Path) -> BaseMotion:
    """A validated base motion from a preset name or a TOML file; one-line errors."""
    from eots.config.presets import validate

    path, data = _preset("base", name_or_path)
    return validate(_BaseMotionFile, data, str(path)).base_motion
