"""One registry of controller kinds (DESIGN "One registry").

A controller is its law module (a compiled ``law`` function), one
:func:`register` call and its gains presets. Every consumer finds it here: the scenario
validator (its gains model), the engine and :class:`~eots.DigitalController` (its
compiled law, parameter record and states), ``eots list`` / ``eots run`` (its ids and
variants), tuning (its search space) and the report (its label).

The law's contract (all SI, numba-compiled, no allocation)::

    law(p, x, theta, omega, yd, yd1, yd2, dx, relax) -> (U before saturation, s, F̂)

fills ``dx`` with d(states)/dt and ``relax`` with the linear decay rate of each state
(integrated exactly by the engine, docs/model.md §3a.3; 0 if none); ``dx`` and ``relax``
arrive zeroed. After each step the engine clamps the states into ``state_bounds(p)``
(projection, docs/model.md §3a.2). ``p`` is the record of :mod:`eots.control.params`;
``s`` is whatever the law calls its sliding variable. The engine calls the law through a
small adapter compiled per kind (:mod:`eots.control.law_abi`); the engine itself is
compiled once for every kind.
"""

from __future__ import annotations

import importlib
import importlib.metadata
from collections.abc import Callable, Mapping
from dataclasses import dataclass, field
from functools import cached_property
from typing import Any

import numpy as np

from eots.catalog import PLUGIN_GROUP
from eots.config.controllers import register_gains, unregister_gains
from eots.control.params import (
    ControllerInputs,
    controller_params,
    param_dtype,
    record_values,
)
from eots.control.search_space import SearchSpace
from eots.control.states import (
    STANDARD_STATES,
    STANDARD_UNITS,
    standard_bounds,
    standard_initial_state,
)

BUILTIN_MODULES = ("eots.control.builtin",)


@dataclass(frozen=True)
class CTemplate:
    """A kind's C code generator (``eots codegen``, docs/codegen.md). ``module`` is
    imported when rendered (by :mod:`eots.codegen.render`) and holds

    - ``HEADER``, ``SOURCE``: the jinja2 texts of ``eots_<id>.h`` / ``.c`` (the header is
      usually :data:`eots.codegen.templates_common.HEADER`; the source may include that
      module's parts);
    - ``constant_groups(spec)``: the law's ``(title, [(name, value, unit), …])`` groups of
      header constants, read from the spec's pydantic gains and nominal axis;
    - ``context(spec)``: the template variables its texts branch on;
    - ``STATES_COMMENT`` and ``STATE_DOCS`` (state name → comment): the state struct's
      comments (the members are :attr:`ControllerKind.states`).

    ``titles``: the header's title of each of the kind's ids."""

    module: str
    titles: Mapping[str, str]

    def load(self):
        """The template module."""
        return importlib.import_module(self.module)


@dataclass(frozen=True)
class ControllerKind:
    """Everything the package needs to know about one kind of controller."""

    name: str
    label: str
    gains: type
    law: Any
    gain_fields: tuple[str, ...]
    states: tuple[str, ...] = STANDARD_STATES
    state_units: Mapping[str, str] = field(default_factory=lambda: dict(STANDARD_UNITS))
    initial_state: Callable[[Any], np.ndarray] = standard_initial_state
    #: (lower, upper) arrays of the states from the parameter record (±inf: unbounded)
    state_bounds: Callable[[np.void], tuple[np.ndarray, np.ndarray]] = standard_bounds
    #: other controller ids run with this law: id -> changes merged into the gains table
    variants: Mapping[str, Mapping[str, Any]] = field(default_factory=dict)
    search_space: SearchSpace | None = None
    #: plot colour of each of its ids (a matplotlib colour; missing: the colour cycle's)
    colors: Mapping[str, str] = field(default_factory=dict)
    #: short name in narrow tables (default: the name in capitals)
    short_label: str = ""
    #: whether ``s`` is a sliding variable (reaching-time metrics; else it is an error)
    sliding: bool = False
    #: (gains dict, signals) -> V(t)'s terms by name, or None: no Lyapunov function
    lyapunov: Callable[[Mapping[str, Any], Mapping[str, np.ndarray]],
                       dict[str, np.ndarray]] | None = None
    #: (gains, e2) -> ω_n/(|κ|√(γ μ̂)/J) of the friction observer's explicit coupling at
    #: error rate e2 (docs/model.md §3a.1), None when these gains run no observer;
    #: None: the kind has no step-stability limit
    step_stability: Callable[[Any, float], float | None] | None = None
    #: its C generator (``eots codegen``); None: it has none
    c_template: CTemplate | None = None

    @cached_property
    def dtype(self) -> np.dtype:
        """The parameter record's dtype."""
        return param_dtype(self.gain_fields)

    @cached_property
    def compiled_law(self):
        """The law's adapter (a numba ``cfunc``), compiled or loaded from the cache on
        first use; the engine calls its ``address``."""
        from eots.control.law_abi import compile_adapter

        return compile_adapter(self.name, self.law, self.dtype, len(self.states))

    @property
    def ids(self) -> tuple[str, ...]:
        """Its controller ids: the name, then the variants."""
        return (self.name, *self.variants)

    @property
    def short(self) -> str:
        """:attr:`short_label`, or the name in capitals."""
        return self.short_label or self.name.upper()

    def params(self, gains, nominal, drive_limit: float | None) -> np.void:
        """The parameter record of ``gains`` with the ``nominal`` axis and drive limit."""
        return controller_params(self.dtype, gains, nominal, drive_limit)

    def inputs(self, gains, nominal, drive_limit: float | None) -> ControllerInputs:
        """The kernels' controller input: parameter record and state bounds."""
        params = self.params(gains, nominal, drive_limit)
        lower, upper = (np.ascontiguousarray(b, dtype=float) for b in self.state_bounds(params))
        n = len(self.states)
        if lower.shape != (n,) or upper.shape != (n,):
            raise ValueError(f"controller {self.name!r}: state_bounds must give two arrays of "
                             f"{n} values")
        return ControllerInputs(self.compiled_law.address, record_values(params), lower, upper)

    def initial(self, gains) -> np.ndarray:
        """The states at t = 0, checked against :attr:`states`."""
        x = np.asarray(self.initial_state(gains), dtype=float)
        if x.shape != (len(self.states),):
            raise ValueError(f"controller {self.name!r}: initial_state gave shape {x.shape}, "
                             f"expected ({len(self.states)},) for states {self.states}")
        return x


