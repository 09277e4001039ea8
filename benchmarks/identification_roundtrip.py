"""Round trip of the friction identification (docs/identification.md), as Markdown tables.

`python benchmarks/identification_roundtrip.py [N_SEEDS]`:

1. `paper-2019-swapped` with ωs = 1°/s, 0.001° encoder, 0.0002° angle noise, everything
   else default: the relative error of each identified parameter per seed, the verdict
   and the residuals over their noise floors (static, presliding);
2. the unmodified `paper-2019-swapped` (published ωs = 0.01 °/s) with the default rig
   (0.01° encoder, 1 kHz) and with the README's form (1e-6° encoder, 150 rad/s loop,
   slowest speed 0.002 °/s): errors and verdicts, and the wall time of each experiment.
"""

from __future__ import annotations

import math
import sys
import time
import warnings

from eots.config.presets import load_axis
from eots.identify.experiments import IDENTIFICATION_RIG, StaticExperiment
from eots.identify.workflow import experiment_job

DEG = math.pi / 180
NAMES = ("Fc", "Fs", "omega_s", "sigma2", "sigma0", "sigma1")
FORMS = {
    "default rig (0.01° encoder, 60 rad/s)": ({}, {}),
    "README form (1e-6° encoder, 150 rad/s, from 0.002 °/s)": (
        {"encoder_resolution": 1e-6 * DEG}, {"loop_bandwidth": 150.0, "min_speed": 0.002 * DEG}),
}


def _run(truth, rig_changes, design_changes):
    rig = IDENTIFICATION_RIG.model_copy(update=rig_changes)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        start = time.perf_counter()
        outcome = experiment_job(truth, rig=rig,
                                 static_design=StaticExperiment(**design_changes))
        return outcome, time.perf_counter() - start


def _error(row) -> str:
    error = "—" if row["relative_error"] is None else f"{100 * row['relative_error']:+.2f} %"
    return error if row["reliable"] else f"{error} ✗"


def _ratios(outcome) -> str:
    static = f"{outcome.static.rms_ / outcome.static.noise_floor_:.2f}"
    fit = outcome.presliding
    dynamic = "—" if fit is None or fit.noise_floor_ is None else \
        f"{fit.rms_ / fit.noise_floor_:.2f}"
    return f"{static} | {dynamic}"


def main(n_seeds: int = 6) -> None:
    truth = load_axis("paper-2019-swapped").with_friction(stribeck_velocity=1.0 * DEG)
    print("| seed | " + " | ".join(NAMES) + " | verdict | static RMS / floor | "
          "presliding RMS / floor |")
    print("|---" * (len(NAMES) + 4) + "|")
    for seed in range(n_seeds):
        outcome, _ = _run(truth, {"encoder_resolution": 0.001 * DEG,
                                  "angle_noise_std": 0.0002 * DEG, "seed": seed}, {})
        table = outcome.summary["comparison"]
        verdict = "reliable" if not outcome.unreliable else \
            "unreliable: " + ", ".join(outcome.unreliable)
        print(f"| {seed} | " + " | ".join(_error(table[n]) for n in NAMES) +
              f" | {verdict} | {_ratios(outcome)} |")
    print()
    print("| `paper-2019-swapped`, published ωs | " + " | ".join(NAMES) + " | wall time |")
    print("|---" * (len(NAMES) + 2) + "|")
    published = load_axis("paper-2019-swapped")
    for label, (rig_changes, design_changes) in FORMS.items():
        outcome, seconds = _run(published, rig_changes, design_changes)
        table = outcome.summary["comparison"]
        print(f"| {label} | " + " | ".join(_error(table[n]) for n in NAMES) +
              f" | {seconds:.1f} s |")
    print("\n✗: marked unreliable (exit code 3, no identified.toml)")


if __name__ == "__main__":
    main(int(sys.argv[1]) if len(sys.argv) > 1 else 6)
