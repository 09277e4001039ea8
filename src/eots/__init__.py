"""eots: precision pointing control of electro-optical targeting systems.

Public entry points::

    from eots import load_scenario, simulate
    result = simulate(load_scenario("sim-sine"))  # the default controller, NFTSM

The public names are imported on first use (PEP 562 module ``__getattr__``), so that
``import eots`` and the command line start without loading pint, SciPy or the compiled
kernels.
"""

from importlib import import_module
from typing import TYPE_CHECKING

from eots import _numba_cache

_numba_cache.configure()  # before any kernel module is imported

#: public name -> module that defines it
_PUBLIC = {
    "ConfigError": "eots.config.presets",
    "load_axis": "eots.config.presets",
    "load_scenario": "eots.config.presets",
    "Scenario": "eots.config.scenario",
    "DigitalController": "eots.control.stepper",
    "Reference": "eots.control.stepper",
    "Result": "eots.sim.result",
    "SimulationDiverged": "eots.sim.simulate",
    "simulate": "eots.sim.simulate",
}

__all__ = [
    "ConfigError",
    "DigitalController",
    "Reference",
    "Result",
    "Scenario",
    "SimulationDiverged",
    "load_axis",
    "load_scenario",
    "simulate",
]

if TYPE_CHECKING:
    from eots.config.presets import ConfigError, load_axis, load_scenario
    from eots.config.scenario import Scenario
    from eots.control.stepper import DigitalController, Reference
    from eots.sim.result import Result
    from eots.sim.simulate import SimulationDiverged, simulate


def __getattr__(name: str):
    if name not in _PUBLIC:
        raise AttributeError(f"module 'eots' has no attribute {name!r}")
    value = getattr(import_module(_PUBLIC[name]), name)
    globals()[name] = value  # later look-ups skip this function
    return value


def __dir__() -> list[str]:
    return sorted(set(globals()) | set(_PUBLIC))
