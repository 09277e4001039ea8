"""Names of the shipped presets and controller ids, readable without importing the
configuration machinery (pint, pydantic), so that ``eots list`` and ``--help`` start fast.
"""

from __future__ import annotations

from importlib.resources import files
from pathlib import Path

CONTROLLER_IDS = ("nftsm", "aibsm", "pid", "nftsm-nocomp", "nftsm-fixed")


def preset_root() -> Path:
    return Path(str(files("eots") / "presets"))


def names(kind: str) -> list[str]:
    """Stems of the TOML files in ``presets/<kind>`` (``axes``, ``scenarios``,
    ``controllers``), sorted."""
    return sorted(p.stem for p in (preset_root() / kind).glob("*.toml"))
