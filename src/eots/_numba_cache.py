"""Point numba's on-disk cache at a folder keyed by the package's source.

numba's ``cache=True`` keys a cached kernel on its own file only, so a kernel that
inlines functions from other modules keeps running their old code after those are
edited. Keying the cache folder on a hash of every source file of the packages that hold
kernels (``KERNEL_PACKAGES``) makes a stale cache impossible, and leaves the cache valid
across edits of the rest (CLI, report, identification). ``NUMBA_CACHE_DIR`` set by the
user wins.
"""

from __future__ import annotations

import hashlib
import os
import sys
from pathlib import Path

#: Every numba kernel lives in these subpackages (a test checks it).
KERNEL_PACKAGES = ("control", "model", "sim")


def kernel_sources(root: Path) -> list[Path]:
    """The ``.py`` files that compiled kernels can be built from, sorted."""
    files = [root / "_numba_cache.py"]
    for package in KERNEL_PACKAGES:
        files += (root / package).rglob("*.py") if (root / package).is_dir() else []
    return sorted(files)


def source_digest(root: Path) -> str:
    """SHA-1 over the paths and contents of :func:`kernel_sources` below ``root``."""
    digest = hashlib.sha1(usedforsecurity=False)
    for path in kernel_sources(root):
        digest.update(str(path.relative_to(root)).encode())
        digest.update(path.read_bytes())
    return digest.hexdigest()[:16]


def configure() -> Path:
    """Set the cache folder (before any kernel is compiled) and return it."""
    if "NUMBA_CACHE_DIR" in os.environ:
        return Path(os.environ["NUMBA_CACHE_DIR"])
    base = Path(os.environ.get("XDG_CACHE_HOME", Path.home() / ".cache"))
    folder = base / "eots" / "numba" / source_digest(Path(__file__).parent)
    os.environ["NUMBA_CACHE_DIR"] = str(folder)
    if "numba" in sys.modules:  # numba read its configuration already
        sys.modules["numba"].config.CACHE_DIR = str(folder)
    return folder
