"""Reliability verdicts of identified parameters (docs/identification.md, "Reliability").

A fitted value is *reliable* unless one of the conditions below applies to it; each
condition adds a reason naming what was seen and the threshold. ``Reliability`` maps
parameter names to their reasons (an empty list is a reliable parameter).

- on a bound, or a standard error above ``UNDETERMINED`` of the value;
- a misfit: an RMS residual above ``MISFIT`` times the noise floor of the measurement;
- an ill-conditioned Jacobian: the parameter takes part in a direction of the
  column-scaled Jacobian whose singular value is below ``RCOND`` of the largest;
- data flagged by the test (speeds below the quantisation limit, drive saturation)
  carrying most of the parameter's information: without it the standard error would be
  more than ``LEANING`` times larger.
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np

from eots.identify.diagnostics import UNDETERMINED

#: An RMS residual above this many noise floors: the model does not describe the data.
MISFIT = 3.0
#: Singular values of the column-scaled Jacobian below this fraction of the largest.
RCOND = 1e-6
#: A parameter whose standard error from the unflagged data alone exceeds this many
#: times the full one leans on the flagged data (they carry over 75 % of its information).
LEANING = 2.0
#: A component of a near-null right singular vector above this involves the parameter.
INVOLVED = 0.1

Reliability = dict[str, list[str]]


def reason(reliability: Reliability, name: str) -> str | None:
    """The reasons against ``name`` joined into one sentence, or None when reliable."""
    return "; ".join(reliability[name]) or None


def spread(names: Sequence[str], values: np.ndarray, stderr: np.ndarray,
           on_bound: np.ndarray) -> Reliability:
    """Reasons for parameters on a bound or with a relative standard error above
    ``UNDETERMINED`` (a NaN standard error counts as undetermined)."""
    out: Reliability = {n: [] for n in names}
    for name, value, err, bound in zip(names, values, stderr, on_bound, strict=True):
        if bound:
            out[name].append("ended on a bound of the search")
        if not err <= UNDETERMINED * abs(value):
            out[name].append(f"standard error {err:.2g} is above {UNDETERMINED:.0%} of the "
                             "value")
    return out


def misfit(names: Sequence[str], rms: float, floor: float, unit: str, source: str
           ) -> Reliability:
    """Every parameter is unreliable when the RMS residual exceeds ``MISFIT`` floors."""
    out: Reliability = {n: [] for n in names}
    if floor > 0 and rms > MISFIT * floor:
        for name in names:
            out[name].append(f"misfit: RMS residual {rms:.3g} {unit} is {rms / floor:.0f}× "
                             f"the noise floor {floor:.3g} {unit} ({source}), above the "
                             f"limit of {MISFIT:g}×")
    return out


def _scaled(jacobian: np.ndarray, values: np.ndarray) -> np.ndarray:
    """The Jacobian with each column multiplied by its parameter's magnitude (unit-free)."""
    return jacobian * np.where(values != 0, np.abs(values), 1.0)


def _involvement(rows: np.ndarray, n: int) -> tuple[np.ndarray, float]:
    """Per parameter, the norm of its components in the near-null space of ``rows``
    (singular values below ``RCOND`` of the largest, and any missing rank); and the
    condition number."""
    if rows.shape[0] == 0:
        return np.ones(n), np.inf
    _, s, vt = np.linalg.svd(rows, full_matrices=False)
    if not s[0] > 0:
        return np.ones(n), np.inf
    strong = vt[s >= RCOND * s[0]]
    # the right singular vectors form an orthonormal basis: what the strong ones miss of
    # each parameter's unit vector lies in the near-null space
    involvement = np.sqrt(np.clip(1.0 - np.sum(strong ** 2, axis=0), 0.0, 1.0))
    condition = s[0] / s[-1] if s.size == n and s[-1] > 0 else np.inf
    return involvement, float(condition)


def ill_conditioned(names: Sequence[str], jacobian: np.ndarray, values: np.ndarray
                    ) -> Reliability:
    """Parameters in near-null directions of the Jacobian with columns scaled by the values
    (so that the test does not depend on units)."""
    involvement, condition = _involvement(_scaled(jacobian, values), len(names))
    return {name: [f"ill-conditioned Jacobian (condition number {condition:.2g}, limit "
                   f"{1 / RCOND:.0g}): the data cannot separate it from the other "
                   "parameters"] if weight > INVOLVED else []
            for name, weight in zip(names, involvement, strict=True)}


def leaning_on(names: Sequence[str], jacobian: np.ndarray, values: np.ndarray,
               flagged: np.ndarray, condition: str) -> Reliability:
    """Parameters that the unflagged rows alone do not determine, or determine with more
    than ``LEANING`` times the standard error of all rows."""
    out: Reliability = {n: [] for n in names}
    if not flagged.any():
        return out
    scaled = _scaled(jacobian, values)
    clean_rows = scaled[~flagged]
    involvement, _ = _involvement(clean_rows, len(names))
    full = np.diag(np.linalg.pinv(scaled.T @ scaled))
    clean = np.diag(np.linalg.pinv(clean_rows.T @ clean_rows))
    for k, name in enumerate(names):
        if involvement[k] > INVOLVED or not np.sqrt(clean[k]) <= LEANING * np.sqrt(full[k]):
            out[name].append(f"rests on {int(flagged.sum())} of {flagged.size} runs "
                             f"{condition}")
    return out


def merge(*parts: Reliability) -> Reliability:
    """The union of the reasons of several checks, in order, without repeats."""
    out: Reliability = {}
    for part in parts:
        for name, why in part.items():
            kept = out.setdefault(name, [])
            kept.extend(r for r in why if r not in kept)
    return out
