"""Round trip of the friction identification over several seeds (docs/identification.md).

`python benchmarks/identification_roundtrip.py [N_SEEDS]`: `paper-2019-swapped` with
ωs = 1°/s, 0.001° encoder, 0.0002° angle noise, everything else default; prints the
relative error of each identified parameter per seed, as a Markdown table.
"""

from __future__ import annotations

import math
import sys
import warnings

from eots.config.presets import load_axis
from eots.identify.experiments import IDENTIFICATION_RIG
from eots.identify.workflow import experiment_job

DEG = math.pi / 180
NAMES = ("Fc", "Fs", "omega_s", "sigma2", "sigma0", "sigma1")


def main(n_seeds: int = 6) -> None:
    truth = load_axis("paper-2019-swapped").with_friction(stribeck_velocity=1.0 * DEG)
    print("| seed | " + " | ".join(NAMES) + " |")
    print("|---" * (len(NAMES) + 1) + "|")
    for seed in range(n_seeds):
        rig = IDENTIFICATION_RIG.model_copy(update={
            "encoder_resolution": 0.001 * DEG, "angle_noise_std": 0.0002 * DEG, "seed": seed})
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")
            table = experiment_job(truth, rig=rig).summary["comparison"]
        cells = [f"{100 * table[n]['relative_error']:+.2f} %" for n in NAMES]
        print(f"| {seed} | " + " | ".join(cells) + " |")


if __name__ == "__main__":
    main(int(sys.argv[1]) if len(sys.argv) > 1 else 6)
