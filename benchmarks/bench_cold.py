"""First-use times from an empty cache, now and at an older commit, in one run:
`python benchmarks/bench_cold.py [--commit 3d259e0] [--only NAME ...]`.

Each measurement runs on a fresh clone of the commit (HEAD for "now": commit first) with
``XDG_CACHE_HOME`` pointing at an empty folder, on this Python, one after the other
(nothing else should run: the load average is printed beside the times):

- ``kernels``: every kernel the built-in scenarios need, for each built-in controller
  (short one-axis ideal, rig and batch runs, two-axis ideal and rig runs, the stepper);
- ``warm``: ``eots warm`` (now only);
- ``stab-ship``, ``sine``: the first ``eots run SCENARIO --controller aibsm|nftsm``;
- ``main-law``: a script that defines and registers a law in ``__main__`` and runs it,
  the engine's kernels already in the cache where the commit can cache them (now: after
  an untimed warm-up; before, a ``__main__`` law compiled its whole engine uncached);
- ``make-test``, ``make-reproduce``: ``make test`` and ``make reproduce`` of the clone,
  the virtual environment's creation and install included (pip's cache is under
  ``XDG_CACHE_HOME`` too, so it downloads again: a fresh machine).

Targets (the one-engine issue): kernels ≤ 90 s, stab-ship ≤ 20 s, sine ≤ 10 s,
main-law ≤ 10 s, make-test ≤ 6 min, make-reproduce ≤ 2 min.
"""

from __future__ import annotations

import argparse
import os
import subprocess
import sys
import tempfile
import textwrap
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
TARGETS = {"kernels": 90, "warm": 90, "stab-ship": 20, "sine": 10, "main-law": 10,
           "make-test": 360, "make-reproduce": 120}

KERNELS = textwrap.dedent("""
    import warnings
    warnings.simplefilter("ignore")
    from eots import DigitalController, Reference, load_scenario, simulate
    from eots.sim.batch import simulate_batch
    short = {"duration": "0.01 s"}
    ideal = {"rig": {"mode": "ideal", "encoder_resolution": "0 deg", "angle_noise_std": "0 deg"}}
    for c in ("nftsm", "aibsm", "pid"):
        for name in ("sim-sine", "sine"):
            simulate(load_scenario(name, c, overrides=short), throw=False)
            simulate_batch([load_scenario(name, c, overrides=short)], traces=True, threads=1)
        simulate(load_scenario("stab-ship", c, overrides={**short, **ideal}), throw=False)
        simulate(load_scenario("stab-ship", c, overrides=short), throw=False)
        sc = load_scenario("sine", c, overrides=short)
        DigitalController(sc.controller, sc.controller_model, sample_period=1e-3).update(
            0.0, 0.0, 0.0, Reference(0.0))
""")

MAIN_LAW = textwrap.dedent("""
    import math, warnings
    from typing import Literal
    import numpy as np
    from numba import njit
    from pydantic import Field
    warnings.simplefilter("ignore")
    from eots import Scenario, load_axis, simulate
    from eots.config._base import Model
    from eots.control.registry import ControllerKind, register

    class PDGains(Model):
        kind: Literal["pd-main"] = "pd-main"
        kp: float = Field(gt=0)
        kd: float = Field(gt=0)

    @njit(inline="always")
    def pd_law(p, x, theta, omega, yd, yd1, yd2, dx, relax):
        e1, e2 = theta - yd, omega - yd1
        dx[0] = abs(e1)
        torque = p.inertia * (yd2 - p.kp * e1 - p.kd * e2)
        return torque * p.resistance / p.torque_constant + p.back_emf_constant * omega, e1, 0.0

    register(ControllerKind(
        name="pd-main", label="PD", gains=PDGains, law=pd_law, gain_fields=("kp", "kd"),
        states=("abs_error_integral",), state_units={"abs_error_integral": "rad*s"},
        initial_state=lambda gains: np.zeros(1),
        state_bounds=lambda p: (np.array([-math.inf]), np.array([math.inf]))))
    sc = Scenario(axis=load_axis("frictionless"), controller=PDGains(kp=900.0, kd=60.0),
                  reference={"kind": "sine", "components": [{"amplitude": 0.1, "frequency": 0.5}]},
                  duration=1.0, solver={"step": 1e-4, "log_period": 1e-3})
    print("rms", float(np.sqrt(np.mean(simulate(sc).error ** 2))))
""")


