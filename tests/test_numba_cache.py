"""The numba cache key covers every module that holds or imports compiled code."""

from __future__ import annotations

from pathlib import Path

import eots
from eots._numba_cache import kernel_sources, source_digest

ROOT = Path(eots.__file__).parent


def test_every_numba_module_is_in_the_cache_key():
    keyed = set(kernel_sources(ROOT))
    using_numba = {p for p in ROOT.rglob("*.py") if "from numba" in p.read_text()
                   or "import numba" in p.read_text()}
    missing = sorted(str(p.relative_to(ROOT)) for p in using_numba - keyed)
    assert not missing, f"modules using numba outside eots._numba_cache.KERNEL_PACKAGES: {missing}"


def test_digest_changes_with_a_kernel_source(tmp_path):
    for name in ("_numba_cache.py", "sim/a.py", "cli/b.py"):
        (tmp_path / name).parent.mkdir(parents=True, exist_ok=True)
        (tmp_path / name).write_text("x = 1\n")
    before = source_digest(tmp_path)
    (tmp_path / "cli/b.py").write_text("x = 2\n")
    assert source_digest(tmp_path) == before  # outside the kernel packages
    (tmp_path / "sim/a.py").write_text("x = 2\n")
    assert source_digest(tmp_path) != before
