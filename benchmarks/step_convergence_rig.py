"""The one-axis rig presets' metrics against the plant step (issue 22 item 1;
docs/numerics.md "Step convergence"): `python benchmarks/step_convergence_rig.py`.

Every rig paper preset (step, sine, multisine) × every controller of `eots reproduce`,
60 s as the presets (``--duration`` to shorten), at plant steps h = Ts, Ts/2, Ts/5,
Ts/10 and 1e-5 s (Ts = 1 ms), and at the preset step with six seeds of the rig's noise
(``rig.seed`` and the disturbance noise's seed). A step "agrees" when each metric of
`eots reproduce` (RMS and max error, RMS voltage, total variation of U; settling and
overshoot for the step) lies within the seeds' spread (max − min, and at least 1e-9 of
the value) of the 1e-5 s run. Prints one row per (preset, controller, step) with the
deviation of each metric from the 1e-5 s run over the seed spread, and the verdict.
``--json FILE`` writes every number.
"""

from __future__ import annotations

import argparse
import json
import math
import warnings

from eots import load_scenario, simulate
from eots.analysis.metrics import summary

PRESETS = ("step", "sine", "multisine")
CONTROLLERS = ("nftsm", "aibsm", "pid", "nftsm-nocomp", "nftsm-fixed")
STEPS = (1e-3, 5e-4, 2e-4, 1e-4)
REFERENCE_STEP = 1e-5
SEEDS = (0, 1, 2, 3, 4, 5)
METRICS = ("rms_error_deg", "max_error_deg", "rms_control_V", "control_total_variation_V")
STEP_METRICS = ("settling_time_s", "overshoot_pct", "steady_state_error_deg")


def run(preset: str, controller: str, step: float, seed: int | None,
        duration: str | None) -> dict:
    overrides: dict = {"solver": {"step": f"{step} s"}}
    if duration:
        overrides["duration"] = duration
    if seed is not None:  # the rig's (encoder, angle noise) and the disturbance's noise
        overrides["rig"] = {"seed": seed}
        overrides["disturbance"] = {"noise": {"seed": 100 + seed}}
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        sc = load_scenario(preset, controller, overrides=overrides)
        return summary(simulate(sc))


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--duration", default=None, help="e.g. '10 s' (default: the preset's)")
    ap.add_argument("--presets", default=",".join(PRESETS))
    ap.add_argument("--controllers", default=",".join(CONTROLLERS))
    ap.add_argument("--json", default=None, help="write every number here")
    args = ap.parse_args()
    out: dict = {}
    print(f"{'preset':10s} {'controller':13s} {'step':>7s}  worst |Δ|/spread (metric)  verdict")
    for preset in args.presets.split(","):
        keys = METRICS + (STEP_METRICS if preset == "step" else ())
        for controller in args.controllers.split(","):
            with warnings.catch_warnings():
                warnings.simplefilter("ignore")
                preset_step = load_scenario(preset, controller).solver.step
            seeds = [run(preset, controller, preset_step, s, args.duration) for s in SEEDS]
            ref = run(preset, controller, REFERENCE_STEP, None, args.duration)
            spread = {}
            for k in keys:
                values = [m[k] for m in seeds if m[k] is not None]
                spread[k] = (max(values) - min(values) if len(values) == len(seeds)
                             else None)
            rows = {}
            for step in STEPS:
                m = run(preset, controller, step, None, args.duration)
                ratios = {}
                for k in keys:
                    if m[k] is None or ref[k] is None:
                        ratios[k] = 0.0 if m[k] == ref[k] else math.inf
                        continue
                    scale = max(spread[k] or 0.0, 1e-9 * abs(ref[k]), 1e-300)
                    ratios[k] = abs(m[k] - ref[k]) / scale
                worst = max(ratios, key=ratios.get)
                agree = ratios[worst] <= 1.0
                rows[step] = {"metrics": {k: m[k] for k in keys}, "ratio": ratios,
                              "agrees": agree}
                print(f"{preset:10s} {controller:13s} {step:7.0e}  {ratios[worst]:8.2f} "
                      f"({worst}){'':4s} {'within' if agree else 'OUTSIDE'}", flush=True)
            out.setdefault(preset, {})[controller] = {
                "preset_step": preset_step, "reference": {k: ref[k] for k in keys},
                "seed_spread": spread, "seeds": [{k: m[k] for k in keys} for m in seeds],
                "steps": {f"{s:g}": r for s, r in rows.items()}}
    if args.json:
        with open(args.json, "w") as fh:
            json.dump(out, fh, indent=1)


if __name__ == "__main__":
    main()