_KINDS: dict[str, ControllerKind] = {}
_loaded = False


def register(kind: ControllerKind, *, replace: bool = False) -> ControllerKind:
    """Add ``kind`` (its name and variants become controller ids); returns it."""
    _load_builtins()
    ids = (kind.name, *kind.variants)
    taken = [i for i in ids if i in controller_ids() and not (replace and i in _ids_of(kind.name))]
    if taken:
        raise ValueError(f"controller ids {taken} are already registered")
    kind.dtype  # noqa: B018  (fail now on a gain name clash)
    _KINDS[kind.name] = kind
    register_gains(kind.gains)
    return kind


def unregister(name: str) -> None:
    """Remove a kind registered by :func:`register` (for tests and plugins)."""
    if _KINDS.pop(name, None) is not None:
        unregister_gains(name)


def _ids_of(name: str) -> tuple[str, ...]:
    kind = _KINDS.get(name)
    return () if kind is None else kind.ids


def plugin_entry_points() -> tuple[importlib.metadata.EntryPoint, ...]:
    """The installed plugins' entry points (group ``eots.controllers``)."""
    return tuple(importlib.metadata.entry_points(group=PLUGIN_GROUP))


def _load_builtins() -> None:
    """Import the built-in kinds, then every plugin's entry point, once."""
    global _loaded
    if not _loaded:
        _loaded = True
        for module in BUILTIN_MODULES:
            importlib.import_module(module)
        for entry in plugin_entry_points():
            try:
                entry.load()
            except Exception as exc:
                raise ImportError(f"controller plugin {entry.name!r} ({entry.value}) failed "
                                  f"to load: {exc}") from exc


def kinds() -> tuple[ControllerKind, ...]:
    """The registered kinds, in registration order."""
    _load_builtins()
    return tuple(_KINDS.values())


def controller_kind(name: str) -> ControllerKind:
    """The kind called ``name`` (a gains ``kind``); a clear error otherwise."""
    _load_builtins()
    try:
        return _KINDS[name]
    except KeyError:
        raise ValueError(f"unknown controller kind {name!r}; valid: "
                         f"{', '.join(_KINDS)}") from None


def controller_ids() -> tuple[str, ...]:
    """Every controller id: each kind, then each kind's variants."""
    all_kinds = kinds()
    return (*(k.name for k in all_kinds), *(v for k in all_kinds for v in k.variants))


def default_id() -> str:
    """The id a command runs when none is given: the first registered kind (NFTSM)."""
    return kinds()[0].name


def color(controller_id: str) -> str | None:
    """The plot colour of ``controller_id`` (None: unknown id or none declared)."""
    for kind in kinds():
        if controller_id in kind.ids:
            return kind.colors.get(controller_id)
    return None


def codegen_ids() -> tuple[str, ...]:
    """The ids whose kind has a C generator (:attr:`ControllerKind.c_template`)."""
    return tuple(i for k in kinds() if k.c_template is not None for i in k.ids)


def resolve_id(controller_id: str) -> tuple[ControllerKind, Mapping[str, Any]]:
    """(kind, changes to its gains table) of a controller id."""
    for kind in kinds():
        if controller_id == kind.name:
            return kind, {}
        if controller_id in kind.variants:
            return kind, kind.variants[controller_id]
    raise ValueError(f"unknown controller {controller_id!r}; valid: {', '.join(controller_ids())}")
