"""Point numba's on-disk cache at a folder keyed by the sources the kernels are built from.

numba's ``cache=True`` keys a cached kernel on its own file only, so a kernel that
inlines functions from other modules keeps running their old code after those are
edited. Keying the cache folder on a hash of the kernel sources makes a stale cache
impossible: the modules that use numba, and the package modules they import, directly
or not, from the kernel packages (``KERNEL_PACKAGES``: the namedtuples and record layouts
the kernels are typed by). Nothing else is in the key, so editing an error message in
``simulate.py``, the CLI or the report keeps every compiled kernel (docs/numerics.md
"One engine"). ``NUMBA_CACHE_DIR`` set by the user wins.
"""

from __future__ import annotations

import hashlib
import os
import re
import sys
from pathlib import Path

#: Every numba kernel lives in these subpackages (a test checks it).
KERNEL_PACKAGES = ("control", "model", "sim")
_IMPORT = re.compile(
    r"^\s*(?:from\s+eots\.([\w.]+)\s+import\s+(\([^)]*\)|[\w, ]+)|import\s+eots\.([\w.]+))", re.M)


def _uses_numba(text: str) -> bool:
    return "from numba" in text or "import numba" in text


def _module_file(root: Path, dotted: str) -> Path | None:
    path = root.joinpath(*dotted.split("."))
    for candidate in (path.with_suffix(".py"), path / "__init__.py"):
        if candidate.is_file():
            return candidate
    return None


def _imports(root: Path, text: str) -> set[Path]:
    """The eots modules ``text`` imports (``from eots.a import b`` names eots/a/b.py
    where that is a module, else eots/a)."""
    found = set()
    for package, names, module in _IMPORT.findall(text):
        if module:
            found.add(_module_file(root, module))
            continue
        for name in re.findall(r"\w+", names):
            found.add(_module_file(root, f"{package}.{name}") or _module_file(root, package))
    return {p for p in found if p is not None}


def kernel_sources(root: Path) -> list[Path]:
    """The ``.py`` files compiled kernels are built from, sorted: this file, the kernel
    packages' modules that use numba, and what they import from the kernel packages."""
    packages = [root / p for p in KERNEL_PACKAGES if (root / p).is_dir()]
    inside = {p for package in packages for p in package.rglob("*.py")}
    todo = [p for p in sorted(inside) if _uses_numba(p.read_text())]
    seen = set(todo)
    while todo:
        for imported in _imports(root, todo.pop().read_text()):
            if imported in inside and imported not in seen:
                seen.add(imported)
                todo.append(imported)
    return sorted({root / "_numba_cache.py", *seen})


def source_digest(root: Path) -> str:
    """SHA-1 over the paths and contents of :func:`kernel_sources` below ``root``."""
    digest = hashlib.sha1(usedforsecurity=False)
    for path in kernel_sources(root):
        digest.update(str(path.relative_to(root)).encode())
        digest.update(path.read_bytes())
    return digest.hexdigest()[:16]


def source_stamp(root: Path) -> str:
    """SHA-1 over the absolute paths, modification times and sizes of
    :func:`kernel_sources`: what numba's own cache index checks before it loads a kernel,
    so that a marker keyed on it (``eots.sim.warm``) is stale exactly when numba's
    entries are (a fresh clone, a checkout, a restored cache)."""
    digest = hashlib.sha1(usedforsecurity=False)
    for path in kernel_sources(root):
        stat = path.stat()
        digest.update(f"{path.resolve()}:{stat.st_mtime_ns}:{stat.st_size};".encode())
    return digest.hexdigest()[:16]


def cache_folder() -> Path:
    """The folder :func:`configure` points numba at."""
    if "NUMBA_CACHE_DIR" in os.environ:
        return Path(os.environ["NUMBA_CACHE_DIR"])
    base = Path(os.environ.get("XDG_CACHE_HOME", Path.home() / ".cache"))
    return base / "eots" / "numba" / source_digest(Path(__file__).parent)


def configure() -> Path:
    """Set the cache folder (before any kernel is compiled) and return it."""
    if "NUMBA_CACHE_DIR" in os.environ:
        return Path(os.environ["NUMBA_CACHE_DIR"])
    folder = cache_folder()
    os.environ["NUMBA_CACHE_DIR"] = str(folder)
    if "numba" in sys.modules:  # numba read its configuration already
        sys.modules["numba"].config.CACHE_DIR = str(folder)
    return folder
