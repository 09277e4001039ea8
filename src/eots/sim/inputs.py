"""The engine's structured inputs (DESIGN "Named inputs all the way down").

Kernels take these namedtuples instead of long positional lists; numba types them as
tuples, so a field access costs nothing. Built from a validated Scenario by
:mod:`eots.sim.packing`.
"""

from __future__ import annotations

from typing import NamedTuple

import numpy as np

from eots.control.params import ControllerInputs

__all__ = ["ControllerInputs", "RigInputs", "Signals", "Steps"]


class Signals(NamedTuple):
    """Reference yd(t) and disturbance Δ(t) in the packed forms of :mod:`eots.sim.waveforms`."""

    ref_kind: int
    ref_params: np.ndarray
    ref_table: np.ndarray
    dist_params: np.ndarray
    dist_table: np.ndarray


class Steps(NamedTuple):
    """Time grid: plant step h (s), steps (ideal) or samples (rig), log decimation, |ω|
    limit, and ``stop``: one int the loops poll; non-zero asks them to return (Ctrl-C).
    The ideal loop takes a step that starts with |ω − yd'| < ``refine_below`` (rad/s; 0:
    never) as ``refine_substeps`` substeps and counts those steps in ``refined[0]``
    (docs/numerics.md "NFTSM ideal: refinement at e2 = 0")."""

    h: float
    count: int
    log_every: int
    max_rate: float
    stop: np.ndarray
    refine_below: float
    refine_substeps: int
    refined: np.ndarray


class RigInputs(NamedTuple):
    """The sampled loop (docs/assumptions.md): sample period, plant steps per sample,
    encoder resolution (rad, 0 = none), angle noise per sample, rate estimator, delay."""

    ts: float
    substeps: int
    resolution: float
    noise: np.ndarray
    est_kind: int
    est_params: np.ndarray
    delay: bool
