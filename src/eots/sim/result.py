"""Result: named time series in SI plus the scenario that made them (DESIGN "Result")."""

from __future__ import annotations

import json
from collections.abc import Mapping
from dataclasses import dataclass, field
from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np

if TYPE_CHECKING:
    import pandas as pd

SIGNAL_UNITS: dict[str, str] = {
    "t": "s", "yd": "rad", "yd_rate": "rad/s", "yd_accel": "rad/s**2", "angle": "rad",
    "rate": "rad/s", "bristle": "rad", "voltage": "V", "friction": "N*m",
    "disturbance": "N*m", "angle_meas": "rad", "rate_meas": "rad/s", "sliding": "-",
    "friction_est": "N*m", "error": "rad",
    # two-axis runs (docs/gimbal.md): shared signals; per-axis ones carry _az / _el
    "los_el": "rad", "los_xel": "rad", "base_rate_x": "rad/s", "base_rate_y": "rad/s",
    "base_rate_z": "rad/s", "los_rate_el": "rad/s", "los_rate_xel": "rad/s",
    "locked_rate_el": "rad/s", "locked_rate_xel": "rad/s", "inertial_angle": "rad",
    "inertial_rate": "rad/s",
}


def unit_of(name: str, state_units: Mapping[str, str] | None = None) -> str:
    """The SI unit of signal ``name`` (a two-axis signal's _az / _el suffix dropped); the
    controller's states from ``state_units`` (its kind's :attr:`state_units`)."""
    units = {**SIGNAL_UNITS, **(state_units or {})}
    if name in units:
        return units[name]
    base, _, suffix = name.rpartition("_")
    return units.get(base, "-") if suffix in ("az", "el") else "-"


def state_units_of(scenario: Mapping[str, Any]) -> Mapping[str, str]:
    """The state units of the kind that ran ``scenario`` (a dict; one or two axes),
    none when that kind is not registered."""
    from eots.control.registry import kinds

    axes = scenario.get("axes") or [scenario]
    kind = (axes[0].get("controller") or {}).get("kind")
    return next((k.state_units for k in kinds() if k.name == kind), {})


def sidecar(path: Path) -> Path:
    """The JSON sidecar of a CSV trace: the file's own name plus ``.json``."""
    return path.with_name(path.name + ".json")


def _name(column: str) -> str:
    return column.split(" [", 1)[0]


