"""The two-axis presets' plant step (1 ms, one step per sample; docs/numerics.md,
"Step convergence") keeps their LOS metrics: AIBSM on ``stab-ship`` and ``track-ship``,
60 s on the rig, at the preset step against a 5e-5 s run with the same seeds, with the
tracking gains the numbers below were measured with (the presets run the stabilization
family since issue 21 item 4).

The rig loop is a discontinuous map (the encoder quantiser), so only metrics converge.
Measured (``python benchmarks/step_convergence_azel.py``): total LOS RMS 86.91 µrad at
1e-3 s against 86.99 at 1e-5 s on ``stab-ship``, 90.03 against 90.04 on ``track-ship``;
a change of noise seed moves them by 0.45 and 0.18 µrad (standard deviation over six
seeds). The tolerance, 1 % of the total RMS (0.87 and 0.90 µrad), leaves room for twice
that seed spread. On the rig the quantiser and the noise, not the plant step, set these
metrics, so what this guards is the engine at one step per sample, not the choice of
step; the choice is made in docs/numerics.md.
"""

from __future__ import annotations

import warnings

import pytest

from eots import load_scenario, simulate
from eots.analysis.gimbal_metrics import gimbal_summary

PRESET_STEP = 1e-3  # s
FINE_STEP = 5e-5  # s
REL = 0.01


def los_rms_total(name: str, step: float | None) -> float:
    """Total LOS RMS [µrad] of the preset with AIBSM, at its own step or at ``step``."""
    overrides = None if step is None else {"solver": {"step": f"{step} s"}}
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        sc = load_scenario(name, "aibsm", gains="tracking", overrides=overrides)
        return gimbal_summary(simulate(sc))["los_rms_urad"]["total"]


@pytest.mark.parametrize("name", ["stab-ship", "stab-vehicle", "track-ship"])
def test_two_axis_presets_step_once_per_sample(name) -> None:
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        sc = load_scenario(name, "aibsm")
    assert sc.solver.step == PRESET_STEP
    assert sc.rig.sample_period == pytest.approx(PRESET_STEP, rel=1e-12)


@pytest.mark.parametrize("name", ["stab-ship", "track-ship"])
def test_preset_step_keeps_the_los_rms_within_the_seed_spread(name) -> None:
    preset, fine = los_rms_total(name, None), los_rms_total(name, FINE_STEP)
    assert preset == pytest.approx(fine, rel=REL)
