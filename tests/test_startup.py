"""A warm command costs its work, not its imports (issue 22 item 5; docs/numerics.md
"Start-up of a warm run")."""

from __future__ import annotations

import json
import os
import subprocess
import sys

#: What a one-axis `eots run` does before the engine call, in a fresh process, then which
#: packages it loaded. No simulation: the kernels are loaded (warmed by conftest), not run.
PROBE = """
import json, sys, warnings
warnings.simplefilter("ignore")
from eots.cli.commands import check_controller
from eots.analysis.metrics import summary
from eots.config.budget import check_run_size
from eots.config.presets import load_scenario
from eots.io.jsonout import dumps_finite
from eots.sim.simulate import prepare

sc = load_scenario(sys.argv[1], check_controller("nftsm"))
check_run_size(sc)
prepare(sc)
heavy = ("scipy.signal", "scipy.integrate", "scipy.stats", "pandas", "matplotlib", "optuna",
         "rich", "control", "dask")
print(json.dumps([m for m in heavy if m in sys.modules]))
"""


def _loaded(scenario: str, tmp_path) -> list[str]:
    from eots._numba_cache import cache_folder

    env = {**os.environ, "XDG_CACHE_HOME": str(tmp_path), "NUMBA_CACHE_DIR": str(cache_folder())}
    done = subprocess.run([sys.executable, "-c", PROBE, scenario], capture_output=True,
                          text=True, env=env, check=True)
    return json.loads(done.stdout.splitlines()[-1])


def test_a_one_axis_run_loads_only_what_it_uses(tmp_path) -> None:
    """None of pandas, matplotlib, Optuna, rich or python-control; `sim-sine`, without
    noise, not SciPy's signal, stats or integrate packages either (`sine` filters its
    disturbance noise with SciPy's Butterworth and sosfiltfilt, and scipy.signal brings
    scipy.stats and with it scipy.integrate; pint, which converts the presets' units,
    imports dask where installed: docs/numerics.md says why eots keeps both)."""
    never = {"pandas", "matplotlib", "optuna", "rich", "control"}
    sine, quiet = _loaded("sine", tmp_path), _loaded("sim-sine", tmp_path)
    assert not never & set(sine) and "scipy.signal" in sine
    assert not (never | {"scipy.signal", "scipy.stats", "scipy.integrate"}) & set(quiet)
