"""Embedded C for the controller step (issue 11; docs/codegen.md).

>>> scenario = load_scenario("sine")              # the default controller, NFTSM
>>> spec = spec_from_scenario(scenario, scenario.controller_id)
>>> code = render(spec, "double")          # eots_nftsm.h / eots_nftsm.c as text
>>> ctl = build(code, folder)              # compiled with the system C compiler, ctypes

The C step mirrors ``DigitalController.update``; the tests compare them sample for
sample on full rig runs.
"""

from eots.codegen.build import CompiledController, build, compile_shared, find_compiler, write
from eots.codegen.render import GeneratedCode, render
from eots.codegen.spec import PRECISIONS, CodegenError, ControllerSpec, spec_from_scenario

__all__ = [
    "PRECISIONS",
    "CodegenError",
    "CompiledController",
    "ControllerSpec",
    "GeneratedCode",
    "build",
    "compile_shared",
    "find_compiler",
    "render",
    "spec_from_scenario",
    "write",
]
