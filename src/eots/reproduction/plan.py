"""What ``eots reproduce`` runs: the paper's scenarios (docs/model.md §6) × every controller.

Each experiment of the paper exists as a rig scenario (sampled, quantised, saturated:
the experiment-like loop) and as its ``-ideal`` variant (continuous loop, same plant,
disturbance and drive limit), so every claim can be checked under both loops.
"""

from __future__ import annotations

from dataclasses import dataclass

QUICK_DURATION_S = 3.0
"""``--quick`` shortens every run to this (or less): same outputs, short signals."""


@dataclass(frozen=True)
class PaperScenario:
    """A preset scenario id, the paper figure it reproduces and its experiment."""

    id: str
    figure: str
    experiment: str
    paper_id: str

    @property
    def is_step(self) -> bool:
        return self.paper_id == "step"


SCENARIOS: tuple[PaperScenario, ...] = (
    PaperScenario("sim-sine", "Fig. 3", "simulation, 1° sine at 0.3 Hz", "sim-sine"),
    PaperScenario("step", "Fig. 6", "experiment A, 20° step", "step"),
    PaperScenario("sine", "Fig. 7", "experiment B, 20° sine at 0.01 Hz", "sine"),
    PaperScenario("multisine", "Fig. 8", "experiment C, 20° @ 0.01 Hz + 10° @ 0.04 Hz",
                  "multisine"),
    PaperScenario("step-ideal", "Fig. 6", "experiment A, ideal loop", "step"),
    PaperScenario("sine-ideal", "Fig. 7", "experiment B, ideal loop", "sine"),
    PaperScenario("multisine-ideal", "Fig. 8", "experiment C, ideal loop", "multisine"),
)
SCENARIO_BY_ID = {s.id: s for s in SCENARIOS}

CONTROLLERS: tuple[str, ...] = ("nftsm", "aibsm", "pid", "nftsm-nocomp", "nftsm-fixed")
"""The paper's controllers and NFTSM's ablations: what `eots reproduce` runs (a
stabilizer such as ``rate-loop`` is not part of the paper's comparison)."""
CONTROLLER_LABELS = {
    "nftsm": "NFTSM (proposed)",
    "aibsm": "AIBSM (after [3])",
    "pid": "PID + friction FF",
    "nftsm-nocomp": "NFTSM, no friction compensation",
    "nftsm-fixed": "NFTSM, estimates not adapted",
}
COMPARED = ("nftsm", "aibsm")
"""The pair every paper figure compares (blue and green curves in the paper)."""
PROPOSED, RIVAL = COMPARED
KINDS = ("nftsm", "aibsm", "pid")
"""The paper's controllers without the ablations: the comparison and gains tables."""
ABLATIONS = ("nftsm-nocomp", "nftsm-fixed")
"""NFTSM without compensation, NFTSM without adaptation (docs/baselines.md §3)."""
