"""The law adapter (eots.control.law_abi): one compiled piece per kind, its cached name
bound to what it binds, and a notice when it was compiled rather than loaded."""

from __future__ import annotations

import ctypes

import numpy as np
from numba import njit

from eots.control import law_abi
from eots.control.params import param_dtype


def _law(p, x, theta, omega, yd, yd1, yd2, dx, relax):
    dx[0] = theta - yd
    return p.inertia * (yd - theta) - omega, theta - yd, 2.0 * omega


def _as_main(function):
    """``function`` as if defined in ``__main__`` (a script or a notebook): uncached."""
    function.__module__ = "__main__"
    return njit(inline="always")(function)


def test_an_uncached_law_is_compiled_announced_and_callable() -> None:
    law = _as_main(_law)
    dtype = param_dtype(())
    seen: list[tuple[str, float]] = []
    law_abi.ON_COMPILED.append(lambda kind, seconds: seen.append((kind, seconds)))
    try:
        adapter = law_abi.compile_adapter("abi-test", law, dtype, 1)
    finally:
        law_abi.ON_COMPILED.pop()
    assert [kind for kind, _ in seen] == ["abi-test"] and seen[0][1] > 0
    assert adapter.address != 0
    # the adapter runs the law: call it through ctypes with a record of inertia 2
    params = np.zeros(1, dtype=dtype)
    params[0]["inertia"] = 2.0
    values = params.view(np.float64).copy()
    x, dx, relax, out = np.zeros(1), np.zeros(1), np.zeros(1), np.zeros(2)
    def pointer(a):
        return a.ctypes.data_as(ctypes.POINTER(ctypes.c_double))

    u = adapter.ctypes(values.ctypes.data, pointer(x), pointer(dx), pointer(relax),
                       0.5, 0.25, 0.1, 0.0, 0.0, pointer(out))
    assert u == 2.0 * (0.1 - 0.5) - 0.25
    assert out.tolist() == [0.5 - 0.1, 0.5] and dx[0] == 0.5 - 0.1


def test_the_name_changes_with_what_the_adapter_binds() -> None:
    law = njit(inline="always")(_law)
    base = law_abi.adapter_name("k", law, param_dtype(()), 1)
    assert base.startswith("law_k_")
    assert law_abi.adapter_name("k", law, param_dtype(()), 2) != base
    assert law_abi.adapter_name("k", law, param_dtype(("g",)), 1) != base
    assert law_abi.adapter_name("k2", law, param_dtype(()), 1) != base
