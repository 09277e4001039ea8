"""A controller law as a C function: the engine's one per-kind compiled piece
(docs/numerics.md "One engine").

The engine is compiled once for every controller. It calls a kind's law through the
address of a small adapter compiled around the unchanged law (a numba ``cfunc``), with
the parameter record as a float buffer::

    double adapter(void *params, double *x, double *dx, double *relax,
                   double theta, double omega, double yd, double yd1, double yd2,
                   double *s_and_f_hat)

returns U before saturation, writes the sliding variable and F̂ into ``s_and_f_hat``.
The adapter views ``params`` as the kind's record and x, dx, relax as arrays of its
states, then calls ``law(p, x, theta, omega, yd, yd1, yd2, dx, relax)`` (the contract of
:mod:`eots.control.registry`), inlined.

Caching: numba keys a cached function on its file, qualified name and bytecode, not on
the globals it reads. Every adapter is the same bytecode (:func:`_adapter`) with its own
globals (LAW, RECORD, N_STATES), so each gets a qualified name of its own that carries a
digest of what it binds: the kind, the law's module, name and source file, the record's
fields and the state count. An edited law file, or new gain fields, name a new adapter.
A law defined in ``__main__`` (a notebook, a script) is compiled in memory, uncached: the
law alone, in about a second.
"""

from __future__ import annotations

import hashlib
import inspect
import re
import sys
import time
import types as pytypes
from collections.abc import Callable
from pathlib import Path

from numba import carray, cfunc, types

_F8 = types.float64
_PTR = types.CPointer(types.float64)
#: The adapter's C signature (the docstring above, in numba's types).
LAW_SIGNATURE = _F8(types.voidptr, _PTR, _PTR, _PTR, _F8, _F8, _F8, _F8, _F8, _PTR)
#: called with (kind, seconds) when an adapter was compiled, not loaded from the cache
#: (numba's ``numba:compile`` event does not fire for a ``cfunc``; the CLI's notice,
#: :mod:`eots.sim.compile_notice`, adds a line here)
ON_COMPILED: list[Callable[[str, float], None]] = []


def _adapter(params, x, dx, relax, theta, omega, yd, yd1, yd2, s_and_f_hat):
    """The template of every adapter; LAW, RECORD and N_STATES are its own globals."""
    p = carray(params, 1, RECORD)[0]  # noqa: F821
    states = carray(x, N_STATES)  # noqa: F821
    rates = carray(dx, N_STATES)  # noqa: F821
    decays = carray(relax, N_STATES)  # noqa: F821
    u, s, f_hat = LAW(p, states, theta, omega, yd, yd1, yd2, rates, decays)  # noqa: F821
    out = carray(s_and_f_hat, 2)
    out[0] = s
    out[1] = f_hat
    return u


def _law_source(law) -> bytes:
    py = getattr(law, "py_func", law)
    try:
        return Path(inspect.getfile(py)).read_bytes()
    except (OSError, TypeError):
        return b""


def _importable(law) -> bool:
    py = getattr(law, "py_func", law)
    module = sys.modules.get(py.__module__)
    return (py.__module__ != "__main__" and module is not None
            and getattr(module, "__file__", None) is not None)


def adapter_name(kind_name: str, law, dtype, n_states: int) -> str:
    """The adapter's qualified name: the kind and a digest of what the adapter binds."""
    py = getattr(law, "py_func", law)
    digest = hashlib.sha1(usedforsecurity=False)
    for part in (kind_name, py.__module__, py.__qualname__, ",".join(dtype.names),
                 str(n_states)):
        digest.update(part.encode() + b"\0")
    digest.update(_law_source(law))
    safe = re.sub(r"\W", "_", kind_name)
    return f"law_{safe}_{digest.hexdigest()[:16]}"


def compile_adapter(kind_name: str, law, dtype, n_states: int):
    """The numba ``cfunc`` of ``law`` (its ``.address`` is what the engine calls),
    cached on disk unless the law lives in ``__main__``."""
    name = adapter_name(kind_name, law, dtype, n_states)
    bound = dict(_adapter.__globals__, LAW=law, RECORD=dtype, N_STATES=n_states)
    function = pytypes.FunctionType(_adapter.__code__, bound, name)
    function.__qualname__ = name
    start = time.perf_counter()
    adapter = cfunc(LAW_SIGNATURE, cache=_importable(law), error_model="numpy")(function)
    if adapter.cache_hits == 0:
        for hook in ON_COMPILED:
            hook(kind_name, time.perf_counter() - start)
    return adapter
