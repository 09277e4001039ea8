"""eots: precision pointing control of electro-optical targeting systems.

Public entry points::

    from eots import load_scenario, simulate
    result = simulate(load_scenario("sim-sine", controller="nftsm"))
"""

from eots import _numba_cache

_numba_cache.configure()  # before any kernel module is imported

from eots.config.presets import ConfigError, load_axis, load_scenario
from eots.config.scenario import Scenario
from eots.control.stepper import DigitalController, Reference
from eots.sim.result import Result
from eots.sim.simulate import SimulationDiverged, simulate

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
