"""The engine's structured inputs (DESIGN "Named inputs all the way down").

Kernels take these namedtuples instead of long positional lists; numba types them as
tuples, so a field access costs nothing. Built from a validated Scenario by
:mod:`eots.sim.packing`.
"""

from __future__ import annotations

from typing import NamedTuple

import numpy as np

from eots.control.params import ControllerInputs

__all__ = ["Batch", "ControllerBatch", "ControllerInputs", "Ragged", "RigBatch", "RigInputs",
           "Signals", "SignalsBatch", "Steps", "StepsBatch"]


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
    encoder resolution (rad, 0 = none), angle noise per sample (the one-axis loop reads an
    empty array as none), rate estimator, delay."""

    ts: float
    substeps: int
    resolution: float
    noise: np.ndarray
    est_kind: int
    est_params: np.ndarray
    delay: bool


class Ragged(NamedTuple):
    """Per-run arrays of one field concatenated along axis 0: run i's rows are
    ``values[at[i]:at[i + 1]]`` (a batch's runs may have tables of different lengths)."""

    values: np.ndarray
    at: np.ndarray


class SignalsBatch(NamedTuple):
    """:class:`Signals` of many runs: ``ref_kind`` per run, the arrays as :class:`Ragged`."""

    ref_kind: np.ndarray
    ref_params: Ragged
    ref_table: Ragged
    dist_params: Ragged
    dist_table: Ragged


class StepsBatch(NamedTuple):
    """:class:`Steps` of many runs, one entry per run (``refined``: one counter per run);
    one ``stop`` flag for all."""

    h: np.ndarray
    count: np.ndarray
    log_every: np.ndarray
    max_rate: np.ndarray
    stop: np.ndarray
    refine_below: np.ndarray
    refine_substeps: np.ndarray
    refined: np.ndarray


class ControllerBatch(NamedTuple):
    """:class:`ControllerInputs` of many runs: law addresses, the records' values and the
    bounds, one row per run."""

    law: np.ndarray
    params: np.ndarray
    lower: np.ndarray
    upper: np.ndarray


class Batch(NamedTuple):
    """What every run of a batch needs: plant records, controllers, signals, time grids."""

    plants: np.ndarray
    controller: ControllerBatch
    signals: SignalsBatch
    steps: StepsBatch


class RigBatch(NamedTuple):
    """:class:`RigInputs` of many runs (noise and estimator parameters as :class:`Ragged`)."""

    ts: np.ndarray
    substeps: np.ndarray
    resolution: np.ndarray
    noise: Ragged
    est_kind: np.ndarray
    est_params: Ragged
    delay: np.ndarray