@dataclass
class Result:
    """A simulation's signals (SI) with ``scenario`` (a dict) and ``meta``.

    Signals: ``t, yd, yd_rate, yd_accel, angle, rate, bristle, voltage, friction,
    disturbance, angle_meas, rate_meas`` and the controller's internals ``sliding``
    (s for NFTSM, e2 for AIBSM, e1 for PID), ``friction_est`` (F̂), ``zhat, muhat,
    nuhat, deltahat, integral``; ``error`` = angle − yd.

    ``meta``: ``step_s``, ``mode``, ``controller``, ``status``, and in an ideal run with
    ``[solver.refine]`` ``refined_steps``, the number of steps taken as substeps.

    A run that diverged under ``simulate(..., throw=False)`` has ``success = False``,
    a ``message`` with the time and state of failure, and the signals up to that time
    (python-control's ``TimeResponseData.success``/``message``).
    """

    signals: dict[str, np.ndarray]
    scenario: dict[str, Any] = field(default_factory=dict)
    meta: dict[str, Any] = field(default_factory=dict)
    #: False when the run stopped early (``simulate(..., throw=False)``); ``message`` says why
    success: bool = True
    message: str = ""

    def __post_init__(self) -> None:
        if "error" not in self.signals and {"angle", "yd"} <= self.signals.keys():
            self.signals["error"] = self.signals["angle"] - self.signals["yd"]

    def __getitem__(self, name: str) -> np.ndarray:
        return self.signals[name]

    def __getattr__(self, name: str) -> np.ndarray:
        signals = self.__dict__.get("signals", {})
        if name in signals:
            return signals[name]
        raise AttributeError(name)

    @property
    def names(self) -> list[str]:
        return list(self.signals)

    def to_frame(self) -> pd.DataFrame:
        """A pandas DataFrame with one column per signal, the unit in each column name."""
        import pandas as pd  # on first use: a run that writes no table never loads it

        states = state_units_of(self.scenario)
        return pd.DataFrame({f"{k} [{unit_of(k, states)}]": v for k, v in self.signals.items()})

    def save(self, path: str | Path) -> Path:
        """Write CSV or Parquet, chosen by the extension; the scenario goes in a sidecar
        named after the file (``trace.csv`` → ``trace.csv.json``) for CSV and in the
        file's metadata for Parquet. Each file is written under a temporary name and
        renamed when complete; a CSV and its sidecar are renamed together once both are
        written (:func:`eots.io.outputs.atomic_write_all`), so a failed save never leaves
        a trace beside the sidecar of another run. A non-finite number in the scenario
        or ``meta`` is refused before anything is written (``NonFiniteError`` naming its
        key)."""
        from eots.io.jsonout import dumps_finite
        from eots.io.outputs import atomic_write, atomic_write_all

        path = Path(path)
        frame = self.to_frame()
        meta = dumps_finite({"scenario": self.scenario, "meta": self.meta,
                             "success": self.success, "message": self.message})
        if path.suffix == ".csv":
            with atomic_write_all([path, sidecar(path)]) as (trace, side):
                frame.to_csv(trace, index=False, float_format="%.17g")
                side.write_text(meta)
        elif path.suffix in (".parquet", ".pq"):
            import pyarrow as pa
            import pyarrow.parquet as pq

            table = pa.Table.from_pandas(frame, preserve_index=False)
            table = table.replace_schema_metadata({**(table.schema.metadata or {}),
                                                   b"eots": meta.encode()})
            with atomic_write(path) as tmp:
                pq.write_table(table, tmp)
        else:
            raise ValueError(f"{path}: unknown extension {path.suffix!r}; use .csv or .parquet")
        return path

    @classmethod
    def load(cls, path: str | Path) -> Result:
        """Read a file written by :meth:`save`."""
        from eots.io.paths import check_regular_file

        path = Path(path)
        if path.suffix not in (".csv", ".parquet", ".pq"):
            raise ValueError(f"{path}: unknown extension {path.suffix!r}; use .csv or .parquet")
        check_regular_file(path, kind="a trace file")
        info: dict[str, Any] = {}
        if path.suffix == ".csv":
            import pandas as pd

            frame = pd.read_csv(path)
            side = next((p for p in (sidecar(path), path.with_suffix(".json")) if p.exists()),
                        None)  # ``trace.json``: the sidecar name before eots 0.2
            if side is not None:
                info = json.loads(side.read_text())
        elif path.suffix in (".parquet", ".pq"):
            import pyarrow.parquet as pq

            table = pq.read_table(path)
            raw = (table.schema.metadata or {}).get(b"eots")
            info = json.loads(raw) if raw else {}
            frame = table.to_pandas()
        signals = {_name(c): frame[c].to_numpy(dtype=float) for c in frame.columns}
        return cls(signals, info.get("scenario", {}), info.get("meta", {}),
                   success=info.get("success", True), message=info.get("message", ""))

    def plot(self, signals: tuple[str, ...] = ("angle", "error", "voltage"), *,
             degrees: bool = True, ax=None):
        """Stacked plots of ``signals`` against time; angles in degrees by default. The
        title names the scenario, the controller and the loop."""
        from eots.report.plotting import plot_signals

        title = (f"scenario '{self.scenario.get('name', '?')}' ({self.meta.get('mode', '?')}): "
                 f"controller {self.meta.get('controller', '?')}")
        return plot_signals([self], signals, degrees=degrees, axes=ax, title=title)
