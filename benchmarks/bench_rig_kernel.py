"""Rig kernel alone, for quick iterations: `python benchmarks/bench_rig_kernel.py`.

Times ``eots.sim.engine.run_rig`` on a preset (default ``sine`` with NFTSM: 60 s,
1 kHz sampling, 10 plant steps per sample, 600 000 plant steps) without ``simulate``'s
packing and Result, and prints the median wall and CPU (thread) time, CPU ns per plant
step, the load average, and a digest of the logs and final state (equal digests:
bit-identical runs), and the CPU time of the same number of plant steps alone under a
U = 0 (``engine.advance_sample`` over them: no controller, log or checks; the
axis stays in presliding under the disturbance, a different regime from the run).
With ``--against DIR`` (a folder holding another commit's ``eots`` package, e.g. from
``git archive``) it times that engine too (repeatable), each in a subprocess of the same
Python, alternating them ``--rounds`` times, and prints the medians and ratios (docs/numerics.md
"Cost of a plant step").
"""

from __future__ import annotations

import argparse
import json
import os
import statistics
import subprocess
import sys
from pathlib import Path

TIMER = r"""
import hashlib, json, math, statistics, sys, time, warnings
import numpy as np
warnings.simplefilter("ignore")
from eots import load_scenario
from eots.sim.engine import N_LOG, N_PLANT
from eots.sim import engine, engine_azel
from eots.sim.packing import pack, pack_rig, pack_steps
try:  # the running measures' argument (engines since the batch kernel)
    from eots.sim.running_metrics import NO_MEASURES
    measures = (NO_MEASURES,)
except ImportError:
    measures = ()
scenario, controller, runs = sys.argv[1], sys.argv[2], int(sys.argv[3])
sc = load_scenario(scenario, controller)
k = pack(sc)
ts = sc.rig.sample_period
substeps = max(1, math.ceil(ts / sc.solver.step - 1e-9))
n = round(sc.duration / ts)
h = ts / substeps
every = max(1, round(sc.solver.log_period / h))
logs = np.empty((N_LOG + k.state0.size, n * substeps // every + 1))
steps = pack_steps(h, n, every, sc.solver.max_rate)
rig = pack_rig(sc.rig, sc.controller_model, substeps, n)
run_rig = engine.run_rig
def run():
    X = np.zeros(N_PLANT + k.state0.size)
    X[0], X[1] = sc.initial_angle, sc.initial_rate
    X[N_PLANT:] = k.state0
    out = run_rig(X, k.plant, k.controller, k.signals, steps, rig, logs, *measures)
    return X, out
run()  # compile or load from cache
times, cpus = [], []
for _ in range(runs):
    t, c = time.perf_counter(), time.thread_time()
    X, out = run()
    cpus.append(time.thread_time() - c)
    times.append(time.perf_counter() - t)
# the plant alone at U = 0 (presliding under the disturbance: no controller, log, check)
def plant():
    X = np.zeros(N_PLANT)
    try:
        engine.advance_sample(X, 0.0, h, n * substeps, 0.0, k.plant, k.signals, math.inf)
    except TypeError:  # engines before the plant interface: the work arrays as arguments
        engine.advance_sample(X, 0.0, h, n * substeps, 0.0, k.plant, k.signals,
                              np.zeros((15, N_PLANT)), np.zeros(8), math.inf)
    return X[0]
plant()
plant_cpus = []
for _ in range(runs):
    c = time.thread_time(); plant(); plant_cpus.append(time.thread_time() - c)
digest = hashlib.sha1(logs[:, :out[0]].tobytes() + X.tobytes()).hexdigest()[:16]
print(json.dumps({"median": statistics.median(times), "min": min(times),
                  "cpu": statistics.median(cpus), "cpu_min": min(cpus),
                  "plant_cpu": statistics.median(plant_cpus),
                  "plant_steps": n * substeps, "digest": digest, "status": out[1]}))
"""


def time_engine(src: Path, scenario: str, controller: str, runs: int) -> dict:
    """Median of ``runs`` warm kernel runs of the engine under ``src``, in a subprocess."""
    env = dict(os.environ, PYTHONPATH=str(src))
    done = subprocess.run([sys.executable, "-c", TIMER, scenario, controller, str(runs)],
                          env=env, capture_output=True, text=True, check=True)
    return json.loads(done.stdout.strip().splitlines()[-1])


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--scenario", default="sine")
    parser.add_argument("--controller", default="nftsm")
    parser.add_argument("--runs", type=int, default=9)
    parser.add_argument("--rounds", type=int, default=3)
    parser.add_argument("--against", type=Path, action="append", default=[],
                        help="another commit's src folder (repeatable)")
    args = parser.parse_args()
    here = Path(__file__).resolve().parents[1] / "src"
    engines = {"this": here, **{str(src): src for src in args.against}}
    results: dict[str, list[dict]] = {name: [] for name in engines}
    print(f"load average {os.getloadavg()[0]:.2f}; {args.scenario} rig {args.controller}, "
          f"{args.runs} warm runs x {args.rounds} rounds")
    for _ in range(args.rounds):
        for name, src in engines.items():
            results[name].append(time_engine(src, args.scenario, args.controller, args.runs))
    for name, rows in results.items():
        med = statistics.median(r["median"] for r in rows)
        best = min(r["min"] for r in rows)
        cpu = statistics.median(r["cpu"] for r in rows)
        cpu_min = min(r["cpu_min"] for r in rows)
        n = rows[0]["plant_steps"]
        print(f"{name}\n  wall median {med * 1e3:7.2f} ms  min {best * 1e3:7.2f} ms  "
              f"CPU median {cpu * 1e3:7.2f} ms = {cpu / n * 1e9:6.1f} ns/plant step "
              f"(min {cpu_min * 1e3:6.2f} ms)  "
              f"digest {rows[0]['digest']} "
              f"plant alone (U = 0) CPU median "
              f"{statistics.median(r['plant_cpu'] for r in rows) * 1e3:7.2f} ms "
              f"status {rows[0]['status']}")
    for src in args.against:
        ratios = []
        for key in ("median", "cpu", "cpu_min"):
            pick = min if key == "cpu_min" else statistics.median
            mine = pick(r[key] for r in results["this"])
            ratios.append(f"{key} {mine / pick(r[key] for r in results[str(src)]):.3f}")
        print(f"this / {src}: " + ", ".join(ratios))
    print(f"load average {os.getloadavg()[0]:.2f} at the end")


if __name__ == "__main__":
    main()