def clone(commit: str, where: Path) -> Path:
    """A fresh clone of this repository at ``commit`` under ``where``."""
    folder = where / f"clone-{commit}"
    subprocess.run(["git", "clone", "--quiet", "--no-checkout", str(ROOT), str(folder)],
                   check=True)
    subprocess.run(["git", "-C", str(folder), "checkout", "--quiet", commit], check=True)
    return folder


def timed(command: list[str], cwd: Path, cache: Path, src: Path | None) -> float:
    """Wall seconds of ``command`` with an empty cache (and ``src`` on the path)."""
    env = {k: v for k, v in os.environ.items() if k not in ("NUMBA_CACHE_DIR", "PYTHONPATH")}
    env["XDG_CACHE_HOME"] = str(cache)
    if src is not None:
        env["PYTHONPATH"] = str(src)
    start = time.perf_counter()
    done = subprocess.run(command, cwd=cwd, env=env, capture_output=True, text=True,
                          check=False)
    seconds = time.perf_counter() - start
    if done.returncode != 0:
        tail = (done.stdout + done.stderr).strip().splitlines()[-3:]
        raise SystemExit(f"{' '.join(command)} failed in {cwd}: {' / '.join(tail)}")
    return seconds


def measure(name: str, repo: Path, scratch: Path) -> float | None:
    """Seconds of measurement ``name`` on the clone ``repo`` (None: not on that commit)."""
    py, src = sys.executable, repo / "src"
    cache = Path(tempfile.mkdtemp(prefix=f"cache-{name}-", dir=scratch))
    cli = [py, "-m", "eots.cli.main"]
    if name == "kernels":
        return timed([py, "-c", KERNELS], repo, cache, src)
    if name == "warm":
        if not (src / "eots/cli/warm.py").is_file():
            return None
        return timed([*cli, "warm"], repo, cache, src)
    if name in ("stab-ship", "sine"):
        controller = "aibsm" if name == "stab-ship" else "nftsm"
        return timed([*cli, "run", name, "--controller", controller, "--json"], repo, cache,
                     src)
    if name == "main-law":
        script = scratch / "main_law.py"
        script.write_text(MAIN_LAW)
        if (src / "eots/sim/warm.py").is_file():  # the engine cached, the law new
            timed([py, "-c", "from eots.sim.warm import warm\nfor _ in warm(): pass"], repo,
                  cache, src)
        return timed([py, str(script)], repo, cache, src)
    target = name.removeprefix("make-")  # the README's command, with its own python3
    return timed(["make", target], repo, cache, None)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--commit", default="3d259e0", help="the older commit (3d259e0)")
    parser.add_argument("--only", nargs="+", choices=list(TARGETS), default=list(TARGETS))
    args = parser.parse_args()
    head = subprocess.run(["git", "-C", str(ROOT), "rev-parse", "--short", "HEAD"],
                          capture_output=True, text=True, check=True).stdout.strip()
    print(f"load average {os.getloadavg()[0]:.2f}; now = {head}, before = {args.commit}; "
          "each figure from an empty cache on a fresh clone")
    with tempfile.TemporaryDirectory(prefix="bench-cold-") as tmp:
        scratch = Path(tmp)
        repos = {"now": clone(head, scratch), "before": clone(args.commit, scratch)}
        print(f"{'measurement':16s} {'before':>9s} {'now':>9s} {'target':>8s}")
        for name in args.only:
            got = {label: measure(name, repo, scratch) for label, repo in repos.items()}
            shown = {k: "-" if v is None else f"{v:8.1f}s" for k, v in got.items()}
            met = got["now"] is not None and got["now"] <= TARGETS[name]
            print(f"{name:16s} {shown['before']:>9s} {shown['now']:>9s} "
                  f"{TARGETS[name]:7d}s {'met' if met else 'MISSED'}  "
                  f"(load {os.getloadavg()[0]:.2f})", flush=True)


if __name__ == "__main__":
    main()
