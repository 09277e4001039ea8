"""The stabilization family against the tracking family on the two-axis presets:
`python benchmarks/stabilization_gains.py [FAMILY ...]` (default: tracking stabilization).

For each scenario (stab-ship, stab-vehicle, track-ship, as shipped) x controller (nftsm,
aibsm, pid, rate-loop) x family: the 10 ms exposure jitter and the drift (< 1 Hz) per LOS
axis (el / xel, µrad) and the RMS drive voltage per gimbal axis, as `eots run --json`
gives them; then the loop margins of each family's rate loop and PID
(`eots.interop.axis_margins`, docs/frequency.md §10). The tables in docs/gains.md come
from this script; what limits each controller is the jitter budget of `eots report
stabilization` (docs/gimbal.md §7a).
"""

from __future__ import annotations

import sys
import warnings

SCENARIOS = ("stab-ship", "stab-vehicle", "track-ship")
CONTROLLERS = ("nftsm", "aibsm", "pid", "rate-loop")


def main(families: list[str]) -> None:
    warnings.simplefilter("ignore")
    from eots import load_scenario, simulate
    from eots.analysis.metrics import summary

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
    from eots.interop.axis_margins import axis_margins

    for family in families:
        for c in ("pid", "rate-loop"):
            m = axis_margins(load_scenario("stab-ship", c, gains=family), "elevation")
            print(f"{family} {c}: crossover {m.crossover_hz} Hz, phase margin "
                  f"{m.phase_margin_deg}°, gain margin {m.gain_margin_db} dB {m.note}")


if __name__ == "__main__":
    main(sys.argv[1:] or ["tracking", "stabilization"])
