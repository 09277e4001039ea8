"""Turn a validated :class:`GimbalScenario` into the two-axis engine's inputs (docs/gimbal.md)."""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import NamedTuple

import numpy as np

from eots.config.gimbal import base_motion_table
from eots.config.gimbal_scenario import GimbalAxis, GimbalScenario
from eots.control.registry import ControllerKind, controller_kind
from eots.model.axis import plant_vector
from eots.model.gimbal import gimbal_record
from eots.sim.inputs import ControllerInputs, RigInputs, Signals
from eots.sim.packing import pack_disturbance, pack_reference, pack_rig

RATE_SOURCES = {"encoder": 0, "gyro": 1, "blend": 2}  # engine_azel.RATE_*


class AzElPlant(NamedTuple):
    """Both axes' plant records, the gimbal record, the base motion table
    [t, ωx, ωy, ωz, ωx', ωy', ωz'], where the azimuth gyro sits (1: on the elevation
    gimbal, measuring the LOS cross-elevation rate; 0: on the azimuth gimbal) and what the
    controllers' angle is (1: a video tracker's, reference plus LOS error; 0: encoder plus
    navigation)."""

    az: np.void
    el: np.void
    gimbal: np.void
    base: np.ndarray
    xel_gyro: float
    tracker: float


class AzElControllers(NamedTuple):
    az: ControllerInputs
    el: ControllerInputs


class AzElSignals(NamedTuple):
    az: Signals
    el: Signals


class AzElSensors(NamedTuple):
    """Rate source code, blend weight, per-axis gyro [α, bias, count] and its white noise
    per sample (rows: azimuth, elevation), and whether the controllers' angle is the
    gyro-held angle (1.0) rather than encoder + navigation (0.0)."""

    rate_source: int
    blend: float
    gyro: np.ndarray
    gyro_noise: np.ndarray
    gyro_angle: float


@dataclass(frozen=True)
class PackedAzEl:
    kind: ControllerKind
    plant: AzElPlant
    controllers: AzElControllers
    signals: AzElSignals
    state0: np.ndarray


def _signals(axis: GimbalAxis, duration: float) -> Signals:
    rk, rp, rt = pack_reference(axis.reference, duration)
    dp, dt = pack_disturbance(axis.disturbance, duration)
    return Signals(ref_kind=rk, ref_params=rp, ref_table=rt, dist_params=dp, dist_table=dt)


def pack_azel(scenario: GimbalScenario) -> PackedAzEl:
    """Everything but the time grid and the rig."""
    kind = controller_kind(scenario.azimuth.controller.kind)
    drive = scenario.rig.drive_limit
    controllers = AzElControllers(*(kind.inputs(a.controller, a.controller_model, drive)
                                    for a in scenario.axes))
    plant = AzElPlant(az=plant_vector(scenario.azimuth.axis),
                      el=plant_vector(scenario.elevation.axis),
                      gimbal=gimbal_record(scenario.gimbal),
                      base=np.ascontiguousarray(base_motion_table(scenario.base_motion,
                                                                  scenario.duration)),
                      xel_gyro=float(scenario.sensors.azimuth_gyro == "cross-elevation"),
                      tracker=float(scenario.sensors.angle_source == "tracker"))
    state0 = np.concatenate([kind.initial(a.controller) for a in scenario.axes])
    return PackedAzEl(kind, plant, controllers,
                      AzElSignals(*(_signals(a, scenario.duration) for a in scenario.axes)),
                      state0)


def pack_azel_rig(scenario: GimbalScenario, substeps: int,
                  n_samples: int) -> tuple[RigInputs, RigInputs, AzElSensors]:
    """Each axis's sampled-loop inputs (own angle noise) and the sensors."""
    rig = scenario.rig
    rigs = [pack_rig(rig, a.controller_model, substeps, n_samples, seed_offset=i)
            for i, a in enumerate(scenario.axes)]
    gyro = np.zeros((2, 3))
    noise = np.zeros((2, n_samples))
    for i, a in enumerate(scenario.axes):
        if a.gyro is None:
            continue
        g = a.gyro
        gyro[i] = [1.0 - math.exp(-2 * math.pi * g.bandwidth * rig.sample_period), g.bias,
                   g.quantisation]
        std = g.noise_std(rig.sample_period)
        if std > 0:
            noise[i] = np.random.default_rng(g.seed).normal(0.0, std, n_samples)
    sensors = AzElSensors(rate_source=RATE_SOURCES[scenario.sensors.rate_source],
                          blend=float(scenario.sensors.blend), gyro=gyro, gyro_noise=noise,
                          gyro_angle=float(scenario.sensors.angle_source == "gyro"))
    return rigs[0], rigs[1], sensors
