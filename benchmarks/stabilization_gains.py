"""The stabilization family against the tracking family on the two-axis presets:
`python benchmarks/stabilization_gains.py [FAMILY ...]` (default: tracking stabilization).

For each scenario (stab-ship, stab-vehicle, track-ship, as shipped) x controller (nftsm,
aibsm, pid, rate-loop) x family: the 10 ms exposure jitter and the drift (< 1 Hz) per LOS
axis (el / xel, µrad) and the RMS drive voltage per gimbal axis, as `eots run --json`
gives them; then the linear margins of each family's rate loop (docs/gains.md,
"stabilization"). `--sources FAMILY` instead: on stab-ship, each controller's 10 ms jitter
with one error source removed at a time (what limits it, until issue 21 item 5's jitter
budget). The tables in docs/gains.md come from this script.
"""

from __future__ import annotations

import copy
import math
import sys
import warnings

import numpy as np

SCENARIOS = ("stab-ship", "stab-vehicle", "track-ship")
CONTROLLERS = ("nftsm", "aibsm", "pid", "rate-loop")
TS = 1e-3  # the presets' sample period
GYRO_HZ = 100.0  # the presets' gyro bandwidth (first-order)


def rate_loop_margins(kp: float, ki: float, k_theta: float, ki_theta: float,
                      ts: float = TS, gyro_hz: float = GYRO_HZ) -> tuple[float, float, float]:
    """(crossover Hz, phase margin deg, gain margin dB) of the nominal rate loop broken at
    the acceleration command v: the plant ω' = v (exact inertia and back-EMF
    cancellation, no friction), the gyro's first-order lag on ω, the angle θ = ω/s read
    without lag, the PI C(s) = K_p + K_i/s on ω − ω_cmd, the outer loop ω_cmd = −(K_θ +
    K_iθ/s) θ, and the 1 ms zero-order hold with the one-sample computation delay
    (e^(−s Ts)·(1 − e^(−s Ts))/(s Ts)):

        L(s) = C(s) H(s) (1/s) [G_gyro(s) + (K_θ + K_iθ/s)/s]
    """
    f = np.logspace(-1, math.log10(0.5 / ts), 200_000)
    s = 2j * np.pi * f
    hold = np.exp(-s * ts) * (1 - np.exp(-s * ts)) / (s * ts)
    gyro = 1 / (1 + s / (2 * np.pi * gyro_hz))
    loop = (kp + ki / s) * hold / s * (gyro + (k_theta + ki_theta / s) / s)
    mag, phase = np.abs(loop), np.degrees(np.unwrap(np.angle(loop)))
    cross = np.flatnonzero((mag[:-1] >= 1) & (mag[1:] < 1))[-1]  # the last gain crossover
    pm = (phase[cross] + 180) % 360
    pm = pm - 360 if pm > 180 else pm
    # the first phase crossover above it: phase through −180° (mod 360°)
    away = phase[cross:] % 360 - 180  # the phase's distance from −180° (mod 360°)
    flips = np.flatnonzero((np.sign(away[:-1]) != np.sign(away[1:]))
                           & (np.abs(np.diff(away)) < 180))
    gm = -20 * math.log10(mag[cross + flips[0]]) if flips.size else math.inf
    return float(f[cross]), float(pm), float(gm)


def _without(data: dict, source: str) -> dict:
    """Scenario data (SI, as ``model_dump`` gives it) with one error source removed."""
    axes = data["axes"]
    if source in ("gyro noise", "all"):
        for a in axes:
            a["gyro"] |= {"noise_density": 0.0, "bias": 0.0}
    if source in ("encoder", "all"):
        data["rig"]["encoder_resolution"] = 0.0
    if source in ("torque noise", "all"):
        for a in axes:
            a["disturbance"]["noise"] = None
    if source in ("base motion", "all"):
        data["base_motion"] = {"kind": "constant"}
    if source in ("delay", "all"):
        data["rig"]["computation_delay"] = False
    return data


SOURCES = ("none", "gyro noise", "encoder", "torque noise", "base motion", "delay", "all")


def sources(family: str) -> None:
    warnings.simplefilter("ignore")
    from eots import load_scenario, simulate
    from eots.analysis.metrics import summary
    from eots.config.gimbal_scenario import GimbalScenario

    print(f"stab-ship, {family} gains: 10 ms jitter el / xel (µrad) with one source removed")
    print("| controller | " + " | ".join(SOURCES) + " |")
    print("|---|" + "---|" * len(SOURCES))
    for c in CONTROLLERS:
        base = load_scenario("stab-ship", c, gains=family).model_dump()
        cells = []
        for source in SOURCES:
            sc = GimbalScenario.model_validate(_without(copy.deepcopy(base), source))
            j = summary(simulate(sc))["jitter_urad"]["exposure"]["10 ms"]
            cells.append(f"{j['el']:.3g} / {j['xel']:.3g}")
        print(f"| {c} | " + " | ".join(cells) + " |", flush=True)


def main(families: list[str]) -> None:
    warnings.simplefilter("ignore")
    from eots import load_scenario, simulate
    from eots.analysis.metrics import summary
    from eots.config.presets import gains_data

    print("| scenario | controller | " + " | ".join(
        f"{f}: 10 ms jitter el / xel, drift el / xel (µrad), RMS U az / el (V)"
        for f in families) + " |")
    print("|---|---|" + "---|" * len(families))
    for name in SCENARIOS:
        for c in CONTROLLERS:
            cells = []
            for family in families:
                try:
                    m = summary(simulate(load_scenario(name, c, gains=family)))
                except Exception as exc:  # a diverged run is a result
                    cells.append(f"{type(exc).__name__}")
                    continue
                j, d = m["jitter_urad"]["exposure"]["10 ms"], m["drift_urad"]
                cells.append(f"{j['el']:.3g} / {j['xel']:.3g}, {d['el']:.3g} / {d['xel']:.3g}, "
                             f"{m['rms_control_V_az']:.2f} / {m['rms_control_V_el']:.2f}")
            print(f"| `{name}` | {c} | " + " | ".join(cells) + " |", flush=True)
    print()
    for family in families:
        g = gains_data(family, "rate-loop")
        fc, pm, gm = rate_loop_margins(g["kp_rate"], g["ki_rate"], g["k_theta"], g["ki_theta"])
        print(f"{family} rate-loop: K_p {g['kp_rate']:.4g}, K_i {g['ki_rate']:.4g}, K_θ "
              f"{g['k_theta']:.4g}, K_iθ {g['ki_theta']:.4g}: crossover {fc:.1f} Hz, phase "
              f"margin {pm:.1f}°, gain margin {gm:.1f} dB")


if __name__ == "__main__":
    if sys.argv[1:2] == ["--sources"]:
        sources(sys.argv[2] if len(sys.argv) > 2 else "stabilization")
    else:
        main(sys.argv[1:] or ["tracking", "stabilization"])
