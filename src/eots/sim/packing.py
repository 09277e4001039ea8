"""Turn validated configuration into the kernels' plain arrays (DESIGN "Layers")."""

from __future__ import annotations

import functools
import math
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from eots.config.plant import Axis
from eots.config.rig import BackwardDifference, Refinement, Rig, TrackingObserver
from eots.config.scenario import Scenario
from eots.config.signals import (
    Disturbance,
    RampReference,
    SineReference,
    StepReference,
    TableReference,
)
from eots.control.registry import ControllerKind, controller_kind
from eots.io.tables import read_columns
from eots.model.axis import plant_vector
from eots.sim.inputs import ControllerInputs, RigInputs, Signals, Steps
from eots.sim.rate_estimators import BACKWARD_DIFFERENCE, ESO
from eots.sim.waveforms import REF_RAMP, REF_SINE, REF_STEP, REF_TABLE

EMPTY_REF_TABLE = np.zeros((0, 4))
EMPTY_DIST_TABLE = np.zeros((0, 2))


@dataclass(frozen=True)
class Packed:
    """Kernel arguments for one scenario: plant record, controller kind, its parameter
    record and initial states, reference and disturbance."""

    plant: np.void
    kind: ControllerKind
    controller: ControllerInputs
    state0: np.ndarray
    signals: Signals


def pack_reference(ref, duration: float) -> tuple[int, np.ndarray, np.ndarray]:
    """(kind, params, table) for :func:`eots.sim.waveforms.reference_at`."""
    if isinstance(ref, SineReference):
        p = [ref.offset]
        for c in ref.components:
            p += [c.amplitude, 2 * math.pi * c.frequency, c.phase]
        return REF_SINE, np.array(p), EMPTY_REF_TABLE
    if isinstance(ref, StepReference):
        rise = ref.rise_time if ref.prefilter == "minimum-jerk" else 0.0
        return REF_STEP, np.array([ref.time, ref.amplitude, ref.initial, rise]), EMPTY_REF_TABLE
    if isinstance(ref, RampReference):
        return REF_RAMP, np.array([ref.time, ref.rate, ref.initial]), EMPTY_REF_TABLE
    if isinstance(ref, TableReference):
        cols = read_columns(ref.file, {"time": ref.time_unit, "angle": ref.angle_unit},
                            {"time": "s", "angle": "rad"}, increasing="time")
        t, y = cols["time"], cols["angle"]
        from scipy.interpolate import CubicSpline  # on first use: SciPy loads in ~1 s

        spline = CubicSpline(t, y)
        return REF_TABLE, np.zeros(1), np.column_stack([t, y, spline(t, 1), spline(t, 2)])
    raise TypeError(f"unknown reference {type(ref).__name__}")


@functools.lru_cache(maxsize=16)
def _lowpass(bandwidth: float, fs: float) -> tuple[tuple[float, ...], ...]:
    """The 2nd-order Butterworth of :func:`band_limited_noise` (designed once per band)."""
    from scipy.signal import butter  # on first use: a run that filters nothing never loads it

    return tuple(map(tuple, butter(2, bandwidth, fs=fs, output="sos")))


def band_limited_noise(std: float, bandwidth: float, duration: float, seed: int) -> np.ndarray:
    """Rows [t, Δ]: white Gaussian noise through a 2nd-order Butterworth at ``bandwidth``,
    rescaled to standard deviation ``std``, sampled at max(20 × bandwidth, 100 Hz)."""
    fs = max(20.0 * bandwidth, 100.0)
    n = math.ceil(duration * fs) + 2
    rng = np.random.default_rng(seed)
    white = rng.standard_normal(n + 200)
    from scipy.signal import sosfiltfilt

    x = sosfiltfilt(np.array(_lowpass(bandwidth, fs)), white)[100:100 + n]
    x *= std / (x.std() or 1.0)
    return np.column_stack([np.arange(n) / fs, x])


