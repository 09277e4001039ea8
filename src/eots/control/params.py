"""The controller parameter record: what a law knows, in one named layout (DESIGN "Named inputs").

Every controller's record starts with the same fields: the nominal axis model the law
believes in (μ = ν = 1), the drive limit, the estimation options (docs/model.md §3, §3a)
and the boundary layer; then the law's own gains (``ControllerKind.gain_fields``, read
from the gains model by name). Kernels read ``p.inertia``, ``p.k1``, …
"""

from __future__ import annotations

import math
from typing import NamedTuple

import numpy as np

from eots.config.plant import Axis
from eots.model.axis import model_values
from eots.model.records import float_dtype, make_record

NOMINAL_FIELDS = ("inertia", "torque_constant", "back_emf_constant", "resistance", "sigma0",
                  "sigma1", "sigma2", "coulomb", "stiction", "stribeck_velocity")
ESTIMATION_FIELDS = ("umax", "mu_lo", "mu_hi", "nu_lo", "nu_hi", "delta_bound", "z_bound",
                     "projection", "compensation", "adaptation", "gamma", "eta1", "eta2",
                     "eta3", "bl_kind", "bl_width")
COMMON_FIELDS = NOMINAL_FIELDS + ESTIMATION_FIELDS
BL_CODES = {"none": 0, "sat": 1, "tanh": 2}


#: Index of ``umax`` in every record's float buffer (the engine saturates U with it).
UMAX = COMMON_FIELDS.index("umax")


class ControllerInputs(NamedTuple):
    """What the engine knows of a controller: the address of its compiled law
    (:mod:`eots.control.law_abi`), its parameter record as float64 values (the record's
    fields in order) and the bounds its states are clamped into."""

    law: int
    params: np.ndarray
    lower: np.ndarray
    upper: np.ndarray


def record_values(record: np.void) -> np.ndarray:
    """The float64 fields of ``record`` as a contiguous array (the same bytes)."""
    return np.array([record], dtype=record.dtype).view(np.float64).copy()


def param_dtype(gain_fields: tuple[str, ...]) -> np.dtype:
    """The record dtype of a controller with law gains ``gain_fields``."""
    clash = set(gain_fields) & set(COMMON_FIELDS)
    if clash:
        raise ValueError(f"gain names {sorted(clash)} clash with the common controller fields")
    return float_dtype(COMMON_FIELDS + tuple(gain_fields))


def common_values(gains, nominal: Axis, drive_limit: float | None) -> dict[str, float]:
    """The common fields: nominal model, drive limit, estimation options (0 if absent)."""
    f = nominal.friction
    values = {name: v for name, v in model_values(nominal).items() if name in NOMINAL_FIELDS}
    values |= {"umax": math.inf if drive_limit is None else drive_limit,
               "mu_lo": f.mu_bounds.low, "mu_hi": f.mu_bounds.high,
               "nu_lo": f.nu_bounds.low, "nu_hi": f.nu_bounds.high, "z_bound": f.bristle_bound}
    est = getattr(gains, "estimation", None)
    values |= {"delta_bound": est.delta_bound if est else 0.0,
               "projection": float(est.projection) if est else 0.0,
               "compensation": float(est.compensation) if est else 0.0,
               "adaptation": float(est.adaptation) if est else 0.0,
               "gamma": est.gamma if est else 0.0, "eta1": est.eta1 if est else 0.0,
               "eta2": est.eta2 if est else 0.0, "eta3": est.eta3 if est else 0.0}
    layer = getattr(gains, "boundary_layer", None)
    values |= {"bl_kind": BL_CODES[layer.kind] if layer else 0.0,
               "bl_width": layer.width if layer else 0.0}
    return values


def controller_params(dtype: np.dtype, gains, nominal: Axis,
                      drive_limit: float | None) -> np.void:
    """The record of ``gains`` with the controller's ``nominal`` axis model."""
    law = {name: getattr(gains, name) for name in dtype.names[len(COMMON_FIELDS):]}
    return make_record(dtype, common_values(gains, nominal, drive_limit) | law)
