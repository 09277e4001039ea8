"""Names of the shipped presets and built-in controller ids, readable without importing
the configuration machinery or the controller registry (pint, pydantic, numba), so that
``eots list`` starts fast (0.3 s; loading the registry takes 1.1 s more). The registry
(:func:`eots.control.registry.controller_ids`) is the authority: ``eots list`` asks it
whenever a plugin is installed (:func:`plugins_installed`), and a test checks that the
built-in ids here are the ones it registers.
"""

from __future__ import annotations

from importlib.metadata import entry_points
from importlib.resources import files
from pathlib import Path

BUILTIN_CONTROLLER_IDS = ("nftsm", "aibsm", "pid", "rate-loop", "nftsm-nocomp", "nftsm-fixed")
#: entry point group of controller plugins (each entry: a module that registers kinds)
PLUGIN_GROUP = "eots.controllers"


def plugins_installed() -> bool:
    """Whether an installed distribution declares an ``eots.controllers`` entry point."""
    return bool(entry_points(group=PLUGIN_GROUP))


def preset_root() -> Path:
    return Path(str(files("eots") / "presets"))


def names(kind: str) -> list[str]:
    """Stems of the TOML files in ``presets/<kind>`` (``axes``, ``scenarios``,
    ``controllers``), sorted."""
    return sorted(p.stem for p in (preset_root() / kind).glob("*.toml"))
