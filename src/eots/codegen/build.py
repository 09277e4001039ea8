"""Compile generated code with the system C compiler and drive it through ctypes.

Used by the software-in-the-loop tests and the float precision study; a target build
uses the two files directly (docs/codegen.md).
"""

from __future__ import annotations

import ctypes
import hashlib
import os
import shutil
import subprocess
from pathlib import Path

import numpy as np

from eots.codegen.render import GeneratedCode
from eots.codegen.spec import CodegenError

STRICT_FLAGS = ("-std=c99", "-Wall", "-Wextra", "-Werror", "-pedantic", "-O2",
                "-Wdouble-promotion", "-Wconversion")


def find_compiler() -> str | None:
    """``$CC`` if set, else ``cc`` or ``gcc`` on PATH; ``None`` when there is none."""
    names = [os.environ["CC"]] if os.environ.get("CC") else ["cc", "gcc"]
    for name in names:
        path = shutil.which(name)
        if path:
            return path
    return None


def write(code: GeneratedCode, folder: Path) -> tuple[Path, Path]:
    """Write the header and source into ``folder`` (created if needed)."""
    folder.mkdir(parents=True, exist_ok=True)
    header, source = folder / code.header_name, folder / code.source_name
    header.write_text(code.header)
    source.write_text(code.source)
    return header, source


def compile_shared(code: GeneratedCode, folder: Path, *, compiler: str | None = None) -> Path:
    """Write ``code`` into ``folder`` and build a shared library with :data:`STRICT_FLAGS`."""
    cc = compiler or find_compiler()
    if cc is None:
        raise CodegenError("no C compiler found (set CC, or install cc/gcc)")
    _, source = write(code, folder)
    # named by content: the dynamic loader caches a library by path, so a rebuilt file
    # under the same name would not be loaded again in this process
    digest = hashlib.sha1((code.header + code.source).encode()).hexdigest()[:12]
    library = folder / f"lib{source.stem}-{digest}.so"
    cmd = [cc, *STRICT_FLAGS, "-fPIC", "-shared", str(source), "-o", str(library), "-lm"]
    done = subprocess.run(cmd, capture_output=True, text=True, check=False)
    if done.returncode != 0:
        lines = done.stderr.strip().splitlines()
        first = next((ln for ln in lines if "error" in ln), lines[0] if lines else "(no output)")
        raise CodegenError(f"{Path(cc).name} failed on {source.name}: {first}")
    return library


class CompiledController:
    """The generated ABI loaded with ctypes: ``reset``, ``step``, ``state`` and, when
    generated, ``rate_reset`` / ``rate_step`` (the same call order as on a target)."""

    def __init__(self, code: GeneratedCode, library: Path) -> None:
        self.code = code
        real = ctypes.c_double if code.precision == "double" else ctypes.c_float
        self._real = real
        self._names = tuple(code.states)
        state_type = type("State", (ctypes.Structure,),
                          {"_fields_": [(name, real) for name in self._names]})
        self._lib = ctypes.CDLL(str(library))
        prefix = f"eots_{code.spec.symbol}"
        self._state = state_type()
        self._state_ref = ctypes.byref(self._state)
        self._state_view = np.ctypeslib.as_array(
            ctypes.cast(ctypes.pointer(self._state), ctypes.POINTER(real)),
            shape=(len(self._names),))
        self._init = self._function(f"{prefix}_init", None, [ctypes.POINTER(state_type)])
        self._step = self._function(f"{prefix}_step", real,
                                    [ctypes.POINTER(state_type)] + [real] * 6)
        self._rate = None
        if code.rate_fields:
            fields = [(f.name, (real if f.ctype == "real" else ctypes.c_uint32) * f.count
                       if f.count > 1 else (real if f.ctype == "real" else ctypes.c_uint32))
                      for f in code.rate_fields]
            rate_type = type("RateState", (ctypes.Structure,), {"_fields_": fields})
            self._rate = rate_type()
            self._rate_ref = ctypes.byref(self._rate)
            self._rate_init = self._function(f"{prefix}_rate_init", None,
                                             [ctypes.POINTER(rate_type)])
            self._rate_step = self._function(f"{prefix}_rate_step", real,
                                             [ctypes.POINTER(rate_type), real, real])
        self.reset()

    def _function(self, name: str, restype, argtypes):
        fn = getattr(self._lib, name)
        fn.restype, fn.argtypes = restype, argtypes
        return fn

    def reset(self) -> None:
        """``eots_<id>_init`` (and ``eots_<id>_rate_init``)."""
        self._init(ctypes.byref(self._state))
        if self._rate is not None:
            self._rate_init(ctypes.byref(self._rate))

    def step(self, t: float, angle_meas: float, rate_meas: float, yd: float, yd_rate: float,
             yd_accel: float) -> float:
        """``eots_<id>_step``: U (V) for this sample."""
        return self._step(self._state_ref, t, angle_meas, rate_meas, yd, yd_rate, yd_accel)

    def rate_step(self, angle_meas: float, u_applied: float) -> float:
        """``eots_<id>_rate_step``: the rate estimate (rad/s) at this sample."""
        if self._rate is None:
            raise CodegenError("no rate estimator was generated for this controller")
        return self._rate_step(self._rate_ref, angle_meas, u_applied)

    @property
    def has_rate_estimator(self) -> bool:
        return self._rate is not None

    @property
    def state_vector(self) -> np.ndarray:
        """A copy of the C state struct, ordered as ``code.states``."""
        return self._state_view.astype(float)

    @property
    def state(self) -> dict[str, float]:
        """The C state struct by name (the names of ``DigitalController.state``)."""
        return {name: float(getattr(self._state, name)) for name in self._names}


def build(code: GeneratedCode, folder: Path, *, compiler: str | None = None
          ) -> CompiledController:
    """Compile ``code`` in ``folder`` and load it."""
    return CompiledController(code, compile_shared(code, folder, compiler=compiler))
