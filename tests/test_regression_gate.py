"""Regression gate: the paper scenarios' metrics are those of the engine before the
registry/records restructuring (commit recorded in tests/data/regression_d96ddee.json,
written by benchmarks/regression_metrics.py on that commit).

Ideal-mode metrics must agree to 1e-9 relative; rig-mode runs keep the arithmetic order,
so their metrics must agree to 1e-12 relative (bit-identical in practice: measured 0
differing numbers over the full `eots reproduce` on the restructured engine).
"""

from __future__ import annotations

import json
import math
import sys
from pathlib import Path

import pytest

sys.path.insert(0, str(Path(__file__).parents[1] / "benchmarks"))
from regression_metrics import CONTROLLERS, SCENARIOS, metrics

REFERENCE = json.loads((Path(__file__).parent / "data" / "regression_d96ddee.json").read_text())
TOLERANCE = {"ideal": 1e-9, "rig": 1e-12}


@pytest.fixture(scope="module")
def current():
    return metrics()


@pytest.mark.parametrize("scenario", SCENARIOS)
def test_metrics_equal_the_reference_engine(current, scenario: str) -> None:
    for controller in CONTROLLERS:
        want, got = REFERENCE["metrics"][scenario][controller], current[scenario][controller]
        assert got["mode"] == want["mode"]
        assert set(got) >= set(want), f"{scenario}/{controller}: metrics missing"
        rtol = TOLERANCE[want["mode"]]
        for key, w in want.items():
            if isinstance(w, float) and math.isfinite(w):
                assert got[key] == pytest.approx(w, rel=rtol, abs=1e-300), \
                    f"{scenario}/{controller} {key}: {got[key]!r} vs {w!r}"
            else:
                assert got[key] == w, f"{scenario}/{controller} {key}"
