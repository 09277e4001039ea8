"""Rate estimation from the quantised angle in rig mode (docs/model.md §3a.6).

- kind 0, backward difference: ω̂ = (θ_k − θ_{k−N})/(N Ts) (shorter window at start-up),
  optionally low-passed: ω̂ ← ω̂ + α (ω_raw − ω̂), α = 1 − exp(−2π f_c Ts).
  ep = [N, α].
- kind 1, extended-state observer (linear ESO, advanced by forward Euler at Ts), with
  its characteristic polynomial (s + ω_b)(s² + 2ζω_b s + ω_b²), c = 2ζ + 1 (ζ = 1: all
  poles at −ω_b):
  e = θ_m − θ̂;  θ̂ += Ts(ω̂ + c ω_b e);  ω̂ += Ts(â + m (b U − a_e ω̂) + c ω_b² e);
  â += Ts ω_b³ e, with m = 1 when the motor model is used. â absorbs friction and
  disturbance, so a constant torque leaves no rate bias. ep = [ω_b, b, a_e, m, ζ].
``memory`` holds the estimator's state between samples (size ``MEMORY``).
"""

from __future__ import annotations

import numpy as np
from numba import njit

BACKWARD_DIFFERENCE, ESO = 0, 1
MAX_WINDOW = 1000
MEMORY = 4 + MAX_WINDOW


@njit(cache=True, error_model="numpy")
def estimate_rate(kind: int, ep: np.ndarray, memory: np.ndarray, k: int, angle: float,
                  ts: float, u_prev: float) -> float:
    """Rate estimate at sample k from the measured angle (rad/s)."""
    if kind == BACKWARD_DIFFERENCE:
        n = int(ep[0])
        ring = 4  # memory[4:4 + n] holds the last n angles (indexed, not sliced: no view)
        if k == 0:
            for i in range(n):
                memory[ring + i] = angle
            memory[0] = 0.0
            return 0.0
        span = min(k, n)
        raw = (angle - memory[ring + k % n]) / (span * ts)
        memory[ring + k % n] = angle
        alpha = ep[1]
        if alpha > 0.0:
            memory[0] += alpha * (raw - memory[0])
        else:
            memory[0] = raw
        return memory[0]
    wb, b, ae, m, c = ep[0], ep[1], ep[2], ep[3], 2.0 * ep[4] + 1.0
    if k == 0:
        memory[0], memory[1], memory[2] = angle, 0.0, 0.0
        return 0.0
    e = angle - memory[0]
    th, om, acc = memory[0], memory[1], memory[2]
    memory[0] = th + ts * (om + c * wb * e)
    memory[1] = om + ts * (acc + m * (b * u_prev - ae * om) + c * wb * wb * e)
    memory[2] = acc + ts * wb * wb * wb * e
    return memory[1]
