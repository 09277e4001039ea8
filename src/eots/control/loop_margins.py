"""Stability margins of the linear laws' nominal sampled loop on a two-axis rig (docs/gains.md,
"stabilization"): the rate loop (docs/rate_loop.md) and the PID (docs/baselines.md §2).

Both laws command an acceleration v that the motor conversion turns into volts with the
nominal J, back-EMF and friction model, so with exact cancellation and no friction the
plant they see is ω' = v. They read the rate ω from the gyro (its first-order response at
``gyro_hz``) and the angle θ = ω/s without lag (encoder plus navigation; the quantiser
ignored); the drive holds v for a sample (ZOH) after the one-sample computation delay.
Broken at v, the loop gain is

    L(s) = H(s) (1/s) [A(s) G(s) + B(s)/s],   H(s) = e^(−d s Ts) (1 − e^(−s Ts))/(s Ts)

with G(s) = 1/(1 + s/ω_g), d = 1 with the delay, and for

- the rate loop: A = N(s) L(s) C(s), B = A (K_θ + K_iθ/s), C = K_p + K_i/s (its lead L and
  notch N when set);
- the PID: A = K_d, B = K_p + K_i/s.

The phase margin is read at the last gain crossover (|L| falling through 1), the gain
margin at the first phase crossover (−180° mod 360°) above it (below it when the phase
margin is negative). The model is nominal:
on the rig the LuGre bristles' damping and the azimuth's larger inertia add a little
margin, the encoder counts and the friction reversals take some away. The sliding-mode
laws (NFTSM, AIBSM) are nonlinear and have no such margins (:func:`margins` gives None).
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

import numpy as np

POINTS = 20_000
#: the kinds with a linear loop here
LINEAR_KINDS = ("rate-loop", "pid")


@dataclass(frozen=True)
class Margins:
    """Gain crossover (Hz), phase margin (deg) and gain margin (dB; inf: no phase
    crossover below Nyquist)."""

    crossover_hz: float
    phase_margin_deg: float
    gain_margin_db: float


def _filters(gains: Any, s: np.ndarray) -> np.ndarray:
    out = np.ones_like(s)
    lead = getattr(gains, "lead", None)
    if lead is not None:
        out = out * (s / (2 * math.pi * lead.zero) + 1) / (s / (2 * math.pi * lead.pole) + 1)
    notch = getattr(gains, "notch", None)
    if notch is not None:
        wn, zp = 2 * math.pi * notch.frequency, notch.damping
        zz = zp * notch.depth
        out = out * (s * s + 2 * zz * wn * s + wn * wn) / (s * s + 2 * zp * wn * s + wn * wn)
    return out


def loop_gain(gains: Any, s: np.ndarray, sample_period: float, gyro_hz: float,
              delay: bool = True) -> np.ndarray | None:
    """L(s) of the module docstring at ``s`` (rad/s, complex); None for a kind with no
    linear loop."""
    kind = getattr(gains, "kind", None)
    if kind == "rate-loop":
        a = _filters(gains, s) * (gains.kp_rate + gains.ki_rate / s)
        b = a * (gains.k_theta + gains.ki_theta / s)
    elif kind == "pid":
        a = np.full_like(s, gains.kd)
        b = gains.kp + gains.ki / s
    else:
        return None
    ts = sample_period
    hold = np.exp(-s * ts * int(delay)) * (1 - np.exp(-s * ts)) / (s * ts)
    gyro = 1 / (1 + s / (2 * math.pi * gyro_hz))
    return hold / s * (a * gyro + b / s)


def margins(gains: Any, sample_period: float, gyro_hz: float, delay: bool = True
            ) -> Margins | None:
    """The :class:`Margins` of ``gains`` (a validated gains model) on a rig of
    ``sample_period`` s with gyros of ``gyro_hz``; None for the nonlinear laws."""
    f = np.logspace(-2, math.log10(0.5 / sample_period), POINTS)
    loop = loop_gain(gains, 2j * math.pi * f, sample_period, gyro_hz, delay)
    if loop is None:
        return None
    mag, phase = np.abs(loop), np.degrees(np.unwrap(np.angle(loop)))
    falls = np.flatnonzero((mag[:-1] >= 1) & (mag[1:] < 1))
    if not falls.size:
        raise ValueError("the loop gain does not cross 1 below Nyquist")
    c = int(falls[-1])
    pm = (phase[c] + 180) % 360
    pm = pm - 360 if pm > 180 else pm
    away = phase % 360 - 180  # the phase's distance from −180° (mod 360°)
    flips = np.flatnonzero((np.sign(away[:-1]) != np.sign(away[1:]))
                           & (np.abs(np.diff(away)) < 180))
    # the first phase crossover above the gain crossover; when the phase is past −180°
    # there (a negative phase margin), the last one below it (a negative gain margin). The
    # ones further below, where |L| > 1 (the integrators' −270° and −360°), are the
    # conditional stability of any loop with integral action, not a margin.
    above, below = flips[flips >= c], flips[flips < c]
    at = (above[:1] if pm >= 0 else below[-1:])
    gm = -20 * math.log10(mag[at[0]]) if at.size else math.inf
    return Margins(float(f[c]), float(pm), float(gm))


def scenario_margins(scenario) -> Margins | None:
    """The margins of a two-axis rig scenario's gains (its elevation axis's: both axes of
    the presets carry one table and one gyro); None without a linear law, a rig or a gyro."""
    axis = scenario.elevation
    if scenario.rig.mode != "rig" or axis.gyro is None:
        return None
    return margins(axis.controller, scenario.rig.sample_period, axis.gyro.bandwidth,
                   scenario.rig.computation_delay)
