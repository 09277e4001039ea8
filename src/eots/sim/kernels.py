"""Compiled entry points per controller kind, cached on disk (DESIGN "One registry").

numba caches a kernel only if every function it calls is a global, not an argument passed
down (a law handed through the engine's call chain makes the kernels uncacheable). So
:mod:`eots.sim.engine` calls the law through its module global ``LAW``, and for each
registered kind a copy of the engine's source with ``LAW`` imported from the kind's law
module is written next to numba's cache and imported; numba compiles and caches its
``run_ideal``, ``run_rig``, ``sample_update`` and ``evaluate`` like any module's. The
copy's name carries a hash of its text and of the law's source file, so an edited
engine or law gets new kernels. A law that is not importable by module path (defined in
``__main__``) gets the same engine compiled in memory, uncached.
"""

from __future__ import annotations

import hashlib
import importlib.util
import inspect
import os
import re
import sys
import tempfile
from pathlib import Path
from types import ModuleType

from eots.control.registry import ControllerKind

_DEF = re.compile(r"^def (\w+)", re.M)
PLACEHOLDER = "LAW: Any = None  # <bound per controller kind by eots.sim.kernels>"


def _engine_source(src: Path | None = None) -> str:
    """eots/sim/engine.py, then eots/sim/engine_azel.py without the imports it takes from
    the engine (one module: the two-axis loops call the same bound law); this package's,
    or those under another ``src`` folder (a benchmark's baseline)."""
    from eots.sim import engine, engine_azel

    if src is None:
        text = Path(inspect.getfile(engine)).read_text()
        azel = Path(inspect.getfile(engine_azel)).read_text()
    else:
        text = (src / "eots/sim/engine.py").read_text()
        azel = (src / "eots/sim/engine_azel.py").read_text()
    if PLACEHOLDER not in text:
        raise RuntimeError("eots.sim.engine lost its LAW placeholder line")
    clash = set(_DEF.findall(text)) & set(_DEF.findall(azel))
    if clash:  # one namespace: the later definition would silently replace the first
        raise RuntimeError(f"eots.sim.engine and eots.sim.engine_azel both define {sorted(clash)}")
    start, end = azel.index("# <template-imports>"), azel.index("# </template-imports>")
    azel = azel[:start] + azel[end:].replace("from __future__ import annotations\n", "")
    return text + "\n\n# --- eots/sim/engine_azel.py ---\n" + azel.replace(
        "from __future__ import annotations\n", "")


def _importable(function) -> tuple[str, str] | None:
    """(module, name) under which ``function`` (a numba dispatcher) can be imported."""
    py = getattr(function, "py_func", function)
    module = sys.modules.get(py.__module__)
    if py.__module__ == "__main__" or module is None or getattr(module, "__file__", None) is None:
        return None
    if getattr(module, py.__name__, None) is not function:
        return None
    return py.__module__, py.__name__


def _source_hash(text: str, function) -> str:
    digest = hashlib.sha1(text.encode(), usedforsecurity=False)
    py = getattr(function, "py_func", function)
    digest.update(Path(inspect.getfile(py)).read_bytes())
    return digest.hexdigest()[:12]


def _write_once(path: Path, text: str) -> None:
    """Write ``text`` to ``path`` unless it is already there (atomic; a changed mtime
    would invalidate numba's index for other processes)."""
    if path.exists() and path.read_text() == text:
        return
    path.parent.mkdir(parents=True, exist_ok=True)
    fd, tmp = tempfile.mkstemp(dir=path.parent, suffix=".tmp")
    with os.fdopen(fd, "w") as fh:
        fh.write(text)
    os.replace(tmp, path)


def _cached_module(kind: ControllerKind, law: tuple[str, str], src: Path | None = None
                   ) -> ModuleType:
    """The engine's source (``src``'s, see :func:`_engine_source`) with ``LAW`` imported
    from the law's module, as a file."""
    header = (f"# The eots engine for controller kind {kind.name!r}, written by "
              "eots.sim.kernels from eots/sim/engine.py: do not edit.\n")
    text = header + _engine_source(src).replace(
        PLACEHOLDER, f"from {law[0]} import {law[1]} as LAW  # noqa: E402")
    name = f"eots_kernels_{kind.name.replace('-', '_')}_{_source_hash(text, kind.law)}"
    folder = Path(os.environ.get("NUMBA_CACHE_DIR", tempfile.gettempdir())) / "eots_kernels"
    path = folder / f"{name}.py"
    _write_once(path, text)
    spec = importlib.util.spec_from_file_location(name, path)
    module = importlib.util.module_from_spec(spec)
    sys.modules[name] = module
    spec.loader.exec_module(module)
    return module


def _memory_module(kind: ControllerKind) -> ModuleType:
    """The same, compiled in memory without a cache (a law defined in ``__main__``)."""
    text = _engine_source().replace(PLACEHOLDER, "LAW = _BOUND_LAW").replace(
        "cache=True", "cache=False")
    module = ModuleType(f"eots_kernels_{kind.name.replace('-', '_')}_uncached")
    module.__dict__["_BOUND_LAW"] = kind.law
    exec(compile(text, f"<eots engine for {kind.name}>", "exec"), module.__dict__)
    return module


_LOADED: dict[tuple[str, int], ModuleType] = {}


def kernels_for(kind: ControllerKind) -> ModuleType:
    """The compiled ``run_ideal``, ``run_rig``, ``sample_update``, ``evaluate`` of ``kind``."""
    key = (kind.name, id(kind.law))
    if key not in _LOADED:
        law = _importable(kind.law)
        _LOADED[key] = _memory_module(kind) if law is None else _cached_module(kind, law)
    return _LOADED[key]
