"""The numbers the paper reports (docs/model.md §6), which the reproduction sets beside its own.

Experiment B (Table 2, ``sine``), experiment C (Table 3, ``multisine``), experiment A
(Fig. 6 text, ``step``). "This paper" is the proposed NFTSM controller, "[3]" the
AIBSM controller of the paper's reference [3]; eots compares them with its ``nftsm``
and its AIBSM baseline derived after [3] (docs/baselines.md §1).
"""

from __future__ import annotations

from types import MappingProxyType

PROPOSED, REF3 = "proposed", "[3]"

TABLES = MappingProxyType({
    "sine": {
        "source": "Table 2 (experiment B, Fig. 7)",
        PROPOSED: {"max_error_deg": 0.78, "max_error_pct": 3.9, "rms_error_deg": 0.2789},
        REF3: {"max_error_deg": 1.32, "max_error_pct": 6.6, "rms_error_deg": 0.4240},
    },
    "multisine": {
        "source": "Table 3 (experiment C, Fig. 8)",
        PROPOSED: {"max_error_deg": 1.13, "max_error_pct": 3.9, "rms_error_deg": 0.3081},
        REF3: {"max_error_deg": 2.76, "max_error_pct": 9.2, "rms_error_deg": 0.7002},
    },
})

STEP = MappingProxyType({
    "source": "§V-A text (experiment A, Fig. 6)",
    "settling_time_s": 0.9,
    "overshoot_pct": 0.0,
    "steady_state_error_deg": 0.01,
})

ENCODER_RESOLUTION_DEG = 0.01
"""The paper's absolute encoder (§V): one count, used as the 'no overshoot' tolerance."""
