"""The ``rate-loop`` kind (docs/rate_loop.md): its law, states and tuning search space.

The space keeps the cascade the gains model requires (docs/rate_loop.md §3): the rate
loop's PI zero a fraction of its gain (K_i = r_i K_p², r_i < 1), the outer loop a
fraction of the rate loop (K_θ = r_θ K_p, r_θ ≤ 0.3) and its integral a fraction of
K_θ² (K_iθ = r_iθ K_θ², r_iθ < 0.3): the nominal quartic is Hurwitz for every point.
Filters and friction feed-forward are fixed at none (a tuned lead or notch needs a
plant with the mode it shapes).
"""

from __future__ import annotations

from typing import Any

from eots.config.controllers import RateLoopGains
from eots.control.rate_loop import STATES, UNITS, initial_state, rate_loop_law
from eots.control.registry import ControllerKind, CTemplate, register
from eots.control.search_space import Param, SearchSpace


def _build(point: dict[str, float], fixed: dict[str, Any], nominal) -> dict[str, Any]:
    kp = point["kp_rate"]
    k_theta = point["k_theta_ratio"] * kp
    return {"kind": "rate-loop", "kp_rate": kp, "ki_rate": point["ki_rate_ratio"] * kp * kp,
            "k_theta": k_theta, "ki_theta": point["ki_theta_ratio"] * k_theta * k_theta}


RATE_LOOP = register(ControllerKind(
    name="rate-loop", label="Rate loop (PI + filters)", short_label="Rate loop",
    gains=RateLoopGains,
    law=rate_loop_law,
    gain_fields=("k_theta", "ki_theta", "kp_rate", "ki_rate", "lead_on", "lead_zero",
                 "lead_pole", "notch_on", "notch_omega", "notch_zeta_pole", "notch_zeta_zero",
                 "friction_ff", "ff_width"),
    states=STATES, state_units=UNITS, initial_state=initial_state,
    c_template=CTemplate("eots.codegen.templates_rate_loop",
                         {"rate-loop": "rate-loop stabilizer (docs/rate_loop.md §1)"}),
    search_space=SearchSpace(
        params=(Param("kp_rate", 30.0, 600.0), Param("ki_rate_ratio", 0.01, 0.5),
                Param("k_theta_ratio", 0.01, 0.3), Param("ki_theta_ratio", 1e-3, 0.3)),
        # docs/rate_loop.md §3: 25 Hz rate loop, PI zero at Kp/5, 3 Hz outer loop
        start={"kp_rate": 160.0, "ki_rate_ratio": 0.2, "k_theta_ratio": 0.12,
               "ki_theta_ratio": 0.05},
        build=_build)))
