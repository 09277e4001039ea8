"""Names of the shipped presets and built-in controller ids, readable without importing
the configuration machinery or the controller registry (pint, pydantic, numba), so that
``eots list`` starts fast. The registry (:func:`eots.control.registry.controller_ids`)
is the authority; a test checks that the built-in ids here are the ones it registers.
"""

from __future__ import annotations

from importlib.resources import files
from pathlib import Path

BUILTIN_CONTROLLER_IDS = ("nftsm", "aibsm", "pid", "rate-loop", "nftsm-nocomp", "nftsm-fixed")


def preset_root() -> Path:
    return Path(str(files("eots") / "presets"))


def names(kind: str) -> list[str]:
    """Stems of the TOML files in ``presets/<kind>`` (``axes``, ``scenarios``,
    ``controllers``), sorted."""
    return sorted(p.stem for p in (preset_root() / kind).glob("*.toml"))
