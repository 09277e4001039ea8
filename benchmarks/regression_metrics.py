"""Write the regression gate's reference metrics:
`python benchmarks/regression_metrics.py OUT.json`.

Every paper scenario × controller id, shortened to 3 s, through `eots.analysis.metrics.summary`;
the rig scenarios at a plant step of ``RIG_STEP`` (their presets' step on the reference
commit), so that the gate checks the engine whatever step the presets choose
(docs/numerics.md "The rig step").
tests/test_regression_gate.py compares the current engine with the file this wrote on an
older commit (the commit is recorded in the file).
"""

from __future__ import annotations

import json
import subprocess
import sys
import warnings

from eots.analysis.metrics import summary
from eots.config.presets import load_scenario

SCENARIOS = ("sim-sine", "step-ideal", "sine-ideal", "multisine-ideal", "step", "sine",
             "multisine")
CONTROLLERS = ("nftsm", "aibsm", "pid", "nftsm-nocomp", "nftsm-fixed")
DURATION = "3 s"
RIG_STEP = "1e-4 s"


def metrics() -> dict[str, dict[str, dict[str, float]]]:
    out: dict[str, dict[str, dict[str, float]]] = {}
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        from eots.sim.simulate import simulate

        for s in SCENARIOS:
            out[s] = {}
            for c in CONTROLLERS:
                sc = load_scenario(s, c, overrides={"duration": DURATION})
                if sc.rig.mode == "rig":
                    sc = load_scenario(s, c, overrides={"duration": DURATION,
                                                        "solver": {"step": RIG_STEP}})
                out[s][c] = {"mode": sc.rig.mode, **summary(simulate(sc))}
    return out


if __name__ == "__main__":
    commit = subprocess.run(["git", "rev-parse", "HEAD"], capture_output=True, text=True,
                            check=False).stdout.strip()
    doc = {"commit": commit, "duration": DURATION, "metrics": metrics()}
    with open(sys.argv[1], "w") as fh:
        json.dump(doc, fh, indent=1, sort_keys=True)
