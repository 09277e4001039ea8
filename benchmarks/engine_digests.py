"""SHA-1 of every logged signal, for every preset x controller, ideal and rig:
`python benchmarks/engine_digests.py OUT.json [--compare OTHER.json]`.

The engine's bit-for-bit check (docs/numerics.md "One engine"): run it on two commits and
compare; any signal whose digest differs is listed. Every one-axis and two-axis preset
runs in its own mode and in the other one (``rig.mode`` switched), shortened to
``--duration`` (3 s by default), with each built-in controller id; a refined ideal
``sim-sine`` run (``[solver.refine]``) covers the refinement path, and a batch of the
one-axis rig presets covers the batch kernel.
"""

from __future__ import annotations

import argparse
import hashlib
import json
import subprocess
import sys
import warnings

import numpy as np

from eots.config.presets import load_scenario

ONE_AXIS = ("sim-sine", "step-ideal", "sine-ideal", "multisine-ideal", "step", "sine",
            "multisine")
TWO_AXES = ("stab-ship", "stab-vehicle", "track-ship")
CONTROLLERS = ("nftsm", "aibsm", "pid", "nftsm-nocomp", "nftsm-fixed")
TWO_AXIS_GAINS = "tracking"
#: ``--pin-steps``: the plant steps the rig presets had before issue 22 moved them to one
#: step per 1 ms sample, so that the engine compares bit for bit with older commits
OLD_RIG_STEPS = {"step": "1e-4 s", "sine": "1e-4 s", "multisine": "1e-4 s",
                 "stab-ship": "2e-4 s", "stab-vehicle": "2e-4 s", "track-ship": "2e-4 s"}


def _digests(result) -> dict[str, str]:
    return {name: hashlib.sha1(np.ascontiguousarray(values).tobytes(),
                               usedforsecurity=False).hexdigest()
            for name, values in sorted(result.signals.items())}


def _other_mode(mode: str) -> dict:
    if mode == "rig":  # the ideal loop measures the true state
        return {"rig": {"mode": "ideal", "encoder_resolution": "0 deg",
                        "angle_noise_std": "0 deg"}}
    return {"rig": {"mode": "rig"}}


def digests(duration: str, pin_steps: bool = False) -> dict[str, dict[str, str]]:
    from eots.sim.batch import simulate_batch
    from eots.sim.simulate import simulate

    out: dict[str, dict[str, str]] = {}
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        for name in (*ONE_AXIS, *TWO_AXES):
            controllers = CONTROLLERS if name in ONE_AXIS else CONTROLLERS[:3]
            # the two-axis presets with the tracking gains they had before the stabilization
            # family (issue 21 item 4), so that older commits compare bit for bit
            gains = None if name in ONE_AXIS else TWO_AXIS_GAINS
            pinned = {"solver": {"step": OLD_RIG_STEPS[name]}} \
                if pin_steps and name in OLD_RIG_STEPS else {}
            for c in controllers:
                base = load_scenario(name, c, gains=gains, overrides={"duration": duration})
                for label, extra in (("own", {}), ("other", _other_mode(base.rig.mode))):
                    sc = load_scenario(name, c, gains=gains,
                                       overrides={"duration": duration, **pinned, **extra})
                    out[f"{name}/{c}/{label}:{sc.rig.mode}"] = _digests(simulate(sc, throw=False))
        refined = load_scenario("sim-sine", "nftsm", overrides={
            "duration": duration, "solver": {"refine": {"rate_error_below": "1e-3 rad/s",
                                                        "substeps": 8}}})
        out["sim-sine/nftsm/refined"] = _digests(simulate(refined))
        batch = [load_scenario(n, c, overrides={"duration": duration} | (
                     {"solver": {"step": OLD_RIG_STEPS[n]}} if pin_steps else {}))
                 for n in ("step", "sine", "multisine") for c in ("nftsm", "pid")]
        for i, r in enumerate(simulate_batch(batch, traces=True)):
            out[f"batch/{i}"] = _digests(r.result)
    return out


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("out")
    parser.add_argument("--duration", default="3 s")
    parser.add_argument("--compare", help="a file an earlier run wrote")
    parser.add_argument("--pin-steps", action="store_true",
                        help="run the rig presets at their plant steps before issue 22")
    args = parser.parse_args()
    commit = subprocess.run(["git", "rev-parse", "HEAD"], capture_output=True, text=True,
                            check=False).stdout.strip()
    doc = {"commit": commit, "duration": args.duration,
           "runs": digests(args.duration, args.pin_steps)}
    with open(args.out, "w") as fh:
        json.dump(doc, fh, indent=1, sort_keys=True)
    if args.compare is None:
        return 0
    with open(args.compare) as fh:
        other = json.load(fh)
    differ = [(run, sig) for run, sigs in other["runs"].items()
              for sig, d in sigs.items() if doc["runs"].get(run, {}).get(sig) != d]
    missing = sorted(set(other["runs"]) - set(doc["runs"]))
    n = sum(len(s) for s in other["runs"].values())
    print(f"{len(other['runs'])} runs, {n} signals against {other['commit'][:7]}: "
          f"{len(differ)} differ, {len(missing)} runs missing")
    for run, sig in differ[:40]:
        print(f"  {run} {sig}")
    print(table(doc["runs"], other["runs"]))
    return 1 if differ or missing else 0


def table(now: dict, before: dict) -> str:
    """Markdown: per preset and controller, the signals equal to ``before``'s, per mode."""
    cells: dict[str, dict[str, list[str]]] = {}
    for run, sigs in before.items():
        parts = run.split("/")
        if len(parts) < 3 or parts[0] == "batch":
            continue
        same = sum(now.get(run, {}).get(k) == d for k, d in sigs.items())
        mode = parts[2].split(":")[-1]
        cells.setdefault(parts[0], {}).setdefault(parts[1], []).append(
            f"{mode} {same}/{len(sigs)}")
    controllers = list(CONTROLLERS)
    lines = ["| preset | " + " | ".join(controllers) + " |",
             "|---" * (len(controllers) + 1) + "|"]
    for preset, row in cells.items():
        lines.append(f"| {preset} | " + " | ".join(", ".join(row.get(c, ["-"]))
                                                  for c in controllers) + " |")
    batch = [r for r in before if r.startswith("batch/")]
    same = sum(now.get(r) == before[r] for r in batch)
    lines.append(f"\nbatch kernel: {same} of {len(batch)} runs with every signal equal")
    return "\n".join(lines)


if __name__ == "__main__":
    sys.exit(main())