def pack_disturbance(dist: Disturbance, duration: float) -> tuple[np.ndarray, np.ndarray]:
    """(params, table) for :func:`eots.sim.waveforms.disturbance_at`."""
    p = [dist.constant]
    for s in dist.sines:
        p += [s.amplitude, 2 * math.pi * s.frequency, s.phase]
    table = EMPTY_DIST_TABLE
    if dist.noise is not None and dist.noise.std > 0:
        table = band_limited_noise(dist.noise.std, dist.noise.bandwidth, duration, dist.noise.seed)
    if dist.table is not None:
        cols = read_columns(Path(dist.table.file),
                            {"time": dist.table.time_unit, "torque": dist.table.torque_unit},
                            {"time": "s", "torque": "N*m"}, increasing="time")
        tab = np.column_stack([cols["time"], cols["torque"]])
        if table.shape[0]:
            grid = np.union1d(table[:, 0], tab[:, 0])
            table = np.column_stack([grid, np.interp(grid, table[:, 0], table[:, 1])
                                     + np.interp(grid, tab[:, 0], tab[:, 1])])
        else:
            table = tab
    return np.array(p), np.ascontiguousarray(table)


def pack_rate_estimator(rig: Rig, nominal: Axis) -> tuple[int, np.ndarray]:
    """(kind, params) for :func:`eots.sim.rate_estimators.estimate_rate`."""
    est = rig.rate_estimator
    ts = rig.sample_period
    if isinstance(est, BackwardDifference):
        alpha = 0.0 if est.cutoff is None else 1.0 - math.exp(-2 * math.pi * est.cutoff * ts)
        return BACKWARD_DIFFERENCE, np.array([float(est.window), alpha])
    if isinstance(est, TrackingObserver):
        m = nominal.motor
        wb = 2 * math.pi * est.bandwidth
        return ESO, np.array([wb, m.input_gain,
                              m.torque_constant * m.back_emf_constant / (m.inertia * m.resistance),
                              1.0 if est.use_model else 0.0, est.damping])
    raise TypeError(f"unknown rate estimator {type(est).__name__}")


def pack_rig(rig: Rig, nominal: Axis, substeps: int, n_samples: int,
             seed_offset: int = 0, *, silent_empty: bool = False) -> RigInputs:
    """The sampled loop's inputs, with the seeded angle noise of every sample (seed
    ``rig.seed + seed_offset``: the second gimbal axis draws its own noise). Without
    noise, ``silent_empty`` gives an empty array instead of zeros (the one-axis loop reads
    it as no noise; a batch of silent runs then holds no per-sample arrays)."""
    if rig.angle_noise_std > 0:
        noise = np.random.default_rng(rig.seed + seed_offset).normal(
            0.0, rig.angle_noise_std, n_samples)
    else:
        noise = np.zeros(0 if silent_empty else n_samples)
    est_kind, ep = pack_rate_estimator(rig, nominal)
    return RigInputs(ts=rig.sample_period, substeps=substeps,
                     resolution=rig.encoder_resolution, noise=noise, est_kind=est_kind,
                     est_params=ep, delay=bool(rig.computation_delay))


def pack_steps(h: float, count: int, log_every: int, max_rate: float,
               refine: Refinement | None = None) -> Steps:
    """The time grid; ``refine`` (``solver.refine``) the ideal loop's refinement near
    e2 = 0 (docs/numerics.md), none by default."""
    below, substeps = (0.0, 1) if refine is None else (refine.rate_error_below,
                                                        refine.substeps)
    return Steps(h=float(h), count=int(count), log_every=int(log_every),
                 max_rate=float(max_rate), stop=np.zeros(1, dtype=np.int64),
                 refine_below=float(below), refine_substeps=int(substeps),
                 refined=np.zeros(1, dtype=np.int64))


def pack(scenario: Scenario) -> Packed:
    """All kernel inputs of ``scenario`` but the time grid."""
    rk, rp, rt = pack_reference(scenario.reference, scenario.duration)
    dp, dt = pack_disturbance(scenario.disturbance, scenario.duration)
    gains = scenario.controller
    kind = controller_kind(gains.kind)
    return Packed(
        plant=plant_vector(scenario.axis),
        kind=kind,
        controller=kind.inputs(gains, scenario.controller_model, scenario.rig.drive_limit),
        state0=kind.initial(gains),
        signals=Signals(ref_kind=rk, ref_params=rp, ref_table=rt, dist_params=dp,
                        dist_table=dt),
    )
