"""Where a generated controller's constants came from: preset, gains family, tuning
record, eots version and commit, for the header comment (issue 11 item 1)."""

from __future__ import annotations

import subprocess
from importlib import metadata
from pathlib import Path
from typing import Any

from eots.config.presets import (
    ConfigError,
    load_scenario,
    preset_root,
    read_toml,
    tuning_info,
)
from eots.config.rig import RateEstimator
from eots.config.scenario import Scenario
from eots.control.registry import resolve_id


def eots_version() -> str:
    try:
        return metadata.version("eots")
    except metadata.PackageNotFoundError:
        return "unknown"


def source_commit() -> str:
    """The git commit of the eots source tree (``+dirty`` with local changes), or
    ``unknown`` outside a checkout."""
    here = Path(__file__).resolve().parent
    try:
        head = subprocess.run(["git", "rev-parse", "--short=12", "HEAD"], cwd=here,
                              capture_output=True, text=True, timeout=5, check=True)
        dirty = subprocess.run(["git", "status", "--porcelain", "--", "."], cwd=here.parent,
                               capture_output=True, text=True, timeout=5, check=True)
    except (OSError, subprocess.SubprocessError):
        return "unknown"
    return head.stdout.strip() + ("+dirty" if dirty.stdout.strip() else "")


def _scenario_file(name_or_path: str | Path) -> Path:
    path = Path(name_or_path)
    return path if path.suffix == ".toml" else preset_root() / "scenarios" / f"{path}.toml"


def _flat(changes: dict[str, Any], prefix: str = "") -> str:
    """``estimation.adaptation = false`` from ``{"estimation": {"adaptation": False}}``."""
    parts = []
    for key, value in changes.items():
        if isinstance(value, dict):
            parts.append(_flat(value, f"{prefix}{key}."))
        else:
            parts.append(f"{prefix}{key} = {str(value).lower()}")
    return ", ".join(parts)


def _tuning_line(family: str, controller_id: str) -> str:
    info = tuning_info(family)
    if not info:
        return "no [tuning] record"
    kind, changes = resolve_id(controller_id)
    base = kind.name
    results = info.get("results", {})
    if results and base not in results:  # the study tuned other kinds of the family
        return (f"[{base}] not tuned: the family's [tuning] results cover "
                f"{', '.join(results)} only")
    result = results.get(base, {})
    parts = [f"tuning {info.get('status', 'status not recorded')}"]
    for key in ("study", "date", "trials", "seed"):
        if key in result:
            parts.append(f"{key} {result[key]}")
    if changes:
        parts.append(f"variant of {base} with {_flat(changes)}")
    return ", ".join(parts)


def load_with_provenance(scenario: str | Path, controller_id: str, *, gains: str | None = None,
                         config: Path | None = None, rate_estimator: RateEstimator | None = None,
                         command: str = "") -> tuple[Scenario, dict[str, str]]:
    """The validated scenario (``gains`` family and ``config`` overrides applied, as
    ``eots run``) and the provenance lines of its controller's constants."""
    overrides: dict[str, Any] = read_toml(config) if config is not None else {}
    sc = load_scenario(scenario, controller_id, gains=gains, overrides=overrides or None)
    if rate_estimator is not None:  # replaced whole, not merged key by key
        sc = sc.model_copy(update={"rig": sc.rig.model_copy(
            update={"rate_estimator": rate_estimator})})
    family = gains or read_toml(_scenario_file(scenario)).get("gains")
    where = f"scenario {sc.name!r}"
    from_config = f" ({config} overrides)" if config is not None else ""
    if config is not None and "controller" in overrides:
        gains_line = f"[controller] table of {config}"
    elif family:
        gains_line = (f"gains family {family!r} (presets/controllers/{family}.toml), "
                      f"[{resolve_id(controller_id)[0].name}]; "
                      + _tuning_line(family, controller_id))
    else:
        gains_line = f"[controller] table of {where}"
    if sc.nominal is not None:
        axis_line = f"nominal axis {sc.nominal.name!r} of {where}{from_config}"
    else:
        axis_line = (f"axis preset {sc.axis.name!r} of {where} with mu = nu = 1 (the "
                     f"controller's nominal model){from_config}")
    rig_line = f"[rig] of {where}{from_config}"
    rate_line = ("--rate-estimator option" if rate_estimator is not None
                 else f"rig.rate_estimator of {where}{from_config}")
    return sc, {"gains": gains_line, "axis": axis_line, "rig": rig_line,
                "rate_estimator": rate_line, "eots": eots_version(), "commit": source_commit(),
                "command": command}


__all__ = ["ConfigError", "eots_version", "load_with_provenance", "source_commit"]
