"""The numba cache key covers every module that holds compiled code and the kernel
modules it imports, and nothing else."""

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


def test_digest_changes_with_a_kernel_source_only(tmp_path):
    files = {"_numba_cache.py": "x = 1\n",
             "sim/kernel.py": "from numba import njit\nfrom eots.sim.layout import (\n    A,\n)\n",
             "sim/layout.py": "A = 1\n",
             "sim/driver.py": "from eots.sim.kernel import f\n",
             "cli/b.py": "x = 1\n"}
    for name, text in files.items():
        (tmp_path / name).parent.mkdir(parents=True, exist_ok=True)
        (tmp_path / name).write_text(text)
    assert [p.relative_to(tmp_path).as_posix() for p in kernel_sources(tmp_path)] == [
        "_numba_cache.py", "sim/kernel.py", "sim/layout.py"]
    before = source_digest(tmp_path)
    for name in ("cli/b.py", "sim/driver.py"):  # no kernel, or only calls kernels
        (tmp_path / name).write_text("x = 2\n")
        assert source_digest(tmp_path) == before, name
    (tmp_path / "sim/layout.py").write_text("A = 2\n")
    assert source_digest(tmp_path) != before


def test_the_drivers_of_the_engine_are_not_in_the_key():
    keyed = {p.relative_to(ROOT).as_posix() for p in kernel_sources(ROOT)}
    assert {"sim/engine.py", "sim/engine_azel.py", "control/law_abi.py"} <= keyed
    assert not keyed & {"sim/simulate.py", "sim/batch.py", "sim/packing.py", "sim/result.py"}
